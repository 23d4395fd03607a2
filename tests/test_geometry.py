"""The geometry rules' array helpers against their plain definitions."""

from __future__ import annotations

import numpy as np
import pytest

from rtglint.rules import geometry


def _reference(values: np.ndarray, valid: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    with np.errstate(invalid="ignore", over="ignore"):
        length = np.sqrt(np.square(values).sum(axis=1))
        off = np.abs(length - 1.0) > geometry.NORMAL_TOLERANCE
    rows = np.flatnonzero(off & valid & np.isfinite(values).all(axis=1))
    return rows, length[rows]


@pytest.mark.parametrize("seed", range(5))
def test_off_unit_normals_are_those_of_the_plain_definition(monkeypatch: pytest.MonkeyPatch, seed: int) -> None:
    """RTG603 tests only the rows outside a band of squared lengths; rows on the very edge
    of the tolerance (a few ulps either side), NaN, infinite and huge rows included."""
    monkeypatch.setattr(geometry, "_CHUNK", 1000)  # several chunks
    rng = np.random.default_rng(seed)
    unit = rng.standard_normal((6000, 3))
    unit /= np.sqrt(np.square(unit).sum(axis=1))[:, None]
    tol = geometry.NORMAL_TOLERANCE
    scale = rng.choice([1.0, 1 + tol, 1 - tol, 0.5, 2.0, 0.0], size=6000)
    scale *= 1 + rng.integers(-8, 9, size=6000) * np.finfo(float).eps
    values = unit * scale[:, None]
    values[rng.integers(0, 6000, 20), 1] = np.nan
    values[rng.integers(0, 6000, 20), 2] = np.inf
    values[rng.integers(0, 6000, 20), 0] = 1e200
    valid = rng.random(6000) > 0.1
    rows, lengths = geometry._off_unit(values, valid)
    expected_rows, expected_lengths = _reference(values, valid)
    assert rows.tolist() == expected_rows.tolist()
    assert lengths.tobytes() == expected_lengths.tobytes()
    assert 0 < rows.size < 6000
