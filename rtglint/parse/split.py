"""Two processes decode one big list: the chunks of a list's rows in a file's bytes are
shared out, the first :data:`SHARE` of them (by bytes) to this process and the rest to a
child forked for the list, which reads the same memory map (nothing of the text is copied
or sent). The child decodes its part without waiting, keeps the results, and sends their
arrays back, raw, through a pipe when it is done; this process decodes its own part in the
meantime and then takes the child's results, so the output is the same as one process's.
A chunk the child could not decode in bulk (or any trouble in the child) is decoded here,
row by row, where its problems are reported.

Used only where it pays: a list of at least :data:`SPLIT_AT` bytes, ``os.fork`` available
and this process running no other thread (forking a process with threads can leave a lock
held for ever in the child). The child never outlives the list: it is killed and reaped on
any error or Ctrl-C here, and it ends at once on Ctrl-C itself or when this process goes
away (its next write fails).
"""

from __future__ import annotations

import os
import signal
from collections.abc import Callable, Iterator, Sequence
from typing import Any, BinaryIO

import numpy as np

from rtglint import forking
from rtglint.model.rows import IndexGroup, PolygonList, RowTable
from rtglint.source import Buffer, read_range

SPLIT_AT = 1 << 24  # lists from 16 MiB on are decoded by two processes
# This process's share of a list's bytes: a little under half, as it also takes the child's
# results in and puts every chunk together.
SHARE = 0.47
_TYPES: dict[str, Any] = {"RowTable": RowTable, "PolygonList": PolygonList, "IndexGroup": IndexGroup}

Decoded = RowTable | PolygonList


def bounds(data: Buffer, start: int, stop: int, size: int) -> list[tuple[int, int]]:
    """The chunks of ``data[start:stop]``: about ``size`` bytes each, cut after a newline."""
    out = []
    while start < stop:
        cut = data.find(b"\n", min(start + size, stop - 1), stop)
        end = stop if cut < 0 else cut + 1
        out.append((start, end))
        start = end
    return out


# --- arrays through the pipe ----------------------------------------------------------------
def _pack(value: Any) -> Any:
    if isinstance(value, np.ndarray):
        if value.ndim and value.shape[0] and value.strides[0] == 0:
            return ("constant", value[:1].copy(), value.shape)
        return ("array", np.ascontiguousarray(value))
    name = type(value).__name__
    return ("object", name, {field: _pack(getattr(value, field)) for field in _TYPES[name].__slots__})


def _unpack(packed: Any) -> Any:
    kind = packed[0]
    if kind == "constant":
        return np.broadcast_to(packed[1], packed[2])
    if kind == "array":
        return packed[1]
    return _TYPES[packed[1]](**{field: _unpack(value) for field, value in packed[2].items()})


def _send(out: BinaryIO, newlines: int, result: Decoded | None) -> None:
    forking.write_value(out, (newlines, None if result is None else _pack(result)))


def _receive(incoming: BinaryIO) -> tuple[int, Decoded | None]:
    newlines, packed = forking.read_value(incoming)
    return newlines, None if packed is None else _unpack(packed)


# --- the two processes ----------------------------------------------------------------------
def first_for_child(chunks: Sequence[tuple[int, int]], share: float | None = None) -> int:
    """The index of the first chunk the child decodes: this process takes the chunks before
    it, about ``share`` of the bytes (at least one chunk, and one is left to the child)."""
    if len(chunks) < 2:
        return len(chunks)
    share = SHARE if share is None else share
    start, stop = chunks[0][0], chunks[-1][1]
    goal = start + share * (stop - start)
    for k, (_, end) in enumerate(chunks[:-1]):
        if end >= goal:
            return k + 1
    return len(chunks) - 1


def _child(data: Buffer, chunks: Sequence[tuple[int, int]], decode: Callable[[bytes], Decoded | None],
           write_end: int) -> None:
    """Decode ``chunks`` one after the other, then send every result in order: the child
    never waits for this process while it decodes."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)  # Ctrl-C ends the child at once, quietly
    done: list[tuple[int, Decoded | None]] = []
    for start, end in chunks:
        raw = read_range(data, start, end)
        try:
            result = decode(raw)
        except Exception:  # the parent decodes the chunk itself (and reports the bug)
            result = None
        done.append((raw.count(b"\n"), result))
        del raw, result
    with os.fdopen(write_end, "wb") as out:
        for newlines, result in done:
            _send(out, newlines, result)


def results(data: Buffer, chunks: Sequence[tuple[int, int]],
            decode: Callable[[bytes], Decoded | None]) -> Iterator[tuple[bytes | None, Decoded | None, int]]:
    """For each chunk in order: (its bytes, None, newlines) for this process to decode, or
    (None, the child's result with lines counted from the chunk's start, newlines). A chunk
    the child did not decode comes as its bytes. Close the iterator when done (``with
    contextlib.closing``): that reaps the child, or kills it if it is still running."""
    first_child = first_for_child(chunks)
    read_end, write_end = os.pipe()
    forking.widen(write_end)
    pid = os.fork()
    if pid == 0:  # the child: decode, send, and never return into the caller
        code = 0
        try:
            os.close(read_end)
            _child(data, chunks[first_child:], decode, write_end)
        except BaseException:
            code = 1
        finally:
            os._exit(code)
    os.close(write_end)
    finished = False
    try:
        with os.fdopen(read_end, "rb") as incoming:
            alive = True
            for k, (start, end) in enumerate(chunks):
                result = None
                if k >= first_child and alive:
                    try:
                        newlines, result = _receive(incoming)
                    except forking.LOST:
                        alive = False  # the child died: this process decodes the rest
                if result is not None:
                    yield None, result, newlines
                    continue
                raw = read_range(data, start, end)
                yield raw, None, raw.count(b"\n")
        finished = True
    finally:
        if not finished:
            try:
                os.kill(pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
        os.waitpid(pid, 0)

