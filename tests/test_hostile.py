"""Hostile inputs (issue #6): each one through the CLI, with the code and exit status it must
give, within 10 seconds.

Most tests run ``python -m rtglint check --format json`` as a subprocess with a 10 s
timeout (so a hang fails the test instead of the run); the 10^5-object file has 60 s, as
it takes 5–11 s on this machine from one hour to the next. Inputs that need the file system to
misbehave on cue (a permission error, a file deleted between discovery and reading) run the
CLI in-process with ``CliRunner`` and a monkeypatched ``open``/``expand``: the tests run as
root, and root reads a ``chmod 000`` file (and searches a ``chmod 000`` folder) all the same,
so permissions cannot produce the error.

A regression found here is marked ``xfail(strict=True)`` until it is fixed (it then turns
into a failure, XPASS, and the marker goes); none is open. The last one was 10^5 objects of
one polygon each (~26 s, then ~4 s: objects read whole, small lists decoded together,
rules over the joined tables of many objects; ``docs/performance.md``).
"""

from __future__ import annotations

import json
import os
import random
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest
from lint_properties import check_json_file, check_result
from typer.testing import CliRunner

from rtglint.config.options import LintOptions
from rtglint.engine.file import lint_bytes

LIMIT = 10.0  # seconds, for every hostile input
PRE = (b"HEADER_TITLE t\nHEADER_VERSION v1.0\nNUMBER_OF_OBJECTS 1\nOUTPUT_VERT_NORMS off\n"
       b"OUTPUT_VERT_COLORS off\nOUTPUT_TEX_COORDS off\nOUTPUT_POLY_NORMS off\n"
       b"OUTPUT_HIERARCHY off\nSHOW_INDEX_COUNTERS off\nOUTPUT_MATERIALS off\nOUTPUT_ANIMATION off\n")
TRI_BODY = b"OBJECT_START tri v3 p1\nVERTEX local\n0 0 0\n1 0 0\n0 1 0\nPOLYGON\n3 v 0 1 2\nOBJECT_END tri\n"
TRI = PRE + TRI_BODY  # a clean rtg20 (PowerAnimator) file: no finding at all


def with_objects(count: int) -> bytes:
    return PRE.replace(b"NUMBER_OF_OBJECTS 1", b"NUMBER_OF_OBJECTS %d" % count)


class Run:
    def __init__(self, status: int, report: dict, seconds: float, stderr: str) -> None:
        self.status = status
        self.report = report
        self.seconds = seconds
        self.stderr = stderr

    @property
    def diagnostics(self) -> list[dict]:
        return [d for f in self.report["files"] for d in f["diagnostics"]]

    @property
    def codes(self) -> set[str]:
        return {d["code"] for d in self.diagnostics}

    def first(self, code: str) -> dict:
        return next(d for d in self.diagnostics if d["code"] == code)

    def file(self, path: str | Path) -> dict:
        return next(f for f in self.report["files"] if f["path"] == str(path))


def cli(*args: str | Path, cwd: Path | None = None, env: dict[str, str] | None = None,
        limit: float = LIMIT) -> Run:
    """``rtglint check --format json ARGS`` as a subprocess; fails after ``limit`` s (a hang
    guard, not a speed test)."""
    command = [sys.executable, "-m", "rtglint", "check", "--format", "json", "--debug",
               "--no-cache", *map(str, args)]
    started = time.monotonic()
    try:
        done = subprocess.run(command, capture_output=True, timeout=limit, cwd=cwd, env=env,
                              stdin=subprocess.DEVNULL)
    except subprocess.TimeoutExpired:
        pytest.fail(f"rtglint took more than {limit} s: {command[4:]}")
    seconds = time.monotonic() - started
    assert done.stdout, done.stderr.decode(errors="replace")
    report = json.loads(done.stdout)
    for result in report["files"]:
        for diagnostic in result["diagnostics"]:
            assert diagnostic["code"] != "RTG900", diagnostic["message"]
    return Run(done.returncode, report, seconds, done.stderr.decode(errors="replace"))


def lint_file(tmp_path: Path, data: bytes, name: str = "asset.rtg", *options: str,
              limit: float = LIMIT) -> Run:
    path = tmp_path / name
    path.write_bytes(data)
    run = cli(*options, path, limit=limit)
    check_json_file(data, run.file(path))  # every diagnostic inside the file
    return run


# --- content -------------------------------------------------------------------------------------
def test_the_clean_file_is_clean(tmp_path):
    run = lint_file(tmp_path, TRI)
    assert (run.status, run.codes) == (0, set())


def test_empty_file(tmp_path):
    run = lint_file(tmp_path, b"")
    assert (run.status, run.codes) == (1, {"RTG004"})
    assert (run.first("RTG004")["line"], run.first("RTG004")["column"]) == (1, 1)


def test_empty_file_of_a_named_dialect(tmp_path):
    run = lint_file(tmp_path, b"", "asset.rtg", "--dialect", "rtg20")
    assert run.status == 1 and "RTG409" in run.codes  # the required flags are missing


def test_only_whitespace(tmp_path):
    run = lint_file(tmp_path, b"  \n\t\n   \t  \n\n")
    assert (run.status, run.codes) == (1, {"RTG004"})


def test_a_megabyte_of_random_bytes(tmp_path):
    data = random.Random(6).randbytes(1 << 20)
    run = lint_file(tmp_path, data)
    assert (run.status, run.codes) == (1, {"RTG002"})


