"""The elided text of a big file: the rows of its big lists left out, a stand-in line each.

A big file (:func:`rtglint.reading.decode.decode`) is decoded with the inside of each big
row list left out: where the rows after a list's first stood, the text the parser reads
holds one *stand-in* line, which says how many lines it stands for. The parser, which never
looks inside a list, reads a few kilobytes instead of the whole file, and every token keeps
its line; the rows are read from the file's bytes when the list is decoded, a chunk at a
time.

:class:`ElidedLists` is the one place that knows what a stand-in looks like. It makes
them (:meth:`ElidedLists.elide`), counts the lines they stand for (the lexer asks
:meth:`ElidedLists.lines_left_out`, the positions :meth:`ElidedLists.lines_before`), tells
rows that hold one (:meth:`ElidedLists.stands_in`), and gives each back as the range of the
file's bytes it stands for when a list decoder claims it (:meth:`ElidedLists.claim`); the
parse is done again on the whole text where a stand-in was never claimed. The file's own
lines are found again through the checkpoints of the reading pass (:meth:`ElidedLists.line_text`).
"""

from __future__ import annotations

import bisect
import re
from collections.abc import Iterator, Sequence
from typing import TYPE_CHECKING

from rtglint.reading.file_bytes import Buffer, drop_pages, drop_pages_around
from rtglint.support import tuning
from rtglint.support.records import record

if TYPE_CHECKING:
    import numpy as np

# A stand-in line is this byte (which no text that reaches the parser holds otherwise: the
# reader reports it as a control byte) and the number of the other lines it stands for.
_MARK = "\x00"
_LIST_TAGS = frozenset((b"VERTEX", b"NORMAL", b"TEXCOORD", b"COLOR", b"POLYGON"))
_FIRST_NOT_BLANK = re.compile(rb"[^ \t\r\n]")
_OBJECT_START = re.compile(rb"^[ \t]*OBJECT_START\b", re.MULTILINE)


@record
class ElidedList:
    """The rows of one list left out: file bytes ``[file_start, file_end)`` stand at
    ``[text_start, text_end)`` of the text, one line that stands for ``hidden_lines`` more."""

    text_start: int
    text_end: int
    file_start: int
    file_end: int
    hidden_lines: int


def rows_to_elide(data: Buffer, gaps: np.ndarray, elide_from: int) -> list[tuple[int, int, int]]:
    """(start, end, lines) of the rows to leave out of ``data``: from the second row of each
    VERTEX, NORMAL, TEXCOORD, COLOR or POLYGON list (after the first OBJECT_START) up to the
    next line that starts with a tag, where that is ``elide_from`` bytes or more. ``gaps``
    holds the tag lines followed by ``elide_from`` bytes or more (offset, line number, and
    the next tag line's): a file of many tag lines costs no loop over them."""
    first_object = _OBJECT_START.search(data)
    if first_object is None:
        return []
    out: list[tuple[int, int, int]] = []
    for start, number, stop, stop_line in gaps[gaps[:, 0] >= first_object.start()].tolist():
        line_end = data.find(b"\n", start) + 1
        words = data[start:min(line_end, start + 256)].split()
        if not words or words[0] not in _LIST_TAGS or stop - line_end < elide_from:
            continue
        first_row = _FIRST_NOT_BLANK.search(data, line_end, stop)
        if first_row is None:
            continue
        second = data.find(b"\n", first_row.start(), stop) + 1
        if second <= 0 or stop - second < elide_from:
            continue
        second_line = number + data[start:second].count(b"\n")
        drop_pages_around(data, start, second)  # (a file of many lists: many scattered reads)
        out.append((second, stop, stop_line - second_line))
    return out


