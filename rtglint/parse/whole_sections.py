"""Sections read whole, each in one token, with the grammar's own terminals: runs of objects,
the preamble, material lists and hierarchy lists.

Most sections of most files are objects written line for line as the grammar says:
``OBJECT_START name counters``, perhaps ``USES_MATERIAL``, tagged lists with their rows,
``OBJECT_END``. The LALR parser takes such an object as about fifteen tokens; a file of
10^5 small objects would spend most of its time feeding them one by one. So where the
parser is about to read a section and the text holds an ``OBJECT_START`` line, the lexer
first tries to read the whole object with patterns composed of the dialect's own terminals
(``OBJECT_START``, ``NAME``, ``COUNTER``, ``USES_MATERIAL``, ``INT``, the list tags,
``SPACE_WORD``, ``ROWS``, ``OBJECT_END``, ``_NL``; nothing about them is written twice),
and then the objects that follow it the same way. When every line of an object matches,
it hands the parser one ``OBJECT_BLOCK`` token for the run of such objects, which carries
for each of them what the builder takes from an object (:func:`take_objects`, each an
:class:`ObjectText`: its words with their places, and its lists' rows), so the builder makes
the same object section from either (``tests/test_blocks.py`` compares the documents). The
lexer is taught this once per parser (:func:`read_objects_whole`, with
:func:`rtglint.parse.lark_hooks.read_whole`) and does it in the parses that ask.
An object that does not match in full is lexed token by token as before, so every syntax
error is still found, reported and recovered from by the grammar.

The preamble (header, counter and flag lines, and rtg18's selection lines), a material
list and a hierarchy list are read whole the same way (:class:`SectionReader`,
:func:`read_sections_whole`): one line pattern per line of the grammar's, composed of its
terminals, each line's words taken with the places the lexer gives them, and one
``PREAMBLE_BLOCK``, ``MATERIAL_BLOCK`` or ``HIERARCHY_BLOCK`` token handed to the parser,
which carries the section as a :class:`SectionText` (its lines' words by terminal). The
builder makes those sections' records from a :class:`SectionText` whether it was read
whole or from the parser's tree. A section with a line of any other shape (and a preamble
not followed by a section) is read token by token, so the grammar still reports it. An
export's preamble, material list and hierarchy are some 85 tokens: read whole, the parse of
a 2.3 KB Maya export costs 1.8M instructions instead of 3.4M.
"""

from __future__ import annotations

import re
from functools import cache
from typing import TYPE_CHECKING

from rtglint.model.document import Word
from rtglint.parse import lark_hooks
from rtglint.parse.rows.pieces import RowPiece
from rtglint.reading.source import Span
from rtglint.support.records import record

if TYPE_CHECKING:
    from lark import Lark, Token

    from rtglint.parse.lark_hooks import RowsFinder

BLOCK = "OBJECT_BLOCK"
_LIST_KIND = {"VERTEX": "vertex_list", "COLOR": "color_list", "NORMAL": "normal_list",
              "TEXCOORD": "texcoord_list", "POLYGON": "polygon_list"}



@record
class ListText:
    """A VERTEX, COLOR, NORMAL, TEXCOORD or POLYGON list as written."""

    kind: str  # vertex_list, color_list, normal_list, texcoord_list, polygon_list
    tag: Word
    space: Word | None  # VERTEX local|world
    pieces: tuple[RowPiece, ...]


@record
class UsesText:
    tag: Word
    index: Word | None
    name: Word | None


@record
class SectionText:
    """A section of the preamble's kind, a material list, a hierarchy list, or one of their
    lines or parts (a material, a node), as written: ``kind`` is its rule in the grammar
    (``header_line``, ``material``, ``hierarchy_node``...), ``head`` the word it starts with
    (a line's tag; None for the preamble), ``words`` its words by terminal (the first of
    each; a word the parser stood in for is not there) and ``parts`` its lines or parts. What
    the builder makes those sections' records of, read whole or token by token."""

    kind: str
    head: Word | None
    words: dict[str, Word]
    parts: tuple[SectionText, ...] = ()


@record
class ObjectText:
    """An object section as written: what the builder makes an ObjectSection of."""

    start: Word
    name: Word | None
    counters: tuple[Word, ...]
    uses: UsesText | None
    lists: tuple[ListText, ...]
    end: Word | None
    end_name: Word | None


