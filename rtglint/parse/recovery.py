"""Parse with the dialect's grammar and recover from syntax errors, so one run reports all
it can.

Recovery is line-oriented, like the format:

* a row of a bulk list that does not match its row pattern is reported token by token,
  replaced by a ``BAD_ROW`` placeholder (the rows after it keep their index) and skipped;
* any other line that does not fit is reported and skipped;
* a line that ends early gets placeholder tokens (empty values) for what it lacks;
* a section tag inside an open section, or the end of the file, closes the open sections
  with placeholder end tags (reported as RTG101 or RTG102, the open section as related);
* where none of that helps, parsing resumes at the next section tag (the ``resume`` start).
"""

from __future__ import annotations

import re
from dataclasses import field
from typing import Any

from lark import Lark, Token, Tree
from lark.exceptions import UnexpectedCharacters, UnexpectedInput, UnexpectedToken

from rtglint.parse import lark_hooks, messages
from rtglint.parse.grammars import RowEnds, parser
from rtglint.parse.whole_sections import read_objects_whole, read_sections_whole
from rtglint.reading.dialect import Dialect
from rtglint.reading.findings import Edit, Finding, Fix, Issue, Related
from rtglint.reading.source import SourceText, Span
from rtglint.support.records import record

MAX_SYNTAX_ISSUES = 1000
_QUIET_LINES = 256  # data lines of an unknown tag skipped one by one before the rest go at once
# a line whose first word may be a tag (RTG's, or an AnimRTG channel): where a skip stops
_TAG_LINE = re.compile(r"^[ \t]*(?:[A-Z]|tran|rot|scal|sPiv|rPiv|ltm|localTM|worldTM)", re.MULTILINE)
_ROW_TERMINALS = {"ROWS"}
_LIST_TAGS = ("VERTEX", "NORMAL", "TEXCOORD", "COLOR", "POLYGON")
_CLOSERS = ("OBJECT_END", "END_MATERIAL_LIST", "END_HIERARCHY_LIST", "END_TEXTURE_TABLE",
            "END_ANIMATION_LIST")
_PLACEHOLDERS = ("NAME", "INT", "REAL", "VEC3", "VEC4", "MAT16", "TEXT", "PATH", "NODE_KIND",
                 "PIXEL_FORMAT", "ENTRIES_WORD", "HEADER_WORD", "BYTES_WORD", "CHANNEL")
_OPENERS = {
    "OBJECT_START": "the object",
    "MATERIAL_LIST": "MATERIAL_LIST",
    "HIERARCHY_LIST": "HIERARCHY_LIST",
    "TEXTURE_TABLE": "TEXTURE_TABLE",
    "ANIMATION_LIST": "ANIMATION_LIST",
}
_CLOSER_OF = {
    "OBJECT_START": "OBJECT_END",
    "MATERIAL_LIST": "END_MATERIAL_LIST",
    "HIERARCHY_LIST": "END_HIERARCHY_LIST",
    "TEXTURE_TABLE": "END_TEXTURE_TABLE",
    "ANIMATION_LIST": "END_ANIMATION_LIST",
}


def token_span(token: Token) -> Span:
    line = token.line or 1
    column = token.column or 1
    end_line = token.end_line or line
    end_column = token.end_column or column + max(len(token), 1)
    if end_line == line and end_column <= column:
        end_column = column + 1
    return Span(line, column, end_line, end_column)


@record(frozen=False)
class ParseResult:
    trees: list[Tree] = field(default_factory=list)
    issues: list[Issue] = field(default_factory=list)
    synthetic: set[int] = field(default_factory=set)  # id() of placeholder tokens
    placeholders: list[Token] = field(default_factory=list)  # keeps those ids from reuse
    stopped: bool = False  # the issue limit was reached: later syntax issues are not reported


