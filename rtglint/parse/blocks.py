"""Whole object sections in one token, read with the grammar's own terminals.

Most sections of most files are objects written line for line as the grammar says:
``OBJECT_START name counters``, perhaps ``USES_MATERIAL``, tagged lists with their rows,
``OBJECT_END``. The LALR parser takes such an object as about fifteen tokens; a file of
10^5 small objects would spend most of its time feeding them one by one. So where the
parser is about to read a section and the text holds an ``OBJECT_START`` line, the lexer
first tries to read the whole object with patterns composed of the dialect's own terminals
(``OBJECT_START``, ``NAME``, ``COUNTER``, ``USES_MATERIAL``, ``INT``, the list tags,
``SPACE_WORD``, ``ROWS``, ``OBJECT_END``, ``_NL``; nothing about them is written twice).
When every line of the object matches, it hands the parser one ``OBJECT_BLOCK`` token and
keeps, beside it, the ``object_section`` subtree the parser would have built from those
tokens, token for token with the same positions (``tests/test_blocks.py`` checks that).
An object that does not match in full is lexed token by token as before, so every syntax
error is still found, reported and recovered from by the grammar.
"""

from __future__ import annotations

import re
from collections.abc import Iterator
from contextlib import contextmanager
from contextvars import ContextVar
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from lark import Lark, Token, Tree

BLOCK = "OBJECT_BLOCK"
_LIST_KIND = {"VERTEX": "vertex_list", "COLOR": "color_list", "NORMAL": "normal_list",
              "TEXCOORD": "texcoord_list", "POLYGON": "polygon_list"}

# The subtrees of the OBJECT_BLOCK tokens of the parse under way, by the token's offset.
_BLOCKS: ContextVar[dict[int, Tree] | None] = ContextVar("rtglint_object_blocks", default=None)


@contextmanager
def collecting() -> Iterator[dict[int, Tree]]:
    """Read objects whole during the parse this encloses; yields their subtrees by offset.
    Outside it the lexer reads objects token by token."""
    blocks: dict[int, Tree] = {}
    reset = _BLOCKS.set(blocks)
    try:
        yield blocks
    finally:
        _BLOCKS.reset(reset)


class ObjectReader:
    """The object patterns of one grammar, and the reader that builds the subtree."""

    def __init__(self, lark: Lark) -> None:
        from lark import Token, Tree

        self.token = Token
        self.tree = Tree
        names = {t.name for t in lark.terminals}

        def term(name: str) -> str:
            return lark.get_terminal(name).pattern.to_regexp()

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
        from rtglint.parse.grammars import ROWS_END, ROWS_START

        self.rows_start = ROWS_START
        self.rows_end = ROWS_END

    def read(self, text: str, pos: int, limit: int, line: int, line_start: int
             ) -> tuple[Tree, int, int, int] | None:
        """The ``object_section`` subtree of the object at ``pos`` and where it ends
        (offset, line, start of that line); None unless the whole object matches."""
        Token = self.token
        Tree = self.tree

        def token(kind: str, match: re.Match[str], group: str) -> Token:
            start, stop = match.span(group)
            column = start - line_start + 1
            return Token(kind, match.group(group), start, line, column, line, column + stop - start, stop)

        def next_line(match: re.Match[str]) -> None:
            nonlocal pos, line, line_start
            start, stop = match.span("nl")
            line += text.count("\n", start, stop)
            line_start = text.rfind("\n", start, stop) + 1
            pos = stop

        head = self.header.match(text, pos, limit)
        if head is None:
            return None
        children: list[Any] = [token("OBJECT_START", head, "tag"), token("NAME", head, "name")]
        if head.start("counters") < head.end("counters"):
            # up to the end of the line: a terminal's look-ahead must see the blank after it
            children.extend(token("COUNTER", m, "counter")
                            for m in self.counter.finditer(text, head.start("counters"), head.end()))
        next_line(head)
        uses = self.uses.match(text, pos, limit) if self.uses is not None else None
        if uses is not None:
            parts = [token("USES_MATERIAL", uses, "tag"), token("INT", uses, "index")]
            if uses.group("name") is not None:
                parts.append(token("NAME", uses, "name"))
            children.append(Tree("uses_material", parts))
            next_line(uses)
        while True:
            listed = self.list_line.match(text, pos, limit)
            if listed is None:
                break
            tag = listed.group("tag")
            parts = [token(tag, listed, "tag")]
            if listed.group("space") is not None:
                if tag != "VERTEX":
                    return None
                parts.append(token("SPACE_WORD", listed, "space"))
            next_line(listed)
            if self.rows_start.match(text, pos, limit):
                found = self.rows_end.search(text, pos, limit)
                if found is None:  # rows to the end of the file: no OBJECT_END
                    return None
                stop = found.end()
                rows = Token("ROWS", "", pos, line, pos - line_start + 1)
                line += text.count("\n", pos, stop)
                line_start = text.rfind("\n", pos, stop) + 1
                rows.end_line, rows.end_column, rows.end_pos = line, stop - line_start + 1, stop
                parts.append(rows)
                pos = stop
            children.append(Tree(_LIST_KIND[tag], parts))
        closing = self.end.match(text, pos, limit)
        if closing is None:
            return None
        parts = [token("OBJECT_END", closing, "tag")]
        if closing.group("name") is not None:
            parts.append(token("NAME", closing, "name"))
        children.append(Tree("object_end", parts))
        next_line(closing)
        return Tree("object_section", children), pos, line, line_start


def read_objects_whole(lark: Lark) -> None:
    """Let the lexer states that may begin a section read an object in one token."""
    from lark import Token

    lexer = getattr(lark.parser, "lexer", None)
    states = getattr(lexer, "lexers", None)
    if not states or "OBJECT_START" not in {t.name for t in lark.terminals}:
        return  # AnimRTG has no objects
    reader = ObjectReader(lark)
    for basic in {id(b): b for b in states.values()}.values():
        if "OBJECT_START" not in {t.name for t in basic.terminals}:
            continue
        regular = basic.next_token

        def next_token(lex_state: Any, parser_state: Any = None, regular: Any = regular) -> Token:
            blocks = _BLOCKS.get()
            counter = lex_state.line_ctr
            whole: str = lex_state.text.text
            pos: int = counter.char_pos
            if (blocks is None or parser_state is None or not whole.startswith("OBJECT_START", pos)
                    or BLOCK not in parser_state.parse_conf.states[parser_state.position]):
                return regular(lex_state, parser_state)
            read = reader.read(whole, pos, lex_state.text.end, counter.line, counter.line_start_pos)
            if read is None:
                return regular(lex_state, parser_state)
            tree, end, line, line_start = read
            token = Token(BLOCK, "", pos, counter.line, counter.column)
            counter.line, counter.line_start_pos, counter.char_pos = line, line_start, end
            counter.column = end - line_start + 1
            token.end_line, token.end_column, token.end_pos = counter.line, counter.column, end
            lex_state.last_token = token
            blocks[pos] = tree
            return token

        basic.next_token = next_token
