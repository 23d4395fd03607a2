"""Work in a forked child: the child shares this process's memory (a memory-mapped file
included) without a copy, and sends back what it made through a pipe, numpy arrays raw
(pickle protocol 5, the buffers after the pickle, never inside it).

:func:`usable` alone decides whether a child may be forked, and every forked path asks it
(the reading pass, the row decoders): on Linux only, the platform these
paths are tested on, and only while this process runs no other thread. Elsewhere, and
whenever it says no, the work is done in this process, with the same result.
"""

from __future__ import annotations

import os
import pickle
import signal
import struct
import sys
import threading
from collections.abc import Callable, Iterator
from typing import Any, BinaryIO

_HEADER = struct.Struct("<qq")  # bytes of the pickle, buffers after it
LOST = (EOFError, OSError, pickle.UnpicklingError, struct.error, KeyError, TypeError, ValueError)
"""What reading a child's value raises when the child died or sent something broken."""


def usable() -> bool:
    """Whether a child may be forked now. Only on Linux, where the forked paths are tested:
    on macOS the system's libraries are not safe to use in a forked child (Python's own
    :mod:`multiprocessing` stopped forking there) and Windows has no fork. Only while this
    process runs no other thread: a lock another thread holds at the fork stays held for
    ever in the child."""
    return sys.platform.startswith("linux") and threading.active_count() == 1


