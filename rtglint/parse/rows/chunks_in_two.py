"""Two processes decode one big list: the chunks of a list's rows in a file's bytes are
shared out (:func:`rtglint.support.forking.share`) between this process, which takes them
from the front, and a child forked for the list, which takes them from the back, until the
two meet, so each decodes as much as its speed allows. The child reads the same memory map
(nothing of the text is copied or sent) and sends each chunk's arrays back, raw
(:func:`pack`); this process yields its own chunks as it goes, then the child's, so the
output is the same as one process's (:func:`decoded_in_two`). A chunk the child could not
decode in bulk (or any trouble in the child) is decoded here, row by row, where its
problems are reported. A big VERTEX, NORMAL or TEXCOORD list of an elided file goes
further: each chunk's rows are written straight into their place in one shared table
(:func:`placed_in_two`).

Used only where :mod:`rtglint.parse.rows.routes` says it pays (a list of ``SPLIT_AT`` bytes
or more) and :func:`rtglint.support.forking.usable` says a child may be forked.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Sequence
from contextlib import closing
from dataclasses import replace
from typing import Any

import numpy as np

from rtglint.model.rows import IndexGroup, PolygonList, RowTable
from rtglint.parse.rows.columns import consecutive_lines, line_numbers, repeated
from rtglint.parse.rows.pieces import RowCheck, RowForm, RowPiece, Table
from rtglint.parse.rows.vectors import TableMerge, plain_rows, plain_table
from rtglint.reading.file_bytes import Buffer, count_byte, drop_pages, read_range, trim_heap
from rtglint.support import forking, tuning

_TYPES: dict[str, Any] = {"RowTable": RowTable, "PolygonList": PolygonList, "IndexGroup": IndexGroup}
# a chunk's bulk decoding (None: the chunk needs the row-by-row path)
Fast = Callable[[RowPiece], "Table | None"]


def cut_chunks(data: Buffer, start: int, stop: int, size: int) -> list[tuple[int, int]]:
    """The chunks of ``data[start:stop]``: about ``size`` bytes each, cut after a newline."""
    out = []
    while start < stop:
        cut = data.find(b"\n", min(start + size, stop - 1), stop)
        end = stop if cut < 0 else cut + 1
        out.append((start, end))
        start = end
    return out


# --- tables through the pipe ----------------------------------------------------------------
# --- tables through the pipe ----------------------------------------------------------------
def pack(value: Any) -> Any:
    """A decoded table as plain arrays (a broadcast one as its one row and shape), ready to
    be pickled with its buffers out of band (:func:`rtglint.support.forking.write_value`)."""
    if isinstance(value, np.ndarray):
        if value.ndim and value.shape[0] and value.strides[0] == 0:
            return ("constant", value[:1].copy(), value.shape)
        return ("array", np.ascontiguousarray(value))
    name = type(value).__name__
    return ("object", name, {field: pack(getattr(value, field)) for field in _TYPES[name].__slots__})


def unpack(packed: Any) -> Any:
    kind = packed[0]
    if kind == "constant":
        return repeated(packed[1], packed[2])
    if kind == "array":
        return packed[1]
    return _TYPES[packed[1]](**{field: unpack(value) for field, value in packed[2].items()})


# --- the two processes ----------------------------------------------------------------------
def _decode_in_child(data: Buffer, chunk: tuple[int, int], decode: Fast) -> tuple[int, Any] | None:
    """Chunk ``chunk`` decoded in the child: (its newlines, the packed result), or None."""
    raw = read_range(data, *chunk)
    result = decode(raw)  # type: ignore[arg-type]
    return None if result is None else (count_byte(raw, 10), pack(result))


def shared_chunks(data: Buffer, chunks: Sequence[tuple[int, int]], decode: Callable[[bytes], Table | None]
                  ) -> Iterator[tuple[bytes | None, Table | None, int]]:
    """For each chunk in order: (its bytes, None, newlines) for this process to decode, or
    (None, the child's result with lines counted from the chunk's start, newlines). A chunk
    the child did not decode comes as its bytes. Close the iterator when done (``with
    contextlib.closing``): that reaps the child, or kills it if it is still running."""
    room = tuning.ARENA_PER_BYTE * sum(end - start for start, end in chunks)
    # (transient: each chunk's arrays are copied into the list's columns as they come)
    with closing(forking.share(len(chunks), lambda k: _decode_in_child(data, chunks[k], decode), room,
                               transient=True)) as shared:
        for k, value in shared:
            if value is not None:
                newlines, packed = value
                yield None, unpack(packed), newlines
                continue
            raw = read_range(data, *chunks[k])
            yield raw, None, count_byte(raw, 10)


def _chunks_of(data: Buffer, piece: RowPiece) -> list[tuple[int, int]]:
    """The ``CHUNK``-sized chunks of a piece of a file's bytes, to share with a child."""
    bounds = cut_chunks(data, piece.start, piece.stop, tuning.CHUNK)
    # finding the bounds mapped a page (a whole folio of the page cache) at each: the child's
    # chunks would stay mapped here, in the resident size, as this process never reads them
    drop_pages(data, piece.start, piece.stop)
    return bounds


