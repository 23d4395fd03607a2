"""Decode bulk row tokens into :mod:`rtglint.model.rows` arrays, checking every row.

Every row of a list must match its row pattern from the grammar (``VEC3_ROW`` …
``POLYGON_ROW``). The fast path checks the shape of all rows of a block at once with numpy
(:mod:`rtglint.parse.rows.bulk`) and converts all its numbers in one call. A block that is not
uniformly well-formed takes the slow path: row by row, each row matched against the
grammar's pattern in full; a row that does not match is reported at the token at fault
(:func:`rtglint.parse.messages.diagnose_row`) and kept as an invalid placeholder row, so
indices keep their meaning. Rows the parser skipped (``BAD_ROW``) become placeholders too.
POLYGON lists are decoded by :mod:`rtglint.parse.rows.polygons`, with this module's machinery.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Iterator, Sequence
from contextlib import closing
from dataclasses import fields, replace
from typing import Any, TypeVar

import numpy as np

from rtglint.model.rows import PolygonList, RowTable
from rtglint.parse import messages
from rtglint.parse.rows import bulk
from rtglint.parse.rows import forked_chunks as split
from rtglint.reading.dialect import Dialect
from rtglint.reading.file_bytes import Buffer, count_byte, drop_pages, read_range, trim_heap
from rtglint.reading.findings import Finding, Issue
from rtglint.reading.source import SourceText, Span
from rtglint.support import forking
from rtglint.support.records import record

INT32_MAX = 2**31 - 1
_NUMERIC_BYTES = bulk.byte_table(b"0123456789.+-eE \t\r\n")
_TABLE_COLUMNS = tuple(f.name for f in fields(RowTable))  # what a list's chunks are merged by
_FRACTION_BYTES = bulk.byte_table(b".eE")


@record
class RowPiece:
    """Rows from ``line`` on: ``text[start:end]`` (``end`` -1: to the end of ``text``), or a
    skipped row (``bad``). ``text`` may be the whole file: nothing is copied until a chunk is
    decoded. With ``data`` (a file's bytes, or one chunk of them) the rows are
    ``data[start:end]`` instead, and ``text`` is unused."""

    text: str
    line: int
    bad: bool = False
    start: int = 0
    end: int = -1
    data: Buffer | None = None

    @property
    def stop(self) -> int:
        if self.end >= 0:
            return self.end
        return len(self.text) if self.data is None else len(self.data)

    @property
    def body(self) -> str:
        if self.data is not None:
            return self.raw().decode("latin-1")
        if self.start == 0 and self.end < 0:
            return self.text
        return self.text[self.start : self.stop]

    def raw(self) -> bytes:
        """The rows as bytes (latin-1: one byte per character)."""
        if self.data is None:
            return self.body.encode("latin-1")
        if self.start == 0 and self.end < 0 and isinstance(self.data, bytes):
            return self.data
        return bytes(self.data[self.start : self.stop])


CHUNK = 1 << 20  # decode big lists 1 MiB at a time: bounded temporaries, and a unit of work
SMALL = 1 << 10  # below this many characters the row-by-row path is faster than numpy's set-up


def _small(piece: RowPiece) -> bool:
    return piece.stop - piece.start < SMALL


def from_file(pieces: Sequence[RowPiece], source: SourceText) -> list[RowPiece]:
    """The pieces, with those that stand for rows left out of an elided text
    (:mod:`rtglint.reading.elided`) turned into ranges of the file's bytes (claimed)."""
    elided = source.elided
    if elided is None:
        return list(pieces)
    out = []
    for piece in pieces:
        found = None if piece.bad or piece.data is not None or piece.text is not source.text \
            else elided.claim(piece.start, piece.stop)
        if found is None:
            out.append(piece)
        else:
            out.append(RowPiece("", piece.line, False, found[0], found[1], elided.data))
    return out


def chunks(pieces: Sequence[RowPiece], size: int | None = None) -> Iterator[RowPiece]:
    """The pieces, with big ones cut at line ends into chunks of about ``size`` characters.
    A chunk of a file's bytes is copied out (and its pages released) as it is reached."""
    size = size or CHUNK
    for piece in pieces:
        if piece.data is not None and piece.end >= 0:  # a range of a file's bytes
            data = piece.data
            start, line, stop = piece.start, piece.line, piece.stop
            while start < stop:
                cut = data.find(b"\n", min(start + size, stop - 1), stop)
                end = stop if cut < 0 else cut + 1
                raw = read_range(data, start, end)
                yield RowPiece("", line, False, 0, -1, raw)
                line += count_byte(raw, 10)
                start = end
            continue
        if piece.bad or piece.stop - piece.start <= size:
            yield piece
            continue
        start, line, stop = piece.start, piece.line, piece.stop
        while start < stop:
            cut = piece.text.find("\n", min(start + size, stop - 1), stop)
            end = stop if cut < 0 else cut + 1
            yield RowPiece(piece.text, line, False, start, end)
            line += piece.text.count("\n", start, end)
            start = end


_Decoded = TypeVar("_Decoded", RowTable, PolygonList)


def _decoded(pieces: Sequence[RowPiece], fast: Callable[[RowPiece], _Decoded | None]
             ) -> Iterator[tuple[RowPiece, _Decoded | None, int]]:
    """Each chunk of the pieces with its bulk decoding (None: the chunk needs the row-by-row
    path, or is a skipped row) and its size. A big enough list in a file's bytes is shared
    with a second process (:mod:`rtglint.parse.rows.forked_chunks`)."""
    for piece in pieces:
        size = piece.stop - piece.start
        if piece.data is not None and piece.end >= 0 and size >= split.SPLIT_AT and forking.usable():
            yield from _decoded_in_two(piece, fast)
            continue
        small = _small(piece)  # (not a small last chunk of a big piece: it would make the
        for chunk in chunks([piece]):  # list's values float64, as the row-by-row path keeps them)
            yield chunk, None if chunk.bad or small else fast(chunk), chunk.stop - chunk.start


def _chunk_bounds(data: Buffer, piece: RowPiece) -> list[tuple[int, int]]:
    """The :data:`CHUNK`-sized chunks of a piece of a file's bytes, to share with a child."""
    bounds = split.bounds(data, piece.start, piece.stop, CHUNK)
    # finding the bounds mapped a page (a whole folio of the page cache) at each: the child's
    # chunks would stay mapped here, in the resident size, as this process never reads them
    drop_pages(data, piece.start, piece.stop)
    return bounds


def _decoded_in_two(piece: RowPiece, fast: Callable[[RowPiece], _Decoded | None]
                    ) -> Iterator[tuple[RowPiece, _Decoded | None, int]]:
    assert piece.data is not None
    bounds = _chunk_bounds(piece.data, piece)

    def in_child(raw: bytes) -> RowTable | PolygonList | None:
        return fast(RowPiece("", 0, False, 0, -1, raw))

    line = piece.line
    with closing(split.results(piece.data, bounds, in_child)) as results:
        for (start, end), (raw, result, newlines) in zip(bounds, results, strict=True):
            if result is None:
                assert raw is not None
                chunk = RowPiece("", line, False, 0, -1, raw)
                yield chunk, fast(chunk), end - start  # (a small last chunk too: see _decoded)
            else:  # the child counted lines from the chunk's start
                moved = replace(result, lines=_line_numbers(line, result.lines))
                yield RowPiece("", line, False, 0, 0, b""), moved, end - start  # type: ignore[misc]
            line += newlines


IssueSink = Callable[[Issue], None]


@record
class RowCheck:
    """What a row of one list must look like, and where to report one that does not."""

    list_tag: str  # VERTEX, NORMAL, TEXCOORD, COLOR, POLYGON
    pattern: re.Pattern[str]
    dialect: Dialect
    source: SourceText
    report: IssueSink
    exact: bool = False  # every value float64 (the Python API), not the linter's float32

    @property
    def value_dtype(self) -> type[np.floating]:
        """The dtype of the values of a bulk-decoded list of this kind."""
        return np.float64 if self.exact else _VALUE_DTYPE.get(self.list_tag, np.float64)

    def rows(self, piece: RowPiece) -> Iterator[tuple[int, list[str] | None]]:
        """(line, tokens) of each non-blank row of a block; tokens None when the row does not
        match the pattern (the problem is reported)."""
        for offset, raw in enumerate(piece.body.split("\n")):
            tokens = raw.split()
            if not tokens:
                continue
            line = piece.line + offset
            if self.pattern.fullmatch(raw.rstrip("\r") + "\n"):
                yield line, tokens
                continue
            code, index, message = messages.diagnose_row(self.list_tag, tokens, self.dialect)
            if index >= len(tokens):
                end = len(raw.rstrip(" \t\r")) + 1
                span = Span(line, end, line, end + 1)
            else:
                span = self.source.token_span(line, index)
            self.report(Issue(code, Finding(span, {"message": message, "what": message})))
            yield line, None


def _fromstring(text: str | bytes) -> np.ndarray | None:
    try:
        return np.fromstring(text, dtype=np.float64, sep=" ")
    except ValueError:
        return None


def _fromstring_integers(text: bytes) -> np.ndarray | None:
    """The integers of ``text`` (tokens of digits with an optional sign, checked by the
    caller); a value beyond int64 comes back as its limit, which the caller rejects."""
    try:
        return np.fromstring(text, dtype=np.int64, sep=" ")
    except ValueError:
        return None


def _invalid_number(source: SourceText, line: int, token: int, what: str) -> Issue:
    return Issue("RTG106", Finding(source.token_span(line, token), {"what": what}))


# --- numeric lists ------------------------------------------------------------------------------
def decode_rows(
    pieces: Sequence[RowPiece],
    width: int,
    *,
    counters_on: bool,
    check: RowCheck,
    max_width: int | None = None,
) -> RowTable:
    """Rows of ``width`` values (up to ``max_width`` for COLOR), each with an optional
    leading counter."""
    max_width = max_width or width
    dtype = check.value_dtype
    first: RowTable | None = None
    columns: dict[str, _Column] = {}
    pieces = from_file(pieces, check.source)
    total = sum(p.stop - p.start for p in pieces)
    done = 0

    def fast(piece: RowPiece) -> RowTable | None:
        return _decode_block(piece, width, max_width, counters_on, dtype)

    if len(pieces) == 1 and max_width == width:
        placed = _placed_in_two(pieces[0], width, dtype, fast, counters_on, check)
        if placed is not None:
            return placed
    for piece, decoded, size in _decoded(pieces, fast):
        done += size
        table = decoded if decoded is not None else _decode_rows_slow([piece], width, max_width, counters_on, check)
        if first is None:
            first = table
            continue
        if not columns:
            columns = {name: _Column() for name in _TABLE_COLUMNS}
            _add_columns(columns, first, total / done)
        _add_columns(columns, table, total / done)
    if first is None:
        return RowTable.empty(max_width)
    if not columns:
        return first
    del first
    table = RowTable(**{name: column.result() for name, column in columns.items()})
    if total >= split.SPLIT_AT:  # once per big list: a trim costs a pass over the heap
        trim_heap()
    return table


def _plain_rows(table: RowTable, width: int, dtype: type[np.floating]) -> bool:
    """Whether ``table`` is what :func:`_fixed_rows` gives: ``width`` values of ``dtype`` per
    row, no counter, every row valid (each a broadcast of one value)."""
    return (table.values.dtype == dtype and table.values.shape[1:] == (width,)
            and all(_is_constant(column) for column in (table.widths, table.has_counter, table.counters, table.valid))
            and (not len(table) or (int(table.widths[0]) == width and not table.has_counter[0]
                                    and int(table.counters[0]) == 0 and bool(table.valid[0]))))


def _placed_in_two(piece: RowPiece, width: int, dtype: type[np.floating],
                   fast: Callable[[RowPiece], RowTable | None], counters_on: bool, check: RowCheck
                   ) -> RowTable | None:
    """A big list of an elided file decoded by two processes straight into its table: the
    checkpoints of the reading pass give the line each chunk starts on, so, where every
    line is a row (blank lines only after the last), each chunk's rows have their place
    in one array in shared memory before any chunk is decoded, and each process writes the
    chunks it decodes there; nothing is sent back or copied again. A chunk that is not so
    (a blank line, a bad row, a value float32 cannot hold) keeps its own table, and the
    list is put together chunk by chunk as :func:`decode_rows` does. None where this does
    not apply: the caller decodes the list."""
    data = piece.data
    size = piece.stop - piece.start
    if data is None or piece.end < 0 or size < split.SPLIT_AT or not forking.usable():
        return None
    elided = check.source.elided
    if elided is None:
        return None
    bounds = _chunk_bounds(data, piece)
    starts = [elided.file_line_at(start) for start, _ in bounds]
    last = elided.file_line_at(piece.stop)
    if last is None or any(line is None for line in starts) or starts[0] != piece.line:
        return None  # (the last: never expected, the checkpoints and the parser agree)
    firsts = [int(line) - piece.line for line in starts]  # type: ignore[arg-type]
    lines = [*firsts[1:], last - piece.line]  # each chunk's end, in lines of the list
    itemsize = np.dtype(dtype).itemsize
    arena = forking.Arena(max(lines[-1], 1) * width * itemsize)
    values = np.frombuffer(arena.memory, dtype=dtype, count=lines[-1] * width).reshape(lines[-1], width)

    def decoded(k: int, raw: bytes, line: int) -> RowTable | int | None:
        """Chunk ``k``'s row count where its rows are in place, else its table."""
        table = fast(RowPiece("", line, False, 0, -1, raw))  # (a small last chunk too: else the copy)
        if table is None:
            return None
        room = lines[k] - firsts[k]
        if _plain_rows(table, width, dtype) and (len(table) == room or (k == len(bounds) - 1 and len(table) <= room)):
            values[firsts[k] : firsts[k] + len(table)] = table.values
            return len(table)
        return table

    def there(k: int) -> Any:
        result = decoded(k, read_range(data, *bounds[k]), 0)
        return result if result is None or isinstance(result, int) else split.pack(result)

    parts: list[RowTable | int] = []
    with closing(forking.share(len(bounds), there, 0)) as shared:
        for k, value in shared:
            line = piece.line + firsts[k]
            if value is None:  # this process's chunk (or one the child left)
                raw = read_range(data, *bounds[k])
                value = decoded(k, raw, line)
                if value is None:
                    value = _decode_rows_slow([RowPiece("", line, False, 0, -1, raw)], width, width, counters_on, check)
            elif not isinstance(value, int):
                table = split.unpack(value)
                value = replace(table, lines=_line_numbers(line, table.lines))
            parts.append(value)
    if all(isinstance(part, int) for part in parts):
        rows = firsts[-1] + int(parts[-1])  # type: ignore[arg-type]
        table = _plain_table(values[:rows], _consecutive_lines(piece.line, rows))
    else:
        columns = {name: _Column() for name in _TABLE_COLUMNS}
        for k, part in enumerate(parts):
            if isinstance(part, int):
                part = _plain_table(values[firsts[k] : firsts[k] + part], _consecutive_lines(piece.line + firsts[k], part))
            _add_columns(columns, part, len(bounds) / (k + 1))
        table = RowTable(**{name: column.result() for name, column in columns.items()})
    trim_heap()
    return table


def _add_columns(columns: dict[str, _Column], table: object, scale: float) -> None:
    for name, column in columns.items():
        column.add(getattr(table, name), scale)


# VERTEX and TEXCOORD values are kept as float32, what the format's readers store (no rule
# computes with them; a value float32 cannot hold keeps its chunk float64). NORMAL and COLOR
# rows stay float64: RTG603 and RTG607 compute with and print them.
_VALUE_DTYPE: dict[str, type[np.floating]] = {"VERTEX": np.float32, "TEXCOORD": np.float32}


def _constant(array: np.ndarray) -> np.ndarray:
    """``array`` as a read-only broadcast of its one value when all its values are equal (no
    memory per row), else itself."""
    if array.ndim != 1 or array.size < 2:
        return array
    first = array[0]
    if not bool((array == first).all()):
        return array
    return np.broadcast_to(np.array(first, dtype=array.dtype), array.shape)


def _is_constant(array: np.ndarray) -> bool:
    """Whether every row of ``array`` is the same one row (a broadcast)."""
    return array.ndim >= 1 and array.shape[0] > 0 and array.strides[0] == 0


class _Column:
    """One column of a list's rows, put together chunk by chunk without a second copy: the
    rows are written into one array sized from the share of the list decoded so far
    (``scale``: the list's bytes over the bytes decoded), grown in place if that was short
    and trimmed at the end (``realloc``, which moves big blocks by remapping pages instead
    of copying them); a column whose every chunk is one broadcast value stays a broadcast."""

    def __init__(self) -> None:
        self.array: np.ndarray | None = None
        self.size = 0
        self.constant: np.ndarray | None = None  # the one row while every part is constant

    def add(self, part: np.ndarray, scale: float = 1.0) -> None:
        rows = int(part.shape[0])
        if not rows:
            if self.array is None and self.constant is None and self.size == 0:
                self.constant = np.zeros((1, *part.shape[1:]), dtype=part.dtype)
            return
        if self.array is None and _is_constant(part):
            if self.size == 0:
                self.constant = part[:1].copy()
                self.size = rows
                return
            if (self.constant is not None and self.constant.dtype == part.dtype
                    and self.constant.shape[1:] == part.shape[1:]
                    and self.constant.tobytes() == part[:1].tobytes()):
                self.size += rows
                return
        if self.array is None:
            dtype = part.dtype if self.constant is None else np.result_type(self.constant, part)
            capacity = int((self.size + rows) * max(scale, 1.0) * 1.02) + 64
            self.array = np.empty((capacity, *part.shape[1:]), dtype=dtype)
            if self.constant is not None and self.size:
                self.array[: self.size] = self.constant
            self.constant = None
        elif np.result_type(self.array, part) != self.array.dtype:
            self.array = self.array.astype(np.result_type(self.array, part))  # a float64 chunk
        capacity = int(self.array.shape[0])
        if self.size + rows > capacity:
            grown = max(int(capacity * 1.25), int((self.size + rows) * max(scale, 1.0) * 1.02) + 64)
            self.array.resize((grown, *self.array.shape[1:]), refcheck=False)
        self.array[self.size : self.size + rows] = part
        self.size += rows

    def result(self) -> np.ndarray:
        if self.array is None:
            assert self.constant is not None
            return np.broadcast_to(self.constant, (self.size, *self.constant.shape[1:]))
        if self.array.shape[0] != self.size:
            self.array.resize((self.size, *self.array.shape[1:]), refcheck=False)
        array, self.array = self.array, None
        return array


def _consecutive_lines(first: int, rows: int) -> np.ndarray:
    """Lines ``first, first + 1, …`` of ``rows`` rows, as :func:`_line_numbers` gives them."""
    return np.arange(first, first + rows, dtype=np.int32 if first + rows - 1 <= INT32_MAX else np.int64)


def _line_numbers(first: int, rows: np.ndarray) -> np.ndarray:
    """1-based line numbers, int32 where they fit."""
    last = first + (int(rows[-1]) if rows.size else 0)
    return (rows.astype(np.int32) + np.int32(first)) if last <= INT32_MAX else first + rows.astype(np.int64)


def _decode_rows_slow(
    pieces: Sequence[RowPiece], width: int, max_width: int, counters_on: bool, check: RowCheck
) -> RowTable:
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
                check.report(_invalid_number(check.source, line, 0, f"the index counter {tokens[0]} {problem}"))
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


def _decode_block(piece: RowPiece, width: int, max_width: int, counters_on: bool,
                  dtype: type[np.floating] = np.float64) -> RowTable | None:
    """All rows of a block in one go, or None when any row needs a closer look."""
    raw = piece.raw()
    if max_width == width or not counters_on:
        fixed = _fixed_rows(piece, raw, max_width, dtype)
        if fixed is not None:
            return fixed
    if raw.translate(None, _ALL_NUMERIC):  # a byte that no numeric row holds
        return None
    if max_width == width or not counters_on:
        full = _full_rows(piece, raw, max_width, dtype, counted=max_width == width)
        if full is not None:
            return full
    tokens = bulk.scan(raw)
    per_row = tokens.per_row
    if per_row.size == 0:
        return RowTable.empty(max_width)
    if int(per_row.min()) < width or int(per_row.max()) > max_width + 1:
        return None
    numbers = _fromstring(raw)
    del raw
    if numbers is None or numbers.size != tokens.count:
        return None
    has_counter = per_row > max_width
    if max_width > width:  # COLOR: a row one longer than RGB is RGBA or counter + RGB
        has_counter |= (per_row > width) & (per_row <= max_width) & counters_on
    counter_tokens = tokens.first[has_counter]
    if counter_tokens.size and (bulk.token_flags(tokens, _FRACTION_BYTES)[counter_tokens].any()
                                or (np.abs(numbers[counter_tokens]) > INT32_MAX).any()):
        return None  # the row-by-row path reports it
    rows = per_row.size
    counters = np.zeros(rows, dtype=np.int32)  # |counter| <= INT32_MAX, checked above
    counters[has_counter] = numbers[counter_tokens].astype(np.int32)  # before float32 rounds them
    numbers = _narrowed(numbers, dtype)
    if has_counter.any():
        position = np.arange(tokens.count) - tokens.first[tokens.row_of] - has_counter[tokens.row_of]
        is_value = position >= 0
        values = np.full((rows, max_width), np.nan, dtype=numbers.dtype)
        values[tokens.row_of[is_value], position[is_value]] = numbers[is_value]
    else:  # (every row full and uncounted: _full_rows has taken the block)
        position = np.arange(tokens.count) - tokens.first[tokens.row_of]
        values = np.full((rows, max_width), np.nan, dtype=numbers.dtype)
        values[tokens.row_of, position] = numbers
    return RowTable(
        values=values,
        widths=_constant((per_row - has_counter).astype(np.int8)),
        has_counter=_constant(has_counter),
        counters=_constant(counters),
        lines=_line_numbers(piece.line, tokens.rows),
        valid=np.broadcast_to(np.True_, (rows,)),
    )


_ALL_NUMERIC = bytes(b for b in range(256) if _NUMERIC_BYTES[b])


def _narrowed(numbers: np.ndarray, dtype: type[np.floating]) -> np.ndarray:
    if dtype is np.float64:
        return numbers
    with np.errstate(over="ignore"):  # a value float32 cannot hold: found below
        narrow = numbers.astype(dtype)
    if (np.isinf(narrow) == np.isinf(numbers)).all():
        return narrow
    return numbers  # a value too large for float32: this chunk stays float64


_POWERS_OF_TEN = tuple(10.0**k for k in range(16))  # exact in float64 up to 10**22


def _first_decimals(data: np.ndarray, dots: np.ndarray) -> int | None:
    """The number of bytes (1 to 15) between the first point at ``dots`` (at least one) and
    the blank after it, or None (none, or too many, or no room after the last point)."""
    blank = np.flatnonzero(data[dots[0] + 1 : dots[0] + 17] <= 32)
    decimals = int(blank[0]) if blank.size else 0
    if not 1 <= decimals < len(_POWERS_OF_TEN) or int(dots[-1]) + decimals + 1 >= data.size:
        return None
    return decimals


def _decimals(data: np.ndarray, dots: np.ndarray) -> int | None:
    """The number of decimals (1 to 15) that follow every point at ``dots`` (at least one)
    in ``data``, or None unless every point is followed by that many digits and then a
    blank: so each point is the last of its token, at the same place from its end."""
    decimals = _first_decimals(data, dots)
    if decimals is None or not (data[dots + decimals + 1] <= 32).all():
        return None
    for k in range(1, decimals + 1):
        if not (data[dots + k] - 48 < 10).all():  # uint8: bytes below '0' wrap round
            return None
    return decimals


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
    decimals = _decimals(data, dots)
    if decimals is None:
        return None
    return _fixed_values(raw, data, dots, decimals, count)


def _fixed_values(raw: bytes, data: np.ndarray, dots: np.ndarray, decimals: int, count: int
                  ) -> np.ndarray | None:
    """The ``count`` fixed-point numbers of ``raw`` (checked by the caller: one point per
    number at ``dots``, each followed by ``decimals`` digits), read as integers."""
    integers = _fromstring_integers(raw.translate(None, b"."))
    if integers is None or integers.size != count or int(np.abs(integers).max()) >= 1 << 53:
        return None
    values = integers / _POWERS_OF_TEN[decimals]
    minus = int(np.count_nonzero(data == 45))
    if minus != int(np.count_nonzero(integers < 0)):  # a "-0.000000": each sign starts a token
        signed = np.searchsorted(dots, np.flatnonzero(data == 45))  # whose point comes next
        if int(signed[-1]) >= count:
            return None  # a sign after the last point: not a number strtod reads
        zero = signed[integers[signed] == 0]
        values[zero] = -0.0
    return values


_FIXED_BYTES = b"0123456789.- \t\r\n"  # all that rows of fixed-point numbers hold


def _fixed_rows(piece: RowPiece, raw: bytes, width: int, dtype: type[np.floating]) -> RowTable | None:
    """The commonest block of all, exporters' ``%f`` rows: every line ``width`` numbers
    ``[-]digits.digits``, with the same number ``k`` of decimals, and no blank line but
    after the last row. What :func:`_full_rows` and :func:`_fixed_point` give for it (the
    same values, to the bit), from fewer passes: no count of tokens per line and no look
    at each decimal. None for any other block.

    Why the checks below are enough, given that nothing but digits, '.', '-' and blanks
    stands in the block: each line up to the last point's holds ``width`` points (those
    after it hold no number: see below); after each point, byte ``k`` is not blank and
    byte ``k + 1`` is, and the next point comes later still, so no two
    points share a token. With every '-' at the start of a token and before a digit or a
    point, each token is a sign and digits and points, and gives the integer parse (the
    points left out) one integer. The parse must give as many integers as there are
    points: so each token holds exactly one point, no blank stands among a point's ``k``
    bytes (a byte after such a blank would start a token without a point), and all the
    bytes but signs and points are digits."""
    if not raw.endswith(b"\n") or raw.translate(None, _FIXED_BYTES):
        return None
    data = np.frombuffer(raw, dtype=np.uint8)
    dots = np.flatnonzero(data == 46)
    ends = np.flatnonzero(data == 10)
    if dots.size:  # blank lines after the last row (a list's piece runs up to the next tag)
        ends = ends[: int(np.searchsorted(ends, dots[-1])) + 1]
    rows = int(ends.size)
    count = rows * width
    if not rows or dots.size != count or len(raw[: int(ends[0])].split()) != width:
        return None  # (a first row of another width: rows with index counters, say)
    per_row = dots.reshape(rows, width)
    if not (per_row[:, -1] < ends).all() or not (per_row[1:, 0] > ends[:-1]).all():
        return None  # a line with more or fewer points than numbers
    decimals = _first_decimals(data, dots)
    if decimals is None or not ((data[dots + decimals] > 32).all() and (data[dots + decimals + 1] <= 32).all()
            and (np.diff(dots) > decimals + 1).all()):
        return None
    minus = np.flatnonzero(data == 45)
    if minus.size:  # numpy reads "- 1000000" as one integer (the block ends with "\n")
        before = data[np.maximum(minus - 1, 0)]
        after = data[minus + 1]
        if not (((minus == 0) | (before <= 32)) & ((after - 48 < 10) | (after == 46))).all():
            return None  # a sign inside a token, or before no number
    numbers = _fixed_values(raw, data, dots, decimals, count)
    if numbers is None:
        return None
    return _plain_table(_narrowed(numbers, dtype).reshape(rows, width), _consecutive_lines(piece.line, rows))


def _plain_table(values: np.ndarray, lines: np.ndarray) -> RowTable:
    """Rows of ``values`` alone, at ``lines``: no counter, every row full and valid (each of
    those columns one broadcast value)."""
    rows, width = values.shape
    return RowTable(values=values, widths=np.broadcast_to(np.int8(width), (rows,)),
                    has_counter=np.broadcast_to(np.False_, (rows,)),
                    counters=np.broadcast_to(np.int32(0), (rows,)), lines=lines,
                    valid=np.broadcast_to(np.True_, (rows,)))


def _full_rows(piece: RowPiece, raw: bytes, width: int, dtype: type[np.floating],
               counted: bool = False) -> RowTable | None:
    """The common blocks, found from the tokens per line alone (no token positions): every
    row ``width`` numbers and no counter, or (``counted``) every row an index counter and
    ``width`` numbers. None for any other block."""
    per_line = bulk.tokens_per_line(raw)
    filled = per_line > 0
    if not filled.any():
        return None
    most, least = int(per_line.max()), int(per_line[filled].min())
    if most != least or most not in (width, width + 1 if counted else width):
        return None
    rows = int(np.count_nonzero(filled))
    lines = _line_numbers(piece.line, np.flatnonzero(filled))
    if most == width + 1:
        return _counted_rows(raw, filled, rows, width, dtype, lines)
    numbers = _fixed_point(raw, rows * width)
    if numbers is None:
        numbers = _fromstring(raw)
    if numbers is None or numbers.size != rows * width:
        return None
    return _plain_table(_narrowed(numbers, dtype).reshape(rows, width), lines)


_COUNTER_LENGTH = 12  # a longer first token (or indentation) is left to the token path


def _counted_rows(raw: bytes, filled: np.ndarray, rows: int, width: int, dtype: type[np.floating],
                  lines: np.ndarray) -> RowTable | None:
    """Rows of an index counter and ``width`` numbers: the counter must be an integer
    token (no '.', 'e' or 'E') that fits in 32 bits, as on the token path."""
    data = np.frombuffer(raw, dtype=np.uint8)
    starts = np.zeros(filled.size, dtype=np.int64)
    starts[1:] = np.flatnonzero(data == 10)[: filled.size - 1] + 1
    at = starts[filled]
    for _ in range(_COUNTER_LENGTH):  # past the indentation
        blank = (data[at] == 32) | (data[at] == 9)
        if not blank.any():
            break
        at[blank] += 1
    else:
        return None
    active = np.arange(at.size)
    for _ in range(_COUNTER_LENGTH + 1):  # along each counter, up to the blank after it
        head = data[at[active]]
        if ((head == 46) | (head == 101) | (head == 69)).any():
            return None  # '.', 'e' or 'E': not an integer
        active = active[head > 32]
        if not active.size:
            break
        at[active] += 1
    else:
        return None
    numbers = _fromstring(raw)
    if numbers is None or numbers.size != rows * (width + 1):
        return None
    table = numbers.reshape(rows, width + 1)
    if (np.abs(table[:, 0]) > INT32_MAX).any():
        return None  # RTG106, row by row
    return RowTable(
        values=_narrowed(np.ascontiguousarray(table[:, 1:]), dtype),
        widths=np.broadcast_to(np.int8(width), (rows,)),
        has_counter=np.broadcast_to(np.True_, (rows,)),
        counters=_constant(table[:, 0].astype(np.int32)),
        lines=lines,
        valid=np.broadcast_to(np.True_, (rows,)),
    )


def row_span(source: SourceText, line: int) -> Span:
    return source.line_span(line)