def test_a_megabyte_of_random_printable_text(tmp_path):
    rng = random.Random(6)
    data = bytes(rng.choice(b"ABCDEFGHIJKLMNOPQRSTUVWXYZ_abcxyz0123456789.+-: \t\n") for _ in range(1 << 20))
    for dialect in ("rtg18", "rtg20", "animrtg"):
        run = lint_file(tmp_path, data, "asset.rtg", "--dialect", dialect)
        assert run.status == 1 and "RTG101" in run.codes


def test_nul_byte_inside_a_valid_file(tmp_path):
    data = TRI.replace(b"1 0 0\n", b"1 \x00 0\n")
    run = lint_file(tmp_path, data)
    assert (run.status, run.codes) == (1, {"RTG002"})
    assert (run.first("RTG002")["line"], run.first("RTG002")["column"]) == (15, 3)
    assert "NUL" in run.first("RTG002")["message"]


def test_control_byte_on_a_cr_line(tmp_path):
    data = TRI.replace(b"\n", b"\r").replace(b"1 0 0\r", b"1 \x07 0\r")
    run = lint_file(tmp_path, data)
    assert (run.status, run.codes) == (1, {"RTG002"})
    assert (run.first("RTG002")["line"], run.first("RTG002")["column"]) == (15, 3)


def test_utf8_byte_order_mark(tmp_path):
    run = lint_file(tmp_path, b"\xef\xbb\xbf" + TRI)
    assert (run.status, run.codes) == (0, {"RTG003"})  # a warning; the file is linted
    assert run.report["files"][0]["dialect"] == "rtg20"
    assert (run.first("RTG003")["line"], run.first("RTG003")["column"]) == (1, 1)


def test_utf8_byte_order_mark_does_not_hide_defects(tmp_path):
    run = lint_file(tmp_path, b"\xef\xbb\xbf" + TRI.replace(b"v3 p1", b"v4 p1"))
    assert (run.status, run.codes) == (1, {"RTG003", "RTG202"})


@pytest.mark.parametrize("bom", [b"\xff\xfe", b"\xfe\xff"], ids=["utf16-le", "utf16-be"])
def test_utf16_byte_order_mark(tmp_path, bom):
    encoded = TRI.decode().encode("utf-16-le" if bom == b"\xff\xfe" else "utf-16-be")
    run = lint_file(tmp_path, bom + encoded)
    assert (run.status, run.codes) == (1, {"RTG002"})
    assert "UTF-16" in run.first("RTG002")["message"]


def test_latin1_bytes_in_names(tmp_path):
    data = TRI.replace(b"tri", b"tr\xe9\xe8")
    run = lint_file(tmp_path, data)
    assert (run.status, run.codes) == (0, {"RTG003"})  # still linted, and clean otherwise
    assert run.report["files"][0]["dialect"] == "rtg20"
    first = run.first("RTG003")
    assert (first["line"], first["column"]) == (12, 16)
    assert "\\xe9\\xe8" in first["message"]  # the bytes, escaped
    assert "\xe9" not in json.dumps(run.report, ensure_ascii=False).split('"message"', 1)[1].split("\n")[0]


def test_latin1_bytes_in_names_file_still_linted(tmp_path):
    data = TRI.replace(b"tri", b"tr\xe9").replace(b"v3 p1", b"v4 p1")
    run = lint_file(tmp_path, data)
    assert (run.status, run.codes) == (1, {"RTG003", "RTG202"})


def test_bare_cr_line_ends(tmp_path):
    run = lint_file(tmp_path, TRI.replace(b"\n", b"\r"))
    assert (run.status, run.codes) == (0, {"RTG005"})
    assert run.report["files"][0]["dialect"] == "rtg20"


def test_bare_cr_line_ends_keep_line_numbers(tmp_path):
    run = lint_file(tmp_path, TRI.replace(b"v3 p1", b"v4 p1").replace(b"\n", b"\r"))
    assert (run.status, run.codes) == (1, {"RTG005", "RTG202"})
    assert run.first("RTG202")["line"] == 12


def test_mixed_crlf_and_lf(tmp_path):
    data = TRI.replace(b"\n", b"\r\n", 5)
    run = lint_file(tmp_path, data)
    assert (run.status, run.codes) == (0, {"RTG005"})
    assert run.first("RTG005")["line"] == 6


FIVE_MB = 5 << 20


def test_five_megabyte_name_on_one_line(tmp_path):
    name = b"n" * FIVE_MB
    run = lint_file(tmp_path, TRI.replace(b"tri", name))
    assert (run.status, run.codes) == (0, set())


