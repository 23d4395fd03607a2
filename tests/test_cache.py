"""The result cache (rtglint.engine.cache): never a stale result, whatever changed — the file, its
configuration, rtglint, the code, a companion file — and never a crash for a bad entry."""

from __future__ import annotations

import json
import os
import pickle
import shutil
from collections.abc import Iterator
from pathlib import Path

import pytest
from batch_assets import arguments, mixed_folder
from typer.testing import CliRunner, Result

import rtglint
import rtglint.engine.cache
import rtglint.engine.file
import rtglint.engine.pool
import rtglint.engine.run
from rtglint.cli.main import app
from rtglint.config.options import LintOptions
from rtglint.engine.cache import CACHEDIR_TAG, HEADER, ResultCache, code_fingerprint
from rtglint.engine.run import lint_paths

REPO = Path(__file__).resolve().parents[1]
runner = CliRunner()


@pytest.fixture
def linted(monkeypatch: pytest.MonkeyPatch) -> list[str]:
    """The paths the engine really lints (lint_bytes), in order."""
    seen: list[str] = []
    real = rtglint.engine.file.lint_bytes

    def counting(data: bytes, path: str, *args: object, **kwargs: object) -> object:
        seen.append(path)
        return real(data, path, *args, **kwargs)  # type: ignore[arg-type]

    monkeypatch.setattr(rtglint.engine.file, "lint_bytes", counting)
    return seen


