"""Whether two assets hold the same content, and where they differ.

Arrays are compared exactly (the same shape and the same numbers, NaN equal to NaN);
``span``, ``path``, ``diagnostics`` and ``layout`` (the white space it was read with) are
where and how an asset came from, not what it holds, and are not compared. ``differences(a, b)`` lists each difference by its place
(``objects[0].vertices``), so a failing round-trip test says what changed.
"""

from __future__ import annotations

from dataclasses import fields, is_dataclass
from typing import Any

import numpy as np

from rtglint.asset.model import Asset

_NOT_CONTENT = frozenset({"span", "path", "diagnostics", "pixels", "layout"})


def differences(a: Asset, b: Asset) -> list[str]:
    """Every place where ``a`` and ``b`` differ in content (empty when they are the same).
    A texture's pixels are compared as :meth:`Asset.pixels` gives them (set on the entry,
    or read from the ``.bin``), whichever way each asset holds them."""
    out: list[str] = []
    _compare(a, b, "asset", out)
    if a.texture_table is not None and b.texture_table is not None:
        for k in range(min(len(a.texture_table.entries), len(b.texture_table.entries))):
            _compare(_pixels(a, k), _pixels(b, k), f"asset.pixels({k})", out)
    return out


def _pixels(asset: Asset, index: int) -> np.ndarray | str:
    try:
        return asset.pixels(index)
    except LookupError:
        return "unreadable"


def _compare(a: Any, b: Any, where: str, out: list[str]) -> None:
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        if not (isinstance(a, np.ndarray) and isinstance(b, np.ndarray)):
            out.append(f"{where}: {_short(a)} != {_short(b)}")
        elif a.shape != b.shape:
            out.append(f"{where}: shape {a.shape} != {b.shape}")
        elif not np.array_equal(a, b, equal_nan=a.dtype.kind == "f" and b.dtype.kind == "f"):
            first = np.flatnonzero(~_equal(a, b))[0]
            out.append(f"{where}: differs first at flat index {first}: "
                       f"{a.reshape(-1)[first]!r} != {b.reshape(-1)[first]!r}")
        return
    if is_dataclass(a) and not isinstance(a, type):
        if type(a) is not type(b):
            out.append(f"{where}: {type(a).__name__} != {type(b).__name__}")
            return
        for item in fields(a):
            if item.name not in _NOT_CONTENT:
                _compare(getattr(a, item.name), getattr(b, item.name), f"{where}.{item.name}", out)
        return
    if isinstance(a, (list, tuple)) and isinstance(b, (list, tuple)):
        if len(a) != len(b):
            out.append(f"{where}: {len(a)} items != {len(b)}")
            return
        for k, (x, y) in enumerate(zip(a, b, strict=True)):
            _compare(x, y, f"{where}[{k}]", out)
        return
    if isinstance(a, dict) and isinstance(b, dict):
        if set(a) != set(b):  # flags are written in the profile's order: the order is not content
            out.append(f"{where}: keys {sorted(a)} != {sorted(b)}")
            return
        for key in a:
            _compare(a[key], b[key], f"{where}[{key!r}]", out)
        return
    if isinstance(a, float) and isinstance(b, float) and np.isnan(a) and np.isnan(b):
        return
    if a != b:
        out.append(f"{where}: {_short(a)} != {_short(b)}")


def _equal(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    flat_a, flat_b = a.reshape(-1), b.reshape(-1)
    same = flat_a == flat_b
    if flat_a.dtype.kind == "f" and flat_b.dtype.kind == "f":
        same |= np.isnan(flat_a) & np.isnan(flat_b)
    return same


def _short(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 80 else text[:77] + "..."