def test_five_megabyte_title(tmp_path):
    run = lint_file(tmp_path, TRI.replace(b"HEADER_TITLE t", b"HEADER_TITLE " + b"t " * (FIVE_MB // 2)))
    assert (run.status, run.codes) == (0, set())


def test_five_megabyte_vertex_row(tmp_path):
    row = b"0.5 " * (FIVE_MB // 4)
    run = lint_file(tmp_path, TRI.replace(b"1 0 0\n", row + b"\n"))
    assert run.status == 1 and "RTG101" in run.codes
    assert run.first("RTG101")["line"] == 15


def test_five_megabyte_polygon_row(tmp_path):
    row = b"3 v " + b"0 1 2 " * (FIVE_MB // 6)
    run = lint_file(tmp_path, TRI.replace(b"3 v 0 1 2\n", row + b"\n"))
    assert run.status == 1 and "RTG208" in run.codes


def test_five_megabyte_line_without_blanks(tmp_path):
    rng = random.Random(5)
    junk = bytes(rng.choice(b"abcxyzXYZ0123456789_.:+-") for _ in range(FIVE_MB))
    run = lint_file(tmp_path, PRE + junk + b"\n" + TRI_BODY)
    assert run.status == 1 and "RTG101" in run.codes


def test_one_megabyte_stream_line(tmp_path):
    line = b"0001.0:" + b" X_Rotate 1.5" * ((1 << 20) // 13)
    run = lint_file(tmp_path, line + b"\n")
    assert run.status == 1 and run.codes == {"RTG706"}  # the channel repeats


def test_five_megabyte_stream_line_against_five_megabytes_of_stream_lines():
    """AnimRTG values are one token each, so 5 MB of a stream takes a while either way; one
    long line must not take much longer than as many ordinary lines."""
    one_line = b"0001.0:" + b" X_Rotate 1.5" * (FIVE_MB // 13) + b"\n"
    ordinary = b"".join(b"%06d.0: X_Rotate 1.5 Y_Rotate 2.5\n" % k for k in range(FIVE_MB // 36))
    assert timed_lint(one_line) < 3 * timed_lint(ordinary) + 0.5


def test_five_megabyte_stream_line(tmp_path):
    line = b"0001.0:" + b" X_Rotate 1.5" * (FIVE_MB // 13)
    run = lint_file(tmp_path, line + b"\n")
    assert run.status == 1 and run.codes == {"RTG706"}  # the channel repeats


def test_a_million_empty_lines(tmp_path):
    run = lint_file(tmp_path, PRE + b"\n" * 10**6 + TRI_BODY)
    assert (run.status, run.codes) == (0, set())


def test_a_million_empty_lines_inside_a_list(tmp_path):
    data = TRI.replace(b"1 0 0\n", b"1 0 0\n" + b"\n" * 10**6).replace(b"v3 p1", b"v4 p1")
    run = lint_file(tmp_path, data)
    assert (run.status, run.codes) == (1, {"RTG202"})
    assert run.first("RTG202")["line"] == 12


def test_a_million_empty_lines_alone(tmp_path):
    run = lint_file(tmp_path, b"\n" * 10**6)
    assert (run.status, run.codes) == (1, {"RTG004"})


# --- numbers ---------------------------------------------------------------------------------
HUGE = b"99999999999999999999"  # > 2^64


@pytest.mark.parametrize("old,new,line", [
    (b"v3", b"v" + HUGE, 12),
    (b"p1", b"p" + HUGE * 5, 12),
    (b"NUMBER_OF_OBJECTS 1", b"NUMBER_OF_OBJECTS " + HUGE, 3),
    (b"v 0 1 2", b"v 0 1 " + HUGE, 18),
    (b"3 v 0", HUGE + b" v 0", 18),
], ids=["vertex-counter", "polygon-counter", "object-count", "vertex-index", "num-verts"])
def test_counters_beyond_2_63(tmp_path, old, new, line):
    run = lint_file(tmp_path, TRI.replace(old, new))
    assert run.status == 1 and "RTG106" in run.codes
    assert run.first("RTG106")["line"] == line


def test_counter_of_a_thousand_digits(tmp_path):
    run = lint_file(tmp_path, TRI.replace(b"v3", b"v" + b"9" * 1000))
    assert (run.status, run.codes) == (1, {"RTG106"})


def test_texture_table_numbers_beyond_2_63(tmp_path):
    data = (RTG18_PRE + b"TEXTURE_TABLE t.bin " + HUGE + b" entries (header: " + HUGE + b" bytes)\n"
            b"RGBA 2 " + HUGE + b" s 16\nEND_TEXTURE_TABLE t.bin\n")
    run = lint_file(tmp_path, data)
    assert run.status == 1 and "RTG106" in run.codes


def test_material_count_beyond_2_63(tmp_path):
    data = TRI.replace(b"OUTPUT_MATERIALS off", b"OUTPUT_MATERIALS on").replace(
        b"OBJECT_START", b"MATERIAL_LIST " + HUGE + b"\nMATERIAL 0\nNAME m\nEND_MATERIAL_LIST\nOBJECT_START")
    run = lint_file(tmp_path, data.replace(b"VERTEX", b"USES_MATERIAL 0 m\nVERTEX"))
    assert run.status == 1 and "RTG106" in run.codes


def test_animation_numbers_beyond_2_63(tmp_path):
    run = lint_file(tmp_path, HUGE * 3 + b".0: X_Rotate 1\n-5.0: X_Rotate " + HUGE * 20 + b"\n")
    assert (run.status, run.codes) == (1, {"RTG701", "RTG604"})  # 10^400 is inf


def test_float_overflow(tmp_path):
    run = lint_file(tmp_path, TRI.replace(b"1 0 0\n", b"1e999999 0 0\n"))
    assert (run.status, run.codes) == (1, {"RTG604"})


def test_negative_object_count(tmp_path):
    run = lint_file(tmp_path, TRI.replace(b"NUMBER_OF_OBJECTS 1", b"NUMBER_OF_OBJECTS -1"))
    assert (run.status, run.codes) == (1, {"RTG201"})


def test_negative_counter_is_a_syntax_error(tmp_path):
    run = lint_file(tmp_path, TRI.replace(b"v3", b"v-3"))
    assert (run.status, run.codes) == (1, {"RTG101"})


def test_negative_vertex_index(tmp_path):
    run = lint_file(tmp_path, TRI.replace(b"v 0 1 2", b"v 0 -1 2"))
    assert run.status == 1 and "RTG301" in run.codes
    assert (run.first("RTG301")["line"], run.first("RTG301")["column"]) == (18, 7)


def test_negative_num_verts(tmp_path):
    run = lint_file(tmp_path, TRI.replace(b"3 v 0", b"-3 v 0"))
    assert run.status == 1 and "RTG208" in run.codes


def test_negative_index_counter(tmp_path):
    data = TRI.replace(b"SHOW_INDEX_COUNTERS off", b"SHOW_INDEX_COUNTERS on").replace(
        b"\n0 0 0\n1 0 0\n0 1 0\n", b"\n0 0 0 0\n-1 1 0 0\n2 0 1 0\n").replace(b"3 v 0", b"0 3 v 0")
    run = lint_file(tmp_path, data)
    assert (run.status, run.codes) == (1, {"RTG307"})


def test_index_counter_beyond_2_63(tmp_path):
    data = TRI.replace(b"SHOW_INDEX_COUNTERS off", b"SHOW_INDEX_COUNTERS on").replace(
        b"\n0 0 0\n1 0 0\n0 1 0\n", b"\n0 0 0 0\n1 1 0 0\n" + HUGE + b" 0 1 0\n").replace(b"3 v 0", b"0 3 v 0")
    run = lint_file(tmp_path, data)
    assert run.status == 1 and "RTG106" in run.codes
    assert "4611686018427387904" not in json.dumps(run.report)


def test_negative_hierarchy_level_and_count(tmp_path):
    data = TRI.replace(b"OUTPUT_HIERARCHY off", b"OUTPUT_HIERARCHY on").replace(
        b"OBJECT_START", b"HIERARCHY_LIST H -1 top_level\n-1 P tri\nEND_HIERARCHY_LIST\nOBJECT_START")
    run = lint_file(tmp_path, data)
    assert (run.status, run.codes) == (1, {"RTG207", "RTG308"})


def test_negative_material_index(tmp_path):
    data = TRI.replace(b"OUTPUT_MATERIALS off", b"OUTPUT_MATERIALS on").replace(
        b"OBJECT_START", b"MATERIAL_LIST 1\nMATERIAL 0\nNAME m\nEND_MATERIAL_LIST\nOBJECT_START")
    run = lint_file(tmp_path, data.replace(b"VERTEX", b"USES_MATERIAL -1 m\nVERTEX"))
    assert (run.status, run.codes) == (1, {"RTG305"})


def test_negative_texture_resolution(tmp_path):
    data = RTG18_PRE + b"TEXTURE_TABLE t.bin 1 entries (header: 0 bytes)\nRGBA -2 -2 s 16\nEND_TEXTURE_TABLE t.bin\n"
    run = lint_file(tmp_path, data)
    assert run.status == 1 and "RTG504" in run.codes


# --- structure -------------------------------------------------------------------------------
def deep_hierarchy(levels: int) -> bytes:
    """``levels`` nested G nodes, then the P node of the one object, under Maya's rules."""
    lines = [b"%d G g%d\n" % (level, level) for level in range(levels)]
    lines.append(b"%d P tri\n" % levels)
    return (with_objects(1).replace(b"OUTPUT_HIERARCHY off", b"OUTPUT_HIERARCHY on")
            + b"HIERARCHY_LIST H 1 top_level\n" + b"".join(lines) + b"END_HIERARCHY_LIST\n" + TRI_BODY)


def test_fifty_thousand_level_hierarchy(tmp_path):
    run = lint_file(tmp_path, deep_hierarchy(50_000))
    assert (run.status, run.codes) == (0, set())


def test_twenty_thousand_level_hierarchy_with_transforms(tmp_path):
    """Every node with its HX transform lines. Transform lines go at about 15,000 a second
    (the builder's per-number spans), so 60,000 of them stay inside the limit; 150,000 (at
    50,000 levels) take about 9 s on an idle 2-core machine."""
    lines = []
    for line in deep_hierarchy(20_000).replace(b"HIERARCHY_LIST H ", b"HIERARCHY_LIST HX ").split(b"\n"):
        lines.append(line)
        if b" G g" in line or line.endswith(b" P tri"):
            lines.append(b"tran: 0 0 0\nrot: 0 0 0\nscal: 1 1 1")
    run = lint_file(tmp_path, b"\n".join(lines))
    assert (run.status, run.codes) == (0, set())


def test_hierarchy_that_climbs_and_falls(tmp_path):
    lines = [b"%d G g%d\n" % (level, k) for k, level in enumerate(
        [*range(5_000), *range(4_999, -1, -1)])]
    lines.append(b"0 P tri\n")
    data = (with_objects(1).replace(b"OUTPUT_HIERARCHY off", b"OUTPUT_HIERARCHY on")
            + b"HIERARCHY_LIST H 2 top_level\n" + b"".join(lines) + b"END_HIERARCHY_LIST\n" + TRI_BODY)
    run = lint_file(tmp_path, data)
    assert (run.status, run.codes) == (1, {"RTG207"})  # 3 nodes at level 0, 2 declared


def objects(count: int) -> bytes:
    body = b"".join(
        b"OBJECT_START o%d v3 p1\nVERTEX local\n0 0 0\n1 0 0\n0 1 0\nPOLYGON\n3 v 0 1 2\nOBJECT_END o%d\n"
        % (k, k) for k in range(count))
    return with_objects(count) + body


def test_hundred_thousand_objects(tmp_path):
    # 9 MB of 10^5 objects: about 5 s on a quiet day here and 11 s on a slow one (some 60 µs
    # an object), so the guard is 60 s; a cost that grew with the square of the objects
    # would take hours
    run = lint_file(tmp_path, objects(100_000), limit=60.0)
    assert (run.status, run.codes) == (0, set())


def test_five_thousand_objects(tmp_path):
    run = lint_file(tmp_path, objects(5_000))
    assert (run.status, run.codes) == (0, set())


def test_object_start_without_end(tmp_path):
    data = PRE + b"OBJECT_START tri v3 p1\nVERTEX local\n0 0 0\n1 0 0\n0 1 0\nPOLYGON\n3 v 0 1 2\n"
    run = lint_file(tmp_path, data)
    assert (run.status, run.codes) == (1, {"RTG102"})
    assert run.first("RTG102")["line"] == 18
    assert run.first("RTG102")["related"][0]["line"] == 12


def test_nine_hundred_object_starts_without_end(tmp_path):
    run = lint_file(tmp_path, with_objects(900) + b"OBJECT_START a v0 p0\n" * 900)
    assert run.status == 1 and run.codes <= {"RTG101", "RTG102", "RTG201", "RTG311"}
    assert "RTG101" in run.codes




def test_ten_thousand_object_starts_without_end(tmp_path):
    run = lint_file(tmp_path, with_objects(10_000) + b"OBJECT_START a v0 p0\n" * 10_000)
    assert run.status == 1 and run.codes <= {"RTG101", "RTG102", "RTG201", "RTG311"}
    assert "RTG101" in run.codes


def test_nine_hundred_unknown_tags(tmp_path):
    run = lint_file(tmp_path, PRE + b"FOO 1 2 3\n" * 900 + TRI_BODY)
    assert run.status == 1 and run.codes == {"RTG104"}


def test_ten_thousand_unknown_tags(tmp_path):
    """Past the syntax-issue limit one RTG101 says that later ones are not reported; the
    flags before and the object after are still read, so nothing else is reported."""
    run = lint_file(tmp_path, PRE + b"FOO 1 2 3\n" * 10_000 + TRI_BODY)
    assert run.status == 1 and run.codes == {"RTG104", "RTG101"}
    assert "not reported" in run.first("RTG101")["message"]


def test_ten_thousand_junk_lines(tmp_path):
    run = lint_file(tmp_path, PRE + b"x y z\n" * 10_000 + TRI_BODY)
    assert run.status == 1 and "RTG101" in run.codes


def test_every_section_opened_and_never_closed(tmp_path):
    data = (with_objects(1).replace(b"OUTPUT_HIERARCHY off", b"OUTPUT_HIERARCHY on")
            .replace(b"OUTPUT_MATERIALS off", b"OUTPUT_MATERIALS on")
            .replace(b"OUTPUT_ANIMATION off", b"OUTPUT_ANIMATION on")
            + b"MATERIAL_LIST 1\nMATERIAL 0\nHIERARCHY_LIST H 1 top_level\n0 P tri\n"
            + b"OBJECT_START tri v3 p1\nVERTEX local\n0 0 0\nANIMATION_LIST\nFRAME 1\n")
    run = lint_file(tmp_path, data)
    assert run.status == 1 and {"RTG101", "RTG102"} <= run.codes


RTG18_PRE = (b"HEADER_TITLE t\nHEADER_VERSION v1.8\nHEADER_DATE Tue Aug 15 21:58:15 1995\n"
             b"NUMBER_OF_OBJECTS 0\nOUTPUT_VERT_NORMS off\nOUTPUT_VERT_COLORS off\n"
             b"OUTPUT_TEX_COORDS off\nOUTPUT_POLY_NORMS off\nOUTPUT_HIERARCHY off\n"
             b"SHOW_INDEX_COUNTERS off\nTEXTURE_MODE per_shader\n")


# --- catastrophic backtracking in the lexer ------------------------------------------------------
def timed_lint(data: bytes, dialect: str | None = None, rounds: int = 3) -> float:
    """The fastest of ``rounds`` lints: a shared machine's noise (another process, a garbage
    collection) only ever adds time, so the minimum is the figure to compare."""
    from rtglint.reading.dialect import Dialect

    options = LintOptions(dialect=Dialect(dialect) if dialect else None)
    lint_bytes(data[:100], "warm.rtg", options)
    best = float("inf")
    for _ in range(rounds):
        started = time.perf_counter()
        result = lint_bytes(data, "x.rtg", options)
        best = min(best, time.perf_counter() - started)
    check_result(data, result)
    return best


def growth(make, small: int, dialect: str | None = None) -> tuple[float, float]:
    """Seconds to lint ``make(small)`` and ``make(2 * small)``."""
    return timed_lint(make(small), dialect), timed_lint(make(2 * small), dialect)


LINEAR_LINES = {
    "name": lambda n: TRI.replace(b"tri", b"n" * n),
    "title": lambda n: TRI.replace(b"HEADER_TITLE t", b"HEADER_TITLE " + b"t " * (n // 2)),
    "vertex-row": lambda n: TRI.replace(b"1 0 0\n", b"0.5 " * (n // 4) + b"\n"),
    "polygon-row": lambda n: TRI.replace(b"3 v 0 1 2\n", b"3 v " + b"0 1 2 " * (n // 6) + b"\n"),
    "blanks-then-tag": lambda n: TRI.replace(b"OBJECT_END", b" " * n + b"OBJECT_END"),
    "blanks-in-rows": lambda n: TRI.replace(b"1 0 0\n", b"1 0 0\n" + b" " * n + b"\n"),
    "trailing-blanks": lambda n: TRI.replace(b"HEADER_TITLE t", b"HEADER_TITLE t" + b" \t" * (n // 2)),
    "path-blanks": lambda n: TRI.replace(b"OBJECT_START", b"MATERIAL_LIST 1\nMATERIAL 0\nTEXTURE_FILENAME a"
                                         + b" " * n + b"b\nEND_MATERIAL_LIST\nOBJECT_START"),
    "stream": lambda n: b"0001.0:" + b" X_Rotate 1.5" * (n // 13) + b"\n",
    "junk": lambda n: PRE + b"x" * n + b"\n" + TRI_BODY,
    "digits-then-blank": lambda n: TRI.replace(b"1 0 0\n", b"1" * n + b" 0 0\n"),
}


@pytest.mark.parametrize("kind", sorted(LINEAR_LINES))
def test_one_long_line_lints_in_linear_time(kind):
    """1 MB and 2 MB versions of one long line: the time may double, not quadruple."""
    small, large = growth(LINEAR_LINES[kind], 1 << 20)
    assert large < 3 * small + 0.25, (kind, small, large)
    assert large < LIMIT


def test_five_megabyte_line_against_five_megabytes_of_rows():
    rows = b"0.5 0.25 0.125\n" * (FIVE_MB // 15)
    ordinary = TRI.replace(b"v3", b"v%d" % (3 + FIVE_MB // 15)).replace(b"1 0 0\n", b"1 0 0\n" + rows)
    one_line = TRI.replace(b"1 0 0\n", b"0.5 " * (FIVE_MB // 4) + b"\n")
    assert timed_lint(one_line) < 10 * timed_lint(ordinary) + 0.5


QUADRATIC = {
    # REAL's `[0-9]+\.?[0-9]*` split a run of digits two ways, so a run that the look-ahead
    # then rejected was retried at every split: n digits cost n^2/2 steps (fixed in 9e1da22
    # with possessive quantifiers; these guard it).
    "real-digits-then-letter": (lambda n: TRI.replace(b"OBJECT_START", b"MATERIAL_LIST 1\nMATERIAL 0\n"
                                                      b"SHININESS " + b"1" * n + b"x\nEND_MATERIAL_LIST\nOBJECT_START"), None),
    "int-digits-then-letter": (lambda n: TRI.replace(b"NUMBER_OF_OBJECTS 1", b"NUMBER_OF_OBJECTS " + b"1" * n + b"x"), None),
    "row-digits-then-letter": (lambda n: TRI.replace(b"1 0 0\n", b"0 0 " + b"1" * n + b"x\n"), None),
    "frame-digits-then-letter": (lambda n: b"0001.0: X_Rotate 1\n" + b"1" * n + b"x: X_Rotate 1\n", "animrtg"),
    "value-digits-then-letter": (lambda n: b"0001.0: X_Rotate 1" + b"1" * n + b"x\n", "animrtg"),
    # dialect sniffing: `[^\r\n]*\S[^\r\n]*` searched over a first line of blanks
    "blank-first-line": (lambda n: b" " * n + b"\nOUTPUT_MATERIALS off\n", None),
}


@pytest.mark.parametrize("kind", sorted(QUADRATIC))
def test_no_quadratic_regex(kind):
    make, dialect = QUADRATIC[kind]
    small, large = timed_lint(make(1_000), dialect), timed_lint(make(4_000), dialect)
    assert large < 8 * small + 0.05, (kind, small, large)  # linear: 4x; quadratic: 16x


def test_twenty_thousand_digits_then_a_letter(tmp_path):
    run = lint_file(tmp_path, TRI.replace(b"1 0 0\n", b"0 0 " + b"1" * 20_000 + b"x\n"))
    assert run.status == 1 and "RTG101" in run.codes


# --- paths ---------------------------------------------------------------------------------------
def test_directory_named_like_an_asset(tmp_path):
    folder = tmp_path / "x.rtg"
    folder.mkdir()
    run = cli(folder)
    # a folder given by name is walked: it holds no *.rtg file, so the argument is RTG001
    assert (run.status, run.codes) == (2, {"RTG001"})


def test_directory_named_like_an_asset_inside_a_walked_folder(tmp_path):
    (tmp_path / "x.rtg").mkdir()
    (tmp_path / "real.rtg").write_bytes(TRI)
    run = cli(tmp_path)
    assert run.status == 0
    assert [f["path"] for f in run.report["files"]] == [str(tmp_path / "real.rtg")]


def test_directory_named_like_an_asset_through_the_engine(tmp_path):
    from rtglint.engine.file import lint_path

    folder = tmp_path / "x.rtg"
    folder.mkdir()
    result = lint_path(str(folder))
    assert [d.code for d in result.diagnostics] == ["RTG001"]
    assert "directory" in result.diagnostics[0].message


def test_broken_symlink(tmp_path):
    link = tmp_path / "gone.rtg"
    link.symlink_to(tmp_path / "nowhere.rtg")
    (tmp_path / "ok.rtg").write_bytes(TRI)
    run = cli(link, tmp_path / "ok.rtg")
    assert run.status == 2
    assert {d["code"] for d in run.file(link)["diagnostics"]} == {"RTG001"}
    assert run.file(tmp_path / "ok.rtg")["diagnostics"] == []  # the other file is linted


def test_broken_symlink_met_while_walking(tmp_path):
    (tmp_path / "gone.rtg").symlink_to(tmp_path / "nowhere.rtg")
    (tmp_path / "ok.rtg").write_bytes(TRI)
    run = cli(tmp_path)
    assert run.status == 2
    assert run.codes == {"RTG001"}
    assert run.file(tmp_path / "ok.rtg")["diagnostics"] == []


def test_symlink_loop_while_walking(tmp_path):
    root = tmp_path / "assets"
    (root / "sub").mkdir(parents=True)
    (root / "sub" / "a.rtg").write_bytes(TRI)
    (root / "sub" / "up").symlink_to(root, target_is_directory=True)
    (root / "self").symlink_to(root / "self")  # a link to itself: ELOOP
    (root / "loop.rtg").symlink_to(root / "loop.rtg")
    run = cli(root)
    paths = [f["path"] for f in run.report["files"]]
    assert paths == [str(root / "loop.rtg"), str(root / "sub" / "a.rtg")]
    assert run.file(root / "sub" / "a.rtg")["diagnostics"] == []
    assert {d["code"] for d in run.file(root / "loop.rtg")["diagnostics"]} == {"RTG001"}
    assert run.status == 2


def test_symlink_loop_under_a_glob(tmp_path):
    (tmp_path / "a.rtg").write_bytes(TRI)
    (tmp_path / "again").symlink_to(tmp_path, target_is_directory=True)
    run = cli(str(tmp_path / "**" / "*.rtg"))
    assert run.status == 0
    assert [f["path"] for f in run.report["files"]] == [str(tmp_path / "a.rtg")]


def test_fifo_named_as_an_asset(tmp_path):
    fifo = tmp_path / "pipe.rtg"
    os.mkfifo(fifo)
    run = cli(fifo)  # must not block on open
    assert (run.status, run.codes) == (2, {"RTG001"})


def test_socket_named_as_an_asset(tmp_path):
    path = tmp_path / "s.rtg"
    server = socket.socket(socket.AF_UNIX)
    try:
        server.bind(str(path))
    except OSError as error:  # a path too long for AF_UNIX
        pytest.skip(f"cannot bind a socket here: {error}")
    try:
        run = cli(path)
    finally:
        server.close()
    assert (run.status, run.codes) == (2, {"RTG001"})


def test_device_named_as_an_asset():
    run = cli("/dev/zero")
    assert (run.status, run.codes) == (2, {"RTG001"})


def _in_process(args: list[str]) -> tuple[int, dict]:
    from rtglint.cli.main import app

    result = CliRunner().invoke(app, ["check", "--format", "json", "--debug", "--no-cache", *args])
    return result.exit_code, json.loads(result.stdout)


def test_unreadable_path(tmp_path, monkeypatch):
    """Root reads any file whatever its mode, so the refusal is simulated: ``open`` in the
    engine raises PermissionError for one path."""
    import rtglint.engine.file

    locked = tmp_path / "locked.rtg"
    locked.write_bytes(TRI)
    (tmp_path / "ok.rtg").write_bytes(TRI)
    real_open = open

    def refusing_open(file, *args, **kwargs):
        if os.fspath(file) == str(locked):
            raise PermissionError(13, "Permission denied", str(locked))
        return real_open(file, *args, **kwargs)

    monkeypatch.setattr(rtglint.engine.file, "open", refusing_open, raising=False)
    status, report = _in_process([str(locked), str(tmp_path / "ok.rtg")])
    assert status == 2
    by_path = {f["path"]: f["diagnostics"] for f in report["files"]}
    assert [d["code"] for d in by_path[str(locked)]] == ["RTG001"]
    assert "Permission denied" in by_path[str(locked)][0]["message"]
    assert by_path[str(tmp_path / "ok.rtg")] == []


def test_unreadable_stat(tmp_path, monkeypatch):
    import rtglint.engine.file

    locked = tmp_path / "locked.rtg"
    locked.write_bytes(TRI)
    real_stat = os.stat

    def refusing_stat(path, *args, **kwargs):
        if os.fspath(path) == str(locked):
            raise PermissionError(13, "Permission denied", str(locked))
        return real_stat(path, *args, **kwargs)

    monkeypatch.setattr(rtglint.engine.file.os, "stat", refusing_stat)
    status, report = _in_process([str(locked)])
    assert status == 2
    assert [d["code"] for d in report["files"][0]["diagnostics"]] == ["RTG001"]


def test_file_deleted_between_discovery_and_reading(tmp_path, monkeypatch):
    import rtglint.engine.discovery

    doomed = tmp_path / "doomed.rtg"
    doomed.write_bytes(TRI)
    (tmp_path / "ok.rtg").write_bytes(TRI)
    real_expand = rtglint.engine.discovery.expand

    def expand_then_delete(paths):
        found = real_expand(paths)
        doomed.unlink()
        return found

    monkeypatch.setattr(rtglint.engine.discovery, "expand", expand_then_delete)
    status, report = _in_process([str(tmp_path)])
    assert status == 2
    by_path = {f["path"]: f["diagnostics"] for f in report["files"]}
    assert [d["code"] for d in by_path[str(doomed)]] == ["RTG001"]
    assert by_path[str(tmp_path / "ok.rtg")] == []


def test_file_deleted_between_stat_and_open(tmp_path, monkeypatch):
    import rtglint.engine.file

    doomed = tmp_path / "doomed.rtg"
    doomed.write_bytes(TRI)
    real_open = open

    def vanishing_open(file, *args, **kwargs):
        if os.fspath(file) == str(doomed):
            doomed.unlink()
        return real_open(file, *args, **kwargs)

    monkeypatch.setattr(rtglint.engine.file, "open", vanishing_open, raising=False)
    status, report = _in_process([str(doomed)])
    assert status == 2
    assert [d["code"] for d in report["files"][0]["diagnostics"]] == ["RTG001"]
    assert "vanished" in report["files"][0]["diagnostics"][0]["message"]


def test_a_crash_in_one_file_does_not_stop_the_others(tmp_path, monkeypatch):
    """A bug becomes RTG900 for that file (with the traceback under --debug), and the other
    files are still linted."""
    import rtglint.parse.builder

    bad = tmp_path / "bad.rtg"
    bad.write_bytes(TRI.replace(b"tri", b"boom"))
    (tmp_path / "ok.rtg").write_bytes(TRI)
    real = rtglint.parse.builder.parse_document

    def exploding(source, dialect, profile):
        if "boom" in source.text:
            raise RecursionError("maximum recursion depth exceeded (simulated)")
        return real(source, dialect, profile)

    monkeypatch.setattr(rtglint.parse.builder, "parse_document", exploding)
    status, report = _in_process([str(tmp_path)])
    by_path = {f["path"]: f["diagnostics"] for f in report["files"]}
    assert status == 1
    assert [d["code"] for d in by_path[str(bad)]] == ["RTG900"]
    assert "Traceback" in by_path[str(bad)][0]["message"]
    assert "exploding" in by_path[str(bad)][0]["message"]
    assert by_path[str(tmp_path / "ok.rtg")] == []


def test_standard_input_of_random_bytes():
    data = random.Random(7).randbytes(1 << 16)
    command = [sys.executable, "-m", "rtglint", "check", "--format", "json", "--no-cache", "-"]
    done = subprocess.run(command, input=data, capture_output=True, timeout=LIMIT)
    report = json.loads(done.stdout)
    assert done.returncode == 1
    assert {d["code"] for f in report["files"] for d in f["diagnostics"]} == {"RTG002"}


def test_a_folder_of_hostile_inputs_with_jobs(tmp_path):
    """Several hostile inputs in one folder, linted serially and by worker processes: the
    same report, every file reported, no hang (the FIFOs are never opened)."""
    folder = tmp_path / "assets"
    folder.mkdir()
    (folder / "ok.rtg").write_bytes(TRI)
    (folder / "random.rtg").write_bytes(random.Random(9).randbytes(1 << 16))
    (folder / "empty.rtg").write_bytes(b"")
    (folder / "open.rtg").write_bytes(PRE + b"OBJECT_START tri v3 p1\n")
    os.mkfifo(folder / "pipe.rtg")
    (folder / "gone.rtg").symlink_to(folder / "nowhere.rtg")
    (folder / "loop.rtg").symlink_to(folder / "loop.rtg")
    (folder / "dir.rtg").mkdir()
    (folder / "dir.rtg" / "inner.rtg").write_bytes(TRI.replace(b"v3", b"v" + HUGE))
    serial = cli("--jobs", "1", folder)
    for jobs in ("2", "4"):
        parallel = cli("--jobs", jobs, folder)
        assert parallel.report == serial.report
        assert parallel.status == serial.status == 2
    codes = {Path(f["path"]).name: {d["code"] for d in f["diagnostics"]} for f in serial.report["files"]}
    assert codes == {"ok.rtg": set(), "random.rtg": {"RTG002"}, "empty.rtg": {"RTG004"},
                     "open.rtg": codes["open.rtg"] | {"RTG102"}, "pipe.rtg": {"RTG001"},
                     "gone.rtg": {"RTG001"}, "loop.rtg": {"RTG001"}, "inner.rtg": {"RTG106"}}


def _skips_counted(monkeypatch: pytest.MonkeyPatch) -> list[int]:
    from rtglint.parse import recovery

    calls = [0]
    real = recovery._Recovery._skip_bad_line

    def counted(self, *args):  # type: ignore[no-untyped-def]
        calls[0] += 1
        return real(self, *args)

    monkeypatch.setattr(recovery._Recovery, "_skip_bad_line", counted)
    return calls


# a second object after the flood, with a finding of its own: what follows is still checked
_AFTER = b"OBJECT_START two v3 p1\nVERTEX local\n0 0 0\n1 0 0\n0 1 0\nPOLYGON\n3 v 0 1 7\nOBJECT_END two\n"


@pytest.mark.parametrize("tag, where", [(b"HIERARCHY_LIST H 1 top", b"POLYGON\n3 v 0 1 2\n"),  # misplaced
                                        (b"FROBNICATE 3", b"OBJECT_END tri\n")])  # unknown, between objects
def test_a_flood_of_bad_lines_is_skipped_in_steps_not_line_by_line(monkeypatch: pytest.MonkeyPatch,
                                                                   tag: bytes, where: bytes) -> None:
    """Past the issue limit (a misplaced tag turns every row after it into a bad line), or
    past a long run of an unknown tag's data, the lines up to the next tag go in one step:
    200,000 stray rows in a big file took 25 s one by one, the whole-text parse after it
    more than a quarter of an hour. The object after them is still checked."""
    from rtglint.parse import recovery

    rows = b"".join(b"v %d %d %d\n" % (k, k + 1, k + 2) for k in range(30_000))
    data = PRE.replace(b"NUMBER_OF_OBJECTS 1", b"NUMBER_OF_OBJECTS 2") + TRI_BODY.replace(
        where, where + tag + b"\n" + rows) + _AFTER
    calls = _skips_counted(monkeypatch)
    result = lint_bytes(data, "flood.rtg", LintOptions())
    assert calls[0] < recovery.MAX_SYNTAX_ISSUES + recovery._QUIET_LINES + 10
    codes = [d.code for d in result.diagnostics]
    assert "RTG301" in codes  # the second object's index 7 is out of range: still checked
    assert codes.count("RTG101") <= recovery.MAX_SYNTAX_ISSUES + 1
