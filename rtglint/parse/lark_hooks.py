"""Every hook into Lark's internals, in one module.

rtglint parses with Lark's public API: :class:`lark.Lark` (built, then ``parse``),
:class:`lark.Token`, :class:`lark.Tree`, :mod:`lark.exceptions` and the documented methods of
the interactive parser an error hands over (``feed_token``, ``accepts``). What it needs
beyond that is here, and nowhere else (``tests/test_architecture.py`` fails on a lark
submodule imported or a name of Lark's internals reached in any other module). lark is
pinned in ``pyproject.toml`` to the minor versions this module is tested with. The hooks,
and why each is worth it:

* :func:`parse` hands Lark a :class:`lark.TextSlice` of rtglint's own (:class:`_ParseText`),
  which the lexer finds again as its ``LexerState.text``: what one parse asks of the lexer
  hooks below rides on it (whether objects are read whole, how to count the lines an
  elided text left out), not in a global, as the parsers are built once and shared. Lark
  takes a slice to start a parse part-way into a text (error recovery resumes at the next
  section without copying the rest).
* :func:`scan_rows` makes the contextual lexer's states that may read ``ROWS`` (the rows of
  a list, up to the next tag line) find them with a search instead of matching the
  terminal's regular expression, which walks every character of every row (it replaces
  those lexers' ``next_token``, and moves the ``LexerState``'s line counter past the rows):
  the rows of a big list cost the parser a search at memory speed.
* :func:`read_whole` makes the states that may begin a section read a run of objects of
  the common shape in one token (``OBJECT_BLOCK``, a :class:`ReadToken` that carries what
  was read), where the parser's state (``ParserState.position`` in its ``parse_conf``)
  accepts one: 20,000 small objects are 1.4 s with it against 3.4 s as fifteen tokens
  each. The preamble, a material list and a hierarchy list are read the same way
  (``PREAMBLE_BLOCK``, ``MATERIAL_BLOCK``, ``HIERARCHY_BLOCK``): some 85 tokens of a small
  Maya export, 1.6M of its 8.1M instructions.
* :func:`root_lexer_without` rebuilds the contextual lexer's fallback (``root_lexer``, a
  ``lark.lexer.BasicLexer`` of every terminal, made from a copy of the parser's
  ``lexer_conf``) without ``ROWS``: the fallback names the token found where another was
  expected, and with ``ROWS`` in it every junk line would be read as the start of a list
  running to the next tag, a cost quadratic in the bad lines.
* :func:`move_lexer` and :func:`parse_stack`: error recovery moves the lexer past a bad line
  (the interactive parser's ``lexer_thread.state.line_ctr``) and looks for the open
  section and list on the parser's value stack (``parser_state.value_stack``).
* :func:`state_number`: the LALR state an error happened in (the ``position`` of the
  error's parser state), by which the messages of known malformed lines are found.
* :func:`terminal_regexp` and :func:`terminal_names`: the regular expression of a terminal
  of the grammar (``TerminalDef.pattern.to_regexp()``) and the names of all: the row
  patterns and the whole-object patterns are composed of the grammar's own terminals.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from copy import copy
from functools import cache
from typing import Any

from lark import Lark, Token, Tree
from lark.exceptions import UnexpectedInput
from lark.lexer import BasicLexer, TextSlice

LinesLeftOut = Callable[[str, int, int], int]
# (pos, limit) -> the rows of a list at ``pos`` in the text of one parse: (end, lines, start
# of the line after) | None
RowsFinder = Callable[[int, int], "tuple[int, int, int] | None"]
# (text, pos, limit, line, line_start, rows_at) -> where what was read ends: (offset, line,
# start of that line), and what was read; None where it does not start at ``pos``
Reader = Callable[[str, int, int, int, int, RowsFinder], "tuple[int, int, int, Any] | None"]


class _ParseText(TextSlice):  # type: ignore[type-arg]
    """The text of one parse, with what it asks of the lexer hooks (a plain subclass: a
    dataclass would compile its methods at start-up)."""

    objects_whole: bool
    rows_at: RowsFinder

    def __init__(self, text: str, start: int, end: int, objects_whole: bool, rows_at: RowsFinder) -> None:
        super().__init__(text, start, end)
        object.__setattr__(self, "objects_whole", objects_whole)  # (a TextSlice is frozen)
        object.__setattr__(self, "rows_at", rows_at)


def parse(lark: Lark, text: str, rows_at: RowsFinder, *, at: int = 0, start: str = "start",
          on_error: Callable[[UnexpectedInput], bool] | None = None, objects_whole: bool = False) -> Tree:
    """``lark.parse`` of ``text`` from offset ``at``, the rows of its lists where ``rows_at``
    finds them (:func:`scan_rows`); with ``objects_whole`` the lexer reads objects (and
    sections) whole where :func:`read_whole` taught it to."""
    piece = _ParseText(text, at, len(text), objects_whole, rows_at)
    return lark.parse(piece, start=start, on_error=on_error)  # type: ignore[arg-type]


class ReadToken(Token):
    """A token read by a reader of :func:`read_whole`, with what it read."""

    __slots__ = ("read",)
    read: Any


def _lexers(lark: Lark, terminal: str) -> list[Any]:
    """The basic lexers of the contextual lexer's states that may match ``terminal``."""
    lexer = getattr(lark.parser, "lexer", None)
    states = getattr(lexer, "lexers", None)
    if not states:
        return []
    return [basic for basic in {id(b): b for b in states.values()}.values()
            if terminal in {t.name for t in basic.terminals}]


