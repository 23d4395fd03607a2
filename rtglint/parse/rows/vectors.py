"""VERTEX, NORMAL, TEXCOORD and COLOR rows decoded into :class:`~rtglint.model.rows.RowTable`
arrays, every row checked against its row pattern (``VEC3_ROW``, ``VEC2_ROW``, ``COLOR_ROW``).

The bulk decoders, which :mod:`rtglint.parse.rows.routes` tries in this order on a block of
rows, each giving exactly what the next would give or declining (None):

* :func:`fixed_point_rows`: exporters' ``%f`` rows, every line ``width`` numbers with the
  same number of decimals, in the fewest passes (the commonest block of all);
* :func:`full_rows`: every row the same number of values (or each an index counter and
  then the values), found from the tokens per line alone;
* :func:`token_rows`: any other block of well-formed rows, token by token with numpy
  (:mod:`rtglint.parse.rows.block_tokens`).

A block they all decline is decoded row by row (:func:`rows_one_by_one`): each row matched
against the grammar's pattern in full, a row that does not match reported at the token at
fault (:func:`rtglint.parse.messages.diagnose_row`) and kept as an invalid placeholder row,
so indices keep their meaning. Rows the parser skipped (``BAD_ROW``) become placeholders too.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import fields

import numpy as np

from rtglint.model.rows import RowTable
from rtglint.parse import messages
from rtglint.parse.rows import block_tokens
from rtglint.parse.rows.columns import (
    Column,
    add_columns,
    consecutive_lines,
    constant,
    is_constant,
    line_numbers,
    repeated,
)
from rtglint.parse.rows.numbers import (
    FRACTION_BYTES,
    INT32_MAX,
    POWERS_OF_TEN,
    decimals_of,
    first_decimals,
    fromstring,
    fromstring_integers,
    narrowed,
)
from rtglint.parse.rows.pieces import RowBlock, RowCheck, RowForm, RowPiece, invalid_number
from rtglint.support import tuning

_NUMERIC_BYTES = block_tokens.byte_table(b"0123456789.+-eE \t\r\n")
_ALL_NUMERIC = bytes(b for b in range(256) if _NUMERIC_BYTES[b])  # all that numeric rows hold
_TABLE_COLUMNS = tuple(f.name for f in fields(RowTable))  # what a list's chunks are merged by


# --- the bulk decoders, in the order they are tried ------------------------------------------
def fixed_point_rows(block: RowBlock, form: RowForm) -> RowTable | None:
    """Exporters' ``%f`` rows (:func:`_fixed_rows`); not for COLOR rows with index counters
    on, where four numbers are a counter and RGB or RGBA."""
    if form.max_width != form.width and form.counters_on:
        return None
    return _fixed_rows(block, form.max_width, form.dtype)


def full_rows(block: RowBlock, form: RowForm) -> RowTable | None:
    """Rows all of ``width`` values (or each an index counter and ``width`` values: not for
    COLOR, whose fourth number may be alpha), from the tokens per line (:func:`_full_rows`)."""
    if not block.only(_ALL_NUMERIC) or (form.max_width != form.width and form.counters_on):
        return None
    return _full_rows(block.piece, block.raw, form.max_width, form.dtype, counted=form.max_width == form.width)


def token_rows(block: RowBlock, form: RowForm) -> RowTable | None:
    """Any block of well-formed rows, token by token: the number of tokens of each row says
    whether it has a counter (COLOR: a row one longer than RGB is RGBA or a counter and RGB,
    as ``counters_on`` says); None when any row needs a closer look."""
    if not block.only(_ALL_NUMERIC):
        return None  # a byte that no numeric row holds
    piece, raw = block.piece, block.raw
    width, max_width, counters_on, dtype = form.width, form.max_width, form.counters_on, form.dtype
    tokens = block_tokens.scan(raw)
    per_row = tokens.per_row
    if per_row.size == 0:
        return RowTable.empty(max_width)
    if int(per_row.min()) < width or int(per_row.max()) > max_width + 1:
        return None
    numbers = fromstring(raw)
    if numbers is None or numbers.size != tokens.count:
        return None
    has_counter = per_row > max_width
    if max_width > width:  # COLOR: a row one longer than RGB is RGBA or counter + RGB
        has_counter |= (per_row > width) & (per_row <= max_width) & counters_on
    counter_tokens = tokens.first[has_counter]
    if counter_tokens.size and (block_tokens.token_flags(tokens, FRACTION_BYTES)[counter_tokens].any()
                                or (np.abs(numbers[counter_tokens]) > INT32_MAX).any()):
        return None  # the row-by-row path reports it
    rows = per_row.size
    counters = np.zeros(rows, dtype=np.int32)  # |counter| <= INT32_MAX, checked above
    counters[has_counter] = numbers[counter_tokens].astype(np.int32)  # before float32 rounds them
    numbers = narrowed(numbers, dtype)
    if has_counter.any():
        position = np.arange(tokens.count) - tokens.first[tokens.row_of] - has_counter[tokens.row_of]
        is_value = position >= 0
        values = np.full((rows, max_width), np.nan, dtype=numbers.dtype)
        values[tokens.row_of[is_value], position[is_value]] = numbers[is_value]
    else:  # (every row full and uncounted: full_rows has taken the block)
        position = np.arange(tokens.count) - tokens.first[tokens.row_of]
        values = np.full((rows, max_width), np.nan, dtype=numbers.dtype)
        values[tokens.row_of, position] = numbers
    return RowTable(
        values=values,
        widths=constant((per_row - has_counter).astype(np.int8)),
        has_counter=constant(has_counter),
        counters=constant(counters),
        lines=line_numbers(piece.line, tokens.rows),
        valid=repeated(True, (rows,)),
    )


# --- row by row -----------------------------------------------------------------------------
def rows_one_by_one(pieces: Sequence[RowPiece], form: RowForm, check: RowCheck) -> RowTable:
    """Every row matched against the row pattern, a bad one reported and kept as an invalid
    placeholder row (float64 values: the row-by-row path never narrows them)."""
    width, max_width, counters_on = form.width, form.max_width, form.counters_on
    if len(pieces) == 1 and not pieces[0].bad and pieces[0].stop - pieces[0].start < tuning.SMALL:
        plain = _plain_rows(pieces[0], width, max_width, check)  # (a bigger block is here because
        if plain is not None:                                     # the bulk decoders declined it)
            return plain
    values: list[list[float]] = []
    widths: list[int] = []
    has_counter: list[bool] = []
    counters: list[int] = []
    lines: list[int] = []
    valid: list[bool] = []
    nan_row = [float("nan")] * max_width

    def invalid(line: int) -> None:
        values.append(nan_row)
        widths.append(0)
        has_counter.append(False)
        counters.append(0)
        lines.append(line)
        valid.append(False)

    for piece in pieces:
        if piece.bad:
            invalid(piece.line)
            continue
        for line, tokens in check.rows(piece):
            if tokens is None:
                invalid(line)
                continue
            counted = _has_counter(len(tokens), width, max_width, counters_on)
            if counted and (not messages.is_int(tokens[0]) or abs(int(tokens[0])) > INT32_MAX):
                problem = "does not fit in 32 bits" if messages.is_int(tokens[0]) else "is not an integer"
                check.report(invalid_number(check.source, line, 0, f"the index counter {tokens[0]} {problem}"))
                invalid(line)
                continue
            numbers = tokens[1:] if counted else tokens
            values.append([float(x) for x in numbers] + [float("nan")] * (max_width - len(numbers)))
            widths.append(len(numbers))
            has_counter.append(counted)
            counters.append(int(tokens[0]) if counted else 0)
            lines.append(line)
            valid.append(True)
    return RowTable(
        values=np.array(values, dtype=np.float64).reshape(-1, max_width),
        widths=np.array(widths, dtype=np.int8),
        has_counter=np.array(has_counter, dtype=bool),
        counters=np.array(counters, dtype=np.int64),
        lines=np.array(lines, dtype=np.int64),
        valid=np.array(valid, dtype=bool),
    )


def _has_counter(ntokens: int, width: int, max_width: int, counters_on: bool) -> bool:
    if ntokens > max_width:
        return True
    if ntokens <= width:
        return False
    # COLOR: 4 tokens are RGB + counter or RGBA; the flag decides.
    return counters_on


# --- putting a list's chunks together -------------------------------------------------------
class TableMerge:
    """The chunks of one list's table put together column by column (:class:`Column`)."""

    def __init__(self) -> None:
        self.columns = {name: Column() for name in _TABLE_COLUMNS}

    def add(self, table: RowTable, scale: float) -> None:
        add_columns(self.columns, table, scale)

    def result(self) -> RowTable:
        return RowTable(**{name: column.result() for name, column in self.columns.items()})