@pytest.fixture
def project(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """A mixed folder; the working folder is its parent."""
    monkeypatch.chdir(tmp_path)
    return mixed_folder(tmp_path)


def check(*args: str, cache: Path | None = None) -> Result:
    where = ["--cache-dir", str(cache)] if cache is not None else []
    return runner.invoke(app, ["check", "--format", "json", "--jobs", "1", *where, *args])


def entries(cache: Path) -> list[Path]:
    return sorted(p for p in (cache / "results").rglob("*") if p.is_file())


def by_name(result: Result) -> dict[str, list[str]]:
    report = json.loads(result.stdout)
    return {os.path.basename(f["path"]): [d["code"] for d in f["diagnostics"]] for f in report["files"]}


# --- hits ----------------------------------------------------------------------------------------


def test_a_second_run_lints_nothing_and_prints_the_same(project: Path, tmp_path: Path,
                                                        linted: list[str]) -> None:
    cache = tmp_path / "cache"
    for fmt in ("json", "full", "concise"):
        first = check("--format", fmt, *arguments(project), cache=cache)
        count = len(linted)
        second = check("--format", fmt, *arguments(project), cache=cache)
        assert len(linted) == count, linted[count:]
        assert (second.exit_code, second.stdout) == (first.exit_code, first.stdout)
    assert count > 10


def test_the_cache_folder_is_tagged_and_ignored(project: Path, tmp_path: Path) -> None:
    cache = tmp_path / "cache"
    check(str(project), cache=cache)
    assert (cache / "CACHEDIR.TAG").read_text() == CACHEDIR_TAG
    assert CACHEDIR_TAG.startswith("Signature: 8a477f597d28d172789f06886806bc55")
    assert (cache / ".gitignore").read_text().splitlines()[-1] == "*"
    assert not [p for p in (cache / "results").rglob(".entry-*")]  # no temporary file left


# --- never stale ---------------------------------------------------------------------------------


def test_an_edited_file_is_linted_again_and_only_it(project: Path, tmp_path: Path,
                                                    linted: list[str]) -> None:
    cache = tmp_path / "cache"
    before = by_name(check(*arguments(project), cache=cache))
    assert before["plane_maya.rtg"] == []
    plane = project / "rtg20" / "plane_maya.rtg"
    plane.write_bytes(plane.read_bytes().replace(b"v 0 1 2", b"v 0 1 9", 1))
    linted.clear()
    after = by_name(check(*arguments(project), cache=cache))
    assert linted == [str(plane)]
    assert "RTG301" in after["plane_maya.rtg"]
    assert {k: v for k, v in after.items() if k != "plane_maya.rtg"} == {
        k: v for k, v in before.items() if k != "plane_maya.rtg"}


@pytest.mark.parametrize("change", [
    ["--select", "RTG2,RTG3"],
    ["--ignore", "RTG605"],
    ["--dialect", "rtg20"],
    ["--debug"],
])
def test_another_configuration_lints_everything_again(project: Path, tmp_path: Path,
                                                      linted: list[str], change: list[str]) -> None:
    cache = tmp_path / "cache"
    check(str(project), cache=cache)
    count = len(linted)
    changed = check(*change, str(project), cache=cache)
    assert len(linted) == 2 * count
    linted.clear()
    fresh = check("--no-cache", *change, str(project))
    assert changed.stdout == fresh.stdout


def test_a_configuration_file_change_lints_everything_again(project: Path, tmp_path: Path,
                                                            linted: list[str]) -> None:
    cache = tmp_path / "cache"
    check(str(project), cache=cache)
    count = len(linted)
    (project / "rtglint.toml").write_text('[severity]\nunused-vertex = "error"\n')
    changed = by_name(check(str(project), cache=cache))
    assert len(linted) == 2 * count
    assert "RTG605" in changed["broken_maya.rtg"]
    report = json.loads(check(str(project), cache=cache).stdout)
    broken = next(f for f in report["files"] if f["path"].endswith("broken_maya.rtg"))
    assert {d["severity"] for d in broken["diagnostics"] if d["code"] == "RTG605"} == {"error"}


def test_an_equivalent_selection_shares_the_entries(project: Path, tmp_path: Path,
                                                    linted: list[str]) -> None:
    """The key holds the codes a selection enables, not how they were spelt."""
    cache = tmp_path / "cache"
    check("--select", "RTG3", str(project), cache=cache)
    linted.clear()
    codes = [r.code for r in rtglint.rules.registry.all_rules() if r.code.startswith("RTG3")]
    check("--select", ",".join(codes), str(project), cache=cache)
    assert linted == []


def test_baseline_and_limits_do_not_invalidate_and_still_apply(project: Path, tmp_path: Path,
                                                               linted: list[str]) -> None:
    """They are applied to the results afterwards: served results are baselined and folded
    exactly as fresh ones."""
    cache = tmp_path / "cache"
    check(*arguments(project), cache=cache)
    baseline = tmp_path / "baseline.json"
    for extra in (["--max-per-rule", "1"], ["--max-issues", "2"], ["--write-baseline", str(baseline)],
                  ["--baseline", str(baseline)]):
        linted.clear()
        cached = check(*extra, *arguments(project), cache=cache)
        assert linted == [], extra
        fresh = check("--no-cache", *extra, *arguments(project))
        assert (cached.exit_code, cached.stdout) == (fresh.exit_code, fresh.stdout), extra
    assert by_name(cached)["broken_maya.rtg"] == []


def test_a_new_version_lints_everything_again(project: Path, tmp_path: Path, linted: list[str],
                                              monkeypatch: pytest.MonkeyPatch) -> None:
    cache = tmp_path / "cache"
    check(str(project), cache=cache)
    count = len(linted)
    monkeypatch.setattr(rtglint, "__version__", "99.0.0")
    check(str(project), cache=cache)
    assert len(linted) == 2 * count
    check(str(project), cache=cache)
    assert len(linted) == 2 * count  # and the new version's entries serve the next run


def test_edited_code_lints_everything_again(project: Path, tmp_path: Path, linted: list[str],
                                            monkeypatch: pytest.MonkeyPatch) -> None:
    cache = tmp_path / "cache"
    check(str(project), cache=cache)
    count = len(linted)
    monkeypatch.setattr(rtglint.engine.cache, "code_fingerprint", lambda: "an edited rule")
    check(str(project), cache=cache)
    assert len(linted) == 2 * count


def test_the_code_fingerprint_covers_rules_grammars_and_the_engine(monkeypatch: pytest.MonkeyPatch) -> None:
    """Every rule module, grammar and the engine go into the fingerprint: changing the bytes
    of any one of them changes it."""
    from rtglint.rules.registry import RULE_MODULES
    from rtglint.support.package_data import grammar_dir

    package = Path(rtglint.__file__).parent
    watched = [package / (module.removeprefix("rtglint.").replace(".", "/") + ".py") for module in RULE_MODULES]
    watched += sorted(grammar_dir().glob("*.lark")) + [package / "engine" / "file.py", package / "parse" / "rows" / "block_tokens.py"]
    assert len(watched) > len(RULE_MODULES) + 2
    original = code_fingerprint()
    real_read = Path.read_bytes
    for target in watched:
        code_fingerprint.cache_clear()

        def edited(self: Path, _target: Path = target) -> bytes:
            data = real_read(self)
            return data + b"\n# edited\n" if self == _target else data

        monkeypatch.setattr(Path, "read_bytes", edited)
        assert code_fingerprint() != original, target
        monkeypatch.undo()
    code_fingerprint.cache_clear()
    assert code_fingerprint() == original


def test_a_changed_bin_lints_the_rtg18_file_again(project: Path, tmp_path: Path,
                                                  linted: list[str]) -> None:
    cache = tmp_path / "cache"
    box = project / "rtg18" / "box_textured.rtg"
    binary = project / "rtg18" / "box_textured.bin"
    assert by_name(check(str(box), cache=cache))["box_textured.rtg"] == []
    data = binary.read_bytes()
    binary.write_bytes(data[:-4])  # 4 bytes short
    linted.clear()
    assert "RTG502" in by_name(check(str(box), cache=cache))["box_textured.rtg"]
    assert linted == [str(box)]
    binary.write_bytes(data[:20] + b"v9.9" + data[24:])  # the header's version, same size
    linted.clear()
    found = by_name(check(str(box), cache=cache))["box_textured.rtg"]
    assert linted == [str(box)]
    assert found == by_name(check("--no-cache", str(box)))["box_textured.rtg"]
    binary.write_bytes(data)
    linted.clear()
    assert by_name(check(str(box), cache=cache))["box_textured.rtg"] == []
    assert linted == [str(box)]
    binary.unlink()
    assert "RTG501" in by_name(check(str(box), cache=cache))["box_textured.rtg"]


def test_pixels_past_the_header_are_not_a_change(project: Path, tmp_path: Path,
                                                 linted: list[str]) -> None:
    """The rules see the .bin's size and header only: other bytes cannot change a result."""
    cache = tmp_path / "cache"
    box = project / "rtg18" / "box_textured.rtg"
    binary = project / "rtg18" / "box_textured.bin"
    check(str(box), cache=cache)
    data = bytearray(binary.read_bytes())
    data[-1] ^= 0xFF
    binary.write_bytes(bytes(data))
    linted.clear()
    assert by_name(check(str(box), cache=cache)) == by_name(check("--no-cache", str(box)))
    assert linted == [str(box)]  # once: the run without the cache


def test_a_texture_that_appears_lints_the_file_again(project: Path, tmp_path: Path,
                                                     linted: list[str]) -> None:
    cache = tmp_path / "cache"
    robot = project / "rtg20" / "robot_poweranimator.rtg"
    assert by_name(check(str(robot), cache=cache))["robot_poweranimator.rtg"] == ["RTG802"]
    (robot.parent / "pix").mkdir()
    (robot.parent / "pix" / "small.rgb").write_bytes(b"\0")
    linted.clear()
    assert by_name(check(str(robot), cache=cache))["robot_poweranimator.rtg"] == []
    assert linted == [str(robot)]


def test_a_renamed_stream_set_is_checked_over_cached_streams(project: Path, tmp_path: Path,
                                                             linted: list[str]) -> None:
    """RTG707 is run-wide, after the cache: served streams still form their set."""
    cache = tmp_path / "cache"
    streams = sorted(str(p) for p in (project / "streams").iterdir())
    first = check(*streams, cache=cache)
    linted.clear()
    second = check(*streams, cache=cache)
    assert linted == []
    assert second.stdout == first.stdout
    assert "RTG707" in by_name(second)["walk_toe#4"]


# --- what is never kept --------------------------------------------------------------------------


def test_standard_input_is_never_cached(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    cache = tmp_path / "cache"
    data = (REPO / "examples" / "rtg20" / "plane_maya.rtg").read_bytes()
    result = runner.invoke(app, ["check", "--format", "json", "--cache-dir", str(cache), "-"], input=data)
    assert result.exit_code == 0, result.output
    assert not cache.exists()


def test_internal_errors_and_unreadable_files_are_not_kept(project: Path, tmp_path: Path,
                                                           monkeypatch: pytest.MonkeyPatch) -> None:
    cache = tmp_path / "cache"
    real = rtglint.engine.file.decode

    def broken(data: bytes, path: str) -> object:
        if path.endswith("plane_maya.rtg"):
            raise RuntimeError("boom")
        return real(data, path)

    monkeypatch.setattr(rtglint.engine.file, "decode", broken)
    plane = str(project / "rtg20" / "plane_maya.rtg")
    assert by_name(check(plane, str(project / "gone.rtg"), cache=cache)) == {
        "plane_maya.rtg": ["RTG900"], "gone.rtg": ["RTG001"]}
    assert not cache.exists() or entries(cache) == []
    monkeypatch.undo()
    assert by_name(check(plane, cache=cache)) == {"plane_maya.rtg": []}


# --- bad entries ---------------------------------------------------------------------------------


class Planted:
    """What a hostile entry would construct when unpickled: a file that must never appear."""

    def __init__(self, marker: str) -> None:
        self.marker = marker

    def __reduce__(self) -> tuple[object, tuple[str, str]]:
        return (open, (self.marker, "w"))


def _corruptions(tmp_path: Path, entry: bytes) -> Iterator[tuple[str, bytes]]:
    yield "empty", b""
    yield "truncated", entry[: len(entry) // 2]
    yield "another header", b"rtglint result cache 999\n" + entry[len(HEADER):]
    yield "garbage", HEADER + os.urandom(64)
    yield "not a result", HEADER + pickle.dumps(("digest", (), "no result"))
    yield "hostile", HEADER + pickle.dumps((b"d", (), Planted(str(tmp_path / "planted"))))


def test_a_bad_entry_is_ignored_and_replaced(project: Path, tmp_path: Path, linted: list[str]) -> None:
    cache = tmp_path / "cache"
    plane = str(project / "rtg20" / "plane_maya.rtg")
    broken = str(project / "rtg20" / "broken_maya.rtg")
    good = check(plane, broken, cache=cache)
    (first, second) = entries(cache)
    kept = first.read_bytes()
    for what, data in _corruptions(tmp_path, kept):
        first.write_bytes(data)
        second.write_bytes(data)
        linted.clear()
        again = check(plane, broken, cache=cache)
        assert (again.exit_code, again.stdout) == (good.exit_code, good.stdout), what
        assert sorted(linted) == sorted([plane, broken]), what
        assert first.read_bytes().startswith(HEADER) and first.read_bytes() != data, what
    assert not (tmp_path / "planted").exists()


def test_an_entry_of_another_file_is_not_served(project: Path, tmp_path: Path) -> None:
    """Two files' entries swapped: the digest tells them apart."""
    cache = tmp_path / "cache"
    plane = str(project / "rtg20" / "plane_maya.rtg")
    broken = str(project / "rtg20" / "broken_maya.rtg")
    good = check(plane, broken, cache=cache)
    first, second = entries(cache)
    a, b = first.read_bytes(), second.read_bytes()
    first.write_bytes(b)
    second.write_bytes(a)
    assert check(plane, broken, cache=cache).stdout == good.stdout


def test_a_cache_that_cannot_be_written_is_a_note_not_a_failure(project: Path, tmp_path: Path) -> None:
    blocked = tmp_path / "not-a-folder"
    blocked.write_text("a file where the cache should be")
    result = check(str(project / "rtg20"), cache=blocked)
    fresh = check("--no-cache", str(project / "rtg20"))
    assert (result.exit_code, result.stdout) == (fresh.exit_code, fresh.stdout)
    assert "the result cache could not be written" in result.stderr
    assert result.stderr.count("\n") == 1


# --- where it lives ------------------------------------------------------------------------------


def test_the_default_cache_is_in_a_project_s_working_folder(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    work = tmp_path / "work"
    shutil.copytree(REPO / "examples", work / "examples")
    monkeypatch.chdir(work)
    runner.invoke(app, ["check", "--format", "json", "examples"])
    assert sorted(os.listdir(work)) == ["examples"]  # not a project's folder: nothing written
    (work / "pyproject.toml").write_text("[project]\nname = 'assets'\n")
    runner.invoke(app, ["check", "--format", "json", "examples"])
    assert (work / ".rtglint_cache" / "CACHEDIR.TAG").is_file()
    assert entries(work / ".rtglint_cache")


def test_no_cache_reads_and_writes_nothing(project: Path, tmp_path: Path, linted: list[str]) -> None:
    (tmp_path / ".git").mkdir()
    check(str(project))
    assert (tmp_path / ".rtglint_cache").is_dir()
    count = len(linted)
    shutil.rmtree(tmp_path / ".rtglint_cache")
    check("--no-cache", str(project))
    assert len(linted) == 2 * count
    assert not (tmp_path / ".rtglint_cache").exists()


def test_cache_dir_and_no_cache_exclude_each_other(tmp_path: Path) -> None:
    result = check("--no-cache", str(tmp_path), cache=tmp_path / "c")
    assert result.exit_code == 2
    assert "exclude each other" in result.stderr


# --- with workers --------------------------------------------------------------------------------


def test_results_from_workers_are_kept(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(rtglint.engine.run, "POOL_MIN_SAVING", 0)
    folder = mixed_folder(tmp_path, copies=20)
    paths = sorted(str(p) for p in folder.rglob("*") if p.is_file() and p.suffix != ".bin")
    cache = ResultCache(tmp_path / "cache")
    cold = lint_paths(paths, LintOptions(), jobs=2, cache=cache)
    assert len(entries(tmp_path / "cache")) == len(paths)

    def no_pool(*args: object, **kwargs: object) -> None:
        raise AssertionError("everything should have come from the cache")

    monkeypatch.setattr(rtglint.engine.pool, "lint_in_pool", no_pool)
    warm_cache = ResultCache(tmp_path / "cache")
    assert lint_paths(paths, LintOptions(), jobs=2, cache=warm_cache) == cold
    assert warm_cache.hits == len(paths)