class ObjectReader:
    """The object patterns of one grammar, and the reader that takes an object apart."""

    def __init__(self, lark: Lark) -> None:
        names = lark_hooks.terminal_names(lark)

        def term(name: str) -> str:
            return lark_hooks.terminal_regexp(lark, name)

        sep = r"[ \t]+"
        end = rf"[ \t]*(?P<nl>{term('_NL')})"
        self.header = re.compile(rf"(?P<tag>{term('OBJECT_START')}){sep}(?P<name>{term('NAME')})"
                                 rf"(?P<counters>(?:{sep}{term('COUNTER')})*){end}")
        self.counter = re.compile(rf"{sep}(?P<counter>{term('COUNTER')})")
        self.uses = (re.compile(rf"(?P<tag>{term('USES_MATERIAL')}){sep}(?P<index>{term('INT')})"
                                rf"(?:{sep}(?P<name>{term('NAME')}))?{end}")
                     if "USES_MATERIAL" in names else None)
        tags = "|".join(term(t) for t in _LIST_KIND)
        self.list_line = re.compile(rf"(?P<tag>{tags})(?:{sep}(?P<space>{term('SPACE_WORD')}))?{end}")
        self.end = re.compile(rf"(?P<tag>{term('OBJECT_END')})(?:{sep}(?P<name>{term('NAME')}))?{end}")

    def read_run(self, text: str, pos: int, limit: int, line: int, line_start: int,
                 rows_at: RowsFinder) -> tuple[int, int, int, list[ObjectText]] | None:
        """The objects one after the other from ``pos`` that match whole: where they end
        (offset, line, start of that line) and what they are; None if the first does not."""
        run: list[ObjectText] = []
        while text.startswith("OBJECT_START", pos):
            read = self.read(text, pos, limit, line, line_start, rows_at)
            if read is None:
                break
            found, pos, line, line_start = read
            run.append(found)
        return (pos, line, line_start, run) if run else None

    def read(self, text: str, pos: int, limit: int, line: int, line_start: int,
             rows_at: RowsFinder) -> tuple[ObjectText, int, int, int] | None:
        """The object at ``pos`` and where it ends (offset, line, start of that line); None
        unless the whole object matches."""

        def word(match: re.Match[str], group: str) -> Word:
            start, stop = match.span(group)
            column = start - line_start + 1
            return Word(text[start:stop], Span(line, column, line, column + stop - start))

        def optional(match: re.Match[str], group: str) -> Word | None:
            return word(match, group) if match.start(group) >= 0 else None

        def next_line(match: re.Match[str]) -> None:
            nonlocal pos, line, line_start
            start, stop = match.span("nl")
            if stop - start == 1:  # one line end, the common case (no bare CR reaches here)
                line += 1
                line_start = stop
            else:
                line += text.count("\n", start, stop)
                line_start = text.rfind("\n", start, stop) + 1
            pos = stop

        head = self.header.match(text, pos, limit)
        if head is None:
            return None
        start_word, name = word(head, "tag"), word(head, "name")
        counters: tuple[Word, ...] = ()
        if head.start("counters") < head.end("counters"):
            # up to the end of the line: a terminal's look-ahead must see the blank after it
            counters = tuple(word(m, "counter")
                             for m in self.counter.finditer(text, head.start("counters"), head.end()))
        next_line(head)
        uses: UsesText | None = None
        found = self.uses.match(text, pos, limit) if self.uses is not None else None
        if found is not None:
            uses = UsesText(word(found, "tag"), word(found, "index"), optional(found, "name"))
            next_line(found)
        lists: list[ListText] = []
        while True:
            listed = self.list_line.match(text, pos, limit)
            if listed is None:
                break
            tag = word(listed, "tag")
            space = optional(listed, "space")
            if space is not None and tag.text != "VERTEX":
                return None
            next_line(listed)
            pieces: tuple[RowPiece, ...] = ()
            rows = rows_at(pos, limit)  # as the lexer reads a ROWS token
            if rows is not None:
                stop, lines, after = rows
                pieces = (RowPiece(text, line, False, pos, stop),)
                line, line_start, pos = line + lines, after, stop
            lists.append(ListText(_LIST_KIND[tag.text], tag, space, pieces))
        closing = self.end.match(text, pos, limit)
        if closing is None:
            return None
        read = ObjectText(start_word, name, counters, uses, tuple(lists), word(closing, "tag"),
                          optional(closing, "name"))
        next_line(closing)
        return read, pos, line, line_start


@cache
def read_objects_whole(lark: Lark) -> None:
    """Let the lexer states of ``lark`` that may begin a section read a run of objects in
    one token, in a parse that asks for it (once per parser; the parsers are built once
    and kept)."""
    if "OBJECT_START" in lark_hooks.terminal_names(lark):  # (AnimRTG has no objects)
        lark_hooks.read_whole(lark, "OBJECT_START", BLOCK, _reader(lark).read_run)


@cache
def _reader(lark: Lark) -> ObjectReader:
    return ObjectReader(lark)


