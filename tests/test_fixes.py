"""Fixes (issue 15): a fix is data (edits of the original bytes), each fixable rule declares
it, the applier changes only the edited bytes, passes settle overlaps, a fix that would add
an error is refused, writes are atomic, ``--fix``/``--diff``/``--unsafe-fixes`` behave as
documented, and the JSON and SARIF reports carry the fixes.

Every fixable rule's failing fixtures (``tests/fixtures/rules/<CODE>.toml``) are fixed here:
the finding goes, the bytes outside the edits stay, a second pass changes nothing. Real Maya
exports (``../shared/corpus/maya``) with a defect put in are fixed back to their bytes.
"""

from __future__ import annotations

import json
import os
import re
import stat
import subprocess
import sys
import tomllib
from pathlib import Path
from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from jsonschema import Draft4Validator, Draft202012Validator
from typer.testing import CliRunner

from rtglint.cli.app import app
from rtglint.cli.main import route
from rtglint.config.options import LintOptions
from rtglint.engine.cache import ResultCache
from rtglint.engine.file import lint_bytes, lint_path
from rtglint.engine.run import lint_paths
from rtglint.fixes import edits as edits_module
from rtglint.fixes.diff import unified_diff
from rtglint.fixes.edits import apply_fixes, line_starts
from rtglint.fixes.passes import MAX_PASSES, fix_bytes
from rtglint.reading.companions import FolderResources
from rtglint.reading.dialect import Dialect, Profile
from rtglint.reading.findings import Applicability, Edit, Fix
from rtglint.reading.source import Span
from rtglint.reporters.json_report import report_schema
from rtglint.results.diagnostics import Diagnostic, FileResult
from rtglint.rules.registry import Severity, all_rules, get

REPO = Path(__file__).resolve().parents[1]
FIXTURES = REPO / "tests" / "fixtures" / "rules"
CORPUS = REPO.parent / "shared" / "corpus" / "maya"
SARIF_SCHEMA = REPO.parent / "shared" / "external" / "sarif-schema-2.1.0.json"
BROKEN_MAYA = REPO / "examples" / "rtg20" / "broken_maya.rtg"
_LINE_END = re.compile(rb"\r\n|\r|\n")
runner = CliRunner()


def invoke(*args: str, input: bytes | None = None) -> Any:
    return runner.invoke(app, route(list(args)), input=input)


def naive_offsets(data: bytes) -> list[int]:
    """The offset where each line starts (index 0 is line 1), by a regular expression: the
    test's own reading of positions, independent of the applier's."""
    bom = 3 if data.startswith(b"\xef\xbb\xbf") else 0
    return [bom] + [m.end() for m in _LINE_END.finditer(data, bom)]


def expected_bytes(data: bytes, fixes: list[Fix]) -> bytes:
    """``data`` with every edit of ``fixes`` written in, the rest copied: what the applier
    must produce when the fixes do not overlap."""
    starts = naive_offsets(data)
    placed = sorted(
        (starts[e.span.line - 1] + e.span.column - 1, starts[e.span.end_line - 1] + e.span.end_column - 1,
         e.content.encode("latin-1"))
        for fix in fixes for e in fix.edits)
    out, at = [], 0
    for start, end, content in placed:
        assert start >= at, "the fixes of one pass overlap"
        out += [data[at:start], content]
        at = end
    return b"".join(out) + data[at:]


# --- the declaration: every fixable rule's fixtures ------------------------------------------
def _cases() -> list[tuple[str, int, dict[str, Any]]]:
    found = []
    for path in sorted(FIXTURES.glob("RTG*.toml")):
        data = tomllib.loads(path.read_text(encoding="utf-8"))
        for index, case in enumerate(data.get("cases", [])):
            found.append((data["code"], index, case))
    return found


CASES = _cases()
FAILING = [(code, index, case) for code, index, case in CASES if case["expect"] == "fail"]