_BLANK_LINE = re.compile(r"\n[ \t]*\r?\n")


def _plain_rows(piece: RowPiece, width: int, max_width: int, check: RowCheck) -> RowTable | None:
    """The rows of a small block in the commonest form, taken in one go: every row matches
    the pattern (checked at once, :meth:`RowCheck.all_match`), one row a line (blank lines
    only after the last), ``width`` values a row and no counter; each value as the row by
    row path reads it (``float``). None for any other block, then read row by row. (The
    rows of a 2.3 KB Maya export: 1.1M instructions row by row, 0.8M so.)"""
    body = piece.body
    rows_end = len(body.rstrip(" \t\r\n"))
    rows = body.count("\n", 0, rows_end) + 1
    tokens = body.split()
    # (each row holds ``width`` values and perhaps a counter: as many tokens as values, no counter)
    if not rows_end or len(tokens) != rows * width or _BLANK_LINE.search(body, 0, rows_end) \
            or not check.all_match(body):
        return None
    values = np.array(list(map(float, tokens)), dtype=np.float64).reshape(rows, width)
    if max_width > width:
        values = np.concatenate((values, np.full((rows, max_width - width), np.nan)), axis=1)
    return RowTable(
        values=values,
        widths=np.full(rows, width, dtype=np.int8),
        has_counter=np.zeros(rows, dtype=bool),
        counters=np.zeros(rows, dtype=np.int64),
        lines=np.arange(piece.line, piece.line + rows, dtype=np.int64),
        valid=np.ones(rows, dtype=bool),
    )


