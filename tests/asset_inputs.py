"""The inputs the Asset, dump and writer tests run over: the examples, the real Maya corpus
(``../shared/corpus/maya``, skipped with a reason when absent), files of every dialect
made by ``bench/generate.py`` at a small size, and the rule fixtures that lint clean."""

from __future__ import annotations

import sys
import tomllib
from pathlib import Path
from types import ModuleType

import pytest

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples"
CORPUS = ROOT.parent / "shared" / "corpus" / "maya"
BENCH = ROOT / "bench"
FIXTURES = ROOT / "tests" / "fixtures" / "rules"

EXAMPLE_FILES = sorted(p for p in EXAMPLES.rglob("*") if p.is_file() and p.suffix != ".bin")
CLEAN_EXAMPLES = [p for p in EXAMPLE_FILES if "broken" not in p.name]


def corpus_files() -> list[Path]:
    if not CORPUS.is_dir():
        pytest.skip(f"the Maya corpus is not at {CORPUS} (shared/ lies beside the repository)")
    return sorted(CORPUS.glob("*.rtg"))


def generator() -> ModuleType:
    """bench/generate.py, the generator of valid files of every dialect."""
    sys.path.insert(0, str(BENCH))
    try:
        import generate
    finally:
        sys.path.remove(str(BENCH))
    return generate


def bench_files(folder: Path, polygons: int = 300) -> list[Path]:
    """Files of every dialect from bench/generate.py (and the rtg18 .bin beside its file)."""
    return [p for p in generator().generate(folder, [polygons]) if p.suffix != ".bin"]


def clean_fixtures() -> list[tuple[str, str, bytes, str | None, str | None]]:
    """(id, name, bytes, dialect, profile) of every fixture case that passes and has no
    companion files: the writer must round-trip them."""
    out = []
    for path in sorted(FIXTURES.glob("RTG*.toml")):
        data = tomllib.loads(path.read_text(encoding="utf-8"))
        for k, case in enumerate(data.get("cases", [])):
            if case.get("expect") != "pass" or "source" not in case or case.get("files") or case.get("kind"):
                continue
            if case.get("streams") or case.get("baseline_source"):
                continue
            text = case["source"].lstrip("\n")
            if case.get("crlf"):
                text = text.replace("\n", "\r\n")
            out.append((f"{data['code']}[{k}]", case.get("filename", "asset.rtg"), text.encode("latin-1"),
                        case.get("dialect") if not case.get("sniff") else None, case.get("profile")))
    return out
