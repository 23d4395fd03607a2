"""The three grammars in ``grammar/`` and their LALR parsers, built once and cached.

From an installed wheel the grammars live in ``rtglint/grammar/``; from a source checkout
in the top-level ``grammar/`` folder.
"""

from __future__ import annotations

import re
from functools import cache
from pathlib import Path
from typing import TYPE_CHECKING, Any

from rtglint.reading.dialect import Dialect
from rtglint.reading.elided import ElidedLists
from rtglint.support.package_data import grammar_dir

if TYPE_CHECKING:
    from lark import Lark, Token


def grammar_path(dialect: Dialect) -> Path:
    return grammar_dir() / f"{dialect.value}.lark"


@cache
def parser(dialect: Dialect) -> Lark:
    """The LALR parser (contextual lexer) of ``dialect``; built from Lark's cache."""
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
    _scan_rows_fast(lark)
    _root_lexer_without_rows(lark)
    return lark


def _root_lexer_without_rows(lark: Lark) -> None:
    """The contextual lexer falls back to a lexer of every terminal to name the token it
    found where another was expected. With ROWS in that lexer, every junk line would be
    read as the start of a list running to the next tag: a quadratic cost over many bad
    lines. The fallback never needs ROWS (a line that is rows is handled where rows belong)."""
    from copy import copy

    from lark.lexer import BasicLexer

    lexer = getattr(lark.parser, "lexer", None)
    if lexer is None or not hasattr(lexer, "root_lexer"):
        return
    conf = copy(lark.lexer_conf)
    conf.terminals = [t for t in conf.terminals if t.name != "ROWS"]
    conf.skip_validation = True
    lexer.root_lexer = BasicLexer(conf)


# ROWS is /(?:[ \t]*[^A-Z \t\r\n][^\r\n]*(?:\r?\n[ \t]*)+)+/: the lines of a list up to the next
# line that starts (after blanks) with an upper-case letter. Matching it with the regular
# expression walks every character of every row; finding the next such line start with a
# search is the same match at memory speed (the reader guarantees a final newline and no bare
# CR). The token carries no copy of its rows: its value is empty and its start_pos/end_pos
# say where the rows are, so the builder slices one list at a time (rows_text()).
_ROWS_START = re.compile(r"[ \t]*[^A-Z \t\r\n]")
_ROWS_END = re.compile(r"\n[ \t]*(?=[A-Z])")
_lines_left_out = ElidedLists.lines_left_out


def rows_text(token: Token, text: str) -> str:
    """The rows a ROWS token stands for."""
    return str(token) or text[token.start_pos or 0 : token.end_pos or 0]


def rows_at(text: str, pos: int, limit: int) -> tuple[int, int, int] | None:
    """The rows of a list that start at ``pos``: where they end (at the next line that starts
    with a tag, else at ``limit``), how many lines they take (those an elided text left out
    included: :mod:`rtglint.reading.elided`) and where the line after them starts; None when
    no rows start there."""
    if not _ROWS_START.match(text, pos, limit):
        return None
    found = _ROWS_END.search(text, pos, limit)
    end = found.end() if found else limit
    last_newline = text.rfind("\n", pos, end)
    if last_newline < 0:
        return None
    return end, text.count("\n", pos, end) + _lines_left_out(text, pos, end), last_newline + 1


def _scan_rows_fast(lark: Lark) -> None:
    from lark import Token

    lexer = getattr(lark.parser, "lexer", None)
    states = getattr(lexer, "lexers", None)
    if not states:
        return
    for basic in {id(b): b for b in states.values()}.values():
        if "ROWS" not in {t.name for t in basic.terminals}:
            continue
        regular = basic.next_token

        def next_token(lex_state: Any, parser_state: Any = None, regular: Any = regular) -> Token:
            counter = lex_state.line_ctr
            whole: str = lex_state.text.text
            limit: int = lex_state.text.end
            pos: int = counter.char_pos
            rows = rows_at(whole, pos, limit)
            if rows is None:
                return regular(lex_state, parser_state)
            end, lines, line_start = rows
            token = Token("ROWS", "", pos, counter.line, counter.column)
            counter.line += lines
            counter.line_start_pos = line_start
            counter.char_pos = end
            counter.column = end - counter.line_start_pos + 1
            token.end_line, token.end_column, token.end_pos = counter.line, counter.column, end
            lex_state.last_token = token
            return token

        basic.next_token = next_token


@cache
def row_pattern(dialect: Dialect, terminal: str) -> re.Pattern[str]:
    """The compiled pattern of one row terminal (``VEC3_ROW``, ``POLYGON_ROW`` …)."""
    return re.compile(parser(dialect).get_terminal(terminal).pattern.to_regexp())
