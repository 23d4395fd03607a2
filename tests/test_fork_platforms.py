"""The forked-child paths run on Linux only (:func:`rtglint.support.forking.usable`): on
macOS and Windows rtglint lints a big file in one process, and its JSON report is the
forked run's, byte for byte.

The inputs are big enough for the real thresholds (none is lowered here): a 5 MiB file of
12 objects (its lists shared with a child) and a 33 MiB one (its reading
pass in two processes too), each with findings in rows and polygons of the first and last
objects, a bad row among them.
"""

from __future__ import annotations

import io
import os
import sys
from collections.abc import Callable
from pathlib import Path

import pytest

from rtglint.config.options import LintOptions
from rtglint.engine.run import lint_paths
from rtglint.reporters.json_report import render
from rtglint.support import forking

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "bench"))
import generate  # noqa: E402


def _broken(polygons: int, objects: int) -> str:
    """A Maya file with non-finite values, an index out of range and two bad rows."""
    lines = generate.maya(polygons, objects=objects).split("\r\n")
    vertex = [k for k, line in enumerate(lines) if line.startswith("VERTEX")]
    polygon = [k for k, line in enumerate(lines) if line == "POLYGON"]
    lines[vertex[0] + 40] = "  0.1 nan 0.3"
    lines[vertex[-1] + 41] = "  1e39 0.0 0.0"
    lines[vertex[-1] + 60] = "  0.1 0.2 zz"
    lines[polygon[0] + 30] = "v 0 1 999999 2 n 0 1 2 3 t 0 1 2 3"
    lines[polygon[-1] + 7] = "v 0 1 2n 3 n 0 1 2 3 t 0 1 2 3"
    return "\r\n".join(lines)


@pytest.fixture(scope="module")
def big_files(tmp_path_factory: pytest.TempPathFactory) -> list[Path]:
    folder = tmp_path_factory.mktemp("big")
    paths = []
    for name, polygons, objects in (("many_objects.rtg", 24_000, 12), ("one_object.rtg", 135_000, 1)):
        path = folder / name
        path.write_bytes(_broken(polygons, objects).encode("latin-1"))
        paths.append(path)
    assert paths[1].stat().st_size >= 32 << 20
    return paths


def _json_report(path: Path) -> str:
    out = io.StringIO()
    render(lint_paths([str(path)], LintOptions()), out)
    return out.getvalue()


def _counting_forks(monkeypatch: pytest.MonkeyPatch) -> list[int]:
    """The forks made from now on in this process (one entry each)."""
    forks: list[int] = []
    real: Callable[[], int] = os.fork

    def counted() -> int:
        forks.append(1)
        return real()

    monkeypatch.setattr(os, "fork", counted)
    return forks


@pytest.fixture(scope="module")
def forked_reports(big_files: list[Path]) -> dict[Path, str]:
    """Each file's report as Linux makes it, with a forked child (checked to be forked)."""
    if not forking.usable():
        pytest.skip("no child can be forked here: nothing to compare with")
    reports = {}
    with pytest.MonkeyPatch.context() as monkeypatch:
        for path in big_files:
            forks = _counting_forks(monkeypatch)
            reports[path] = _json_report(path)
            assert forks, f"{path.name} was linted without a forked child"
    return reports


@pytest.mark.parametrize("platform", ["darwin", "win32"])
@pytest.mark.parametrize("which", [0, 1], ids=["many_objects", "one_object"])
def test_off_linux_a_big_file_is_linted_in_one_process_with_the_same_report(
        monkeypatch: pytest.MonkeyPatch, big_files: list[Path], forked_reports: dict[Path, str],
        platform: str, which: int) -> None:
    path = big_files[which]
    expected = forked_reports[path]
    assert '"RTG604"' in expected and '"RTG101"' in expected  # findings from the child's work too

    def forbidden() -> int:
        raise AssertionError(f"forked on {platform}")  # an internal error (RTG900) in the report

    monkeypatch.setattr(sys, "platform", platform)
    monkeypatch.setattr(os, "fork", forbidden)
    assert not forking.usable()
    assert _json_report(path) == expected
