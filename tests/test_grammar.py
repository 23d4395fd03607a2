"""The grammars: they build, the message table is live, and the fast ROWS match is the
grammar's ROWS regular expression, whether each list's end is searched for or looked up in
the text's tag lines."""

from __future__ import annotations

import re

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from lark.exceptions import UnexpectedInput
from lark.lexer import LexerState, TextSlice

from rtglint.parse import messages
from rtglint.parse.grammars import RowEnds, grammar_path, parser, rows_text
from rtglint.parse.lark_hooks import state_number, terminal_regexp
from rtglint.reading.dialect import Dialect
from rtglint.support import tuning


@pytest.mark.parametrize("dialect", list(Dialect))
def test_grammar_builds_lalr_contextual(dialect: Dialect) -> None:
    lark = parser(dialect)
    assert lark.options.parser == "lalr" and lark.options.lexer == "contextual"
    assert grammar_path(dialect).read_text(encoding="utf-8").startswith("//")


@pytest.mark.parametrize("dialect", list(Dialect))
def test_every_message_example_is_a_syntax_error(dialect: Dialect) -> None:
    """A table entry whose example parses would never produce its message."""
    lark = parser(dialect)
    for label, texts in messages.examples(dialect).items():
        for text in texts:
            with pytest.raises(UnexpectedInput):
                lark.parse(text, start="start")
            assert label


@pytest.mark.parametrize("dialect", list(Dialect))
def test_every_example_finds_a_message(dialect: Dialect) -> None:
    """The state an example fails in maps to a message (its own or an earlier label's)."""
    lark = parser(dialect)
    for texts in messages.examples(dialect).values():
        for text in texts:
            try:
                lark.parse(text, start="start")
            except UnexpectedInput as error:
                assert messages.example_message(dialect, state_number(error)) is not None, text


_ROW_LINE = st.one_of(
    st.from_regex(r"[ \t]{0,3}[-0-9.v][-0-9 .evntNTRGB]{0,30}", fullmatch=True),
    st.from_regex(r"[ \t]{0,3}[A-Z][A-Z_]{0,12}( [a-z0-9]{1,5})?", fullmatch=True),
    st.just(""), st.just("  "), st.just("\t"),
)


@pytest.mark.parametrize("indexed", [False, True], ids=["searched", "tag lines"])
@settings(max_examples=300, deadline=None, derandomize=True)
@given(lines=st.lists(_ROW_LINE, min_size=1, max_size=12), crlf=st.booleans())
def test_fast_rows_match_is_the_rows_regex(lines: list[str], crlf: bool, indexed: bool) -> None:
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(tuning, "INDEX_TAG_LINES_FROM", 0 if indexed else 1 << 40)
        _check_rows_token(lines, crlf)


def _check_rows_token(lines: list[str], crlf: bool) -> None:
    text = ("\r\n" if crlf else "\n").join(lines) + ("\r\n" if crlf else "\n")
    lark = parser(Dialect.RTG20)
    rows = re.compile(terminal_regexp(lark, "ROWS"))
    expected = rows.match(text)
    for basic in {id(b): b for b in lark.parser.lexer.lexers.values()}.values():
        if "ROWS" in {t.name for t in basic.terminals}:
            state = LexerState(TextSlice(text, 0, len(text)))
            try:
                token = basic.next_token(state)
            except (UnexpectedInput, EOFError):
                token = None
            if expected:
                assert token is not None and token.type == "ROWS"
                assert rows_text(token, text) == expected.group()
                assert (token.end_line, token.end_column) == (state.line_ctr.line, state.line_ctr.column)
                assert token.end_line == 1 + expected.group().count("\n")
            else:
                assert token is None or token.type != "ROWS"
            break
    else:  # pragma: no cover
        pytest.fail("no lexer state produces ROWS")


_ROW_END = re.compile(r"\n[ \t]*(?=[A-Z])")
_LINE = st.one_of(
    _ROW_LINE,
    st.from_regex(r"[ \t]{5,20}[A-Z][a-z ]{0,4}", fullmatch=True),  # past the blanks numpy walks back
    st.from_regex(r"[ \t]{0,2}[0-9.]{1,4}( [A-Zé€][0-9]?){0,3}", fullmatch=True),  # letters in a row
)


@settings(max_examples=300, deadline=None, derandomize=True)
@given(lines=st.lists(_LINE, min_size=1, max_size=16), lead=st.sampled_from(["", " ", "A", "\n"]))
def test_tag_lines_end_the_rows_where_the_search_does(lines: list[str], lead: str) -> None:
    """The end of each list looked up in the tag lines is the search's, from every offset
    and up to every limit, in Latin-1 texts and (searched then) others."""
    text = lead + "\n".join(lines) + "\n"
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(tuning, "INDEX_TAG_LINES_FROM", 0)
        ends = RowEnds(text)
        ends._end(0, len(text))  # the tag lines found
    for pos in range(len(text)):
        for limit in {len(text), pos + 1, min(len(text), pos + 7), text.find("\n", pos) + 1 or len(text)}:
            found = _ROW_END.search(text, pos, limit)
            assert ends._end(pos, limit) == (found.end() if found else limit), (pos, limit)
