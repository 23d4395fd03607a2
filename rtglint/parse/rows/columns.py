"""The columns of a decoded list, as the decoders share them: one value as a broadcast
(:func:`constant`), a list's chunks put together column by column without a second copy
(:class:`Column`), and line numbers as int32 where they fit.
"""

from __future__ import annotations

import numpy as np

from rtglint.parse.rows.numbers import INT32_MAX


def repeated(value: object, shape: tuple[int, ...], dtype: type | None = None) -> np.ndarray:
    """``value`` (a scalar, or one row of ``shape[1:]``) as each row of an array of ``shape``:
    read-only, every row the same memory (stride 0), as ``np.broadcast_to`` makes it, at half
    its cost (some fifty such columns a file: 3 µs each against 5)."""
    row = np.array(value, dtype=dtype)
    if row.ndim != len(shape) - 1:
        row = row.reshape(shape[1:])
    row.flags.writeable = False
    return np.ndarray(shape, row.dtype, buffer=row, strides=(0, *row.strides))


def constant(array: np.ndarray) -> np.ndarray:
    """``array`` as a read-only broadcast of its one value when all its values are equal (no
    memory per row), else itself."""
    if array.ndim != 1 or array.size < 2:
        return array
    first = array[0]
    if not bool((array == first).all()):
        return array
    return repeated(first, array.shape, array.dtype)


def is_constant(array: np.ndarray) -> bool:
    """Whether every row of ``array`` is the same one row (a broadcast)."""
    return array.ndim >= 1 and array.shape[0] > 0 and array.strides[0] == 0


class Column:
    """One column of a list's rows, put together chunk by chunk without a second copy: the
    rows are written into one array sized from the share of the list decoded so far
    (``scale``: the list's bytes over the bytes decoded), grown in place if that was short
    and trimmed at the end (``realloc``, which moves big blocks by remapping pages instead
    of copying them); a column whose every chunk is one broadcast value stays a broadcast."""

    def __init__(self) -> None:
        self.array: np.ndarray | None = None
        self.size = 0
        self.constant: np.ndarray | None = None  # the one row while every part is constant

    def add(self, part: np.ndarray, scale: float = 1.0) -> None:
        rows = int(part.shape[0])
        if not rows:
            if self.array is None and self.constant is None and self.size == 0:
                self.constant = np.zeros((1, *part.shape[1:]), dtype=part.dtype)
            return
        if self.array is None and is_constant(part):
            if self.size == 0:
                self.constant = part[:1].copy()
                self.size = rows
                return
            if (self.constant is not None and self.constant.dtype == part.dtype
                    and self.constant.shape[1:] == part.shape[1:]
                    and self.constant.tobytes() == part[:1].tobytes()):
                self.size += rows
                return
        if self.array is None:
            dtype = part.dtype if self.constant is None else np.result_type(self.constant, part)
            capacity = int((self.size + rows) * max(scale, 1.0) * 1.02) + 64
            self.array = np.empty((capacity, *part.shape[1:]), dtype=dtype)
            if self.constant is not None and self.size:
                self.array[: self.size] = self.constant
            self.constant = None
        elif np.result_type(self.array, part) != self.array.dtype:
            self.array = self.array.astype(np.result_type(self.array, part))  # a float64 chunk
        capacity = int(self.array.shape[0])
        if self.size + rows > capacity:
            grown = max(int(capacity * 1.25), int((self.size + rows) * max(scale, 1.0) * 1.02) + 64)
            self.array.resize((grown, *self.array.shape[1:]), refcheck=False)
        self.array[self.size : self.size + rows] = part
        self.size += rows

    def result(self) -> np.ndarray:
        if self.array is None:
            assert self.constant is not None
            return repeated(self.constant, (self.size, *self.constant.shape[1:]))
        if self.array.shape[0] != self.size:
            self.array.resize((self.size, *self.array.shape[1:]), refcheck=False)
        array, self.array = self.array, None
        return array


def add_columns(columns: dict[str, Column], table: object, scale: float) -> None:
    for name, column in columns.items():
        column.add(getattr(table, name), scale)


def consecutive_lines(first: int, rows: int) -> np.ndarray:
    """Lines ``first, first + 1, …`` of ``rows`` rows, as :func:`line_numbers` gives them."""
    return np.arange(first, first + rows, dtype=np.int32 if first + rows - 1 <= INT32_MAX else np.int64)


def line_numbers(first: int, rows: np.ndarray) -> np.ndarray:
    """1-based line numbers, int32 where they fit."""
    last = first + (int(rows[-1]) if rows.size else 0)
    return (rows.astype(np.int32) + np.int32(first)) if last <= INT32_MAX else first + rows.astype(np.int64)