class _Recovery:
    """The ``on_error`` handler of one parse."""

    def __init__(self, source: SourceText, dialect: Dialect, result: ParseResult) -> None:
        self.source = source
        self.text = source.text
        self.dialect = dialect
        self.result = result
        self.quiet_until = -1  # skip-cascade guard: errors before this offset are not reported
        self.data_quiet = -1  # data lines from here on follow an unknown tag: skipped quietly
        self.quiet_lines = 0  # how many such lines were skipped in a row

    # -- reporting ------------------------------------------------------------------------
    def silent(self, offset: int = -1) -> bool:
        """Whether a problem at ``offset`` goes unreported (a skip cascade, or the limit)."""
        return 0 <= offset < self.quiet_until or self.result.stopped

    def report(self, code: str, span: Span, message: str, related: tuple[Related, ...] = (),
               offset: int = -1, fix: Fix | None = None, **args: object) -> None:
        if self.silent(offset):
            return
        if len(self.result.issues) >= MAX_SYNTAX_ISSUES:
            # Say so once; recovery goes on quietly, so what follows is still checked.
            line = span.line
            message = (f"more than {MAX_SYNTAX_ISSUES} syntax problems; those from line {line} "
                       "on are not reported")
            self.result.issues.append(Issue("RTG101", Finding(span, {"message": message, "what": message})))
            self.result.stopped = True
            return
        payload: dict[str, Any] = {"message": message, "what": message}
        payload.update(args)
        self.result.issues.append(Issue(code, Finding(span, payload, related=related, fix=fix)))

    # -- helpers --------------------------------------------------------------------------
    def _line_bounds(self, offset: int) -> tuple[int, int]:
        start = self.text.rfind("\n", 0, offset) + 1
        end = self.text.find("\n", offset)
        return start, (len(self.text) if end < 0 else end)

    def _at_line_start(self, offset: int) -> bool:
        start, _ = self._line_bounds(offset)
        return self.text[start:offset].strip(" \t") == ""

    def _word_at(self, offset: int) -> tuple[str, int]:
        start, end = self._line_bounds(offset)
        left = offset
        while left > start and self.text[left - 1] not in " \t":
            left -= 1
        right = offset
        while right < end and self.text[right] not in " \t\r":
            right += 1
        return self.text[left:right], left

    def _span_of(self, offset: int, width: int) -> Span:
        line, column = self.source.position(offset)
        return Span(line, column, line, column + max(width, 1))

    def _skip_to(self, ip: Any, target: int) -> None:
        """Move the lexer to ``target`` (forward or back: a token lexed by the fallback lexer
        may have run past the line the error is on)."""
        target = max(0, min(target, len(self.text)))
        if target == lark_hooks.lexer_offset(ip):
            return
        line, column = self.source.position(target) if target < len(self.text) else (
            self.text.count("\n") + 1, 1)
        lark_hooks.move_lexer(ip, target, line, column)

    def _line_rest(self, line_end: int) -> int:
        """Where the rest of a line ends, before its CR LF."""
        return line_end - 1 if self.text[line_end - 1:line_end] == "\r" else line_end

    def _placeholder(self, ip: Any, kind: str, near: int) -> Token:
        line, column = self.source.position(min(near, max(len(self.text) - 1, 0)))
        token = Token(kind, "", start_pos=near, line=line, column=column, end_line=line,
                      end_column=column + 1, end_pos=near)
        self.result.synthetic.add(id(token))
        self.result.placeholders.append(token)
        ip.feed_token(token)
        return token

    def _open_section(self, ip: Any) -> Token | None:
        for value in reversed(lark_hooks.parse_stack(ip)):
            if isinstance(value, Token) and value.type in _OPENERS:
                return value
            if isinstance(value, Tree) and value.data in ("object_section",):
                continue
        return None

    def _list_tag(self, ip: Any) -> str | None:
        for value in reversed(lark_hooks.parse_stack(ip)):
            if isinstance(value, Token) and value.type in _LIST_TAGS:
                return value.type
            if isinstance(value, Token) and value.type in _OPENERS:
                return None
        return None

    def _repair(self, ip: Any, wanted: str, near: int) -> bool:
        """Feed placeholders and closers until ``wanted`` is acceptable."""
        for _ in range(16):
            accepts = ip.accepts()
            if wanted in accepts:
                return True
            # accepts(), not choices(): LALR tables list lookaheads a state merely shares
            choices = accepts
            # Close what is open before completing a line; complete a line before filling
            # in values (a placeholder level would open a new hierarchy node, and so on).
            pick = next((c for c in (*_CLOSERS, "_NL", *_PLACEHOLDERS) if c in choices), None)
            if pick is None:
                return False
            try:
                self._placeholder(ip, pick, near)
            except UnexpectedInput:
                return False
        return wanted in ip.accepts()

    # -- the handler ----------------------------------------------------------------------
    def __call__(self, error: UnexpectedInput) -> bool:
        if isinstance(error, UnexpectedCharacters):
            return self._characters(error)
        if isinstance(error, UnexpectedToken):
            return self._token(error)
        return False

    def _characters(self, error: UnexpectedCharacters) -> bool:
        ip = error.interactive_parser
        offset = error.pos_in_stream
        allowed = set(error.allowed or ())
        line_start, line_end = self._line_bounds(offset)
        at_start = self._at_line_start(offset)
        if allowed & _ROW_TERMINALS and at_start:
            first = self.text[line_start:line_end].split()
            if first and self._is_row(first[0]):
                return self._bad_row(ip, line_start, line_end)
        word, word_start = self._word_at(offset)
        return self._skip_bad_line(ip, word, word_start, allowed, lark_hooks.state_number(error), at_start)

    def _skip_bad_line(self, ip: Any, word: str, word_start: int, allowed: set[str],
                       state: int | None, at_start: bool) -> bool:
        """Report the line at ``word`` (unless it is a data line after an unknown tag) and
        move the lexer past it, or past the rest of it when the error is mid-line."""
        line_start, line_end = self._line_bounds(word_start)
        if at_start and not messages.looks_like_tag(word):
            quiet = line_start == self.data_quiet
            if self.result.stopped or (quiet and self.quiet_lines >= _QUIET_LINES):
                # nothing more is reported (the limit), or a long run of an unknown tag's
                # data: the lines up to the next that may start with a tag go in one step,
                # not one by one through the parser (200,000 stray rows took 25 s that way)
                found = _TAG_LINE.search(self.text, line_end + 1)
                resume = found.start() if found else len(self.text)
            elif quiet:
                resume = line_end + 1
                self.quiet_lines += 1
            else:
                resume = -1
            if resume >= 0:
                if quiet:
                    self.data_quiet = resume
                self._skip_to(ip, resume)
                return True
        self.quiet_lines = 0
        resume = self._classify_word(word, word_start, allowed, state, at_start)
        self._skip_to(ip, resume if resume is not None else
                      (line_end + 1 if at_start else self._line_rest(line_end)))
        self.quiet_until = line_end + 1
        return True

    def _is_row(self, first_word: str) -> bool:
        """Whether a line that begins with ``first_word`` where rows belong is a (bad) row:
        every line of an AnimRTG stream is; in RTG a tag begins something else."""
        return self.dialect is Dialect.ANIMRTG or not messages.looks_like_tag(first_word)

    def _bad_row(self, ip: Any, line_start: int, line_end: int) -> bool:
        list_tag = "STREAM" if self.dialect is Dialect.ANIMRTG else self._list_tag(ip) or "VERTEX"
        line_text = self.text[line_start:line_end]
        tokens = line_text.split()
        code, index, message = messages.diagnose_row(list_tag, tokens, self.dialect)
        line, _ = self.source.position(line_start)
        if index >= len(tokens):  # something is missing at the end of the row
            end = len(line_text.rstrip(" \t\r")) + 1
            span = Span(line, end, line, end + 1)
        else:
            span = self.source.token_span(line, index)
        self.report(code, span, message)
        line_no, column = self.source.position(line_start)
        token = Token("BAD_ROW", line_text, start_pos=line_start, line=line_no, column=column,
                      end_line=line_no, end_column=column + len(line_text), end_pos=line_end)
        ip.feed_token(token)
        self._skip_to(ip, line_end + 1)
        return True

    def _classify_word(self, word: str, word_start: int, allowed: set[str], state: int | None,
                       at_start: bool) -> int | None:
        """Report the problem at ``word``; return where to resume when a whole foreign
        section is to be skipped."""
        span = self._span_of(word_start, len(word))
        if at_start and messages.looks_like_tag(word):
            other = messages.foreign_dialect(word, self.dialect)
            if other is not None:
                self.report("RTG407", span, messages.foreign_message(word, self.dialect, other),
                            offset=word_start, construct=word)
                if word in _CLOSER_OF:
                    return self._end_of_foreign_section(word, word_start)
                return None
            if not messages.known_tag(word, self.dialect):
                if not self.silent(word_start):  # the suggestion costs more than the rest
                    close = messages.close_tags(word, self.dialect)
                    fix = None
                    if len(close) == 1:  # one near miss: renaming it is a guess, but a good one
                        fix = Fix.unsafe(f"write {close[0]}", (Edit(span, close[0]),))
                    self.report("RTG104", span, f"unknown tag {word}", offset=word_start, tag=word,
                                suggestion=messages.unknown_tag_suggestion(word, self.dialect), fix=fix)
                # the data lines of an unknown tag are not reported one by one
                self.data_quiet = self._line_bounds(word_start)[1] + 1
                return None
        numeric = allowed & {"INT", "REAL", "VEC3", "VEC4", "MAT16", "COUNTER"}
        if numeric and messages.invalid_number(word):
            self.report("RTG106", span, f"{word} is not a valid number", offset=word_start)
            return None
        found = f"{word!r}" if word else "the end of the line"
        label = messages.example_message(self.dialect, state)
        if label:
            message = f"unexpected {found}: {label}"
        else:
            message = f"unexpected {found}; expected {messages.expected_list(allowed)}"
        self.report("RTG101", span, message, offset=word_start)
        return None

    def _end_of_foreign_section(self, tag: str, offset: int) -> int:
        """Just past the line that ends the foreign section opened at ``offset``, or the
        start of the next section of this dialect, whichever comes first."""
        closer = _CLOSER_OF[tag]
        position = self.text.find("\n", offset)
        while position >= 0:
            line_start = position + 1
            head = self.text[line_start:line_start + 64].lstrip(" \t")
            if head.startswith(closer):
                end = self.text.find("\n", line_start)
                return len(self.text) if end < 0 else end + 1
            if head.startswith(tuple(messages.SECTION_TAGS)):
                word = head.split(None, 1)[0] if head.split() else ""
                if messages.foreign_dialect(word, self.dialect) is None:
                    return line_start
            position = self.text.find("\n", line_start)
        return len(self.text)

    def _token(self, error: UnexpectedToken) -> bool:
        ip = error.interactive_parser
        token: Token = error.token
        expected = set(error.expected or ())
        if token.type == "$END":
            return self._end_of_file(ip, token)
        offset = token.start_pos if token.start_pos is not None else 0
        if token.type == "_NL":
            return self._line_ends_early(ip, token, offset, expected, lark_hooks.state_number(error))
        # The fallback lexer may have read a longer token than the word at the error.
        word, word_start = self._word_at(offset)
        line_start, line_end = self._line_bounds(offset)
        at_start = self._at_line_start(word_start)
        if at_start and expected & _ROW_TERMINALS and word and self._is_row(word):
            return self._bad_row(ip, line_start, line_end)
        if at_start and word in _OPENERS and messages.foreign_dialect(word, self.dialect) is None:
            self._skip_to(ip, word_start + len(word))
            opener = Token(word, word, start_pos=word_start, line=token.line, column=token.column,
                           end_line=token.line, end_column=(token.column or 1) + len(word),
                           end_pos=word_start + len(word))
            if self._close_open_sections(ip, opener):
                return True
        return self._skip_bad_line(ip, word, word_start, expected, lark_hooks.state_number(error), at_start)

    def _close_open_sections(self, ip: Any, opener: Token) -> bool:
        """A section tag inside an open section: close it with placeholders, report, go on."""
        opened = self._open_section(ip)
        if not self._repair(ip, opener.type, opener.start_pos or 0):
            return False
        related = ()
        closer = "its end tag"
        if opened is not None:
            related = (Related(token_span(opened), f"{opened} opened here"),)
            closer = _CLOSER_OF.get(opened.type, closer)
        self.report("RTG101", token_span(opener), f"{opener} begins before {closer} closes the open section",
                    related=related, offset=opener.start_pos or 0)
        ip.feed_token(opener)
        return True

    def _line_ends_early(self, ip: Any, token: Token, offset: int, expected: set[str],
                         state: int | None) -> bool:
        label = messages.example_message(self.dialect, state)
        message = (f"the line ends early: {label}" if label else
                   f"the line ends early; expected {messages.expected_list(expected)}")
        self.report("RTG101", self._span_of(offset, 1), message, offset=offset)
        if self._repair(ip, "_NL", offset):
            ip.feed_token(token)
        self.quiet_until = offset + 1
        return True

    def _end_of_file(self, ip: Any, token: Token) -> bool:
        opened = self._open_section(ip)
        near = max(len(self.text) - 1, 0)
        if not self._repair(ip, "$END", near):
            return False
        last = self.source.last_line()
        related = ()
        section = "the file's preamble"
        expected = ""
        if opened is not None:
            related = (Related(token_span(opened), f"{opened} opened here"),)
            section = _OPENERS[opened.type]
            if opened.type in ("OBJECT_START",):
                section = f"the object {self._name_after(opened)}".rstrip()
            expected = f" (no {_CLOSER_OF[opened.type]})"
        self.report("RTG102", self.source.line_span(last), f"the file ends inside {section}{expected}",
                    related=related, section=section, expected=expected)
        return True

    def _name_after(self, opened: Token) -> str:
        start = opened.end_pos or 0
        end = self.text.find("\n", start)
        words = self.text[start:end if end >= 0 else len(self.text)].split()
        return words[0] if words else ""


