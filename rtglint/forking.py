"""Work in a forked child: the child shares this process's memory (a memory-mapped file
included) without a copy, and sends back what it made through a pipe, numpy arrays raw
(pickle protocol 5, the buffers after the pickle, never inside it).

Forking is only safe while this process runs no other thread (:func:`usable`): a lock
another thread holds at the fork stays held for ever in the child.
"""

from __future__ import annotations

import os
import pickle
import signal
import struct
import threading
from collections.abc import Callable
from typing import Any, BinaryIO

_HEADER = struct.Struct("<qq")  # bytes of the pickle, buffers after it
LOST = (EOFError, OSError, pickle.UnpicklingError, struct.error, KeyError, TypeError, ValueError)
"""What reading a child's value raises when the child died or sent something broken."""


def usable() -> bool:
    return hasattr(os, "fork") and threading.active_count() == 1


def widen(pipe: int) -> None:
    """Let the pipe hold up to 1 MiB (Linux), so results pass in fewer, larger steps."""
    try:
        import fcntl

        fcntl.fcntl(pipe, getattr(fcntl, "F_SETPIPE_SZ", 1031), 1 << 20)
    except (ImportError, OSError):
        pass  # the default size works, a little slower


def write_value(out: BinaryIO, value: Any) -> None:
    """``value`` pickled, its arrays' buffers written raw after it (no copy into the pickle)."""
    buffers: list[pickle.PickleBuffer] = []
    meta = pickle.dumps(value, protocol=5, buffer_callback=buffers.append)
    views = [buffer.raw() for buffer in buffers]
    out.write(_HEADER.pack(len(meta), len(views)))
    out.write(struct.pack(f"<{len(views)}q", *(view.nbytes for view in views)))
    out.write(meta)
    for view in views:
        out.write(view)


def _read_exactly(incoming: BinaryIO, size: int) -> bytearray:
    buffer = bytearray(size)
    view = memoryview(buffer)
    done = 0
    while done < size:
        count = incoming.readinto(view[done:])
        if not count:
            raise EOFError("the child ended early")
        done += count
    return buffer


def read_value(incoming: BinaryIO) -> Any:
    meta_size, count = _HEADER.unpack(_read_exactly(incoming, _HEADER.size))
    sizes = struct.unpack(f"<{count}q", _read_exactly(incoming, 8 * count)) if count else ()
    meta = _read_exactly(incoming, meta_size)
    buffers = [_read_exactly(incoming, size) for size in sizes]
    return pickle.loads(meta, buffers=buffers)


class Forked:
    """``work()`` run in a forked child while this process goes on; :meth:`result` waits for
    what it returned (None if the child failed: the caller does the work itself). Use it as
    a context manager: leaving it reaps the child, killing it first if it is still running.
    Only where :func:`usable` says so."""

    def __init__(self, work: Callable[[], Any]) -> None:
        read_end, write_end = os.pipe()
        widen(write_end)
        self._pid = os.fork()
        if self._pid == 0:  # the child: work, send, and never return into the caller
            code = 0
            try:
                os.close(read_end)
                signal.signal(signal.SIGINT, signal.SIG_DFL)
                value = work()
                with os.fdopen(write_end, "wb") as out:
                    write_value(out, value)
            except BaseException:
                code = 1
            finally:
                os._exit(code)
        os.close(write_end)
        self._incoming: BinaryIO | None = os.fdopen(read_end, "rb")
        self._reaped = False

    def result(self) -> Any:
        if self._incoming is None:
            return None
        try:
            return read_value(self._incoming)
        except LOST:
            return None
        finally:
            self._incoming.close()
            self._incoming = None
            self._reap()  # it has sent all it will: done, or dead

    def _reap(self) -> None:
        if self._reaped:
            return
        self._reaped = True
        try:
            os.kill(self._pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        os.waitpid(self._pid, 0)

    def __enter__(self) -> Forked:
        return self

    def __exit__(self, *exc: object) -> None:
        if self._incoming is not None:
            self._incoming.close()
            self._incoming = None
        self._reap()