def _advance(lex_state: Any, token: Token, end: int, line: int, line_start: int) -> Token:
    """``token`` (at the lexer's position) ending at ``end``, on ``line`` that starts at
    ``line_start``: the lexer moved past it."""
    counter = lex_state.line_ctr
    counter.line, counter.line_start_pos, counter.char_pos = line, line_start, end
    counter.column = end - line_start + 1
    token.end_line, token.end_column, token.end_pos = line, counter.column, end
    lex_state.last_token = token
    return token


@cache
def scan_rows(lark: Lark, finder: Callable[[str], RowsFinder]) -> None:
    """Let the lexer states of ``lark`` that may read ROWS take them where the text's
    :data:`RowsFinder` says (from :func:`parse`; ``finder`` makes one for a text parsed
    otherwise), as one token whose value is empty (its start_pos/end_pos say where the rows
    are)."""
    for basic in _lexers(lark, "ROWS"):
        regular = basic.next_token

        def next_token(lex_state: Any, parser_state: Any = None, regular: Any = regular) -> Token:
            counter = lex_state.line_ctr
            text = lex_state.text
            pos: int = counter.char_pos
            rows_at = getattr(text, "rows_at", None) or finder(text.text)
            rows = rows_at(pos, text.end)
            if rows is None:
                return regular(lex_state, parser_state)
            end, lines, line_start = rows
            token = Token("ROWS", "", pos, counter.line, counter.column)
            return _advance(lex_state, token, end, counter.line + lines, line_start)

        basic.next_token = next_token


@cache
def read_whole(lark: Lark, first: str, terminal: str, read: Reader, prefix: str = "") -> None:
    """Let the lexer states of ``lark`` that may read the terminal ``first`` try ``read``
    first, in a parse that asks for it (:func:`parse`'s ``objects_whole``), at a line that
    starts with ``prefix`` (default: ``first``, a keyword's name), where the parser accepts
    ``terminal`` next: a :class:`ReadToken` of type ``terminal`` that carries what ``read``
    made of the text, else the lexer's own token."""
    prefix = prefix or first
    for basic in _lexers(lark, first):
        regular = basic.next_token

        def next_token(lex_state: Any, parser_state: Any = None, regular: Any = regular) -> Token:
            text = lex_state.text
            counter = lex_state.line_ctr
            whole: str = text.text
            pos: int = counter.char_pos
            if (parser_state is None or not getattr(text, "objects_whole", False)
                    or not whole.startswith(prefix, pos)
                    or terminal not in parser_state.parse_conf.states[parser_state.position]):
                return regular(lex_state, parser_state)
            found = read(whole, pos, text.end, counter.line, counter.line_start_pos, text.rows_at)
            if found is None:
                return regular(lex_state, parser_state)
            end, line, line_start, value = found
            token = ReadToken(terminal, "", pos, counter.line, counter.column)
            token.read = value
            return _advance(lex_state, token, end, line, line_start)

        basic.next_token = next_token


def root_lexer_without(lark: Lark, terminal: str) -> None:
    """The contextual lexer's fallback lexer (every terminal, to name the token found where
    another was expected) made without ``terminal``."""
    lexer = getattr(lark.parser, "lexer", None)
    if lexer is None or not hasattr(lexer, "root_lexer"):
        return
    conf = copy(lark.lexer_conf)
    conf.terminals = [t for t in conf.terminals if t.name != terminal]
    conf.skip_validation = True
    lexer.root_lexer = BasicLexer(conf)


def move_lexer(parser: Any, offset: int, line: int, column: int) -> None:
    """Put the lexer of an interactive ``parser`` (an error's) at ``offset``, the start of
    ``line``'s ``column``."""
    counter = parser.lexer_thread.state.line_ctr
    counter.char_pos = offset
    counter.line = line
    counter.column = column
    counter.line_start_pos = offset - column + 1


def lexer_offset(parser: Any) -> int:
    """Where the lexer of an interactive ``parser`` is."""
    return int(parser.lexer_thread.state.line_ctr.char_pos)


def parse_stack(parser: Any) -> Sequence[object]:
    """The values (tokens and trees) on an interactive ``parser``'s stack, oldest first."""
    return parser.parser_state.value_stack  # type: ignore[no-any-return]


def state_number(error: UnexpectedInput) -> int | None:
    """The number of the LALR state ``error`` happened in, if it says."""
    position = getattr(getattr(error, "state", None), "position", None)
    return position if isinstance(position, int) else None


def terminal_regexp(lark: Lark, name: str) -> str:
    """The regular expression of the terminal ``name``."""
    return lark.get_terminal(name).pattern.to_regexp()  # type: ignore[no-any-return]


def terminal_names(lark: Lark) -> frozenset[str]:
    """The names of the grammar's terminals."""
    return frozenset(t.name for t in lark.terminals)
