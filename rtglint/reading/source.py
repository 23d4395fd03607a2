"""The text of one input file and positions inside it.

Everything downstream points into a :class:`SourceText` with 1-based lines and columns.
Line starts are indexed lazily: a clean file never pays for the index.

A large file may come *hollowed* (:func:`rtglint.reading.decode`): ``text`` is then the file
with the inside of each big row list replaced by one line, ``\\x00`` and the number of the
other lines it stands for (``\\x00123455``), so the parser, which never looks inside a list,
reads a few kilobytes instead of the whole file. The lexer counts those lines
(:mod:`rtglint.parse.grammars`), so every token keeps its line. The rows themselves are read
from the file's bytes (``data``, usually a memory map) when a list is decoded, a chunk at a
time, and :meth:`SourceText.line_text` reads every line from the bytes too.
"""

from __future__ import annotations

import bisect
import mmap
import re
import sys
from collections.abc import Callable, Sequence
from functools import cache
from typing import TYPE_CHECKING

from rtglint.support.records import record

if TYPE_CHECKING:
    import numpy as np

_TOKEN = re.compile(r"[^ \t\r\n]+")
_NEAR = 256  # lines up to here are found by scanning, without building the line index
CHECKPOINT = 64  # a hollowed file indexes the start of every 64th line
_PAGE = mmap.PAGESIZE

Buffer = bytes | mmap.mmap


@record
class Span:
    """A 1-based, end-exclusive region: ``line:column`` up to ``end_line:end_column``."""

    line: int
    column: int
    end_line: int
    end_column: int

    @classmethod
    def point(cls, line: int, column: int = 1, width: int = 1) -> Span:
        return cls(line, column, line, column + max(width, 0))


@record
class Hollow:
    """Rows left out of a hollowed text: file bytes ``[file_start, file_end)`` stand at
    ``[text_start, text_end)`` of the text, one line that stands for ``hidden`` more."""

    text_start: int
    text_end: int
    file_start: int
    file_end: int
    hidden: int


_AROUND = 1 << 21  # the kernel maps up to a 2 MiB folio of the page cache at one touch


def release(data: Buffer, start: int, end: int) -> None:
    """Let the kernel drop the pages of ``data[start:end]`` from this process (a memory
    map's pages are read from the page cache again if touched): what has been decoded no
    longer counts in the resident size."""
    if isinstance(data, mmap.mmap) and hasattr(mmap, "MADV_DONTNEED") and end > start:
        first = start - start % _PAGE
        try:
            data.madvise(mmap.MADV_DONTNEED, first, end - first)
        except (OSError, ValueError):  # pragma: no cover - a platform without it
            pass


def release_around(data: Buffer, start: int, end: int) -> None:
    """:func:`release` of ``data[start:end]`` and of what the kernel mapped around it at a
    touch there: a large folio of the page cache is mapped whole (up to :data:`_AROUND`
    bytes). For the scattered reads a memory map's pages would otherwise pile up from."""
    release(data, max(0, start - _AROUND), min(len(data), end + _AROUND))


@cache
def _malloc_trim() -> Callable[[int], int] | None:
    if not sys.platform.startswith("linux"):
        return None
    try:
        import ctypes

        return ctypes.CDLL("libc.so.6").malloc_trim  # type: ignore[no-any-return]
    except (OSError, AttributeError):  # not glibc
        return None


def give_back() -> None:
    """Return the heap's free memory to the system (glibc keeps what the temporaries of a
    big decode freed, and it would count in the resident size for the rest of the run).
    Not after every list: the next list's temporaries would take the pages back, a page
    fault each (a file of many mid-size lists ran a quarter slower)."""
    trim = _malloc_trim()
    if trim is not None:
        trim(0)


def count_byte(raw: bytes, byte: int) -> int:
    """How many times ``byte`` occurs in ``raw`` (a compare and a count with numpy: faster
    than ``bytes.count`` where the byte is frequent, as newlines are)."""
    import numpy as np

    return int(np.count_nonzero(np.frombuffer(raw, dtype=np.uint8) == byte))


def read_range(data: Buffer, start: int, end: int) -> bytes:
    """A copy of ``data[start:end]``, releasing the pages it came from."""
    chunk = data[start:end]
    release(data, start, end)
    return chunk