def start_child(parent: int) -> None:
    """What a forked child does first: end at once on Ctrl-C (quietly, SIGINT's default)
    and be killed by the kernel when ``parent`` dies (Linux's PR_SET_PDEATHSIG), so that a
    SIGTERM or SIGKILL of the parent leaves no child working on alone."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)
    try:
        import ctypes

        ctypes.CDLL(None).prctl(1, signal.SIGKILL)  # 1: PR_SET_PDEATHSIG
    except (OSError, AttributeError):
        return
    if os.getppid() != parent:  # the parent died before the request took hold
        os._exit(1)


def widen(pipe: int) -> None:
    """Let the pipe hold up to 1 MiB (Linux), so results pass in fewer, larger steps."""
    try:
        import fcntl

        fcntl.fcntl(pipe, getattr(fcntl, "F_SETPIPE_SZ", 1031), 1 << 20)
    except (ImportError, OSError):
        pass  # the default size works, a little slower


_MAP_NORESERVE = 0x4000  # Linux: virtual room only; a page is taken when the child writes it


class Arena:
    """Memory shared with a child (made before the fork), which the child writes its arrays'
    bytes into while it works, as many as fit: they reach this process without the pipe,
    one copy instead of two, and this process reads them where they are. Only the child
    places buffers (:meth:`place`); the place of each is sent with the value's pickle."""

    def __init__(self, size: int) -> None:
        import mmap

        flags = mmap.MAP_SHARED | (_MAP_NORESERVE if sys.platform.startswith("linux") else 0)
        self.memory = mmap.mmap(-1, max(size, 1), flags=flags)
        self.used = 0

    def place(self, view: memoryview) -> int:
        """Where ``view``'s bytes now stand in the arena (-1: they do not fit)."""
        at = (self.used + 63) & ~63  # aligned, as numpy's own buffers are
        if at + view.nbytes > len(self.memory):
            return -1
        self.memory[at : at + view.nbytes] = view
        self.used = at + view.nbytes
        return at

    def view(self, at: int, size: int) -> memoryview:
        return memoryview(self.memory)[at : at + size]

    def free_pages(self, start: int, end: int) -> None:
        """Give back the whole pages of ``[start, end)``: their memory is freed (not merely
        unmapped here), so what has been read and copied out no longer counts anywhere."""
        import mmap

        page = mmap.PAGESIZE
        first, last = -(-start // page) * page, end // page * page
        advice = getattr(mmap, "MADV_REMOVE", getattr(mmap, "MADV_DONTNEED", None))
        if advice is None or last <= first:
            return
        try:
            self.memory.madvise(advice, first, last - first)
        except (OSError, ValueError):  # pragma: no cover - a kernel without it
            pass


def encode_value(value: Any, arena: Arena | None = None) -> list[bytes | memoryview]:
    """``value`` pickled, its arrays' buffers raw after it (no copy into the pickle), or in
    ``arena`` where they fit: the parts to write, in order."""
    buffers: list[pickle.PickleBuffer] = []
    meta = pickle.dumps(value, protocol=5, buffer_callback=buffers.append)
    views = [buffer.raw() for buffer in buffers]
    places = [-1 if arena is None else arena.place(view) for view in views]
    sent = [view for view, at in zip(views, places, strict=True) if at < 0]
    places_and_sizes = [number for at, view in zip(places, views, strict=True) for number in (at, view.nbytes)]
    return [_HEADER.pack(len(meta), len(views)), struct.pack(f"<{2 * len(views)}q", *places_and_sizes),
            meta, *sent]


def write_value(out: BinaryIO, value: Any, arena: Arena | None = None) -> None:
    """``value`` written as :func:`encode_value` gives it."""
    write_parts(out, encode_value(value, arena))


def write_parts(out: BinaryIO, parts: list[bytes | memoryview]) -> None:
    for part in parts:
        out.write(part)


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


def read_value(incoming: BinaryIO, arena: Arena | None = None) -> Any:
    """A value :func:`write_value` wrote; its buffers placed in ``arena`` are read there (no
    copy: the arrays stand in the arena)."""
    return _read_placed(incoming, arena)[0]


def _read_placed(incoming: BinaryIO, arena: Arena | None) -> tuple[Any, tuple[int, int] | None]:
    """:func:`read_value`, and the part of the arena its buffers stand in (None: none)."""
    meta_size, count = _HEADER.unpack(_read_exactly(incoming, _HEADER.size))
    places = struct.unpack(f"<{2 * count}q", _read_exactly(incoming, 16 * count)) if count else ()
    meta = _read_exactly(incoming, meta_size)
    buffers: list[bytearray | memoryview] = []
    for at, size in zip(places[0::2], places[1::2], strict=True):
        if at < 0:
            buffers.append(_read_exactly(incoming, size))
        elif arena is None or at + size > len(arena.memory):
            raise ValueError("a buffer placed outside the arena")
        else:
            buffers.append(arena.view(at, size))
    placed = [(at, at + size) for at, size in zip(places[0::2], places[1::2], strict=True) if at >= 0]
    extent = (min(a for a, _ in placed), max(b for _, b in placed)) if placed else None
    return pickle.loads(meta, buffers=buffers), extent


def _fork(body: Callable[[BinaryIO], None]) -> tuple[int, BinaryIO] | None:
    """A child forked to run ``body`` on the write end of a pipe (then it exits, never
    returning into the caller): its pid and the read end here. None where no child can be
    had (another thread runs here, no descriptor is left, or fork fails with EAGAIN or ENOMEM):
    the caller does the work."""
    if not usable():
        return None
    try:
        read_end, write_end = os.pipe()
    except OSError:
        return None
    widen(write_end)
    parent = os.getpid()
    try:
        pid = os.fork()
    except OSError:
        os.close(read_end)
        os.close(write_end)
        return None
    if pid == 0:
        code = 0
        try:
            os.close(read_end)
            start_child(parent)
            with os.fdopen(write_end, "wb") as out:
                body(out)
        except BaseException:
            code = 1
        finally:
            os._exit(code)
    os.close(write_end)
    return pid, os.fdopen(read_end, "rb")


def _end(pid: int) -> None:
    """Reap child ``pid``, killing it first if it still runs (a child that has sent all it
    will is done, or about to be)."""
    try:
        os.kill(pid, signal.SIGKILL)
    except ProcessLookupError:
        pass
    os.waitpid(pid, 0)


class Forked:
    """``work()`` run in a forked child while this process goes on; :meth:`result` waits for
    what it returned (None if the child failed: the caller does the work itself). Use it as
    a context manager: leaving it reaps the child, killing it first if it is still running.
    Where :func:`usable` says no, there is no child and :meth:`result` is None."""

    def __init__(self, work: Callable[[], Any]) -> None:
        self._incoming: BinaryIO | None = None
        self._pid = 0
        self._reaped = True  # until there is a child (none could be had: result() is None)
        started = _fork(lambda out: write_value(out, work()))
        if started is not None:
            self._pid, self._incoming = started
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
        if not self._reaped:
            self._reaped = True
            _end(self._pid)

    def __enter__(self) -> Forked:
        return self

    def __exit__(self, *exc: object) -> None:
        if self._incoming is not None:
            self._incoming.close()
            self._incoming = None
        self._reap()


# --- work shared out item by item -------------------------------------------------------------
_PAIR = struct.Struct("<qq")  # the first and the last item nobody has taken yet


class _Claims:
    """Which items are taken: this process takes them from the front, the child from the
    back, under a lock in memory they share, until the two meet. Each does as many as its
    speed allows (the other core may be busy), and neither waits for the other."""

    def __init__(self, count: int) -> None:
        import mmap
        import multiprocessing

        self._shared = mmap.mmap(-1, _PAIR.size)
        _PAIR.pack_into(self._shared, 0, 0, count - 1)
        self._lock = multiprocessing.get_context("fork").Lock()

    def take(self, front: bool, alive: Callable[[], bool] | None = None) -> int | None:
        """The next item from the front (this process) or the back (the child), or None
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


def _run_in_child(in_child: Callable[[int], Any], k: int) -> Any:
    """Item ``k`` done in the child; None (this process does it) if it fails."""
    try:
        return in_child(k)
    except Exception:  # this process does the item itself (and reports what is wrong)
        return None


def _child(claims: _Claims, in_child: Callable[[int], Any], out: BinaryIO, arena: Arena | None) -> None:
    done: list[list[bytes | memoryview]] = []  # each item encoded as it is done: its arrays
    while (k := claims.take(front=False)) is not None:  # go to the arena meanwhile
        done.append(encode_value((k, _run_in_child(in_child, k)), arena))
    for parts in reversed(done):
        write_parts(out, parts)


def _arena(size: int) -> Arena | None:
    if size <= 0:
        return None
    try:
        return Arena(min(size, ARENA_LIMIT))
    except (OSError, ValueError, OverflowError):  # no room: through the pipe, as ever
        return None


ARENA_LIMIT = 1 << 30  # the most shared memory one share reserves (what does not fit is piped)


def share(count: int, in_child: Callable[[int], Any], arena: int = 0, *, transient: bool = False
          ) -> Iterator[tuple[int, Any]]:
    """Items ``0 … count-1`` shared out with a forked child: in order of ``k``, (k, None)
    for each item this process must do itself (as the iteration reaches it), and (k, the
    value ``in_child(k)`` returned in the child) for the others. The child takes items from
    the back and keeps its values until the two meet, then sends them; an item it failed
    (``in_child`` raised or returned None), or all the rest if it dies, comes as (k, None).
    Close the iterator when done (``with contextlib.closing``): that reaps the child, or
    kills it if it is still running. Where :func:`usable` says no, every item comes as
    (k, None). ``arena``: the bytes of shared memory to reserve for the child's arrays
    (:class:`Arena`; at most :data:`ARENA_LIMIT`), so that they need not pass the pipe.
    ``transient``: the caller is done with a value once it has asked for the item after
    the next (it copies what it keeps), so the arena's pages under older values are given
    back as the iteration goes: the arena never holds more than two items here."""
    if count <= 0:
        return
    started = None
    memory: Arena | None = None
    if usable():
        try:
            claims = _Claims(count)
        except OSError:  # no shared lock here (no /dev/shm)
            pass
        else:
            memory = _arena(arena)
            started = _fork(lambda out: _child(claims, in_child, out, memory))
    if started is None:  # no second process: all here
        yield from ((k, None) for k in range(count))
        return
    pid, incoming = started
    reaped = False

    def alive() -> bool:
        nonlocal reaped
        if not reaped and os.waitpid(pid, os.WNOHANG)[0] == 0:
            return True
        reaped = True
        return False

    try:
        with incoming:
            mine = 0
            while (k := claims.take(front=True, alive=alive)) is not None:
                mine = k + 1
                yield k, None
            child_alive = True
            held: list[tuple[int, int]] = []  # (transient) the arena under the values in use
            for k in range(mine, count):  # the child's, in order
                value = None
                if child_alive:
                    try:
                        (got, value), extent = _read_placed(incoming, memory)
                        if got != k:
                            raise EOFError("the child sent its items out of order")
                    except LOST:
                        child_alive, value = False, None  # it died: this process does the rest
                    else:
                        if transient and memory is not None and extent is not None:
                            held.append(extent)
                            if len(held) > 2:
                                memory.free_pages(*held.pop(0))
                yield k, value
    finally:
        if not reaped:
            _end(pid)