def _asset(case: dict[str, Any], folder: Path) -> tuple[Path, LintOptions] | None:
    """The case's asset written in ``folder`` (with its companion files) and its options, or
    None for a case that is not one file's bytes (a stream set, a missing path)."""
    if "streams" in case or case.get("kind") or "baseline_source" in case:
        return None
    if "source_hex" in case:
        raw = bytes.fromhex("".join(case["source_hex"].split()))
    else:
        text = case["source"]
        if case.get("crlf"):
            text = text.replace("\r\n", "\n").replace("\n", "\r\n")
        raw = text.encode("latin-1")
    asset = folder / case.get("filename", "asset.rtg")
    asset.write_bytes(raw)
    for name, spec in case.get("files", {}).items():
        target = folder / name
        target.parent.mkdir(parents=True, exist_ok=True)
        if spec.get("fifo") or "symlink" in spec or spec.get("directory"):
            return None
        text = spec.get("text", "").encode("latin-1")
        target.write_bytes(text + b"\0" * max(0, int(spec.get("size", len(text))) - len(text)))
    options = LintOptions(
        dialect=None if case.get("sniff") or "dialect" not in case else Dialect(case["dialect"]),
        profile=Profile(case["profile"]) if "profile" in case else None,
        max_file_size=int(case.get("max_file_size", LintOptions().max_file_size)),
    )
    return asset, options


def test_declared_fixes_match_what_the_fixtures_produce(tmp_path: Path) -> None:
    """A rule that declares a fix produces one on a failing fixture, always of the declared
    applicability; a rule that declares none never produces one."""
    produced: dict[str, set[Applicability]] = {}
    for number, (_, _, case) in enumerate(CASES):
        folder = tmp_path / str(number)
        folder.mkdir()
        made = _asset(case, folder)
        if made is None:
            continue
        asset, options = made
        for diagnostic in lint_path(str(asset), options).diagnostics:
            if diagnostic.fix is not None:
                produced.setdefault(diagnostic.code, set()).add(diagnostic.fix.applicability)
    for rule in all_rules():
        if rule.fix is None:
            assert rule.code not in produced, f"{rule.code} produces a fix it does not declare"
        else:
            assert produced.get(rule.code) == {rule.fix}, (
                f"{rule.code} declares a {rule.fix.value} fix; its fixtures produce {produced.get(rule.code)}")


FIXABLE = {rule.code for rule in all_rules() if rule.fix is not None}
FIXABLE_CASES = [c for c in FAILING if c[0] in FIXABLE]


@pytest.mark.parametrize("case", FIXABLE_CASES, ids=[f"{c[0]}[{c[1]}]" for c in FIXABLE_CASES])
def test_a_fixture_fixed(case: tuple[str, int, dict[str, Any]], tmp_path: Path) -> None:
    """The rule's fixes applied to its failing fixture: the bytes outside the edits are the
    same, the fixed findings are gone, and a second pass of its fixes changes nothing."""
    code, _, data = case
    made = _asset(data, tmp_path)
    assert made is not None
    asset, options = made
    before = asset.read_bytes()
    resources = FolderResources(tmp_path)
    found = [d for d in lint_bytes(before, str(asset), options, resources).diagnostics if d.code == code]
    fixes = [d.fix for d in found if d.fix is not None]
    if not fixes:
        pytest.skip(f"no fix offered here ({data.get('name')}): the finding is not certain to fix")
    distinct = list(dict.fromkeys(fixes))
    applied = apply_fixes(before, distinct)
    assert applied.deferred == () and applied.invalid == ()
    after = applied.data
    assert after == expected_bytes(before, distinct)
    assert len(naive_offsets(after)) == len(naive_offsets(before))  # no line added or removed
    remaining = [d for d in lint_bytes(after, str(asset), options, resources).diagnostics if d.code == code]
    fixed_places = {(d.line, d.column) for d in found if d.fix is not None}
    assert not [d for d in remaining if (d.line, d.column) in fixed_places], remaining
    again = [d.fix for d in remaining if d.fix is not None]
    assert apply_fixes(after, again).data == after


def test_the_number_of_fixable_rules() -> None:
    safe = sorted(r.code for r in all_rules() if r.fix is Applicability.SAFE)
    unsafe = sorted(r.code for r in all_rules() if r.fix is Applicability.UNSAFE)
    assert safe == ["RTG005", "RTG103", "RTG201", "RTG202", "RTG203", "RTG204", "RTG205", "RTG206",
                    "RTG207", "RTG208", "RTG209", "RTG307"]
    assert unsafe == ["RTG104", "RTG401", "RTG402", "RTG403", "RTG404", "RTG405", "RTG406", "RTG410"]


# --- the applier --------------------------------------------------------------------------------
def _fix(line: int, column: int, end_column: int, content: str, end_line: int | None = None) -> Fix:
    return Fix.safe("test", (Edit(Span(line, column, end_line or line, end_column), content),))


