"""The three grammars in ``grammar/`` and their LALR parsers, built once and cached.

From an installed wheel the grammars live in ``rtglint/grammar/``; from a source checkout
in the top-level ``grammar/`` folder.
"""

from __future__ import annotations

import re
from functools import cache
from pathlib import Path
from typing import TYPE_CHECKING

from rtglint.parse import lark_hooks
from rtglint.reading.dialect import Dialect
from rtglint.support.package_data import grammar_dir

if TYPE_CHECKING:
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
    lark_hooks.scan_rows(lark, rows_at)
    lark_hooks.root_lexer_without(lark, "ROWS")
    return lark


# ROWS is /(?:[ \t]*[^A-Z \t\r\n][^\r\n]*(?:\r?\n[ \t]*)+)+/: the lines of a list up to the next
# line that starts (after blanks) with an upper-case letter. Matching it with the regular
# expression walks every character of every row; finding the next such line start with a
# search is the same match at memory speed (the reader guarantees a final newline and no bare
# CR). The token carries no copy of its rows: its value is empty and its start_pos/end_pos
# say where the rows are, so the builder slices one list at a time (rows_text()).
_ROWS_START = re.compile(r"[ \t]*[^A-Z \t\r\n]")
_ROWS_END = re.compile(r"\n[ \t]*(?=[A-Z])")


def rows_text(token: Token, text: str) -> str:
    """The rows a ROWS token stands for."""
    return str(token) or text[token.start_pos or 0 : token.end_pos or 0]


def rows_at(text: str, pos: int, limit: int, lines_left_out: LinesLeftOut | None = None
            ) -> tuple[int, int, int] | None:
    """The rows of a list that start at ``pos``: where they end (at the next line that starts
    with a tag, else at ``limit``), how many lines they take (with ``lines_left_out``, that
    of an elided text, :mod:`rtglint.reading.elided`, the lines its stand-ins stand for) and
    where the line after them starts; None when no rows start there."""
    if not _ROWS_START.match(text, pos, limit):
        return None
    found = _ROWS_END.search(text, pos, limit)
    end = found.end() if found else limit
    last_newline = text.rfind("\n", pos, end)
    if last_newline < 0:
        return None
    lines = text.count("\n", pos, end)
    if lines_left_out is not None:
        lines += lines_left_out(text, pos, end)
    return end, lines, last_newline + 1


@cache
def row_pattern(dialect: Dialect, terminal: str) -> re.Pattern[str]:
    """The compiled pattern of one row terminal (``VEC3_ROW``, ``POLYGON_ROW`` …)."""
    return re.compile(lark_hooks.terminal_regexp(parser(dialect), terminal))