def no_rows(form: RowForm) -> RowTable:
    """The table of a list without rows."""
    return RowTable.empty(form.max_width)


def plain_rows(table: RowTable, width: int, dtype: type[np.floating]) -> bool:
    """Whether ``table`` is what :func:`_fixed_rows` gives: ``width`` values of ``dtype`` per
    row, no counter, every row valid (each a broadcast of one value)."""
    return (table.values.dtype == dtype and table.values.shape[1:] == (width,)
            and all(is_constant(column) for column in (table.widths, table.has_counter, table.counters, table.valid))
            and (not len(table) or (int(table.widths[0]) == width and not table.has_counter[0]
                                    and int(table.counters[0]) == 0 and bool(table.valid[0]))))


# --- the fixed-point and full-row blocks ------------------------------------------------------
def _fixed_point(raw: bytes, count: int) -> np.ndarray | None:
    """The ``count`` numbers of ``raw`` when every one is written ``[-]digits.digits`` with
    the same number ``k`` of decimals and no exponent (printf's ``%f``, as exporters write
    them), read as integers with the point left out and divided by 10**k: for an integer
    below 2**53 that division is correctly rounded, so each value is the one ``strtod``
    gives, to the bit (negative zeros included). Twice as fast as the float parser; None
    for any other block. (As many points as numbers, each the last of its token: one per
    number.)"""
    if b"e" in raw or b"E" in raw or b"+" in raw or not raw.endswith(b"\n"):
        return None
    data = np.frombuffer(raw, dtype=np.uint8)
    dots = np.flatnonzero(data == 46)
    if dots.size != count or not count:
        return None
    decimals = decimals_of(data, dots)
    if decimals is None:
        return None
    return _fixed_values(raw, data, dots, decimals, count)