@settings(max_examples=300, deadline=None, derandomize=True, database=None)
@given(data=st.lists(st.sampled_from([b"a", b"bc", b"\n", b"\r", b"\r\n", b" "]), max_size=60).map(b"".join),
       chunk=st.sampled_from([1, 2, 3, 7, 1 << 22]))
def test_line_starts_agree_with_a_regular_expression(data: bytes, chunk: int) -> None:
    old = edits_module.CHUNK
    edits_module.CHUNK = chunk  # small chunks: line ends split at every place a chunk can end
    try:
        expected = naive_offsets(data)
        found = line_starts(data, range(1, len(expected) + 3))
    finally:
        edits_module.CHUNK = old
    assert found == {k + 1: offset for k, offset in enumerate(expected)}


def test_overlapping_fixes_wait_for_the_next_pass() -> None:
    data = b"one two three\n"
    first = _fix(1, 1, 4, "1")
    overlapping = _fix(1, 3, 8, "X")
    inside_line_end = _fix(1, 14, 1, "\r\n", end_line=2)
    applied = apply_fixes(data, [overlapping, first, inside_line_end])
    assert applied.data == b"1 two three\r\n"
    assert applied.applied == (1, 2) and applied.deferred == (0,)


def test_same_fixes_count_once_and_insertions_at_one_place_overlap() -> None:
    data = b"ab\n"
    same = _fix(1, 1, 2, "A")
    applied = apply_fixes(data, [same, same, _fix(1, 3, 3, "x"), _fix(1, 3, 3, "y")])
    assert applied.data == b"Abx\n"
    assert applied.applied == (0, 1, 2) and applied.deferred == (3,)


def test_edits_outside_the_file_are_invalid_and_unneeded_edits_are_not_counted() -> None:
    data = b"ab\ncd"
    applied = apply_fixes(data, [_fix(7, 1, 2, "x"), _fix(1, 5, 6, "x"), _fix(2, 1, 2, "c"),
                                 _fix(1, 1, 1, "\u20ac")])
    assert applied.data == data
    assert applied.invalid == (0, 1, 3) and applied.unneeded == (2,) and not applied.changed


def _fake(data: bytes) -> FileResult:
    """A lint for the pass tests: a fix capitalising the first letter while it is ``a``, and
    one capitalising the second over both letters (they overlap)."""
    found = []
    if data[:1] == b"a":
        found.append(Diagnostic("RTG999", "first", Severity.WARNING, "a", Span(1, 1, 1, 2),
                                fix=_fix(1, 1, 2, "A")))
    if data[1:2] == b"b":
        found.append(Diagnostic("RTG999", "second", Severity.WARNING, "b", Span(1, 1, 1, 3),
                                fix=_fix(1, 1, 3, data[:1].decode() + "B")))
    return FileResult("x", None, None, tuple(found))


def test_overlapping_edits_are_applied_in_two_passes_with_a_lint_between() -> None:
    fixed = fix_bytes(b"ab\n", lint=_fake)
    assert fixed.data == b"AB\n"
    assert fixed.fixed == 2 and fixed.passes == 3  # the lint of each pass's bytes, and the last
    assert fix_bytes(fixed.data, lint=_fake).changed is False


def test_passes_are_bounded() -> None:
    counter = {"n": 0}

    def growing(data: bytes) -> FileResult:  # a fix that is never done
        counter["n"] += 1
        fix = _fix(1, 1, 1, "x")
        return FileResult("x", None, None, (Diagnostic("RTG999", "x", Severity.WARNING, "x",
                                                       Span(1, 1, 1, 2), fix=fix),))

    fixed = fix_bytes(b"a\n", lint=growing)
    assert counter["n"] == MAX_PASSES + 1 and fixed.data == b"x" * MAX_PASSES + b"a\n"


def test_a_fix_that_adds_an_error_is_refused() -> None:
    def worse(data: bytes) -> FileResult:
        if data.startswith(b"a"):
            return FileResult("x", None, None, (Diagnostic("RTG999", "x", Severity.WARNING, "x",
                                                           Span(1, 1, 1, 2), fix=_fix(1, 1, 2, "b")),))
        return FileResult("x", None, None, (Diagnostic("RTG998", "y", Severity.ERROR, "y",
                                                       Span(1, 1, 1, 2)),))

    fixed = fix_bytes(b"a\n", lint=worse)
    assert fixed.refused and fixed.data == b"a\n" and fixed.fixed == 0
    assert [d.code for d in fixed.added] == ["RTG998"]