def decoded_in_two(piece: RowPiece, fast: Fast) -> Iterator[tuple[RowPiece, Table | None, int]]:
    """Each chunk of ``piece`` (a range of a file's bytes) with its bulk decoding (None: the
    chunk needs the row-by-row path) and its size, the chunks shared with a child."""
    assert piece.data is not None
    bounds = _chunks_of(piece.data, piece)

    def in_child(raw: bytes) -> Table | None:
        return fast(RowPiece("", 0, False, 0, -1, raw))

    line = piece.line
    with closing(shared_chunks(piece.data, bounds, in_child)) as results:
        for (start, end), (raw, result, newlines) in zip(bounds, results, strict=True):
            if result is None:
                assert raw is not None
                chunk = RowPiece("", line, False, 0, -1, raw)
                yield chunk, fast(chunk), end - start  # (a small last chunk too: as one process would)
            else:  # the child counted lines from the chunk's start
                moved = replace(result, lines=line_numbers(line, result.lines))
                yield RowPiece("", line, False, 0, 0, b""), moved, end - start  # type: ignore[misc]
            line += newlines


def placed_in_two(piece: RowPiece, form: RowForm, check: RowCheck, fast: Fast,
                  one_by_one: Callable[[Sequence[RowPiece], RowForm, RowCheck], RowTable]) -> RowTable | None:
    """A big list of an elided file decoded by two processes straight into its table: the
    checkpoints of the reading pass give the line each chunk starts on, so, where every
    line is a row (blank lines only after the last), each chunk's rows have their place
    in one array in shared memory before any chunk is decoded, and each process writes the
    chunks it decodes there; nothing is sent back or copied again. A chunk that is not so
    (a blank line, a bad row, a value float32 cannot hold) keeps its own table, and the
    list is put together chunk by chunk as one process would. None where this does not
    apply (no checkpoints): the caller decodes the list."""
    data = piece.data
    elided = check.source.elided
    if data is None or piece.end < 0 or elided is None:
        return None
    width, dtype = form.width, form.dtype
    bounds = _chunks_of(data, piece)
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
        assert isinstance(table, RowTable)
        room = lines[k] - firsts[k]
        if plain_rows(table, width, dtype) and (len(table) == room or (k == len(bounds) - 1 and len(table) <= room)):
            values[firsts[k] : firsts[k] + len(table)] = table.values
            return len(table)
        return table

    def in_child(k: int) -> Any:
        result = decoded(k, read_range(data, *bounds[k]), 0)
        return result if result is None or isinstance(result, int) else pack(result)

    parts: list[RowTable | int] = []
    with closing(forking.share(len(bounds), in_child, 0)) as shared:
        for k, value in shared:
            line = piece.line + firsts[k]
            if value is None:  # this process's chunk (or one the child left)
                raw = read_range(data, *bounds[k])
                value = decoded(k, raw, line)
                if value is None:
                    value = one_by_one([RowPiece("", line, False, 0, -1, raw)], form, check)
            elif not isinstance(value, int):
                table = unpack(value)
                value = replace(table, lines=line_numbers(line, table.lines))
            parts.append(value)
    if all(isinstance(part, int) for part in parts):
        rows = firsts[-1] + int(parts[-1])  # type: ignore[arg-type]
        table = plain_table(values[:rows], consecutive_lines(piece.line, rows))
    else:
        merge = TableMerge()
        for k, part in enumerate(parts):
            if isinstance(part, int):
                part = plain_table(values[firsts[k] : firsts[k] + part], consecutive_lines(piece.line + firsts[k], part))
            merge.add(part, len(bounds) / (k + 1))
        table = merge.result()
    trim_heap()
    return table