def take_objects(token: Token) -> list[ObjectText]:
    """The objects an ``OBJECT_BLOCK`` token stands for, handed over once: the token lets
    go of them (the builder is done with each as it goes, and a tree of 10^5 objects does
    not keep them all to its end)."""
    assert isinstance(token, lark_hooks.ReadToken)
    objects: list[ObjectText] = token.read
    token.read = []
    return objects


# --- the preamble, material lists and hierarchy lists, read whole ----------------------------------
PREAMBLE_BLOCK = "PREAMBLE_BLOCK"
MATERIAL_BLOCK = "MATERIAL_BLOCK"
HIERARCHY_BLOCK = "HIERARCHY_BLOCK"
SECTION_BLOCKS = frozenset((PREAMBLE_BLOCK, MATERIAL_BLOCK, HIERARCHY_BLOCK))
# what may follow the preamble: a section, else the parser says what the line is
_SECTION_TAGS = ("MATERIAL_LIST", "HIERARCHY_LIST", "OBJECT_START", "ANIMATION_LIST", "TEXTURE_TABLE")
_DIGITS = 9  # an integer of more digits may not fit in 32 bits: left to the parser (RTG106)


class _Line:
    """One line pattern: its rule, and for each of its terminals (the first the line's tag;
    one past the first may be left out) the number of its group in the pattern."""

    __slots__ = ("kind", "pattern", "groups", "newline")

    def __init__(self, kind: str, pattern: re.Pattern[str], terminals: tuple[str, ...]) -> None:
        self.kind = kind
        self.pattern = pattern
        self.groups = tuple((pattern.groupindex[f"g{k}"], terminal) for k, terminal in enumerate(terminals))
        self.newline = pattern.groupindex["nl"]


class _Walk:
    """The lines of a section from ``pos`` on, each matched whole by a line pattern and made
    a :class:`SectionText` whose words have the places the lexer gives the tokens."""

    __slots__ = ("text", "pos", "limit", "line", "line_start")

    def __init__(self, text: str, pos: int, limit: int, line: int, line_start: int) -> None:
        self.text, self.pos, self.limit, self.line, self.line_start = text, pos, limit, line, line_start

    def read(self, form: _Line, parts: tuple[SectionText, ...] = ()) -> SectionText | None:
        """The line at the walk's place if ``form`` matches it whole (None else), the walk
        moved past it."""
        found = form.pattern.match(self.text, self.pos, self.limit)
        if found is None:
            return None
        spans = found.regs
        text, line, line_start = self.text, self.line, self.line_start
        words: dict[str, Word] = {}
        head: Word | None = None
        for group, terminal in form.groups:
            start, stop = spans[group]
            if start < 0:
                continue
            if terminal == "INT" and stop - start > _DIGITS:
                return None  # (it may not fit in 32 bits: the parser's RTG106)
            column = start - line_start + 1
            word = Word(text[start:stop], Span(line, column, line, column + stop - start))
            if head is None:
                head = word
            if terminal not in words:
                words[terminal] = word
        start, stop = spans[form.newline]
        if stop - start == 1:
            self.line = line + 1
            self.line_start = stop
        else:
            self.line = line + text.count("\n", start, stop)
            self.line_start = text.rfind("\n", start, stop) + 1
        self.pos = stop
        return SectionText(form.kind, head, words, parts)

    def read_any(self, forms: tuple[_Line, ...]) -> SectionText | None:
        for form in forms:
            found = self.read(form)
            if found is not None:
                return found
        return None

    def end(self, section: SectionText) -> tuple[int, int, int, SectionText]:
        return self.pos, self.line, self.line_start, section