# --- real rules: passes, refusal, acceptance ---------------------------------------------------
PREAMBLE18 = """HEADER_TITLE Alias|Wavefront Real Time Games Output
HEADER_VERSION v1.8
HEADER_DATE Tue Aug 15 21:58:15 1995
NUMBER_OF_OBJECTS 1
OUTPUT_VERT_NORMS off
OUTPUT_VERT_COLORS off
OUTPUT_TEX_COORDS off
OUTPUT_POLY_NORMS off
OUTPUT_HIERARCHY off
SHOW_INDEX_COUNTERS off
TEXTURE_MODE color
"""


def test_two_fixes_on_one_line_and_a_name_fixed_in_one_pass() -> None:
    data = (PREAMBLE18 + "OBJECT_START tri v4 p2\nVERTEX world\n0 0 0\n1 0 0\n0 1 0\nPOLYGON\n"
            "3 v 0 1 2 RGB 255 0 0\nOBJECT_END box\n").encode()
    found = lint_bytes(data, "a.rtg").diagnostics
    assert {d.code for d in found if d.fix} == {"RTG202", "RTG205", "RTG103"}
    fixed = fix_bytes(data, "a.rtg")
    assert fixed.fixed == 3 and fixed.passes == 2
    assert b"OBJECT_START tri v3 p1\n" in fixed.data and b"OBJECT_END tri\n" in fixed.data
    assert [d.code for d in fixed.result.diagnostics] == []
    assert fix_bytes(fixed.data, "a.rtg").changed is False


def test_an_unsafe_fix_that_would_add_an_error_is_refused_and_nothing_is_written(tmp_path: Path) -> None:
    # NORMALS -> NORMAL makes a NORMAL list appear although OUTPUT_VERT_NORMS is off (RTG402)
    data = (PREAMBLE18 + "OBJECT_START tri v3 p1\nVERTEX world\n0 0 0\n1 0 0\n0 1 0\nNORMALS\n"
            "0 0 1\n0 0 1\n0 0 1\nPOLYGON\n3 v 0 1 2 RGB 255 0 0\nOBJECT_END tri\n").encode()
    fixed = fix_bytes(data, "a.rtg", unsafe=True)
    assert fixed.refused and fixed.data is data and fixed.fixed == 0
    assert "RTG402" in {d.code for d in fixed.added}
    asset = tmp_path / "a.rtg"
    asset.write_bytes(data)
    result = invoke("check", "--fix", "--unsafe-fixes", "--no-cache", str(asset))
    assert result.exit_code == 1
    assert asset.read_bytes() == data
    assert f"{asset} not fixed: the fixes would add RTG402 at 17:1" in result.stderr
    assert "fixed 0 findings" in result.stderr


def test_acceptance_broken_maya(tmp_path: Path) -> None:
    """``--diff`` shows the counter fix; ``--fix`` on a copy makes RTG202 go and leaves every
    other line as it was."""
    shown = invoke("check", "--diff", "--no-cache", str(BROKEN_MAYA))
    assert shown.exit_code == 1
    assert "-OBJECT_START pPlane1 v5 n4 p2\n+OBJECT_START pPlane1 v4 n4 p2\n" in shown.stdout
    assert shown.stdout.startswith(f"--- {BROKEN_MAYA}\n+++ {BROKEN_MAYA}\n@@ -32,7 +32,7 @@\n")
    assert "would fix 1 finding" in shown.stderr
    copy = tmp_path / "broken_maya.rtg"
    copy.write_bytes(BROKEN_MAYA.read_bytes())
    done = invoke("check", "--fix", "--format", "json", "--no-cache", str(copy))
    assert done.exit_code == 1  # RTG104 and RTG301 remain
    report = json.loads(done.stdout)
    codes = [d["code"] for d in report["files"][0]["diagnostics"]]
    assert "RTG202" not in codes and codes == ["RTG104", "RTG605", "RTG603", "RTG301"]
    assert report["summary"]["fixed"] == 1
    assert "rtglint: fixed 1 finding (4 remaining)" in done.stderr
    before, after = BROKEN_MAYA.read_bytes().split(b"\n"), copy.read_bytes().split(b"\n")
    assert [k + 1 for k, (a, b) in enumerate(zip(before, after, strict=True)) if a != b] == [35]
    again = invoke("check", "--fix", "--no-cache", str(copy))
    assert copy.read_bytes() == b"\n".join(after) and "fixed 0 findings" in again.stderr
    assert invoke("check", "--diff", "--no-cache", str(copy)).exit_code == 0