class SourceText:
    """The decoded text of a file (latin-1, so every byte maps to one character)."""

    __slots__ = ("text", "path", "_starts", "data", "hollows", "_checkpoints", "_claimed",
                 "_hollow_starts", "_hollow_ends", "_shift", "_hidden")

    def __init__(self, text: str, path: str = "<string>", *, data: Buffer | None = None,
                 hollows: Sequence[Hollow] = (),
                 checkpoints: Sequence[tuple[int, np.ndarray]] = ()) -> None:
        self.text = text
        self.path = path
        self._starts: np.ndarray | None = None
        self.data = data if hollows else None
        self.hollows = tuple(hollows)
        # the start of every CHECKPOINT-th line, in runs: (the number of a run's first line,
        # the offsets of that line and of every CHECKPOINT-th line after it)
        self._checkpoints = tuple(checkpoints)
        self._claimed: set[int] = set()
        self._hollow_starts = [h.text_start for h in self.hollows]
        self._hollow_ends = [h.text_end for h in self.hollows]
        shift = hidden = 0
        self._shift = [0]  # file offset - text offset after each hollow
        self._hidden = [0]  # lines hidden before the end of each hollow
        for hollow in self.hollows:
            shift += (hollow.file_end - hollow.file_start) - (hollow.text_end - hollow.text_start)
            hidden += hollow.hidden
            self._shift.append(shift)
            self._hidden.append(hidden)

    # -- hollowed text --------------------------------------------------------------------
    def file_range(self, start: int, end: int) -> tuple[int, int] | None:
        """The file offsets of text ``[start, end)`` when hollows lie inside it (each then
        counts as read), else None. A hollow only partly inside is never mapped."""
        if not self.hollows:
            return None
        first = bisect.bisect_left(self._hollow_starts, start)
        last = bisect.bisect_left(self._hollow_starts, end)
        if first == last:
            return None
        if self.hollows[last - 1].text_end > end or (
                first > 0 and self.hollows[first - 1].text_end > start):
            return None
        self._claimed.update(range(first, last))
        return start + self._shift[first], end + self._shift[last]

    def fully_read(self) -> bool:
        """Whether every hollow was decoded as the rows of a list."""
        return len(self._claimed) == len(self.hollows)

    def whole(self) -> SourceText:
        """The same file, not hollowed (for a parse that needs the whole text)."""
        if not self.hollows or self.data is None:
            return self
        import codecs

        text, _ = codecs.latin_1_decode(self.data)
        return SourceText(text, self.path)

    def file_line_at(self, offset: int) -> int | None:
        """The number of the line of a hollowed file that starts at byte ``offset`` of the
        file (a checkpoint and at most ``CHECKPOINT - 1`` lines after it), or None where no
        checkpoint says (not a hollowed file)."""
        if self.data is None or not self._checkpoints:
            return None
        import numpy as np

        for first, offsets in reversed(self._checkpoints):
            if offsets.size and int(offsets[0]) <= offset:
                index = int(np.searchsorted(offsets, offset, side="right")) - 1
                start = int(offsets[index])
                line = first + index * CHECKPOINT + self.data[start:offset].count(b"\n")
                release_around(self.data, start, offset)
                return line
        return None

    def _file_line(self, line: int) -> str:
        assert self.data is not None
        run = bisect.bisect_right([first for first, _ in self._checkpoints], line) - 1
        if run < 0:
            return ""
        first, offsets = self._checkpoints[run]
        index = (line - first) // CHECKPOINT
        if not 0 <= index < len(offsets):
            return ""
        data = self.data
        start = int(offsets[index])
        for _ in range((line - first) % CHECKPOINT):
            start = data.find(b"\n", start) + 1
            if start <= 0 or start >= len(data):
                return ""
        end = data.find(b"\n", start)
        if end < 0:
            end = len(data)
        text = data[start:end].decode("latin-1").rstrip("\r")
        release_around(data, int(offsets[index]), end)  # the file's pages never pile up
        return text

    # -- line index -----------------------------------------------------------------------
    def _line_starts(self) -> np.ndarray:
        if self._starts is None:
            import numpy as np  # only a file with findings in its rows needs the index

            data = np.frombuffer(self.text.encode("latin-1", "replace"), dtype=np.uint8)
            newlines = np.flatnonzero(data == 10)
            del data
            dtype = np.int32 if len(self.text) < 2**31 - 1 else np.int64
            starts = np.empty(newlines.size + 1, dtype=dtype)
            starts[0] = 0
            starts[1:] = newlines + 1
            if starts.size > 1 and starts[-1] == len(self.text):
                starts = starts[:-1]  # a final newline does not open a line
            self._starts = starts
        return self._starts

    def _near_line_start(self, line: int) -> int:
        start = 0
        for _ in range(line - 1):
            start = self.text.find("\n", start) + 1
            if start == 0 or start >= len(self.text):
                return -1
        return start

    @property
    def line_count(self) -> int:
        if self._starts is None:  # one counting pass, no index
            count = self.text.count("\n")
            count = count if self.text.endswith("\n") else count + 1
        else:
            count = len(self._line_starts())
        return max(1, count + self._hidden[-1])

    def line_text(self, line: int) -> str:
        """The text of 1-based ``line`` without its line end ('' outside the file)."""
        if self.hollows:
            return self._file_line(line)
        if self._starts is None and 1 <= line <= _NEAR:
            start = self._near_line_start(line)  # no index for a line near the top
            if start < 0:
                return ""
        else:
            starts = self._line_starts()
            if not 1 <= line <= len(starts):
                return ""
            start = int(starts[line - 1])
        end = self.text.find("\n", start)
        if end < 0:
            end = len(self.text)
        return self.text[start:end].rstrip("\r")

    def position(self, offset: int) -> tuple[int, int]:
        """1-based (line, column) of a character offset."""
        import numpy as np

        starts = self._line_starts()
        index = int(np.searchsorted(starts, offset, side="right")) - 1
        hidden = self._hidden[bisect.bisect_right(self._hollow_ends, offset)] if self.hollows else 0
        return index + hidden + 1, offset - int(starts[index]) + 1

    def last_line(self) -> int:
        return max(self.line_count, 1)

    # -- tokens of a line -----------------------------------------------------------------
    def token_span(self, line: int, index: int) -> Span:
        """The span of the ``index``-th whitespace-separated token of ``line`` (0-based).

        Falls back to the whole line when the line has fewer tokens.
        """
        text = self.line_text(line)
        for k, match in enumerate(_TOKEN.finditer(text)):
            if k == index:
                return Span(line, match.start() + 1, line, match.end() + 1)
        return self.line_span(line)

    def tokens_span(self, line: int, first: int, last: int) -> Span:
        """From the ``first`` to the ``last`` whitespace-separated token of ``line`` (0-based,
        inclusive; either the whole line where the line has fewer tokens, as
        :meth:`token_span` finds each), the line read once."""
        text = self.line_text(line)
        found: dict[int, tuple[int, int]] = {}
        for k, match in enumerate(_TOKEN.finditer(text)):
            if k == first or k == last:
                found[k] = match.span()
                if len(found) == 2 or first == last:
                    break
        if first not in found or last not in found:
            whole = self.line_span(line)
            a = found.get(first, (whole.column - 1, whole.end_column - 1))
            b = found.get(last, (whole.column - 1, whole.end_column - 1))
        else:
            a, b = found[first], found[last]
        return Span(line, min(a[0], b[0]) + 1, line, max(a[1], b[1]) + 1)

    def token_at(self, line: int, column: int) -> tuple[int, Span] | None:
        """The index (0-based, as :meth:`token_span` counts) and span of the token of ``line``
        that holds byte ``column`` (1-based; a column just after a token counts as in it),
        or None where no token is."""
        text = self.line_text(line)
        for k, match in enumerate(_TOKEN.finditer(text)):
            if match.start() + 1 <= column <= match.end() + 1:
                return k, Span(line, match.start() + 1, line, match.end() + 1)
            if match.start() + 1 > column:
                break
        return None

    def line_span(self, line: int) -> Span:
        """The span of the non-blank part of ``line``."""
        text = self.line_text(line)
        stripped = text.lstrip(" \t")
        column = len(text) - len(stripped) + 1
        width = len(stripped.rstrip(" \t"))
        return Span(line, column, line, column + max(width, 1))
