"""A file's bytes in memory, and the memory a big file's decoding gives back.

A big file is read through a memory map (:func:`load`): its pages are the page cache's, and
every range the reader and the decoders have read is copied out with :func:`read_range`,
which lets the kernel drop the range's pages from this process again (:func:`drop_pages`),
so a 100 MB file never counts whole in the resident size. :func:`trim_heap` returns to the
system what the temporaries of a big decode freed; :func:`keep_freed_heap` lets a run of
many files keep what their temporaries freed, for the next file's.
"""

from __future__ import annotations

import mmap
import sys
from collections.abc import Callable
from functools import cache
from typing import BinaryIO

from rtglint.support import tuning

Buffer = bytes | mmap.mmap

_PAGE = mmap.PAGESIZE
_AROUND = 1 << 21  # the kernel maps up to a 2 MiB folio of the page cache at one touch


def load(handle: BinaryIO, size: int) -> Buffer:
    """The bytes of an open file: a read-only memory map from ``tuning.MAP_AT`` bytes on (its
    pages are the page cache's, and the decoders drop them once read), else ``bytes``. A
    smaller file is read into ``bytes``, which a file cut short while it is read cannot turn
    into a fault (a memory map past the new end of a file raises SIGBUS)."""
    if size >= tuning.MAP_AT:
        try:
            return mmap.mmap(handle.fileno(), 0, access=mmap.ACCESS_READ)
        except (OSError, ValueError):
            pass  # a file that cannot be mapped is read
    return handle.read()


def drop_pages(data: Buffer, start: int, end: int) -> None:
    """Let the kernel drop the pages of a memory map's ``data[start:end]`` from this process
    (they are read from the page cache again if touched): what has been read no longer
    counts in the resident size. Nothing for ``bytes``."""
    if isinstance(data, mmap.mmap) and hasattr(mmap, "MADV_DONTNEED") and end > start:
        first = start - start % _PAGE
        try:
            data.madvise(mmap.MADV_DONTNEED, first, end - first)
        except (OSError, ValueError):  # pragma: no cover - a platform without it
            pass


def drop_pages_around(data: Buffer, start: int, end: int) -> None:
    """:func:`drop_pages` of ``data[start:end]`` and of what the kernel mapped around it at a
    touch there: a large folio of the page cache is mapped whole (up to :data:`_AROUND`
    bytes). For the scattered reads a memory map's pages would otherwise pile up from."""
    drop_pages(data, max(0, start - _AROUND), min(len(data), end + _AROUND))


def read_range(data: Buffer, start: int, end: int) -> bytes:
    """A copy of ``data[start:end]``, dropping the pages it came from."""
    chunk = data[start:end]
    drop_pages(data, start, end)
    return chunk


def count_byte(raw: bytes, byte: int) -> int:
    """How many times ``byte`` occurs in ``raw`` (a compare and a count with numpy: faster
    than ``bytes.count`` where the byte is frequent, as newlines are)."""
    import numpy as np

    return int(np.count_nonzero(np.frombuffer(raw, dtype=np.uint8) == byte))


@cache
def _glibc(name: str) -> Callable[..., int] | None:
    """The C library's function ``name`` where it is glibc's (None elsewhere)."""
    if not sys.platform.startswith("linux"):
        return None
    try:
        import ctypes  # (numpy has imported it already)

        return getattr(ctypes.CDLL("libc.so.6"), name)  # type: ignore[no-any-return]
    except (OSError, AttributeError):  # not glibc
        return None


_M_TRIM_THRESHOLD, _M_MMAP_THRESHOLD = -1, -3  # mallopt's parameters (malloc.h)


def keep_freed_heap() -> None:
    """Let glibc keep in the heap what the temporaries of a file freed, for the next file's:
    a block below ``tuning.HEAP_MAP_FROM`` comes from the heap instead of a memory map of its
    own, and the heap's free top is given back to the system only beyond
    ``tuning.HEAP_TRIM_FROM``. By default every temporary array of more than 128 KiB is a
    fresh map, and each of its pages costs a page fault when first written. A setting of
    the whole process, chosen by the command line (:func:`rtglint.cli.main.run`) and its
    workers; :func:`trim_heap` still gives the heap back after a big list."""
    mallopt = _glibc("mallopt")
    if mallopt is not None:
        mallopt(_M_MMAP_THRESHOLD, tuning.HEAP_MAP_FROM)
        mallopt(_M_TRIM_THRESHOLD, tuning.HEAP_TRIM_FROM)


def trim_heap() -> None:
    """Return the heap's free memory to the system (glibc keeps what the temporaries of a
    big decode freed, and it would count in the resident size for the rest of the run).
    Not after every list: the next list's temporaries would take the pages back, a page
    fault each (a file of many mid-size lists ran a quarter slower)."""
    trim = _glibc("malloc_trim")
    if trim is not None:
        trim(0)
