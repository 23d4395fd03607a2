"""The text of one input file and positions inside it.

Everything downstream points into a :class:`SourceText` with 1-based lines and columns.
Line starts are indexed lazily: a clean file never pays for the index.

A big file's text may be *elided* (:mod:`rtglint.reading.elided`): the rows of its big lists
left out, a stand-in line each. Its lines and positions are those of the file all the same
(the text's :class:`~rtglint.reading.elided.ElidedLists` counts what it left out), and
:meth:`SourceText.line_text` reads every line from the file's bytes.
"""

from __future__ import annotations

import re
from functools import cache
from typing import TYPE_CHECKING

from rtglint.support import tuning
from rtglint.support.records import record

if TYPE_CHECKING:
    import numpy as np

    from rtglint.reading.elided import ElidedLists
    from rtglint.reading.file_bytes import Buffer

_TOKEN = re.compile(r"[^ \t\r\n]+")


@cache
def _tokens_pattern(first: int, last: int) -> re.Pattern[str]:
    """A line's tokens ``first`` to ``last`` (0-based, as ``_TOKEN`` finds them): group 1
    starts at the first, the match ends with the last."""
    token, blanks = r"[^ \t\r\n]+", r"[ \t\r\n]+"
    return re.compile(rf"[ \t\r\n]*(?:{token}{blanks}){{{first}}}({token}(?:{blanks}{token}){{{last - first}}})")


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


class SourceText:
    """The decoded text of a file (latin-1, so every byte maps to one character)."""

    __slots__ = ("text", "path", "_starts", "elided")

    def __init__(self, text: str, path: str = "<string>", *, elided: ElidedLists | None = None) -> None:
        self.text = text
        self.path = path
        self._starts: np.ndarray | None = None
        self.elided = elided if elided else None  # the lists left out of ``text``, if any

    @property
    def data(self) -> Buffer | None:
        """The file's bytes behind an elided text (None: ``text`` is the whole file)."""
        return self.elided.data if self.elided is not None else None

    def whole(self) -> SourceText:
        """The same file, nothing left out (for a parse that needs the whole text)."""
        if self.elided is None:
            return self
        return SourceText(self.elided.whole_text(), self.path)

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
        return max(1, count + (self.elided.hidden_lines if self.elided is not None else 0))

    def line_text(self, line: int) -> str:
        """The text of 1-based ``line`` without its line end ('' outside the file)."""
        if self.elided is not None:
            return self.elided.line_text(line)
        if self._starts is None and 1 <= line <= tuning.NEAR_LINES:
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
        hidden = self.elided.lines_before(offset) if self.elided is not None else 0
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
        :meth:`token_span` finds each), the line read once and matched once."""
        text = self.line_text(line)
        low, high = min(first, last), max(first, last)
        found = _tokens_pattern(low, high).match(text)
        if found is not None:
            return Span(line, found.start(1) + 1, line, found.end() + 1)
        whole = self.line_span(line)  # fewer tokens: what is missing stands for the line
        spans = [m.span() for m in _TOKEN.finditer(text)]
        edge = (whole.column - 1, whole.end_column - 1)
        a = spans[low] if low < len(spans) else edge
        b = spans[high] if high < len(spans) else edge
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
