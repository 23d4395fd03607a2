"""Whole object sections in one token, read with the grammar's own terminals.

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
:func:`rtglint.parse.lark_hooks.read_objects_whole`) and does it in the parses that ask.
An object that does not match in full is lexed token by token as before, so every syntax
error is still found, reported and recovered from by the grammar.
"""

from __future__ import annotations

import re
from functools import cache
from typing import TYPE_CHECKING

from rtglint.model.document import Word
from rtglint.parse import lark_hooks
from rtglint.parse.grammars import rows_at
from rtglint.parse.rows.pieces import RowPiece
from rtglint.reading.source import Span
from rtglint.support.records import record

if TYPE_CHECKING:
    from lark import Lark, Token

    from rtglint.parse.lark_hooks import LinesLeftOut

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
                 lines_left_out: LinesLeftOut | None) -> tuple[int, int, int, list[ObjectText]] | None:
        """The objects one after the other from ``pos`` that match whole: where they end
        (offset, line, start of that line) and what they are; None if the first does not."""
        run: list[ObjectText] = []
        while text.startswith("OBJECT_START", pos):
            read = self.read(text, pos, limit, line, line_start, lines_left_out)
            if read is None:
                break
            found, pos, line, line_start = read
            run.append(found)
        return (pos, line, line_start, run) if run else None

    def read(self, text: str, pos: int, limit: int, line: int, line_start: int,
             lines_left_out: LinesLeftOut | None = None) -> tuple[ObjectText, int, int, int] | None:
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
            rows = rows_at(text, pos, limit, lines_left_out)  # as the lexer reads a ROWS token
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


def read_objects_whole(lark: Lark) -> None:
    """Let the lexer states of ``lark`` that may begin a section read a run of objects in
    one token, in a parse that asks for it (once per parser; the parsers are built once
    and kept)."""
    if "OBJECT_START" in lark_hooks.terminal_names(lark):  # (AnimRTG has no objects)
        lark_hooks.read_objects_whole(lark, "OBJECT_START", BLOCK, _reader(lark).read_run)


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
