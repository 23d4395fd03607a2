"""Tokens of a bulk row block, found with numpy over the block's bytes.

A block of rows (a chunk of a list) is scanned once: where its lines start, where its
white-space-separated tokens start and end, which line each token is on. The bulk decoders
(:mod:`rtglint.parse.rows.vectors`, :mod:`rtglint.parse.rows.polygons`) use this to check
the shape of every row and to convert all the numbers of a block in one call, without a
Python loop over rows.
"""

from __future__ import annotations

import numpy as np

from rtglint.support.records import record


@record(eq=False)
class BlockTokens:
    """The tokens of one block of text.

    ``starts``/``ends``: byte offsets of each token (end exclusive); ``line``: the block line
    (0-based) of each token; ``rows``: the block lines that hold tokens, in order;
    ``row_of``: for each token, the index of its row in ``rows``; ``per_row``: tokens per
    row; ``first``: index of each row's first token.
    """

    data: np.ndarray
    starts: np.ndarray
    ends: np.ndarray
    line: np.ndarray
    rows: np.ndarray
    row_of: np.ndarray
    per_row: np.ndarray
    first: np.ndarray

    @property
    def count(self) -> int:
        return int(self.starts.shape[0])

    def first_bytes(self) -> np.ndarray:
        return self.data[self.starts]

    def lengths(self) -> np.ndarray:
        return self.ends - self.starts


def scan(raw: bytes) -> BlockTokens:
    """The tokens of ``raw``. The callers have checked that every byte is white space or
    printable ASCII, so a byte is white space exactly when it is at most 32."""
    data = np.frombuffer(raw, dtype=np.uint8)
    if data.size == 0:
        empty = np.zeros(0, dtype=np.int64)
        return BlockTokens(data, empty, empty, empty, empty, empty, empty, empty)
    word = data > 32
    edge = np.empty_like(word)  # where a token starts or ends: word differs from the byte before
    edge[0] = word[0]
    np.not_equal(word[1:], word[:-1], out=edge[1:])
    del word
    edges = np.flatnonzero(edge)
    del edge
    starts = edges[0::2]  # tokens and gaps alternate, and the text starts outside a token
    ends = edges[1::2]
    if ends.size < starts.size:  # the text ends inside a token
        ends = np.append(ends, data.size)
    newlines = np.flatnonzero(data == 10)
    line = np.searchsorted(newlines, starts)  # newlines before each token
    if line.size:
        boundary = np.empty(line.size, dtype=bool)
        boundary[0] = True
        np.not_equal(line[1:], line[:-1], out=boundary[1:])
        first = np.flatnonzero(boundary)
        rows = line[first]
        per_row = np.diff(np.append(first, line.size))
        row_of = np.cumsum(boundary) - 1
    else:
        first = rows = per_row = row_of = np.zeros(0, dtype=np.int64)
    return BlockTokens(data, starts, ends, line, rows, row_of, per_row, first)


def token_starts(data: np.ndarray) -> np.ndarray:
    """For each byte of ``data`` (at least one), whether a white-space-separated token
    starts there: a word byte after a blank one, or at the start."""
    word = data > 32
    start = np.empty_like(word)
    start[0] = word[0]
    np.greater(word[1:], word[:-1], out=start[1:])
    return start


def tokens_per_line(raw: bytes) -> np.ndarray:
    """How many white-space-separated tokens each line of ``raw`` holds (a last line without
    its newline included), without finding where they are: cheaper than :func:`scan`."""
    data = np.frombuffer(raw, dtype=np.uint8)
    if data.size == 0:
        return np.zeros(0, dtype=np.int32)
    start = token_starts(data)
    newlines = np.flatnonzero(data == 10)
    lines = np.empty(newlines.size + 1, dtype=np.int64)
    lines[0] = 0
    lines[1:] = newlines + 1
    if lines[-1] == data.size:  # the text ends with a newline: no line after it
        lines = lines[:-1]
    return np.add.reduceat(start.view(np.uint8), lines, dtype=np.int32)


def token_flags(block: BlockTokens, table: np.ndarray) -> np.ndarray:
    """For each token, whether any of its bytes is marked in ``table`` (a 256-entry bool)."""
    if not block.count:
        return np.zeros(0, dtype=bool)
    chars = np.flatnonzero(table)
    if chars.size <= 4:  # a few compares run faster than a table look-up per byte
        marked = block.data == chars[0]
        for char in chars[1:]:
            marked |= block.data == char
    else:
        marked = table[block.data]
    # each token with the blanks after it, up to the next token: blanks are never marked
    return np.logical_or.reduceat(marked, block.starts)


def byte_table(chars: bytes) -> np.ndarray:
    table = np.zeros(256, dtype=bool)
    table[list(chars)] = True
    return table
