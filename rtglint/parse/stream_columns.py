"""The lines of an AnimRTG stream put together column by column (:class:`StreamColumns`).

A stream line ``0001.0: X_Rotate 1.58 Y_Rotate 0.928`` adds one entry to the per-line
columns (its line, its frame) and one per channel/value pair to the others. The lines'
tokens are converted ``tuning.STREAM_LINES_AT_ONCE`` lines at a time, a column at a time,
into typed arrays, so a stream of a million frames never holds a Python object per number
or per token.
"""

from __future__ import annotations

from array import array
from itertools import chain

import numpy as np

from rtglint.model.document import Stream
from rtglint.support import tuning


class StreamColumns:
    """The stream lines read so far (their tokens checked against STREAM_LINE)."""

    def __init__(self) -> None:
        self.lines = array("q")
        self.frames = array("d")
        self.counts = array("q")
        self.channels = array("i")
        self.values = array("d")
        self.codes: dict[str, int] = {}  # channel names, in the order they first appear
        self._unconverted: list[list[str]] = []
        self._unconverted_lines: list[int] = []

    def add(self, line: int, tokens: list[str]) -> None:
        """Line ``line``: ``<frame>: <Channel> <value> …`` as its tokens."""
        self._unconverted.append(tokens)
        self._unconverted_lines.append(line)
        if len(self._unconverted) >= tuning.STREAM_LINES_AT_ONCE:
            self._convert()

    def _convert(self) -> None:
        rows, self._unconverted = self._unconverted, []
        self.lines.extend(self._unconverted_lines)
        self._unconverted_lines = []
        self.frames.extend([float(tokens[0][:-1]) for tokens in rows])
        self.counts.extend([len(tokens) // 2 for tokens in rows])
        names = list(chain.from_iterable(tokens[1::2] for tokens in rows))
        codes = self.codes
        for name in dict.fromkeys(names):
            if name not in codes:
                codes[name] = len(codes)
        self.channels.extend(map(codes.__getitem__, names))
        self.values.extend(map(float, chain.from_iterable(tokens[2::2] for tokens in rows)))

    def build(self) -> Stream:
        self._convert()
        start = np.zeros(len(self.counts) + 1, dtype=np.int64)
        np.cumsum(np.frombuffer(self.counts, dtype=np.int64), out=start[1:])
        return Stream(
            lines=np.frombuffer(self.lines, dtype=np.int64).copy(),
            frames=np.frombuffer(self.frames, dtype=np.float64).copy(),
            start=start,
            channels=np.frombuffer(self.channels, dtype=np.intc).astype(np.int32),
            values=np.frombuffer(self.values, dtype=np.float64).copy(),
            names=tuple(self.codes),
        )
