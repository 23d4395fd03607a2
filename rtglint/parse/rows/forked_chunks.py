"""Two processes decode one big list: the chunks of a list's rows in a file's bytes are
shared out (:func:`rtglint.support.forking.share`) between this process, which takes them from the
front, and a child forked for the list, which takes them from the back, until the two
meet, so each decodes as much as its speed allows. The child reads the same memory map
(nothing of the text is copied or sent) and sends each chunk's arrays back, raw
(:func:`pack`); this process yields its own chunks as it goes, then the child's, so the
output is the same as one process's. A chunk the child could not decode in bulk (or any
trouble in the child) is decoded here, row by row, where its problems are reported.

Used only where it pays: a list of at least :data:`SPLIT_AT` bytes, and where
:func:`rtglint.support.forking.usable` says a child may be forked.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Sequence
from contextlib import closing
from typing import Any

import numpy as np

from rtglint.model.rows import IndexGroup, PolygonList, RowTable
from rtglint.reading.file_bytes import Buffer, count_byte, read_range
from rtglint.support import forking

SPLIT_AT = 1 << 24  # lists from 16 MiB on are decoded by two processes
_TYPES: dict[str, Any] = {"RowTable": RowTable, "PolygonList": PolygonList, "IndexGroup": IndexGroup}

Decoded = RowTable | PolygonList
# shared memory reserved for the child's arrays, per byte of rows: a row's arrays take up to
# about five times its text (``0 0 0`` as three float64 and a line number); beyond, the pipe
ARENA_PER_BYTE = 6


def bounds(data: Buffer, start: int, stop: int, size: int) -> list[tuple[int, int]]:
    """The chunks of ``data[start:stop]``: about ``size`` bytes each, cut after a newline."""
    out = []
    while start < stop:
        cut = data.find(b"\n", min(start + size, stop - 1), stop)
        end = stop if cut < 0 else cut + 1
        out.append((start, end))
        start = end
    return out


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
        return np.broadcast_to(packed[1], packed[2])
    if kind == "array":
        return packed[1]
    return _TYPES[packed[1]](**{field: unpack(value) for field, value in packed[2].items()})


# --- the two processes ----------------------------------------------------------------------
def _decode_there(data: Buffer, chunk: tuple[int, int],
                  decode: Callable[[bytes], Decoded | None]) -> tuple[int, Any] | None:
    """Chunk ``chunk`` decoded in the child: (its newlines, the packed result), or None."""
    raw = read_range(data, *chunk)
    result = decode(raw)
    return None if result is None else (count_byte(raw, 10), pack(result))


def results(data: Buffer, chunks: Sequence[tuple[int, int]],
            decode: Callable[[bytes], Decoded | None]) -> Iterator[tuple[bytes | None, Decoded | None, int]]:
    """For each chunk in order: (its bytes, None, newlines) for this process to decode, or
    (None, the child's result with lines counted from the chunk's start, newlines). A chunk
    the child did not decode comes as its bytes. Close the iterator when done (``with
    contextlib.closing``): that reaps the child, or kills it if it is still running."""
    room = ARENA_PER_BYTE * sum(end - start for start, end in chunks)
    # (transient: each chunk's arrays are copied into the list's columns as they come)
    with closing(forking.share(len(chunks), lambda k: _decode_there(data, chunks[k], decode), room,
                               transient=True)) as shared:
        for k, value in shared:
            if value is not None:
                newlines, packed = value
                yield None, unpack(packed), newlines
                continue
            raw = read_range(data, *chunks[k])
            yield raw, None, count_byte(raw, 10)