class SectionReader:
    """The line patterns of the preamble, material lists and hierarchy lists, composed of the
    grammar's own terminals, and the readers that take such a section apart: each reads a
    section whose every line is of the grammar's common shape, else None (the parser reads
    it token by token and says what is wrong)."""

    def __init__(self, lark: Lark) -> None:
        names = lark_hooks.terminal_names(lark)

        def term(name: str) -> str:
            return lark_hooks.terminal_regexp(lark, name)

        def line(kind: str, *terminals: str, optional: int = 0) -> _Line:
            """A line of ``terminals`` (the last ``optional`` of them may be left out)."""
            pattern = ""
            for k, name in enumerate(terminals):
                item = f"(?P<g{k}>{term(name)})" if not k else rf"[ \t]+(?P<g{k}>{term(name)})"
                pattern += f"(?:{item})?" if k >= len(terminals) - optional else item
            return _Line(kind, re.compile(rf"{pattern}[ \t]*(?P<nl>{term('_NL')})"), terminals)

        self.preamble_lines = tuple(form for form in (
            line("header_line", "HEADER_TAG", "TEXT", optional=1),
            line("counter_line", "NUMBER_OF_OBJECTS", "INT"),
            line("flag_line", "FLAG_NAME", "NAME", optional=1),
            line("selection_line", "TEXTURE_MODE", "NAME", optional=1) if "TEXTURE_MODE" in names else None,
        ) if form is not None)
        self.after_preamble = re.compile("|".join(term(t) for t in _SECTION_TAGS if t in names))
        if "MATERIAL_LIST" in names:
            self.material_list = line("material_list", "MATERIAL_LIST", "INT")
            self.material = line("material", "MATERIAL", "INT")
            self.material_lines = (
                line("material_name", "NAME_TAG", "NAME"),
                line("material_property", "COLOR_PROPERTY", "VEC3"),
                line("material_property", "SCALAR_PROPERTY", "REAL"),
                line("texture_name", "TEXTURE_NAME", "NAME"),
                line("texture_path", "TEXTURE_FILENAME", "PATH"),
                line("texture_path", "FILENAME", "NAME", "FILE_WORD", "PATH"),
            )
            self.material_end = line("end", "END_MATERIAL_LIST")
        self.hierarchy_list = line("hierarchy_list", "HIERARCHY_LIST", "INFO_LEVEL", "INT", "TOP_LEVEL", optional=3)
        self.node = line("hierarchy_node", "INT", "NODE_KIND", "NAME")
        self.transforms = (line("transform", "VEC3_TAG", "VEC3"), line("transform", "LTM_TAG", "VEC4"))
        self.hierarchy_end = line("end", "END_HIERARCHY_LIST")

    def preamble(self, text: str, pos: int, limit: int, line: int, line_start: int,
                 rows_at: RowsFinder) -> tuple[int, int, int, SectionText] | None:
        """The header, counter, flag (and selection) lines, in the grammar's order, up to the
        first section."""
        walk = _Walk(text, pos, limit, line, line_start)
        lines: list[SectionText] = []
        for form in self.preamble_lines:
            while (found := walk.read(form)) is not None:
                lines.append(found)
        if walk.pos < limit and not self.after_preamble.match(text, walk.pos, limit):
            return None  # (a line the parser reports)
        return walk.end(SectionText("preamble", None, {}, tuple(lines)))

    def materials(self, text: str, pos: int, limit: int, line: int, line_start: int,
                  rows_at: RowsFinder) -> tuple[int, int, int, SectionText] | None:
        return _list_section(_Walk(text, pos, limit, line, line_start), self.material_list,
                             self.material, self.material_lines, self.material_end)

    def hierarchy(self, text: str, pos: int, limit: int, line: int, line_start: int,
                  rows_at: RowsFinder) -> tuple[int, int, int, SectionText] | None:
        return _list_section(_Walk(text, pos, limit, line, line_start), self.hierarchy_list,
                             self.node, self.transforms, self.hierarchy_end)


def _list_section(walk: _Walk, head_form: _Line, item_form: _Line, line_forms: tuple[_Line, ...],
                  end_form: _Line) -> tuple[int, int, int, SectionText] | None:
    """A material or hierarchy list from ``walk``'s place: its head line, each item (a
    material, a node) with the lines under it, and its end line; None unless all match."""
    head = walk.read(head_form)
    if head is None:
        return None
    items: list[SectionText] = []
    while (item := walk.read(item_form)) is not None:
        lines: list[SectionText] = []
        while (found := walk.read_any(line_forms)) is not None:
            lines.append(found)
        items.append(SectionText(item.kind, item.head, item.words, tuple(lines)))
    end = walk.read(end_form)
    if end is None:
        return None
    return walk.end(SectionText(head.kind, head.head, head.words | end.words, tuple(items)))


@cache
def read_sections_whole(lark: Lark) -> None:
    """Let ``lark`` read the preamble, a material list and a hierarchy list whole where it
    may, in a parse that asks for it (once per parser)."""
    names = lark_hooks.terminal_names(lark)
    if "NUMBER_OF_OBJECTS" not in names:  # (AnimRTG)
        return
    reader = SectionReader(lark)
    lark_hooks.read_whole(lark, "HEADER_TAG", PREAMBLE_BLOCK, reader.preamble, "HEADER_")
    if "MATERIAL_LIST" in names:
        lark_hooks.read_whole(lark, "MATERIAL_LIST", MATERIAL_BLOCK, reader.materials)
    lark_hooks.read_whole(lark, "HIERARCHY_LIST", HIERARCHY_BLOCK, reader.hierarchy)


def take_section(token: Token) -> SectionText:
    """The section a ``PREAMBLE_BLOCK``, ``MATERIAL_BLOCK`` or ``HIERARCHY_BLOCK`` token
    stands for."""
    assert isinstance(token, lark_hooks.ReadToken)
    section: SectionText = token.read
    return section