def parse_text(source: SourceText, dialect: Dialect, *, objects_whole: bool = True) -> ParseResult:
    """Parse ``source``; every syntax issue is in the result, never raised. Objects of the
    common shape are read whole (:mod:`rtglint.parse.whole_sections`) unless ``objects_whole``
    is off (the tests compare the two)."""
    lark: Lark = parser(dialect)
    read_objects_whole(lark)
    read_sections_whole(lark)
    result = ParseResult()
    recovery = _Recovery(source, dialect, result)
    text = source.text
    rows_at = RowEnds(text, source.elided.lines_left_out if source.elided is not None else None).rows_at
    start_symbol = "start"
    position = 0
    while position < len(text):
        try:
            result.trees.append(lark_hooks.parse(lark, text, rows_at, at=position, start=start_symbol,
                                                 on_error=recovery, objects_whole=objects_whole))
            return result
        except UnexpectedInput as error:
            offset = getattr(error, "pos_in_stream", None) or 0
            line, column = source.position(min(offset, max(len(text) - 1, 0)))
            if not any(i.finding.span.line == line for i in result.issues):
                recovery.report("RTG101", Span.point(line, column),
                                f"unexpected input; expected {messages.expected_list(getattr(error, 'expected', None) or getattr(error, 'allowed', None) or ())}")
            position = _next_section(text, max(offset, position) + 1, recovery.dialect)
            start_symbol = "resume"
    return result


def _next_section(text: str, offset: int, dialect: Dialect) -> int:
    """The offset of the next line that begins a section (or a stream line), else the end."""
    tags = tuple(messages.SECTION_TAGS)
    position = text.find("\n", offset)
    while position >= 0:
        line_start = position + 1
        stripped = text[line_start:line_start + 64].lstrip(" \t")
        if dialect is Dialect.ANIMRTG and stripped[:1].isdigit():
            return line_start
        if stripped.startswith(tags):
            return line_start
        position = text.find("\n", line_start)
    return len(text)
