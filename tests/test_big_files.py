"""The big-file path: a memory-mapped, elided text and file-backed row decoding give the
same findings as the ordinary path, for clean and broken files alike (thresholds lowered
so that small inputs take it)."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

from rtglint.config.options import LintOptions
from rtglint.engine import file as engine
from rtglint.engine.file import lint_path
from rtglint.parse.rows import chunks_in_two, lists_in_two
from rtglint.reading import decode as reading
from rtglint.reading import file_bytes
from rtglint.support import forking, tuning

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "bench"))
import generate  # noqa: E402


def _findings(path: Path) -> list[tuple[object, ...]]:
    result = lint_path(str(path), LintOptions())
    return [(d.code, d.span, d.message) for d in result.diagnostics]


def _calls(monkeypatch: pytest.MonkeyPatch, owner: object, name: str) -> list[tuple[tuple[object, ...], object]]:
    """Every call of ``owner.name`` from now on (in this process): its arguments and what it
    returned. The calls themselves go through unchanged."""
    calls: list[tuple[tuple[object, ...], object]] = []
    real = getattr(owner, name)

    def recorded(*args: object, **kwargs: object) -> object:
        result = real(*args, **kwargs)
        calls.append((args, result))
        return result

    monkeypatch.setattr(owner, name, recorded)
    return calls


@pytest.fixture
def small_thresholds(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(tuning, "MAP_AT", 1)
    monkeypatch.setattr(tuning, "ELIDE_LISTS_FROM", 64)
    monkeypatch.setattr(tuning, "PASS_CHUNK", 4096)
    monkeypatch.setattr(tuning, "CHUNK", 4096)


def _variants(base: str) -> dict[str, str]:
    lines = base.split("\n")
    polygon = lines.index("POLYGON")
    vertex = next(i for i, line in enumerate(lines) if line.startswith("VERTEX"))
    out = {"clean": base}
    broken = list(lines)
    broken[vertex + 40] = "  0.1 nan 0.3"
    broken[vertex + 41] = "  1e39 0.0 0.0"  # finite in float64, not in float32
    broken[polygon + 30] = "v 0 1 999999 2 n 0 1 2 3 t 0 1 2 3"
    out["findings"] = "\n".join(broken)
    syntax = list(lines)
    syntax[vertex + 60] = "  0.1 0.2 zz"
    out["bad_row"] = "\n".join(syntax)
    tag = list(lines)
    tag.insert(polygon + 50, "HIERARCHY_LIST H 1 top_level")
    out["stray_tag"] = "\n".join(tag)
    out["crlf"] = base.replace("\n", "\r\n")
    out["no_final_newline"] = base.rstrip("\n")
    return out


def _variant_and_findings(path: Path, monkeypatch: pytest.MonkeyPatch, name: str,
                          objects: int = 1) -> tuple[str, list[tuple[object, ...]]]:
    """Variant ``name`` of a 2000-polygon Maya file written to ``path``, and its findings
    the ordinary way (never elided)."""
    text = _variants(generate.maya(2000, objects=objects).replace("\r\n", "\n"))[name]
    path.write_bytes(text.encode("latin-1"))
    monkeypatch.setattr(tuning, "ELIDE_FILES_FROM", 1 << 60)
    expected = _findings(path)
    if name in ("findings", "bad_row", "stray_tag"):
        assert expected
    return text, expected


@pytest.mark.parametrize("loaded", ["mapped", "read"])
@pytest.mark.parametrize("name", ["clean", "findings", "bad_row", "stray_tag", "crlf", "no_final_newline"])
def test_elided_path_gives_the_same_findings(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                               name: str, loaded: str) -> None:
    path = tmp_path / "big.rtg"
    _, expected = _variant_and_findings(path, monkeypatch, name)
    if loaded == "mapped":
        monkeypatch.setattr(tuning, "MAP_AT", 1)
    else:  # read into bytes, and elided all the same
        monkeypatch.setattr(tuning, "ELIDE_FILES_FROM", 1)
    monkeypatch.setattr(tuning, "ELIDE_LISTS_FROM", 64)
    monkeypatch.setattr(tuning, "PASS_CHUNK", 4096)
    monkeypatch.setattr(tuning, "CHUNK", 4096)
    if loaded == "read" and name != "no_final_newline":
        source = reading.decode(path.read_bytes(), str(path)).source
        assert source is not None and source.elided
    assert _findings(path) == expected


def test_elided_text_keeps_lines_and_leaves_rows_out(tmp_path: Path, small_thresholds: None) -> None:
    text = generate.maya(2000).replace("\r\n", "\n")
    path = tmp_path / "big.rtg"
    path.write_bytes(text.encode())
    with open(path, "rb") as handle:
        data = file_bytes.load(handle, path.stat().st_size)
    source = reading.decode(data, str(path)).source
    assert source is not None and source.elided
    assert len(source.text) < len(text) // 4
    assert source.line_count == text.count("\n")
    lines = text.split("\n")
    for number in (1, 40, 41, 2000, len(lines) - 1):
        assert source.line_text(number) == lines[number - 1]


def test_pa20_and_rtg18_take_the_elided_path_with_the_same_findings(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    rtg18, binary = generate.rtg18(3000, "big.bin")
    texts = {"pa.rtg": generate.pa20(3000), "big.rtg": rtg18}
    (tmp_path / "big.bin").write_bytes(binary)
    expected = {}
    for name, text in texts.items():
        (tmp_path / name).write_text(text)
        expected[name] = _findings(tmp_path / name)
    monkeypatch.setattr(tuning, "MAP_AT", 1)
    monkeypatch.setattr(tuning, "ELIDE_LISTS_FROM", 64)
    monkeypatch.setattr(tuning, "CHUNK", 8192)
    for name in texts:
        assert _findings(tmp_path / name) == expected[name]


@pytest.mark.parametrize("name", ["clean", "findings", "bad_row", "stray_tag", "crlf", "no_final_newline"])
def test_a_mapped_file_without_big_lists_is_decoded_whole_with_the_same_findings(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch, name: str) -> None:
    # many objects whose lists are all below HOLLOW_AT: nothing to leave out
    path = tmp_path / "many.rtg"
    text, expected = _variant_and_findings(path, monkeypatch, name, objects=40)
    monkeypatch.setattr(tuning, "MAP_AT", 1)
    monkeypatch.setattr(tuning, "PASS_CHUNK", 4096)
    with open(path, "rb") as handle:
        data = file_bytes.load(handle, path.stat().st_size)
    decoded = reading.decode(data, str(path))
    assert decoded.source is not None and not decoded.source.elided
    if name != "no_final_newline":  # that one is decoded the ordinary way, which adds the newline
        assert reading.elided_text(data, str(path)) is not None
        assert decoded.source.text == text
    assert _findings(path) == expected


def _read(path: Path) -> tuple[object, ...]:
    with open(path, "rb") as handle:
        data = file_bytes.load(handle, path.stat().st_size)
    decoded = reading.decode(data, str(path))
    source = decoded.source
    issues = [(issue.code, issue.finding.span) for issue in decoded.issues]
    if source is None:
        return None, issues
    elided = source.elided.lists if source.elided is not None else ()
    lines = source.text.count("\n") + sum(one.hidden_lines for one in elided)
    # every line as read back through the checkpoints (one more: past the end)
    return source.text, elided, [source.line_text(k) for k in range(1, lines + 2)], issues


@pytest.mark.parametrize("name", ["clean", "findings", "stray_tag", "crlf", "mixed", "control"])
def test_the_reading_pass_in_two_processes_reads_what_one_reads(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch, small_thresholds: None, name: str) -> None:
    variants = _variants(generate.maya(2000).replace("\r\n", "\n"))
    variants["mixed"] = variants["crlf"][: len(variants["crlf"]) * 3 // 4].replace("\r\n", "\n") \
        + variants["crlf"][len(variants["crlf"]) * 3 // 4 :]  # LF, then CRLF in the second half
    clean = variants["clean"]
    variants["control"] = clean[: len(clean) * 3 // 4] + "\x01" + clean[len(clean) * 3 // 4 :]
    path = tmp_path / "big.rtg"
    path.write_bytes(variants[name].encode("latin-1"))
    monkeypatch.setattr(tuning, "SPLIT_PASS_AT", 1 << 60)
    one = _read(path)
    monkeypatch.setattr(tuning, "SPLIT_PASS_AT", 4096)
    from rtglint.support import forking

    forks = _calls(monkeypatch, forking, "Forked")
    assert _read(path) == one
    assert forks, "the two-process pass was not taken"


def test_a_reading_pass_child_that_fails_leaves_its_half_to_this_process(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch, small_thresholds: None) -> None:
    import os

    path = tmp_path / "big.rtg"
    path.write_bytes(generate.maya(2000).replace("\r\n", "\n").encode())
    monkeypatch.setattr(tuning, "SPLIT_PASS_AT", 1 << 60)
    one = _read(path)
    monkeypatch.setattr(tuning, "SPLIT_PASS_AT", 4096)
    parent = os.getpid()
    real = reading._pass

    def dying(*args: object) -> object:
        if os.getpid() != parent:
            os._exit(3)
        return real(*args)  # type: ignore[arg-type]

    monkeypatch.setattr(reading, "_pass", dying)
    assert _read(path) == one


def test_forked_work_comes_back_or_comes_back_none() -> None:
    import os

    from rtglint.support import forking

    with forking.Forked(lambda: (os.getpid(), np.arange(100_000))) as child:
        pid, array = child.result()
    assert pid != os.getpid() and np.array_equal(array, np.arange(100_000))

    def broken() -> None:
        raise RuntimeError("a bug in the child")

    with forking.Forked(broken) as child:
        assert child.result() is None
    with forking.Forked(lambda: 1) as child:
        pass  # never asked: leaving reaps it
    with pytest.raises(ChildProcessError):
        os.waitpid(child._pid, os.WNOHANG)



def _share_arrays(count: int, room: int) -> list[tuple[int, object]]:
    """``forking.share`` of items whose values are arrays of 8 kB and more; this process
    takes its items slowly, so that the child takes some."""
    import time
    from contextlib import closing

    from rtglint.support import forking

    got = []
    with closing(forking.share(count, lambda k: (k, np.full(1000 + k, k, dtype=np.float64)), room)) as shared:
        for k, value in shared:
            if value is None:
                time.sleep(0.005)
            got.append((k, value))
    return got


@pytest.mark.parametrize("room", [0, 1 << 20, 20_000])  # the pipe; all in the arena; some in each
def test_a_childs_arrays_come_through_the_arena_or_the_pipe_alike(room: int) -> None:
    got = _share_arrays(40, room)
    assert [k for k, _ in got] == list(range(40))
    from_child = [(k, value) for k, value in got if value is not None]
    assert from_child, "the child took no item"
    for k, (same, array) in from_child:  # type: ignore[misc]
        assert same == k and np.array_equal(array, np.full(1000 + k, k, dtype=np.float64))
    # an array read in the arena stands there (its base is a view of it); one from the pipe
    # stands in the bytes read
    def owner(array: np.ndarray) -> object:
        while isinstance(array.base, np.ndarray):
            array = array.base
        return array.base

    import mmap

    in_arena = sum(isinstance(getattr(owner(array), "obj", None), mmap.mmap)
                   for _, (_, array) in from_child)  # type: ignore[misc]
    if room == 0:
        assert in_arena == 0
    elif room == 1 << 20:
        assert in_arena == len(from_child)
    else:  # 20 kB holds two arrays of 8 kB: the rest came through the pipe
        assert 0 < in_arena < len(from_child)


def test_a_transient_share_gives_back_the_arena_under_values_two_items_old() -> None:
    """With ``transient``, the pages under a value are given back once the item after the
    next is asked for, never sooner: the value in hand and the one before stay whole."""
    import time
    from contextlib import closing

    from rtglint.support import forking

    size = 1 << 16  # float64s: 512 KiB a value, whole pages
    kept: list[tuple[int, np.ndarray]] = []
    with closing(forking.share(24, lambda k: (k, np.full(size, k + 1.0)), 64 << 20, transient=True)) as shared:
        for k, value in shared:
            if value is None:
                time.sleep(0.01)  # this process is slow: the child takes the most
                continue
            kept.append((k, value[1]))
            for _, array in kept[-2:]:  # the value in hand and the one before: whole
                assert array[0] == array[-1] == array.mean() != 0
    assert len(kept) >= 4, "the child took too few items"
    given_back = [k for k, array in kept[:-2] if not array.any()]
    assert given_back == [k for k, _ in kept[:-2]]  # every older one: its pages freed (zeros)


def test_an_arena_that_cannot_be_had_leaves_the_pipe(monkeypatch: pytest.MonkeyPatch) -> None:
    from rtglint.support import forking

    def refused(size: int) -> None:
        raise OSError("no shared memory")

    monkeypatch.setattr(forking, "Arena", refused)
    got = _share_arrays(10, 1 << 20)
    assert [k for k, _ in got] == list(range(10))
    assert all(value is None or np.array_equal(value[1], np.full(1000 + k, k)) for k, value in got)

def test_vertex_values_are_float32_unless_too_large(tmp_path: Path, small_thresholds: None) -> None:
    from rtglint.parse.builder import parse_document
    from rtglint.reading.dialect import Dialect, Profile

    text = generate.maya(500)
    source = reading.decode(text.encode(), "x.rtg", elide_lists_from=64).source
    assert source is not None
    doc = parse_document(source, Dialect.RTG20, Profile.MAYA)
    obj = doc.objects[0]
    assert obj.vertex is not None and obj.normal is not None
    assert obj.vertex.rows.values.dtype == np.float32
    assert obj.normal.rows.values.dtype == np.float64
    assert engine  # the engine reads big files through reading.load


@pytest.fixture
def two_processes(monkeypatch: pytest.MonkeyPatch, small_thresholds: None) -> None:
    monkeypatch.setattr(tuning, "SPLIT_AT", 4096)


def _lint_many_ways(path: Path, monkeypatch: pytest.MonkeyPatch) -> list[list[tuple[object, ...]]]:
    out = []
    for at in (1 << 60, 4096):
        monkeypatch.setattr(tuning, "SPLIT_AT", at)
        out.append(_findings(path))
    return out


@pytest.mark.parametrize("name", ["clean", "findings", "bad_row", "crlf"])
def test_two_processes_give_the_findings_of_one(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                                small_thresholds: None, name: str) -> None:
    calls = _calls(monkeypatch, chunks_in_two, "shared_chunks")
    text = _variants(generate.maya(2000).replace("\r\n", "\n"))[name]
    path = tmp_path / "big.rtg"
    path.write_bytes(text.encode("latin-1"))
    one, two = _lint_many_ways(path, monkeypatch)
    assert calls, "the two-process path was not taken"
    assert one == two


def test_pa20_and_rtg18_in_two_processes(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                         small_thresholds: None) -> None:
    rtg18, binary = generate.rtg18(3000, "big.bin")
    (tmp_path / "big.bin").write_bytes(binary)
    for name, text in {"pa.rtg": generate.pa20(3000), "big.rtg": rtg18}.items():
        (tmp_path / name).write_text(text)
        one, two = _lint_many_ways(tmp_path / name, monkeypatch)
        assert one == two


def _split_and_expected(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> tuple[Path, list[tuple[object, ...]]]:
    """A file with findings, its findings in one process, and lists split from now on."""
    path = tmp_path / "big.rtg"
    path.write_bytes(_variants(generate.maya(2000).replace("\r\n", "\n"))["findings"].encode())
    monkeypatch.setattr(tuning, "SPLIT_AT", 1 << 60)
    expected = _findings(path)
    monkeypatch.setattr(tuning, "SPLIT_AT", 4096)
    return path, expected


@pytest.mark.parametrize("slow", ["parent", "child"])
def test_the_faster_process_takes_more_chunks(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                              two_processes: None, slow: str) -> None:
    """The two take chunks from either end until they meet: with one of them slowed down,
    the other decodes most of the list, and the findings do not change."""
    import os
    import time
    from contextlib import closing

    path, expected = _split_and_expected(tmp_path, monkeypatch)
    parent = os.getpid()
    mine: list[int] = []
    real = chunks_in_two.shared_chunks

    def counted(data, chunks, decode):  # type: ignore[no-untyped-def]
        def slow_child(raw: bytes):  # type: ignore[no-untyped-def]
            assert os.getpid() != parent
            time.sleep(0.005)
            return decode(raw)

        here = 0
        with closing(real(data, chunks, slow_child if slow == "child" else decode)) as got:
            for item in got:
                if item[0] is not None:  # a chunk for this process to decode
                    here += 1
                    if slow == "parent":
                        time.sleep(0.005)
                yield item
        mine.extend((here, len(chunks)))

    monkeypatch.setattr(chunks_in_two, "shared_chunks", counted)
    assert _findings(path) == expected
    here, total = sum(mine[0::2]), sum(mine[1::2])
    assert total > 20
    if slow == "parent":
        assert here < total / 2
    else:
        assert here > total / 2


def test_a_child_that_fails_or_dies_leaves_the_work_to_this_process(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch, two_processes: None) -> None:
    import os

    path, expected = _split_and_expected(tmp_path, monkeypatch)
    parent = os.getpid()
    real_there = chunks_in_two._decode_in_child

    def failing(*args):  # type: ignore[no-untyped-def]
        if os.getpid() != parent:
            raise RuntimeError("a bug in the child")
        return real_there(*args)

    monkeypatch.setattr(chunks_in_two, "_decode_in_child", failing)
    assert _findings(path) == expected

    def dying(*args):  # type: ignore[no-untyped-def]
        assert os.getpid() != parent
        os._exit(3)

    monkeypatch.setattr(chunks_in_two, "_decode_in_child", dying)
    assert _findings(path) == expected


def test_no_child_is_left_behind(tmp_path: Path, monkeypatch: pytest.MonkeyPatch, two_processes: None) -> None:
    import os


    path = tmp_path / "big.rtg"
    path.write_bytes(generate.maya(2000).replace("\r\n", "\n").encode())
    children: list[int] = []
    real_fork = os.fork

    def fork() -> int:
        pid = real_fork()
        if pid:
            children.append(pid)
        return pid

    monkeypatch.setattr(os, "fork", fork)
    from rtglint.support import forking

    real_read = forking._read_placed
    seen = [0]

    def interrupted(incoming, arena):  # type: ignore[no-untyped-def]
        seen[0] += 1
        if seen[0] == 2:
            raise KeyboardInterrupt
        return real_read(incoming, arena)

    monkeypatch.setattr(forking, "_read_placed", interrupted)
    with pytest.raises(KeyboardInterrupt):
        _findings(path)
    assert children
    for pid in children:
        with pytest.raises(ChildProcessError):
            os.waitpid(pid, os.WNOHANG)  # already reaped


def test_a_memory_mapped_file_is_served_from_the_cache(tmp_path: Path, small_thresholds: None) -> None:
    from rtglint.engine.cache import ResultCache, content_digest
    from rtglint.engine.file import lint_file

    path = tmp_path / "big.rtg"
    data = generate.maya(2000).replace("\r\n", "\n").encode()
    path.write_bytes(data)
    options = LintOptions()
    linted = lint_file(str(path), options, keep=True)
    assert linted.keepable
    assert linted.digest == content_digest(data)
    results = ResultCache(tmp_path / "cache")
    results.put(str(path), options, linted)
    assert results.get(str(path), options) == linted.result


def test_many_tag_lines_go_the_ordinary_way(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    path = tmp_path / "tags.rtg"
    path.write_bytes(b"HEADER_TITLE x\n" + b"A\n" * 20000 + b"OBJECT_START o\nVERTEX\n" + b"  1 2 3\n" * 3000)
    expected = _findings(path)
    monkeypatch.setattr(tuning, "MAP_AT", 1)
    monkeypatch.setattr(tuning, "ELIDE_LISTS_FROM", 64)
    monkeypatch.setattr(tuning, "PASS_CHUNK", 4096)
    with open(path, "rb") as handle:
        source = reading.decode(file_bytes.load(handle, path.stat().st_size), str(path)).source
    assert source is not None and len(source.elided) == 1
    assert _findings(path) == expected


def _many_objects(name: str) -> str:
    text = generate.maya(12000, objects=12).replace("\r\n", "\n")
    lines = text.split("\n")
    vertex = [i for i, line in enumerate(lines) if line.startswith("VERTEX")]
    polygon = [i for i, line in enumerate(lines) if line == "POLYGON"]
    if name == "findings":
        lines[vertex[3] + 40] = "  0.1 nan 0.3"
        lines[vertex[9] + 41] = "  1e39 0.0 0.0"
        lines[polygon[5] + 30] = "v 0 1 999999 2 n 0 1 2 3 t 0 1 2 3"
    if name == "bad_rows":
        lines[vertex[2] + 60] = "  0.1 0.2 zz"
        lines[polygon[10] + 7] = "v 0 1 2n 3 n 0 1 2 3 t 0 1 2 3"
    return "\n".join(lines)


def _counts(shares: list[tuple[tuple[object, ...], object]]) -> list[int]:
    """The item count of each recorded ``forking.share``."""
    return [int(args[0]) for args, _ in shares]  # type: ignore[call-overload]


@pytest.mark.parametrize("name", ["clean", "findings", "bad_rows"])
def test_the_lists_of_many_objects_shared_with_a_child_give_the_findings_of_one(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch, small_thresholds: None, name: str) -> None:
    path = tmp_path / "many.rtg"
    path.write_bytes(_many_objects(name).encode())
    monkeypatch.setattr(tuning, "SHARE_AT", 1 << 60)
    one = _findings(path)
    assert (name == "clean") == (not one)
    monkeypatch.setattr(tuning, "SHARE_AT", 4096)
    shares = _calls(monkeypatch, forking, "share")
    assert _findings(path) == one
    assert shares and max(_counts(shares)) >= 12, "the lists were not shared"


def test_a_list_the_child_fails_is_decoded_here(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                                small_thresholds: None) -> None:
    import os

    path = tmp_path / "many.rtg"
    path.write_bytes(_many_objects("bad_rows").encode())
    monkeypatch.setattr(tuning, "SHARE_AT", 1 << 60)
    one = _findings(path)
    monkeypatch.setattr(tuning, "SHARE_AT", 4096)
    parent = os.getpid()
    real = lists_in_two._in_child
    calls = [0]

    def flaky(waiting, decode):  # type: ignore[no-untyped-def]
        assert os.getpid() != parent
        calls[0] += 1
        if calls[0] % 2:
            raise RuntimeError("a bug in the child")
        return real(waiting, decode)

    monkeypatch.setattr(lists_in_two, "_in_child", flaky)
    assert _findings(path) == one


@pytest.mark.parametrize("trouble", ["fork", "lock", "thread"])
def test_without_a_second_process_everything_is_done_here(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                                          small_thresholds: None, trouble: str) -> None:
    """fork() failing (EAGAIN: no process left), no shared lock (no /dev/shm, as in some
    containers) or another thread running: the same findings, from this process alone, and
    no internal error."""
    import errno
    import multiprocessing
    import os

    path = tmp_path / "big.rtg"
    path.write_bytes(_variants(generate.maya(2000).replace("\r\n", "\n"))["findings"].encode())
    expected = _findings(path)
    monkeypatch.setattr(tuning, "SPLIT_AT", 4096)
    monkeypatch.setattr(tuning, "SHARE_AT", 4096)
    monkeypatch.setattr(tuning, "SPLIT_PASS_AT", 4096)

    def refused(*args: object, **kwargs: object) -> None:
        raise OSError(errno.EAGAIN if trouble == "fork" else errno.ENOSYS, "refused")

    if trouble == "fork":
        monkeypatch.setattr(os, "fork", refused)
    elif trouble == "lock":
        context = multiprocessing.get_context("fork")
        monkeypatch.setattr(type(context), "Lock", refused)
    else:  # another thread runs: forking is not safe, and no one may fork
        import threading

        def forbidden() -> int:
            raise AssertionError("forked while another thread runs")  # an internal error

        monkeypatch.setattr(os, "fork", forbidden)
        done = threading.Event()
        waiting = threading.Thread(target=done.wait)
        waiting.start()
        try:
            assert _findings(path) == expected
        finally:
            done.set()
            waiting.join()
        return
    assert _findings(path) == expected
    assert not any(code == "RTG900" for code, _, _ in expected)


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="PR_SET_PDEATHSIG is Linux's")
@pytest.mark.parametrize("how", ["Forked", "share"])
def test_a_child_dies_with_its_parent(tmp_path: Path, how: str) -> None:
    """A parent killed outright (SIGKILL, or SIGTERM's default) leaves no child working on
    alone: the kernel kills it too."""
    import subprocess
    import time

    code = f"""
import os, sys, time
from contextlib import closing
from rtglint.support import forking
if {how!r} == "Forked":
    child = forking.Forked(lambda: time.sleep(60))
    print(child._pid, flush=True)
else:
    shared = forking.share(2, lambda k: time.sleep(60))
    next(shared)  # the child is forked; this process takes item 0
    print("started", flush=True)
time.sleep(0.5)
os.kill(os.getpid(), 9)
"""
    process = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True)
    first = process.stdout.readline() if process.stdout else ""
    children = subprocess.run(["pgrep", "-P", str(process.pid)], capture_output=True, text=True).stdout.split()
    process.wait(timeout=30)
    assert first and children, "no child was started"

    def alive(pid: int) -> bool:
        try:
            state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
        except (FileNotFoundError, ProcessLookupError):
            return False
        return state != "Z"

    deadline = time.monotonic() + 10
    while any(alive(int(pid)) for pid in children) and time.monotonic() < deadline:
        time.sleep(0.02)
    assert not any(alive(int(pid)) for pid in children), "the child outlived its parent"


def _tables(path: Path) -> list[tuple[str, object]]:
    """Every row list of the file's document, as parsed through the big-file path."""
    from rtglint.parse.builder import parse_document
    from rtglint.reading.dialect import sniff_dialect, sniff_profile

    with open(path, "rb") as handle:
        data = file_bytes.load(handle, path.stat().st_size)
    source = reading.decode(data, str(path)).source
    assert source is not None
    dialect = sniff_dialect(source.text)
    assert dialect is not None
    doc = parse_document(source, dialect, sniff_profile(source.text, dialect))
    out: list[tuple[str, object]] = [("issues", sorted((i.code, i.finding.span) for i in doc.issues))]
    for obj in doc.objects:
        for name in ("vertex", "normal", "texcoord"):
            found = getattr(obj, name)
            if found is not None:
                out.append((name, found.rows))
    return out


def _owner(array: np.ndarray) -> object:
    while isinstance(array.base, np.ndarray):
        array = array.base
    return array.base


@pytest.mark.parametrize("name", ["clean", "findings", "bad_row", "crlf", "blank_line", "blank_lines_after"])
def test_rows_placed_by_two_processes_are_the_rows_of_one(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                                          two_processes: None, name: str) -> None:
    """Big numeric lists go straight into one shared table, each chunk at the line the
    checkpoints give; a chunk that is not all plain rows keeps its own table and the list
    is put together as before. Either way the tables are those of one process, to the bit."""
    import mmap

    from rtglint.support import forking

    variants = _variants(generate.maya(3000).replace("\r\n", "\n"))
    lines = variants["clean"].split("\n")
    normal = lines.index("NORMAL")
    blank = list(lines)
    blank.insert(normal + 500, "")
    variants["blank_line"] = "\n".join(blank)
    after = list(lines)
    after.insert(lines.index("TEXCOORD"), "   ")
    variants["blank_lines_after"] = "\n".join(after)
    path = tmp_path / "big.rtg"
    path.write_bytes(variants[name].encode("latin-1"))
    monkeypatch.setattr(tuning, "SPLIT_AT", 1 << 60)
    one = _tables(path)
    monkeypatch.setattr(tuning, "SPLIT_AT", 4096)
    calls = _calls(monkeypatch, chunks_in_two, "placed_in_two")
    two = _tables(path)
    owners = [None if table is None else _owner(table.values) for _, table in calls]  # type: ignore[attr-defined]
    placed = [isinstance(owner, mmap.mmap) or isinstance(getattr(owner, "obj", None), mmap.mmap)
              for owner in owners]
    assert [k for k, _ in one] == [k for k, _ in two]
    assert one[0] == two[0]  # the same issues
    for (kind, a), (_, b) in zip(one[1:], two[1:], strict=True):
        for field in RowTableFields:
            left, right = np.asarray(getattr(a, field)), np.asarray(getattr(b, field))
            assert left.dtype == right.dtype and left.shape == right.shape, (kind, field)
            assert left.tobytes() == right.tobytes(), (kind, field)
    assert forking.usable()
    expected = {"clean": [True, True, True], "crlf": [True, True, True], "blank_lines_after": [True, True, True],
                "findings": [False, True, True], "bad_row": [False, True, True], "blank_line": [True, False, True]}
    assert placed == expected[name]


RowTableFields = ("values", "widths", "has_counter", "counters", "lines", "valid")


def test_scattered_reads_of_a_map_drop_the_folios_around_them(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    # The kernel maps a large folio of the page cache whole (up to 2 MiB) at one touch, so
    # every scattered read of a memory map gives back what lies around it too: the text
    # between the lists, each list's first row, and a line found from the checkpoints.
    text = generate.maya(30000, objects=60).replace("\r\n", "\n")  # 7 MB: more than 2 x 2 MiB
    path = tmp_path / "many.rtg"
    path.write_bytes(text.encode())
    monkeypatch.setattr(tuning, "MAP_AT", 1)
    monkeypatch.setattr(tuning, "ELIDE_LISTS_FROM", 4096)
    drops = _calls(monkeypatch, file_bytes, "drop_pages")
    with open(path, "rb") as handle:
        data = file_bytes.load(handle, path.stat().st_size)
    source = reading.decode(data, str(path)).source
    assert source is not None and source.elided is not None and len(source.elided) > 30

    def covered(start: int, end: int) -> bool:  # by a drop of its own, not of the whole file
        return any(a <= max(0, start - (1 << 21)) and min(len(text), end + (1 << 21)) <= b  # type: ignore[operator]
                   for (_, a, b), _ in drops if (a, b) != (0, len(text)))

    at = 0
    for elided in source.elided:  # the text kept between two elided lists, read from the map
        assert covered(at, elided.file_start), (at, elided.file_start)
        at = elided.file_end
    drops.clear()
    offset = text.index("POLYGON", len(text) // 2)
    line = source.elided.file_line_at(offset)
    assert line == text.count("\n", 0, offset) + 1
    assert covered(offset, offset)


def test_a_group_no_polygon_writes_stays_one_value_when_chunks_are_merged(
        tmp_path: Path, small_thresholds: None) -> None:
    from rtglint.parse.builder import parse_document
    from rtglint.reading.dialect import Dialect

    path = tmp_path / "pa.rtg"
    path.write_text(generate.pa20(3000))  # v groups only, in many chunks
    with open(path, "rb") as handle:
        data = file_bytes.load(handle, path.stat().st_size)
    source = reading.decode(data, str(path)).source
    assert source is not None and source.elided
    polygons = parse_document(source, Dialect.RTG20, None).objects[0].polygon.rows
    assert len(polygons) == 3000
    for letter in "nt":
        group = polygons.group(letter)
        assert group.start.shape == (3001,) and group.start.strides == (0,)  # no memory per polygon
        assert not group.lengths().any() and not group.present.any()
    assert polygons.v.start.strides != (0,) and int(polygons.v.start[-1]) == polygons.v.index.shape[0]