def _fixed_values(raw: bytes, data: np.ndarray, dots: np.ndarray, decimals: int, count: int,
                  minus: np.ndarray | None = None) -> np.ndarray | None:
    """The ``count`` fixed-point numbers of ``raw`` (checked by the caller: one point per
    number at ``dots``, each followed by ``decimals`` digits), read as integers; ``minus``:
    where its signs are, if the caller found them."""
    integers = fromstring_integers(raw.translate(None, b"."))
    if integers is None or integers.size != count or int(np.abs(integers).max()) >= 1 << 53:
        return None
    values = integers / POWERS_OF_TEN[decimals]
    if minus is None:
        minus = np.flatnonzero(data == 45)
    if minus.size != int(np.count_nonzero(integers < 0)):  # a "-0.000000": each sign starts a token
        signed = np.searchsorted(dots, minus)  # whose point comes next
        if int(signed[-1]) >= count:
            return None  # a sign after the last point: not a number strtod reads
        zero = signed[integers[signed] == 0]
        values[zero] = -0.0
    return values


_FIXED_BYTES = b"0123456789.- \t\r\n"  # all that rows of fixed-point numbers hold


def _fixed_rows(block: RowBlock, width: int, dtype: type[np.floating]) -> RowTable | None:
    """The commonest block of all, exporters' ``%f`` rows: every line ``width`` numbers
    ``[-]digits.digits``, with the same number ``k`` of decimals, or blank (as between the
    small lists of a file joined end to end: :mod:`rtglint.parse.rows.gathered`). What
    :func:`_full_rows` and :func:`_fixed_point` give for it (the same values, to the bit),
    from fewer passes: no count of tokens per line and no look at each decimal. None for
    any other block.

    Why the checks below are enough, given that nothing but digits, '.', '-' and blanks
    stands in the block: each line up to the last point's holds ``width`` points or none
    (a line of none, and those after the last point's, hold no number: see below); after
    each point, byte ``k`` is not blank and byte ``k + 1`` is, and the next point comes
    later still, so no two points share a token. With every '-' at the start of a token and before a digit or a
    point, each token is a sign and digits and points, and gives the integer parse (the
    points left out) one integer. The parse must give as many integers as there are
    points: so each token holds exactly one point, no blank stands among a point's ``k``
    bytes (a byte after such a blank would start a token without a point), and all the
    bytes but signs and points are digits."""
    piece, raw = block.piece, block.raw
    if not raw.endswith(b"\n") or not block.only(_FIXED_BYTES):
        return None
    data = np.frombuffer(raw, dtype=np.uint8)
    dots = np.flatnonzero(data == 46)
    ends = np.flatnonzero(data == 10)
    if not dots.size:
        return None
    ends = ends[: int(np.searchsorted(ends, dots[-1])) + 1]  # (blank lines after the last row)
    rows = int(ends.size)
    filled: np.ndarray | None = None  # the lines that are rows, where not all are
    if dots.size != rows * width or not _points_per_line(dots, ends, width):
        points = np.diff(np.searchsorted(dots, ends), prepend=0)  # on each line
        filled = points > 0  # a line of no point is blank (or holds a number without one: below)
        rows = int(np.count_nonzero(filled))
        if dots.size != rows * width or not (points[filled] == width).all():
            return None  # a line with more or fewer points than numbers
    count = rows * width
    first = 0 if filled is None else int(np.argmax(filled))
    if len(raw[int(ends[first - 1]) + 1 if first else 0 : int(ends[first])].split()) != width:
        return None  # (a first row of another width: rows with index counters, say)
    decimals = first_decimals(data, dots)
    if decimals is None or not ((data[dots + decimals] > 32).all() and (data[dots + decimals + 1] <= 32).all()
            and (np.diff(dots) > decimals + 1).all()):
        return None
    minus = np.flatnonzero(data == 45)
    if minus.size:  # numpy reads "- 1000000" as one integer (the block ends with "\n")
        before = data[np.maximum(minus - 1, 0)]
        after = data[minus + 1]
        if not (((minus == 0) | (before <= 32)) & ((after - 48 < 10) | (after == 46))).all():
            return None  # a sign inside a token, or before no number
    numbers = _fixed_values(raw, data, dots, decimals, count, minus)
    if numbers is None:
        return None
    lines = (consecutive_lines(piece.line, rows) if filled is None
             else line_numbers(piece.line, np.flatnonzero(filled)))
    return plain_table(narrowed(numbers, dtype).reshape(rows, width), lines)