# --- corpus files with a defect put in --------------------------------------------------------
CORPUS_FILES = sorted(CORPUS.glob("*.rtg")) if CORPUS.is_dir() else []
corpus = pytest.mark.skipif(not CORPUS_FILES, reason=f"the Maya corpus is not at {CORPUS} (../shared)")


def _first(pattern: bytes, data: bytes) -> re.Match[bytes]:
    found = re.search(pattern, data, re.MULTILINE)
    assert found is not None, pattern
    return found


def _defects(data: bytes) -> dict[str, bytes]:
    """The corpus file with one defect each: a counter off by one on every OBJECT_START,
    NUMBER_OF_OBJECTS off by one, and some CRLF line ends turned to LF."""
    counters = re.sub(rb"^(OBJECT_START \S+ v)(\d+)", lambda m: m.group(1) + str(int(m.group(2)) + 1).encode(),
                      data, flags=re.MULTILINE)
    objects = _first(rb"^NUMBER_OF_OBJECTS (\d+)", data)
    count = data[:objects.start(1)] + str(int(objects.group(1)) + 1).encode() + data[objects.end(1):]
    lines = data.split(b"\r\n")
    mixed = b"".join(line + (b"\n" if k % 7 == 3 else b"\r\n") for k, line in enumerate(lines[:-1])) + lines[-1]
    return {"counters": counters, "objects": count, "line-ends": mixed}


@corpus
@pytest.mark.parametrize("path", CORPUS_FILES, ids=[p.name for p in CORPUS_FILES])
def test_corpus_defects_are_fixed_back_to_the_original_bytes(path: Path) -> None:
    original = path.read_bytes()
    assert original.count(b"\r\n") == original.count(b"\n")  # CRLF throughout, as Maya writes
    resources = FolderResources(path.parent)
    for name, broken in _defects(original).items():
        assert broken != original
        fixed = fix_bytes(broken, str(path), resources=resources)
        assert not fixed.refused, (name, fixed.added)
        assert fixed.data == original, f"{path.name}: the {name} defect was not fixed back"
        assert not [d for d in fixed.result.diagnostics if d.severity is Severity.ERROR]


@corpus
def test_corpus_object_end_names_are_fixed_back() -> None:
    """Maya writes no name on OBJECT_END: with the right names written in, a wrong one is
    fixed back to the right one, and nothing else changes."""
    path = CORPUS / "torso.rtg"
    original = path.read_bytes()
    names = re.findall(rb"^OBJECT_START (\S+)", original, re.MULTILINE)
    parts = original.split(b"OBJECT_END\r\n")
    assert len(parts) == len(names) + 1
    named = b"".join(part + b"OBJECT_END " + name + b"\r\n" for part, name in zip(parts, names, strict=False))
    named += parts[-1]
    wrong = named.replace(b"OBJECT_END " + names[1] + b"\r\n", b"OBJECT_END " + names[0] + b"\r\n", 1)
    assert wrong != named
    fixed = fix_bytes(wrong, str(path), resources=FolderResources(path.parent))
    assert fixed.data == named and fixed.fixed == 1


# --- files, standard input, --diff -----------------------------------------------------------------
def test_the_write_is_atomic_keeps_the_mode_and_follows_a_link(tmp_path: Path) -> None:
    asset = tmp_path / "real" / "broken_maya.rtg"
    asset.parent.mkdir()
    asset.write_bytes(BROKEN_MAYA.read_bytes())
    asset.chmod(0o640)
    link = tmp_path / "link.rtg"
    link.symlink_to(asset)
    result = invoke("check", "--fix", "--no-cache", str(link))
    assert result.exit_code == 1
    assert link.is_symlink() and b"pPlane1 v4 n4" in asset.read_bytes()
    assert stat.S_IMODE(asset.stat().st_mode) == 0o640
    assert sorted(p.name for p in asset.parent.iterdir()) == ["broken_maya.rtg"]  # no temporary left


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes into a read-only folder")
def test_a_file_that_cannot_be_written_is_left_as_it_was(tmp_path: Path) -> None:
    asset = tmp_path / "ro" / "broken_maya.rtg"
    asset.parent.mkdir()
    asset.write_bytes(BROKEN_MAYA.read_bytes())
    asset.parent.chmod(0o555)
    try:
        result = invoke("check", "--fix", "--no-cache", str(asset))
    finally:
        asset.parent.chmod(0o755)
    assert result.exit_code == 2 and "cannot be written" in result.stderr
    assert asset.read_bytes() == BROKEN_MAYA.read_bytes()


