"""The benchmark scripts keep working (smallest size only; no timing is asserted)."""

from __future__ import annotations

import math
import re
import subprocess
import sys
from pathlib import Path

import pytest

from rtglint.engine.file import lint_path

ROOT = Path(__file__).resolve().parents[1]
BENCH = ROOT / "bench"


def test_generated_files_are_deterministic_and_valid(tmp_path: Path) -> None:
    sys.path.insert(0, str(BENCH))
    try:
        import generate
    finally:
        sys.path.remove(str(BENCH))
    first = generate.generate(tmp_path / "a", [200])
    second = generate.generate(tmp_path / "b", [200])
    assert [p.name for p in first] == [p.name for p in second]
    for a, b in zip(first, second, strict=True):
        assert a.read_bytes() == b.read_bytes(), a.name
    for path in first:
        if path.suffix == ".bin":
            continue
        result = lint_path(str(path))
        bad = [d for d in result.diagnostics if d.severity.value in ("error", "warning")]
        assert not bad, (path.name, bad[:3])
        assert result.dialect == ("animrtg" if path.name.startswith("anim") else
                                  "rtg18" if path.name.startswith("rtg18") else "rtg20")


@pytest.mark.skipif(not (Path("/usr/bin/wc").exists() or Path("/bin/wc").exists()), reason="needs wc")
def test_run_script_produces_its_table(tmp_path: Path) -> None:
    result = subprocess.run(
        [sys.executable, str(BENCH / "run.py"), "--sizes", "200", "--rounds", "1", "--skip-batch",
         "--linear", "0.05", "0.1", "--archive-copies", "3", "--out", str(tmp_path)],
        capture_output=True, text=True, timeout=300,
    )
    assert result.returncode == 0, result.stderr
    report = (tmp_path / "report.md").read_text()
    assert "| maya_200.rtg |" in report and "rtglint/C" in report
    assert "ratio (target ≤ 1.5)" in report and "ratio, warm cache" in report
    assert "## Linear cost" in report and "MB/s beyond the start-up" in report
    assert "## Write" in report and "| maya_200.rtg |" in report.split("## Write")[1]
    rows = [line for line in report.split("## Write")[1].splitlines() if line.startswith("| maya_200")]
    assert rows and rows[0].rstrip().endswith("| yes |")  # the writer wrote the input back
    exported = report.split("## Export")[1]
    assert "export ÷ lint" in exported
    assert "| maya_200.rtg |" in exported or "export extra is not installed" in exported
    archive = report.split("## An archive of real-size exports")[1]
    if (ROOT.parent / "shared" / "corpus" / "maya").is_dir():
        assert "| archive: 18 files" in archive and "| arm.rtg | 2.3 |" in archive
        assert "rtglint --jobs 1 (target ≤ 1.5, stretch 1.0)" in archive
        assert re.search(r"Each round's `--jobs 1` ÷ C loop, in the order run: \d+\.\d\d(, \d+\.\d\d)*\.", archive)
    else:
        assert "absent: skipped" in archive


def test_machine_ceiling_is_a_ratio() -> None:
    sys.path.insert(0, str(BENCH))
    try:
        import run
    finally:
        sys.path.remove(str(BENCH))
    ratio = run.machine_ceiling(1, spins=20_000)
    assert ratio > 0 and math.isfinite(ratio)  # a ratio of times: its value is the machine's


def test_server_script_produces_its_table(tmp_path: Path) -> None:
    pytest.importorskip("pygls", reason="the lsp extra is not installed")
    sys.path.insert(0, str(BENCH))
    try:
        import generate
    finally:
        sys.path.remove(str(BENCH))
    (path,) = generate.generate(tmp_path, [200], only="maya_200.rtg")
    result = subprocess.run([sys.executable, str(BENCH / "server.py"), str(path), "--rounds", "1"],
                            capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr
    assert "| rtglint server: didOpen to first diagnostics |" in result.stdout
    assert "same diagnostics count: yes" in result.stdout