def _points_per_line(dots: np.ndarray, ends: np.ndarray, width: int) -> bool:
    """Whether each line (ending at ``ends``) holds ``width`` of the points at ``dots``, given
    that there are as many points as that makes: the cheap check of a block without a blank
    line, the common case."""
    per_row = dots.reshape(ends.size, width)
    return bool((per_row[:, -1] < ends).all() and (per_row[1:, 0] > ends[:-1]).all())


def plain_table(values: np.ndarray, lines: np.ndarray) -> RowTable:
    """Rows of ``values`` alone, at ``lines``: no counter, every row full and valid (each of
    those columns one broadcast value)."""
    rows, width = values.shape
    return RowTable(values=values, widths=repeated(width, (rows,), np.int8),
                    has_counter=repeated(False, (rows,)),
                    counters=repeated(0, (rows,), np.int32), lines=lines,
                    valid=repeated(True, (rows,)))


def _full_rows(piece: RowPiece, raw: bytes, width: int, dtype: type[np.floating],
               counted: bool = False) -> RowTable | None:
    """The common blocks, found from the tokens per line alone (no token positions): every
    row ``width`` numbers and no counter, or (``counted``) every row an index counter and
    ``width`` numbers. None for any other block."""
    per_line = block_tokens.tokens_per_line(raw)
    filled = per_line > 0
    if not filled.any():
        return None
    most, least = int(per_line.max()), int(per_line[filled].min())
    if most != least or most not in (width, width + 1 if counted else width):
        return None
    rows = int(np.count_nonzero(filled))
    lines = line_numbers(piece.line, np.flatnonzero(filled))
    if most == width + 1:
        return _counted_rows(raw, filled, rows, width, dtype, lines)
    numbers = _fixed_point(raw, rows * width)
    if numbers is None:
        numbers = fromstring(raw)
    if numbers is None or numbers.size != rows * width:
        return None
    return plain_table(narrowed(numbers, dtype).reshape(rows, width), lines)




def _counted_rows(raw: bytes, filled: np.ndarray, rows: int, width: int, dtype: type[np.floating],
                  lines: np.ndarray) -> RowTable | None:
    """Rows of an index counter and ``width`` numbers: the counter must be an integer
    token (no '.', 'e' or 'E') that fits in 32 bits, as on the token path."""
    data = np.frombuffer(raw, dtype=np.uint8)
    starts = np.zeros(filled.size, dtype=np.int64)
    starts[1:] = np.flatnonzero(data == 10)[: filled.size - 1] + 1
    at = starts[filled]
    for _ in range(tuning.COUNTER_SCAN):  # past the indentation
        blank = (data[at] == 32) | (data[at] == 9)
        if not blank.any():
            break
        at[blank] += 1
    else:
        return None
    active = np.arange(at.size)
    for _ in range(tuning.COUNTER_SCAN + 1):  # along each counter, up to the blank after it
        head = data[at[active]]
        if ((head == 46) | (head == 101) | (head == 69)).any():
            return None  # '.', 'e' or 'E': not an integer
        active = active[head > 32]
        if not active.size:
            break
        at[active] += 1
    else:
        return None
    numbers = fromstring(raw)
    if numbers is None or numbers.size != rows * (width + 1):
        return None
    table = numbers.reshape(rows, width + 1)
    if (np.abs(table[:, 0]) > INT32_MAX).any():
        return None  # RTG106, row by row
    return RowTable(
        values=narrowed(np.ascontiguousarray(table[:, 1:]), dtype),
        widths=repeated(width, (rows,), np.int8),
        has_counter=repeated(True, (rows,)),
        counters=constant(table[:, 0].astype(np.int32)),
        lines=lines,
        valid=repeated(True, (rows,)),
    )