def test_a_failed_write_leaves_no_temporary(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    from rtglint.fixes import files

    asset = tmp_path / "a.rtg"
    asset.write_bytes(b"old\n")

    def broken(source: str, target: object) -> None:
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(files.os, "replace", broken)
    with pytest.raises(OSError):
        files.write_atomically(str(asset), b"new\n")
    assert asset.read_bytes() == b"old\n" and [p.name for p in tmp_path.iterdir()] == ["a.rtg"]


def test_fix_on_standard_input_writes_the_fixed_text_to_stdout() -> None:
    data = BROKEN_MAYA.read_bytes()
    result = invoke("check", "--fix", "--unsafe-fixes", "--format", "json", "-", input=data)
    assert result.exit_code == 1
    assert result.stdout_bytes == data.replace(b"v5 n4", b"v4 n4").replace(b"EMISSION", b"EMMISION")
    assert "rtglint: fixed 2 findings (3 remaining)" in result.stderr
    report = json.loads(result.stderr[: result.stderr.rindex("}") + 1])
    assert report["summary"]["fixed"] == 2
    clean = invoke("check", "--fix", "-", input=result.stdout_bytes)
    assert clean.stdout_bytes == result.stdout_bytes  # nothing to fix: the text as it came
    refused = invoke("check", "--fix", "-", "other.rtg", input=data)
    assert refused.exit_code == 2 and "standard input" in refused.stderr


def test_diff_writes_nothing_and_exits_1_only_with_a_diff(tmp_path: Path) -> None:
    asset = tmp_path / "a.rtg"
    asset.write_bytes(BROKEN_MAYA.read_bytes())
    shown = invoke("check", "--diff", "--unsafe-fixes", "--no-cache", str(asset))
    assert shown.exit_code == 1 and shown.stdout.count("@@ ") == 2
    assert asset.read_bytes() == BROKEN_MAYA.read_bytes()
    clean = REPO / "examples" / "rtg20" / "plane_maya.rtg"
    none = invoke("check", "--diff", "--no-cache", str(clean))
    assert none.exit_code == 0 and none.stdout == "" and "no fixes" in none.stderr


def test_diff_of_line_ends_and_a_last_line_without_one() -> None:
    before = b"a\r\nb\nc\r\nd"
    after = b"a\r\nb\r\nc\r\nd"
    expected = "--- f\n+++ f\n@@ -1,4 +1,4 @@\n a\r\n-b\n+b\r\n c\r\n d\n\\ No newline at end of file\n"
    assert unified_diff("f", before, after, [2, 3]) == expected
    assert unified_diff("f", before, after, None) == expected
    assert unified_diff("f", before, before, [1]) == ""


# --- selection, baseline, cache, jobs ------------------------------------------------------------
def _broken_tree(tmp_path: Path, count: int = 3) -> list[Path]:
    out = []
    for k in range(count):
        path = tmp_path / f"b{k}.rtg"
        path.write_bytes(BROKEN_MAYA.read_bytes())
        out.append(path)
    return out


def test_fix_follows_select_ignore_and_jobs(tmp_path: Path) -> None:
    files = _broken_tree(tmp_path)
    ignored = invoke("check", "--fix", "--unsafe-fixes", "--ignore", "RTG202", "--no-cache",
                     "--jobs", "2", *map(str, files))
    assert "fixed 3 findings" in ignored.stderr
    for path in files:
        data = path.read_bytes()
        assert b"EMMISION" in data and b"v5 n4" in data


def test_baselined_findings_are_not_fixed(tmp_path: Path) -> None:
    (asset,) = _broken_tree(tmp_path, 1)
    baseline = tmp_path / "baseline.json"
    assert invoke("check", "--write-baseline", str(baseline), "--no-cache", str(asset)).exit_code == 0
    result = invoke("check", "--fix", "--baseline", str(baseline), "--no-cache", str(asset))
    assert result.exit_code == 0 and asset.read_bytes() == BROKEN_MAYA.read_bytes()
    assert "fixed 0 findings" in result.stderr


def test_the_cache_keeps_and_serves_fixes(tmp_path: Path) -> None:
    (asset,) = _broken_tree(tmp_path, 1)
    cache = ResultCache(tmp_path / "cache")
    first = lint_paths([str(asset)], LintOptions(), cache=cache)
    again_cache = ResultCache(tmp_path / "cache")
    second = lint_paths([str(asset)], LintOptions(), cache=again_cache)
    assert again_cache.hits == 1
    assert first == second
    fixes = [d.fix for d in second.files[0].diagnostics if d.fix is not None]
    assert len(fixes) == 2 and fixes[0].applicability is Applicability.UNSAFE


# --- reports ---------------------------------------------------------------------------------------
def test_json_and_sarif_carry_the_fixes() -> None:
    examples = [str(p) for p in sorted((REPO / "examples").rglob("*.rtg"))]
    report = json.loads(invoke("check", "--format", "json", "--no-cache", *examples).stdout)
    Draft202012Validator(report_schema()).validate(report)
    fixes = {d["code"]: d["fix"] for f in report["files"] for d in f["diagnostics"] if "fix" in d}
    assert fixes["RTG202"] == {"applicability": "safe", "message": "set the v counter to v4", "edits": [
        {"line": 35, "column": 22, "endLine": 35, "endColumn": 24, "content": "v4"}]}
    assert fixes["RTG104"]["applicability"] == "unsafe" and fixes["RTG103"]["edits"][0]["content"] == "x2y2box"
    if not SARIF_SCHEMA.is_file():
        pytest.skip(f"the SARIF schema is not at {SARIF_SCHEMA}")
    log = json.loads(invoke("check", "--format", "sarif", "--no-cache", *examples).stdout)
    assert list(Draft4Validator(json.loads(SARIF_SCHEMA.read_text())).iter_errors(log)) == []
    (result,) = [r for r in log["runs"][0]["results"] if r["ruleId"] == "RTG202"]
    (change,) = result["fixes"][0]["artifactChanges"]
    assert change["replacements"] == [{"deletedRegion": {"startLine": 35, "startColumn": 22, "endLine": 35,
                                                         "endColumn": 24}, "insertedContent": {"text": "v4"}}]


def test_rules_and_explain_say_which_rules_are_fixable() -> None:
    rules = json.loads(invoke("rules", "--format", "json").stdout)
    assert {r["code"]: r["fix"] for r in rules}["RTG202"] == "safe"
    assert {r["code"]: r["fix"] for r in rules}["RTG301"] is None
    assert "Fix:       unsafe" in invoke("explain", "RTG104").stdout
    rule = get("RTG005")
    assert rule is not None and rule.fix is Applicability.SAFE


# --- big files ------------------------------------------------------------------------------------
def test_a_big_file_is_fixed_with_a_few_edits(tmp_path: Path) -> None:
    """A 12 MB file (decoded elided): the counter fix is one edit, written into the bytes
    without splitting them into lines, and the diff reads only the lines around it."""
    rows = 400_000
    head = (PREAMBLE18 + f"OBJECT_START big v{rows + 1} p1\nVERTEX world\n").encode()
    body = b"0.000000 1.000000 2.000000\n" * rows
    tail = b"POLYGON\n3 v 0 1 2 RGB 255 0 0\nOBJECT_END big\n"
    data = head + body + tail
    result = lint_bytes(data, "big.rtg")
    (found,) = [d for d in result.diagnostics if d.code == "RTG202"]
    assert found.fix is not None and len(found.fix.edits) == 1
    fixed = fix_bytes(data, "big.rtg")
    assert fixed.data == data.replace(f"v{rows + 1}".encode(), f"v{rows}".encode(), 1)
    assert fixed.lines == (12,)
    assert unified_diff("big.rtg", data, fixed.data, fixed.lines).count("\n") == 11


def test_mixed_line_ends_in_a_big_file_are_one_fix_applied_in_one_pass() -> None:
    lines = [f"{k} 0.0 0.0 0.0".encode() for k in range(50_000)]
    head = (PREAMBLE18.replace("SHOW_INDEX_COUNTERS off", "SHOW_INDEX_COUNTERS on")
            + "OBJECT_START big v50000 p1\nVERTEX world\n").encode().replace(b"\n", b"\r\n")
    body = b"".join(line + (b"\n" if k % 3 == 0 else b"\r\n") for k, line in enumerate(lines))
    data = head + body + b"POLYGON\r\n0 3 v 0 1 2 RGB 255 0 0\r\nOBJECT_END big\r\n"
    (found,) = [d for d in lint_bytes(data, "mixed.rtg").diagnostics if d.code == "RTG005"]
    assert found.fix is not None and len(found.fix.edits) == 16_667
    fixed = fix_bytes(data, "mixed.rtg")
    assert fixed.passes == 2 and fixed.data == data.replace(b"\r\n", b"\n").replace(b"\n", b"\r\n")


# --- the property: mutated documents ---------------------------------------------------------------
def _errors(data: bytes) -> dict[tuple[str, int], int]:
    counts: dict[tuple[str, int], int] = {}
    for d in lint_bytes(data, "asset.rtg", LintOptions(debug=True)).diagnostics:
        if d.severity is Severity.ERROR:
            counts[(d.code, d.line)] = counts.get((d.code, d.line), 0) + 1
    return counts


def _mutations() -> st.SearchStrategy[bytes]:
    sys.path.insert(0, str(REPO / "tests"))
    from test_fuzz_properties import mutated_documents

    return mutated_documents()


@settings(max_examples=400, deadline=None, derandomize=True, database=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large,
                                 HealthCheck.filter_too_much])
