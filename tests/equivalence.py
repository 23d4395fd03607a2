"""The inputs of the tests that compare a fast path with the plain one.

``tests/test_blocks.py`` (objects read whole), ``tests/test_small_lists.py`` (small lists
decoded together) and ``tests/test_joined.py`` (rules over the joined tables of many
objects) each check one property on the same inputs, in groups: the examples, the real
corpus (when ``../shared`` is beside the project), every rule fixture in each dialect, and
the generated seeds of the fuzzing campaign (which mutates them further in each file's own
test).
"""

from __future__ import annotations

import tomllib
from collections.abc import Callable, Iterator
from pathlib import Path

import pytest
from test_fuzz_properties import SEEDS

from rtglint.reading.dialect import Dialect

ROOT = Path(__file__).resolve().parents[1]
CORPUS = ROOT.parent / "shared" / "corpus" / "maya"
EXAMPLES = sorted(p for p in (ROOT / "examples").rglob("*") if p.suffix in (".rtg", ".anim"))
GROUPS = ("examples", "corpus", "fixtures", "seeds")

Input = tuple[str, bytes, Dialect | None]


def _fixture_texts() -> Iterator[tuple[str, str]]:
    for path in sorted((ROOT / "tests" / "fixtures" / "rules").glob("*.toml")):
        for k, case in enumerate(tomllib.loads(path.read_text(encoding="utf-8")).get("cases", [])):
            if isinstance(case, dict) and isinstance(case.get("source"), str):
                yield f"{path.stem}/{k}", case["source"]


FIXTURES = list(_fixture_texts())


def inputs(group: str) -> list[Input]:
    if group == "examples":
        return [(p.name, p.read_bytes(), None) for p in EXAMPLES]
    if group == "corpus":
        return [(p.name, p.read_bytes(), None) for p in sorted(CORPUS.glob("*.rtg"))] if CORPUS.is_dir() else []
    if group == "fixtures":
        return [(f"{name} ({dialect})", text.encode("latin-1", "replace"), dialect)
                for name, text in FIXTURES for dialect in (None, Dialect.RTG18, Dialect.RTG20)]
    assert group == "seeds"
    return [(f"seed {k}", data, None) for k, data in enumerate(SEEDS)]


def check_group(group: str, check: Callable[[bytes, Dialect | None], object]) -> None:
    """``check`` every input of ``group``; a failure names the input."""
    cases = inputs(group)
    if group == "corpus" and not cases:
        pytest.skip("../shared/corpus is not beside the project")
    assert cases, group
    for name, data, dialect in cases:
        try:
            check(data, dialect)
        except AssertionError as error:
            raise AssertionError(f"{group}: {name}") from error
