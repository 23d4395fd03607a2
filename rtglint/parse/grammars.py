"""The three grammars in ``grammar/`` and their LALR parsers, built once and cached.

From an installed wheel the grammars live in ``rtglint/grammar/``; from a source checkout
in the top-level ``grammar/`` folder.
"""

from __future__ import annotations

import re
from bisect import bisect_left
from functools import cache
from pathlib import Path
from typing import TYPE_CHECKING

from rtglint.parse import lark_hooks
from rtglint.reading.dialect import Dialect
from rtglint.support import tuning
from rtglint.support.package_data import grammar_dir

if TYPE_CHECKING:
    import numpy as np
    from lark import Lark, Token

    from rtglint.parse.lark_hooks import LinesLeftOut


def grammar_path(dialect: Dialect) -> Path:
    return grammar_dir() / f"{dialect.value}.lark"


@cache
def parser(dialect: Dialect) -> Lark:
    """The LALR parser (contextual lexer) of ``dialect``; built from Lark's cache, its lexer
    taught to find rows fast (:func:`rtglint.parse.lark_hooks.scan_rows`)."""
    from lark import Lark

    text = grammar_path(dialect).read_text(encoding="utf-8")
    lark = Lark(
        text,
        parser="lalr",
        lexer="contextual",
        start=["start", "resume", "row_pattern"],
        maybe_placeholders=False,
        cache=True,
    )
    lark_hooks.scan_rows(lark, lambda text: RowEnds(text).rows_at)
    lark_hooks.root_lexer_without(lark, "ROWS")
    return lark


# ROWS is /(?:[ \t]*[^A-Z \t\r\n][^\r\n]*(?:\r?\n[ \t]*)+)+/: the lines of a list up to the next
# line that starts (after blanks) with an upper-case letter. Matching it with the regular
# expression walks every character of every row; the end of the rows is found instead as the
# next such line start (:class:`RowEnds`: the reader guarantees a final newline and no bare
# CR). The token carries no copy of its rows: its value is empty and its start_pos/end_pos
# say where the rows are, so the builder slices one list at a time (rows_text()).
_ROWS_START = re.compile(r"[ \t]*[^A-Z \t\r\n]")
_ROWS_END = re.compile(r"\n[ \t]*(?=[A-Z])")


def rows_text(token: Token, text: str) -> str:
    """The rows a ROWS token stands for."""
    return str(token) or text[token.start_pos or 0 : token.end_pos or 0]


class RowEnds:
    """Where the rows of the lists of one text end: at the next line that starts (after
    blanks) with a tag, an upper-case letter. In a text of ``tuning.INDEX_TAG_LINES_FROM``
    characters or more the tag lines are found once, by numpy over the text's bytes
    (:func:`_tag_lines`), and each list's end is looked up in them; in a smaller one, or one
    with a character beyond Latin-1 (a language-server buffer), the end is searched for
    (``_ROWS_END``) list by list. With ``lines_left_out`` (that of an elided text,
    :mod:`rtglint.reading.elided`) the lines its stand-ins stand for are counted too."""

    __slots__ = ("text", "lines_left_out", "_tags")

    def __init__(self, text: str, lines_left_out: LinesLeftOut | None = None) -> None:
        self.text = text
        self.lines_left_out = lines_left_out
        self._tags: tuple[list[int], list[int]] | None = None

    def rows_at(self, pos: int, limit: int) -> tuple[int, int, int] | None:
        """The rows of a list that start at ``pos``: where they end (at the next line that
        starts with a tag, else at ``limit``), how many lines they take and where the line
        after them starts; None when no rows start there."""
        text = self.text
        if not _ROWS_START.match(text, pos, limit):
            return None
        end = self._end(pos, limit)
        last_newline = text.rfind("\n", pos, end)
        if last_newline < 0:
            return None
        lines = text.count("\n", pos, end)
        if self.lines_left_out is not None:
            lines += self.lines_left_out(text, pos, end)
        return end, lines, last_newline + 1

    def _end(self, pos: int, limit: int) -> int:
        """Where ``_ROWS_END`` searched for from ``pos`` up to ``limit`` ends, else ``limit``."""
        if self._tags is None and len(self.text) >= tuning.INDEX_TAG_LINES_FROM:
            self._tags = _tag_lines(self.text)
        if not self._tags:
            found = _ROWS_END.search(self.text, pos, limit)
            return found.end() if found else limit
        newlines, letters = self._tags
        index = bisect_left(newlines, pos)  # the first line end from pos on
        if index < len(letters) and letters[index] < limit:
            return letters[index]
        return limit


_BLANKS_LOOKED_AT = 8  # blanks before a letter walked back over in numpy; more in Python


def _tag_lines(text: str) -> tuple[list[int], list[int]] | tuple[()]:
    """Every match of ``_ROWS_END`` in ``text``, in order: the offsets of its line end and of
    the tag letter after it (where it ends); () for a text with a character beyond Latin-1.
    Each upper-case letter is walked back from over the blanks before it: a tag line's when
    a line end comes before them."""
    import numpy as np

    try:
        data = np.frombuffer(text.encode("latin-1"), dtype=np.uint8)  # one byte a character
    except UnicodeEncodeError:
        return ()
    letters = np.flatnonzero((data - np.uint8(65)) < 26)  # A-Z (the subtraction wraps)
    letters = letters[letters > 0]
    before = letters - 1
    def blank(at: np.ndarray) -> np.ndarray:  # a blank with a byte before it
        return ((data[at] == 32) | (data[at] == 9)) & (at > 0)

    for _ in range(_BLANKS_LOOKED_AT):
        walking = blank(before)
        if not walking.any():
            break
        before[walking] -= 1
    else:
        for at in np.flatnonzero(blank(before)).tolist():  # a long run of blanks: each byte once
            start = int(before[at])
            while start > 0 and text[start] in " \t":
                start -= 1
            before[at] = start
    found = data[before] == 10
    return before[found].tolist(), letters[found].tolist()


@cache
def row_pattern(dialect: Dialect, terminal: str) -> re.Pattern[str]:
    """The compiled pattern of one row terminal (``VEC3_ROW``, ``POLYGON_ROW`` …)."""
    return re.compile(lark_hooks.terminal_regexp(parser(dialect), terminal))