@given(data=_mutations(), unsafe=st.booleans())
def test_fixing_mutated_documents_never_raises_never_adds_an_error_and_is_idempotent(
        data: bytes, unsafe: bool) -> None:
    options = LintOptions(debug=True)
    fixed = fix_bytes(data, "asset.rtg", options, unsafe=unsafe)
    assert not [d for d in fixed.result.diagnostics if d.code == "RTG900"]
    if not fixed.changed:
        assert fixed.data is data
        return
    before, after = _errors(data), _errors(bytes(fixed.data))
    assert all(after[key] <= before.get(key, 0) for key in after), (before, after)
    assert fix_bytes(fixed.data, "asset.rtg", options, unsafe=unsafe).changed is False


def test_the_fix_process_runs_as_a_command(tmp_path: Path) -> None:
    asset = tmp_path / "a.rtg"
    asset.write_bytes(BROKEN_MAYA.read_bytes())
    done = subprocess.run([sys.executable, "-m", "rtglint", "check", "--fix", "--no-cache", str(asset)],
                          capture_output=True, text=True, timeout=120, stdin=subprocess.DEVNULL,
                          env={**os.environ, "PYTHONPATH": str(REPO)})
    assert done.returncode == 1 and "rtglint: fixed 1 finding (4 remaining)" in done.stderr
    assert b"v4 n4" in asset.read_bytes()


