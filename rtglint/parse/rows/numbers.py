"""The numbers of a block of rows read in one call, as the bulk decoders share them.

numpy's parsers read every number of a block at once (:func:`fromstring`,
:func:`fromstring_integers`); exporters' fixed-point numbers (``%f``: the same number of
decimals after every point, no exponent) are read as integers with the points left out and
divided by a power of ten, which gives the bits ``strtod`` gives, twice as fast
(:func:`decimals_of` finds that number of decimals).
"""

from __future__ import annotations

import numpy as np

from rtglint.parse.rows.block_tokens import byte_table

INT32_MAX = 2**31 - 1
FRACTION_BYTES = byte_table(b".eE")  # a token with one of these is not an integer


def fromstring(text: str | bytes) -> np.ndarray | None:
    """The numbers of ``text`` as float64 (None where numpy refuses a token)."""
    try:
        return np.fromstring(text, dtype=np.float64, sep=" ")
    except ValueError:
        return None


def fromstring_integers(text: bytes) -> np.ndarray | None:
    """The integers of ``text`` (tokens of digits with an optional sign, checked by the
    caller); a value beyond int64 comes back as its limit, which the caller rejects."""
    try:
        return np.fromstring(text, dtype=np.int64, sep=" ")
    except ValueError:
        return None


def narrowed(numbers: np.ndarray, dtype: type[np.floating]) -> np.ndarray:
    """``numbers`` as ``dtype`` (float32), unless a value float32 cannot hold: then as they are."""
    if dtype is np.float64:
        return numbers
    with np.errstate(over="ignore"):  # a value float32 cannot hold: found below
        narrow = numbers.astype(dtype)
    if (np.isinf(narrow) == np.isinf(numbers)).all():
        return narrow
    return numbers  # a value too large for float32: this chunk stays float64


POWERS_OF_TEN = tuple(10.0**k for k in range(16))  # exact in float64 up to 10**22


def first_decimals(data: np.ndarray, dots: np.ndarray) -> int | None:
    """The number of bytes (1 to 15) between the first point at ``dots`` (at least one) and
    the blank after it, or None (none, or too many, or no room after the last point)."""
    blank = np.flatnonzero(data[dots[0] + 1 : dots[0] + 17] <= 32)
    decimals = int(blank[0]) if blank.size else 0
    if not 1 <= decimals < len(POWERS_OF_TEN) or int(dots[-1]) + decimals + 1 >= data.size:
        return None
    return decimals


def decimals_of(data: np.ndarray, dots: np.ndarray) -> int | None:
    """The number of decimals (1 to 15) that follow every point at ``dots`` (at least one)
    in ``data``, or None unless every point is followed by that many digits and then a
    blank: so each point is the last of its token, at the same place from its end."""
    decimals = first_decimals(data, dots)
    if decimals is None or not (data[dots + decimals + 1] <= 32).all():
        return None
    for k in range(1, decimals + 1):
        if not (data[dots + k] - 48 < 10).all():  # uint8: bytes below '0' wrap round
            return None
    return decimals