class ElidedLists:
    """The lists left out of one file's text, and the way back to the file's bytes."""

    __slots__ = ("data", "lists", "_checkpoints", "_claimed", "_starts", "_ends", "_shift", "_hidden")

    def __init__(self, data: Buffer, lists: Sequence[ElidedList],
                 checkpoints: Sequence[tuple[int, np.ndarray]]) -> None:
        self.data = data
        self.lists = tuple(lists)
        # the start of every tuning.CHECKPOINT-th line, in runs: (the number of a run's first
        # line, the offsets of that line and of every CHECKPOINT-th line after it)
        self._checkpoints = tuple(checkpoints)
        self._claimed: set[int] = set()
        self._starts = [elided.text_start for elided in self.lists]
        self._ends = [elided.text_end for elided in self.lists]
        shift = hidden = 0
        self._shift = [0]  # file offset - text offset after each list
        self._hidden = [0]  # lines hidden before the end of each list
        for elided in self.lists:
            shift += (elided.file_end - elided.file_start) - (elided.text_end - elided.text_start)
            hidden += elided.hidden_lines
            self._shift.append(shift)
            self._hidden.append(hidden)

    @classmethod
    def elide(cls, data: Buffer, rows: Sequence[tuple[int, int, int]],
              checkpoints: Sequence[tuple[int, np.ndarray]]) -> tuple[str, ElidedLists]:
        """The text of ``data`` with each of ``rows`` ((start, end, lines): what
        :func:`rows_to_elide` gives) replaced by a stand-in line, and the lists left out.
        The pages of ``data`` read meanwhile are dropped."""
        pieces: list[str] = []
        lists: list[ElidedList] = []
        at = text_at = 0
        for start, end, lines in rows:
            pieces.append(data[at:start].decode("latin-1"))
            drop_pages_around(data, at, start)  # (the pieces are scattered: their pages would pile up)
            text_at += start - at
            stand_in = f"{_MARK}{lines - 1}\n"
            pieces.append(stand_in)
            lists.append(ElidedList(text_at, text_at + len(stand_in), start, end, lines - 1))
            text_at += len(stand_in)
            at = end
        pieces.append(data[at:len(data)].decode("latin-1"))
        drop_pages(data, 0, len(data))
        return "".join(pieces), cls(data, lists, checkpoints)

    # -- what the text's stand-ins stand for ------------------------------------------------
    @staticmethod
    def lines_left_out(text: str, start: int, end: int) -> int:
        """The lines the stand-ins between ``start`` and ``end`` of ``text`` stand for,
        beyond their own (what a lexer adds to its line count over those rows)."""
        hidden = 0
        at = text.find(_MARK, start, end)
        while at >= 0:
            newline = text.find("\n", at, end)
            if newline < 0:
                break
            count = text[at + 1 : newline]
            hidden += int(count) if count.isdigit() else 0
            at = text.find(_MARK, newline, end)
        return hidden

    @staticmethod
    def stands_in(text: str, start: int, end: int) -> bool:
        """Whether ``text[start:end]`` holds a stand-in (rows much bigger in the file)."""
        return text.find(_MARK, start, end) >= 0

    @property
    def hidden_lines(self) -> int:
        """The lines of the file that no line of the text holds."""
        return self._hidden[-1]

    def lines_before(self, offset: int) -> int:
        """The lines hidden before text ``offset``."""
        return self._hidden[bisect.bisect_right(self._ends, offset)]

    def __iter__(self) -> Iterator[ElidedList]:
        return iter(self.lists)

    def __len__(self) -> int:
        return len(self.lists)

    # -- claimed back -----------------------------------------------------------------------
    def claim(self, start: int, end: int) -> tuple[int, int] | None:
        """The file offsets of text ``[start, end)`` when stand-ins lie inside it (each then
        counts as claimed: its rows are decoded), else None. A stand-in only partly inside
        is never claimed."""
        first = bisect.bisect_left(self._starts, start)
        last = bisect.bisect_left(self._starts, end)
        if first == last:
            return None
        if self.lists[last - 1].text_end > end or (first > 0 and self.lists[first - 1].text_end > start):
            return None
        self._claimed.update(range(first, last))
        return start + self._shift[first], end + self._shift[last]

    def all_claimed(self) -> bool:
        """Whether every list left out was decoded as the rows of a list."""
        return len(self._claimed) == len(self.lists)

    def whole_text(self) -> str:
        """The file's text, nothing left out."""
        import codecs

        text, _ = codecs.latin_1_decode(self.data)
        return text

    # -- the file's lines -------------------------------------------------------------------
    def file_line_at(self, offset: int) -> int | None:
        """The number of the line that starts at byte ``offset`` of the file (a checkpoint
        and at most ``tuning.CHECKPOINT - 1`` lines after it), or None where no checkpoint says."""
        if not self._checkpoints:
            return None
        import numpy as np

        for first, offsets in reversed(self._checkpoints):
            if offsets.size and int(offsets[0]) <= offset:
                index = int(np.searchsorted(offsets, offset, side="right")) - 1
                start = int(offsets[index])
                line = first + index * tuning.CHECKPOINT + self.data[start:offset].count(b"\n")
                drop_pages_around(self.data, start, offset)
                return line
        return None

    def line_text(self, line: int) -> str:
        """The text of the file's 1-based ``line`` without its line end ('' outside the
        file), read from the file's bytes."""
        run = bisect.bisect_right([first for first, _ in self._checkpoints], line) - 1
        if run < 0:
            return ""
        first, offsets = self._checkpoints[run]
        checkpoint = tuning.CHECKPOINT
        index = (line - first) // checkpoint
        if not 0 <= index < len(offsets):
            return ""
        data = self.data
        start = int(offsets[index])
        for _ in range((line - first) % checkpoint):
            start = data.find(b"\n", start) + 1
            if start <= 0 or start >= len(data):
                return ""
        end = data.find(b"\n", start)
        if end < 0:
            end = len(data)
        text = data[start:end].decode("latin-1").rstrip("\r")
        drop_pages_around(data, int(offsets[index]), end)  # the file's pages never pile up
        return text