def test_the_fixes_page_lists_every_fixable_rule() -> None:
    page = (REPO / "docs" / "fixes.md").read_text(encoding="utf-8")
    listed = dict(re.findall(r"^\| (RTG\d{3}) \| [a-z0-9-]+ \| (safe|unsafe) \|", page, re.MULTILINE))
    assert listed == {r.code: r.fix.value for r in all_rules() if r.fix is not None}
    assert f"{len(listed)} rules are fixable" in page


def test_each_file_is_fixed_under_its_own_configuration(tmp_path: Path) -> None:
    """A folder whose rtglint.toml ignores RTG202 keeps its counter; the file beside it does
    not."""
    (tmp_path / "kept").mkdir()
    kept = tmp_path / "kept" / "a.rtg"
    fixed = tmp_path / "b.rtg"
    for path in (kept, fixed):
        path.write_bytes(BROKEN_MAYA.read_bytes())
    (tmp_path / "kept" / "rtglint.toml").write_text('ignore = ["RTG202"]\n')
    result = invoke("check", "--fix", "--no-cache", str(kept), str(fixed))
    assert "fixed 1 finding" in result.stderr
    assert kept.read_bytes() == BROKEN_MAYA.read_bytes()
    assert b"pPlane1 v4 n4" in fixed.read_bytes()
