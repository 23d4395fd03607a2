"""Two processes decode one big list: the chunks of a list's rows in a file's bytes are
shared out between this process, which takes them from the front, and a child forked for
the list, which takes them from the back, until the two meet (:class:`_Claims`), so each
decodes as much as its speed allows. The child reads the same memory map (nothing of the
text is copied or sent), keeps its results and sends their arrays back, raw, through a
pipe once the two have met; this process yields its own chunks as it goes, then the
child's, so the output is the same as one process's. A chunk the child could not decode
in bulk (or any trouble in the child) is decoded here, row by row, where its problems are
reported.

Used only where it pays: a list of at least :data:`SPLIT_AT` bytes, ``os.fork`` available
and this process running no other thread (forking a process with threads can leave a lock
held for ever in the child). The child never outlives the list: it is killed and reaped on
any error or Ctrl-C here, and it ends at once on Ctrl-C itself or when this process goes
away (its next write fails). A child that dies holding the lock is noticed while waiting
for it.
"""

from __future__ import annotations

import os
import signal
import struct
from collections.abc import Callable, Iterator, Sequence
from typing import Any, BinaryIO

import numpy as np

from rtglint import forking
from rtglint.model.rows import IndexGroup, PolygonList, RowTable
from rtglint.parse import bulk
from rtglint.source import Buffer, read_range

SPLIT_AT = 1 << 24  # lists from 16 MiB on are decoded by two processes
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
_PAIR = struct.Struct("<qq")  # the first and the last chunk nobody has taken yet


class _Claims:
    """Which chunks are taken: this process takes them from the front, the child from the
    back, under a lock in memory they share, until the two meet. Each decodes as many as
    its speed allows (the other core may be busy), and neither waits for the other."""

    def __init__(self, count: int) -> None:
        import mmap
        import multiprocessing

        self._shared = mmap.mmap(-1, _PAIR.size)
        _PAIR.pack_into(self._shared, 0, 0, count - 1)
        self._lock = multiprocessing.get_context("fork").Lock()

    def take(self, front: bool, alive: Callable[[], bool] | None = None) -> int | None:
        """The next chunk from the front (this process) or the back (the child), or None
        when none is left. ``alive`` (this process): whether the child still runs, asked
        while the lock is slow to come, so that a child that died holding it is seen."""
        while not self._lock.acquire(timeout=0.2):
            if alive is not None and not alive():
                return self._take(front)  # it holds nothing any more: nobody else takes
        try:
            return self._take(front)
        finally:
            self._lock.release()

    def _take(self, front: bool) -> int | None:
        first, last = _PAIR.unpack_from(self._shared, 0)
        if first > last:
            return None
        if front:
            _PAIR.pack_into(self._shared, 0, first + 1, last)
            return first
        _PAIR.pack_into(self._shared, 0, first, last - 1)
        return last


def _child(data: Buffer, chunks: Sequence[tuple[int, int]], decode: Callable[[bytes], Decoded | None],
           write_end: int, claims: _Claims) -> None:
    """Decode chunks from the back until the two processes meet, then send every result
    in chunk order: the child never waits for this process while it decodes."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)  # Ctrl-C ends the child at once, quietly
    done: list[tuple[int, int, Decoded | None]] = []
    while (k := claims.take(front=False)) is not None:
        raw = read_range(data, *chunks[k])
        try:
            result = decode(raw)
        except Exception:  # the parent decodes the chunk itself (and reports the bug)
            result = None
        done.append((k, bulk.count_byte(raw, 10), result))
        del raw, result
    with os.fdopen(write_end, "wb") as out:
        for k, newlines, result in reversed(done):
            forking.write_value(out, k)
            _send(out, newlines, result)


def results(data: Buffer, chunks: Sequence[tuple[int, int]],
            decode: Callable[[bytes], Decoded | None]) -> Iterator[tuple[bytes | None, Decoded | None, int]]:
    """For each chunk in order: (its bytes, None, newlines) for this process to decode, or
    (None, the child's result with lines counted from the chunk's start, newlines). A chunk
    the child did not decode comes as its bytes. Close the iterator when done (``with
    contextlib.closing``): that reaps the child, or kills it if it is still running."""
    if not chunks:
        return
    claims = _Claims(len(chunks))
    read_end, write_end = os.pipe()
    forking.widen(write_end)
    pid = os.fork()
    if pid == 0:  # the child: decode, send, and never return into the caller
        code = 0
        try:
            os.close(read_end)
            _child(data, chunks, decode, write_end, claims)
        except BaseException:
            code = 1
        finally:
            os._exit(code)
    os.close(write_end)
    reaped = False

    def alive() -> bool:
        nonlocal reaped
        if not reaped and os.waitpid(pid, os.WNOHANG)[0] == 0:
            return True
        reaped = True
        return False

    finished = False
    try:
        with os.fdopen(read_end, "rb") as incoming:
            mine = 0
            while (k := claims.take(front=True, alive=alive)) is not None:
                mine = k + 1
                raw = read_range(data, *chunks[k])
                yield raw, None, bulk.count_byte(raw, 10)
            child_alive = True
            for k in range(mine, len(chunks)):  # the child's, in order
                result = None
                if child_alive:
                    try:
                        if forking.read_value(incoming) != k:
                            raise EOFError("the child sent the chunks out of order")
                        newlines, result = _receive(incoming)
                    except forking.LOST:
                        child_alive = False  # the child died: this process decodes the rest
                if result is not None:
                    yield None, result, newlines
                    continue
                raw = read_range(data, *chunks[k])
                yield raw, None, bulk.count_byte(raw, 10)
        finished = True
    finally:
        if not reaped:
            if not finished:
                try:
                    os.kill(pid, signal.SIGKILL)
                except ProcessLookupError:
                    pass
            os.waitpid(pid, 0)
