"""The writers: ``rtglint.write`` / ``rtglint write``.

* ``write(load(x))`` is byte for byte ``x`` for every real Maya export of the corpus (the
  one edited by hand after export too: its layout trivia are kept) and for every file the
  writer wrote; the bench generator's files of every dialect come back identical; so does
  an example whose white space around its keyword lines was changed (hypothesis).
* For every other valid file (examples, rule fixtures that lint clean), ``load(write(load(x)))``
  holds the same content as ``load(x)``, and what is written lints with no error.
* An asset a dialect cannot hold is refused, naming the part, and nothing is written.
* The bulk formatter gives the text the scalar one gives, whatever the numbers.
"""

from __future__ import annotations

import io
import json
import os
import re
import stat
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from asset_inputs import (
    CLEAN_EXAMPLES,
    EXAMPLES,
    ROOT,
    bench_files,
    clean_fixtures,
    corpus_files,
    generator,
)
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import rtglint
from rtglint.asset.compare import differences
from rtglint.asset.layout import LineLayout
from rtglint.writing import rows
from rtglint.writing.numbers import fixed_text

ENV = {**os.environ, "PYTHONPATH": str(ROOT)}
HAND_EDITED = "player.rtg"  # shared/corpus/maya/SOURCES.md: edited by hand after export


def _written(asset: rtglint.Asset, **options: object) -> bytes:
    out = io.BytesIO()
    rtglint.write(asset, out, **options)  # type: ignore[arg-type]
    return out.getvalue()


def _errors(asset: rtglint.Asset) -> list[tuple[str, int, str]]:
    return [(d.code, d.line, d.message) for d in asset.diagnostics if d.severity.value == "error"]


def test_every_real_export_writes_back_byte_for_byte() -> None:
    results = {}
    for path in corpus_files():
        original = path.read_bytes()
        asset = rtglint.load(path)
        written = _written(asset)
        results[path.name] = written == original
        assert differences(rtglint.load(path), rtglint.loads(written)) == []
        if path.name == HAND_EDITED:
            # the hand edit (rtg-in-the-wild.md Q14): a TAB-indented TEXTURE_FILENAME and no
            # blank line after the material, kept as the asset's layout trivia; without
            # them, the writer writes Maya's layout (four spaces, the blank line)
            assert asset.materials[0].layout == {"TEXTURE_FILENAME": LineLayout(indent="\t")}
            assert asset.layout == {"END_MATERIAL_LIST": LineLayout(leading=())}
            before = original.split(b"\r\n")
            canonical = _written(asset, layout=False).split(b"\r\n")
            assert before[27] == b"\tTEXTURE_FILENAME player.bmp"
            assert canonical[27:29] == [b"    TEXTURE_FILENAME player.bmp", b""]
            assert before[:27] == canonical[:27] and before[28:] == canonical[29:]
        else:
            assert asset.layout is None and all(
                section.layout is None for section in asset.sections()), path.name
    assert results == {p.name: True for p in corpus_files()}, results


def test_the_bench_files_of_every_dialect_write_back_byte_for_byte(tmp_path: Path) -> None:
    for path in bench_files(tmp_path / "in"):
        out = tmp_path / "out" / path.name
        out.parent.mkdir(exist_ok=True)
        written = rtglint.write(rtglint.load(path), out)
        assert out.read_bytes() == path.read_bytes(), path.name
        for companion in written[1:]:  # the rtg18 .bin
            assert companion.read_bytes() == (path.parent / companion.name).read_bytes()


def _round_trip(asset: rtglint.Asset, folder: Path, name: str) -> tuple[rtglint.Asset, bytes]:
    """Written and read back: to a file (with its .bin) when the asset came from one, else
    as bytes (as it was read: without a folder, so without a .bin)."""
    if asset.path is None:
        text = _written(asset)
        return rtglint.loads(text, dialect=asset.dialect, profile=asset.profile, strict=False), text
    out = folder / name
    rtglint.write(asset, out)
    back = rtglint.load(out, dialect=asset.dialect, profile=asset.profile, strict=False)
    return back, out.read_bytes()


def _check_round_trip(asset: rtglint.Asset, folder: Path, name: str) -> None:
    back, text = _round_trip(asset, folder, name)
    assert differences(asset, back) == [], name
    if not _errors(asset):
        assert _errors(back) == [], name
    again, text_again = _round_trip(back, folder / "again", name)
    assert text_again == text, f"{name}: the writer's own file does not write back byte for byte"


@pytest.mark.parametrize("path", CLEAN_EXAMPLES, ids=lambda p: p.name)
def test_examples_round_trip(path: Path, tmp_path: Path) -> None:
    (tmp_path / "again").mkdir()
    _check_round_trip(rtglint.load(path), tmp_path, path.name)


def test_corpus_files_are_fixed_points_of_the_writer(tmp_path: Path) -> None:
    (tmp_path / "again").mkdir()
    for path in corpus_files():
        _check_round_trip(rtglint.load(path), tmp_path, path.name)


FIXTURES = clean_fixtures()


@pytest.mark.parametrize(("name", "filename", "data", "dialect", "profile"), FIXTURES, ids=[f[0] for f in FIXTURES])
def test_clean_rule_fixtures_round_trip(name: str, filename: str, data: bytes, dialect: str | None,
                                        profile: str | None, tmp_path: Path) -> None:
    asset = rtglint.loads(data, dialect=dialect, profile=profile, strict=False)
    if _errors(asset):
        pytest.skip(f"{name} passes for its own code but has other errors")
    (tmp_path / "again").mkdir()
    _check_round_trip(asset, tmp_path, filename)


def test_a_value_is_never_rounded_away(tmp_path: Path) -> None:
    asset = rtglint.load(EXAMPLES / "rtg20" / "plane_maya.rtg")
    obj = asset.objects[0]
    obj.vertices[0] = [0.1234567891, -1e-9, 12345678.5]
    obj.vertices[1] = [1 / 3, -0.0, 2.5e6]
    text = _written(asset)
    assert b"  0.1234567891 -0.000000001 12345678.500000\r\n" in text
    assert b"  0.3333333333333333 -0.000000 2500000.000000\r\n" in text
    back = rtglint.loads(text)
    assert np.array_equal(back.objects[0].vertices, obj.vertices)
    assert np.signbit(back.objects[0].vertices[1, 1])


def test_what_is_written_lints_clean_and_newlines_can_be_chosen() -> None:
    asset = rtglint.load(EXAMPLES / "rtg20" / "plane_maya.rtg")
    lf = _written(asset, newline="lf")
    assert b"\r" not in lf and lf.count(b"\n") == _written(asset).count(b"\r\n")
    assert _errors(rtglint.loads(lf)) == []
    crlf = _written(rtglint.load(EXAMPLES / "rtg20" / "robot_poweranimator.rtg"), newline="crlf")
    assert crlf.count(b"\r\n") == crlf.count(b"\n")


def test_profiles_and_dialects_convert_where_they_can() -> None:
    robot = rtglint.load(EXAMPLES / "rtg20" / "robot_poweranimator.rtg")
    maya = rtglint.loads(_written(robot, profile="maya"))
    assert maya.profile == "maya" and maya.header.version == "4.04" and _errors(maya) == []
    assert len(maya.objects) == 2 and maya.animation is not None
    plane = rtglint.load(EXAMPLES / "rtg20" / "plane_maya.rtg")
    plane.materials = []
    plane.objects[0].material = None
    with pytest.raises(rtglint.WriteError, match="2 of its 2 polygons have neither a T texture index nor a colour"):
        _written(plane, dialect="rtg18")
    plane.objects[0].polygons.color = np.array([[255.0, 0.0, 0.0], [0.0, 255.0, 0.0]])
    as18 = rtglint.loads(_written(plane, dialect="rtg18"))
    assert as18.dialect == "rtg18" and _errors(as18) == []
    assert np.array_equal(as18.objects[0].vertices, plane.objects[0].vertices)


@pytest.mark.parametrize(("source", "dialect", "part"), [
    ("rtg20/robot_poweranimator.rtg", "rtg18", "the animation (ANIMATION_LIST, 3 frames) is rtg20 only"),
    ("rtg20/robot_poweranimator.rtg", "rtg18", "the materials (1, MATERIAL_LIST) are rtg20 only"),
    ("rtg18/box_textured.rtg", "rtg20", "the texture table (box_textured.bin, TEXTURE_TABLE) is rtg18 only"),
    ("rtg18/box_textured.rtg", "rtg20", "object 0 (x2y2box) has polygon T texture tails"),
    ("animrtg/xxx_node#24", "rtg20", "the AnimRTG stream (5 lines) can only be written as animrtg"),
    ("rtg20/plane_maya.rtg", "animrtg", "an AnimRTG stream holds only its lines, not objects, materials"),
])
def test_what_a_dialect_cannot_hold_is_refused_and_nothing_is_written(
        source: str, dialect: str, part: str, tmp_path: Path) -> None:
    asset = rtglint.load(EXAMPLES / source)
    target = tmp_path / "out.rtg"
    with pytest.raises(rtglint.WriteError) as caught:
        rtglint.write(asset, target, dialect=dialect)
    assert part in str(caught.value) and part in " ".join(caught.value.parts)
    assert list(tmp_path.iterdir()) == []
    stream = io.BytesIO()
    with pytest.raises(rtglint.WriteError):
        rtglint.write(asset, stream, dialect=dialect)
    assert stream.getvalue() == b""


def test_names_that_are_not_one_word_are_refused(tmp_path: Path) -> None:
    asset = rtglint.load(EXAMPLES / "rtg20" / "plane_maya.rtg")
    asset.objects[0].name = "p Plane"
    asset.materials[0].name = ""
    with pytest.raises(rtglint.WriteError) as caught:
        rtglint.write(asset, tmp_path / "x.rtg")
    assert "object 0 is named 'p Plane'" in str(caught.value)
    assert "material 0 is named ''" in str(caught.value)


def test_a_failed_write_leaves_the_old_file_and_no_temporary(tmp_path: Path) -> None:
    asset = rtglint.load(EXAMPLES / "rtg18" / "box_textured.rtg")
    target = tmp_path / "box.rtg"
    target.write_bytes(b"the old file\n")
    target.chmod(0o640)
    asset.path = None  # its .bin can no longer be read: no pixels to write
    with pytest.raises(rtglint.WriteError, match="texture entry 0 .*no pixels"):
        rtglint.write(asset, target)
    assert target.read_bytes() == b"the old file\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["box.rtg"]
    good = rtglint.load(EXAMPLES / "rtg18" / "box_textured.rtg")
    assert [p.name for p in rtglint.write(good, target)] == ["box.rtg", "box_textured.bin"]
    assert stat.S_IMODE(target.stat().st_mode) == 0o640  # the file's mode is kept
    assert target.read_bytes() == (EXAMPLES / "rtg18" / "box_textured.rtg").read_bytes()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["box.rtg", "box_textured.bin"]


def test_a_bin_named_outside_the_folder_is_not_written(tmp_path: Path) -> None:
    asset = rtglint.load(EXAMPLES / "rtg18" / "box_textured.rtg")
    asset.texture_table.entries[0].pixels = asset.pixels(0)
    asset.texture_table.bin_name = "../escape.bin"
    (tmp_path / "in").mkdir()
    with pytest.raises(rtglint.WriteError, match="cannot be written beside"):
        rtglint.write(asset, tmp_path / "in" / "box.rtg")
    assert list((tmp_path / "in").iterdir()) == [] and not (tmp_path / "escape.bin").exists()


def test_an_asset_built_from_nothing_writes_in_each_dialect(tmp_path: Path) -> None:
    corners = np.array([[x, y, z] for z in (0, 1) for y in (0, 1) for x in (0, 1)], dtype=float)
    faces = [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]]
    uv = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=float)
    for dialect, profile in (("rtg20", "maya"), ("rtg20", "poweranimator"), ("rtg18", None)):
        asset = rtglint.Asset(dialect=dialect, profile=profile)
        polygons = rtglint.Polygons.from_lists(faces, t=[[0, 1, 2, 3]] * 6)
        cube = rtglint.RtgObject("cube", vertices=corners, texcoords=uv, polygons=polygons)
        asset.objects.append(cube)
        if dialect == "rtg20":
            asset.materials.append(rtglint.Material.make("skin", texture_name="file1", texture_file="skin.bmp"))
            cube.material = 0
        else:
            asset.header.date = "Tue Aug 15 21:58:15 1995"  # the .bin header says it too
            polygons.texture = np.zeros(6, dtype=np.int64)
            image = np.zeros((2, 2, 4), dtype=np.uint8)
            image[..., 0] = 255
            asset.texture_table = rtglint.TextureTable(
                "cube.bin", [rtglint.TextureEntry(2, 2, "x2y2skin", pixels=image)], header_bytes=64)
        out = tmp_path / dialect / (profile or "") / "cube.rtg"
        out.parent.mkdir(parents=True)
        rtglint.write(asset, out)
        back = rtglint.load(out)
        assert back.dialect == dialect and back.profile == profile
        assert [d.code for d in back.diagnostics if d.severity.value in ("error", "warning")] == []
        assert np.array_equal(back.objects[0].vertices, corners)
        assert back.objects[0].polygons.v.lists() == faces
        assert back.objects[0].triangles().shape == (12, 3)
        if dialect == "rtg18":
            assert np.array_equal(back.pixels(0), image)


def test_lint_of_an_asset_is_the_lint_of_what_it_writes() -> None:
    asset = rtglint.load(EXAMPLES / "rtg20" / "plane_maya.rtg")
    asset.objects[0].polygons.v.indices[0] = 9  # out of range
    report = rtglint.lint(asset)
    assert [d.code for d in report.files[0].diagnostics] == ["RTG301"]
    assert report.files[0].path == str(EXAMPLES / "rtg20" / "plane_maya.rtg")
    assert report.exit_code() == 1


# --- layout trivia ---------------------------------------------------------------------------

def _player() -> bytes:
    """player.rtg, edited by hand after export (skipped with a reason without the corpus)."""
    return next(p for p in corpus_files() if p.name == HAND_EDITED).read_bytes()


def test_a_hand_edited_file_keeps_its_white_space_and_an_edit_its_own_lines() -> None:
    data = _player()
    asset = rtglint.loads(data)
    material = asset.materials[0]
    material.name = "skin"  # an edited value: the line keeps its layout (none to keep here)
    material.diffuse[:] = [0.5, 0.25, 1.0]
    asset.objects[0].name = asset.hierarchy.nodes[0].name = "body"
    asset.materials.append(rtglint.Material.make("eyes", texture_file="eyes.bmp"))  # made in Python
    written = _written(asset)
    lines = written.split(b"\r\n")
    assert lines[20] == b"    NAME skin" and lines[22] == b"    DIFFUSE 0.500000 0.250000 1.000000"
    assert lines[27] == b"\tTEXTURE_FILENAME player.bmp"  # kept: the line is still written
    # Maya's layout for the material added (the blank line after the hand-edited material too:
    # it is the MATERIAL line's), and no blank line before END_MATERIAL_LIST (the file's)
    assert lines[28:39] == [b"", b"    MATERIAL 1", b"    NAME eyes", b"    AMBIENT 0.000000 0.000000 0.000000",
                            b"    DIFFUSE 0.800000 0.800000 0.800000", b"    SPECULAR 0.000000 0.000000 0.000000",
                            b"    EMMISION 0.000000 0.000000 0.000000", b"    SHININESS 0.000000",
                            b"    TRANSPARENCY 0.000000", b"    TEXTURE_FILENAME eyes.bmp", b"END_MATERIAL_LIST"]
    back = rtglint.loads(written)
    assert _errors(back) == [] and back.materials[1].texture_file == "eyes.bmp"
    assert differences(asset, back) == []
    material.texture_files = []  # the TAB-indented line is no longer written: nothing of it is
    assert b"\tTEXTURE_FILENAME" not in _written(asset) and b"\t" not in _written(asset)


def test_a_layout_applies_only_where_the_asset_is_written_as_it_was_read() -> None:
    data = _player()
    asset = rtglint.loads(data)
    canonical = _written(asset, layout=False)
    assert canonical != data and b"\t" not in canonical
    assert rtglint.loads(canonical).layout is None  # Maya's own layout: nothing to keep
    assert b"\t" not in _written(asset, profile="poweranimator")  # another exporter's layout
    asset.reset_layout()
    assert all(section.layout is None for section in asset.sections()) and _written(asset) == canonical


def test_a_layout_that_is_not_white_space_is_refused(tmp_path: Path) -> None:
    asset = rtglint.load(EXAMPLES / "rtg20" / "plane_maya.rtg")
    asset.objects[0].layout = {"VERTEX": LineLayout(indent="x")}
    with pytest.raises(rtglint.WriteError, match="object 0's layout of 'VERTEX' holds more than spaces and TABs"):
        rtglint.write(asset, tmp_path / "x.rtg")
    assert list(tmp_path.iterdir()) == []


def test_every_kind_of_section_keeps_its_lines() -> None:
    """A TAB before, two spaces inside, spaces after, and a blank line before a line of each
    kind of section, in a file of each dialect: all kept, each in its own section."""
    robot = (EXAMPLES / "rtg20" / "robot_poweranimator.rtg").read_bytes()
    cases = {
        "plane_maya.rtg": ((EXAMPLES / "rtg20" / "plane_maya.rtg").read_bytes(),
                           ["HEADER_VERSION", "OUTPUT_LOCAL", "MATERIAL_LIST", "SHININESS", "0 P",
                            "END_HIERARCHY_LIST", "NORMAL", "OBJECT_END"]),
        "robot_poweranimator.rtg": (robot, ["NUMBER_OF_OBJECTS", "NAME", "FILENAME", "HIERARCHY_LIST", "1 P arm",
                                            "tran: 1.0000", "ANIMATION_LIST", "FRAME 2", "OBJECT arm",
                                            "OBJECT_END arm", "END_ANIMATION_LIST"]),
        "robot as Maya writes it": (_written(rtglint.loads(robot), profile="maya"),
                                    ["0 G robot", "1 P arm", "scal:", "FRAME 3", "OBJECT arm", "rPiv:"]),
        "box_textured.rtg": ((EXAMPLES / "rtg18" / "box_textured.rtg").read_bytes(),
                             ["OUTPUT_HIERARCHY", "TEXTURE_MODE", "TEXTURE_TABLE", "0 RGBA", "END_TEXTURE_TABLE",
                              "POLYGON"]),
    }
    for name, (original, starts) in cases.items():
        newline = b"\r\n" if b"\r\n" in original else b"\n"
        lines = original.split(newline)
        edited = list(lines)
        for start in starts:
            k = next(i for i, line in enumerate(lines) if line.strip().startswith(start.encode()))
            words = lines[k].split()
            edited[k] = b" \t" + newline + b"\t" + b"  ".join(words) + b"  "  # and a blank line before it
        data = newline.join(edited)
        asset = rtglint.loads(data, strict=False)
        assert _errors(asset) == [], name
        assert _written(asset) == data, name
        kept = sum(len(section.layout or {}) for section in asset.sections())
        assert kept >= len(starts), name
        assert differences(asset, rtglint.loads(original, strict=False)) == [], name


def test_a_big_file_keeps_its_layout_too(tmp_path: Path) -> None:
    """From 1 MiB on, a file is read with its big lists left out of the text (the NORMAL
    list here: 720 KB): the lines after them are read from the file itself."""
    text = generator().maya(6000)
    text = (text.replace("\r\nNORMAL\r\n", "\r\n\r\n\tNORMAL\r\n")
            .replace("\r\nTEXCOORD\r\n", "\r\n  TEXCOORD \r\n")
            .replace("\r\nOBJECT_END\r\n", "\r\n OBJECT_END\r\n")
            .replace("USES_MATERIAL 0 lambert1", "USES_MATERIAL\t0  lambert1"))
    data = text.encode("latin-1") + b" \r\n"
    assert len(data) > 1 << 20
    path = tmp_path / "big.rtg"
    path.write_bytes(data)
    asset = rtglint.load(path)
    assert sorted(asset.objects[0].layout) == ["NORMAL", "OBJECT_END", "TEXCOORD", "USES_MATERIAL"]
    assert asset.layout == {"END_OF_FILE": LineLayout(leading=("", " "))}
    assert _written(asset) == data


def _row_lines(lines: list[bytes]) -> set[int]:
    """The lines of ``lines`` that are rows of a VERTEX, COLOR, NORMAL, TEXCOORD or POLYGON
    list (the layout of rows is not kept: they are written in the profile's)."""
    rows, inside = set(), False
    for k, line in enumerate(lines):
        words = line.split()
        if words and re.fullmatch(rb"[A-Z][A-Z_]+", words[0]):
            inside = words[0] in (b"VERTEX", b"COLOR", b"NORMAL", b"TEXCOORD", b"POLYGON")
        elif inside and words:
            rows.add(k)
    return rows


SPACES = st.sampled_from(["\t", "  ", " \t", "\t\t", "   ", "", " "]).map(str.encode)


@st.composite
def _mutated(draw: st.DrawFn, keyword_lines_only: bool) -> tuple[str, bytes]:
    """An example with its white space changed: indents, gaps between words, trailing
    white space, blank lines (empty, or white space only) added and taken out."""
    path = draw(st.sampled_from(TEXT_EXAMPLES if keyword_lines_only else CLEAN_EXAMPLES))
    data = path.read_bytes()
    newline = b"\r\n" if b"\r\n" in data else b"\n"
    lines = data.split(newline)
    final = lines[-1] == b""
    if final:
        lines.pop()
    for _ in range(draw(st.integers(1, 6))):
        rows = _row_lines(lines) if keyword_lines_only else set()
        k = draw(st.integers(0, len(lines) - (0 if keyword_lines_only else 1)))
        kind = draw(st.sampled_from(["indent", "gap", "trailing", "blank", "unblank"]))
        if k == len(lines) or k in rows:
            if kind != "blank" or k in rows:
                continue
            lines.append(draw(SPACES))  # blank lines at the end of the file
            continue
        line, space = lines[k], draw(SPACES)
        words = line.split()
        if kind == "indent" and words:
            lines[k] = space + line.lstrip(b" \t")
        elif kind == "gap" and len(words) > 1:
            at = draw(st.integers(1, len(words) - 1))
            lead = line[: len(line) - len(line.lstrip(b" \t"))]
            tail = line[len(line.rstrip(b" \t")):]
            lines[k] = lead + b" ".join(words[:at]) + (space or b" ") + b" ".join(words[at:]) + tail
        elif kind == "trailing" and words:
            lines[k] = line.rstrip(b" \t") + space
        elif kind == "blank":
            lines.insert(k, space)  # before line k
        elif kind == "unblank" and not words:
            del lines[k]
    return path.name, newline.join(lines) + (newline if final else b"")


TEXT_EXAMPLES = [p for p in CLEAN_EXAMPLES if p.suffix == ".rtg"]  # not the AnimRTG streams: rows only


@settings(max_examples=150, deadline=None, derandomize=True, database=None,
          suppress_health_check=[HealthCheck.too_slow])
@given(case=_mutated(keyword_lines_only=True))
def test_white_space_changed_around_keyword_lines_writes_back_byte_for_byte(case: tuple[str, bytes]) -> None:
    name, data = case
    asset = rtglint.loads(data, strict=False)
    written = _written(asset)
    assert written == data, name
    if not _errors(rtglint.loads((EXAMPLES / _folder(name) / name).read_bytes(), strict=False)):
        assert _errors(asset) == [], name


@settings(max_examples=150, deadline=None, derandomize=True, database=None,
          suppress_health_check=[HealthCheck.too_slow])
@given(case=_mutated(keyword_lines_only=False))
def test_white_space_changed_anywhere_reads_back_the_same_and_lints_clean(case: tuple[str, bytes]) -> None:
    name, data = case
    asset = rtglint.loads(data, strict=False)
    written = _written(asset)
    back = rtglint.loads(written, dialect=asset.dialect, profile=asset.profile, strict=False)
    assert differences(asset, back) == [], name
    if not _errors(asset):
        assert _errors(back) == [], name
    assert _written(back) == written, f"{name}: the writer's own file does not write back byte for byte"


def _folder(name: str) -> str:
    return next(p.parent.name for p in CLEAN_EXAMPLES if p.name == name)


def test_lines_read_forward_are_the_source_lines() -> None:
    """The cursor the layout reader finds lines with gives each line as SourceText does,
    whatever the order they are asked for in (far ahead, back, past the end)."""
    from rtglint.reading.source import SourceText
    from rtglint.writing.trivia import TextLines

    rng = np.random.default_rng(5)
    rows = "".join(f"  {k} {k * 0.5:.6f} {'x' * (k % 7)}\r\n" for k in range(30000))  # 700 KB
    for text in ("", "a", "a\n", "a\r\n\r\nb", "\n\n", "x\n" * 3000 + "y  \r\nz", rows, rows + "end"):
        source, lines = SourceText(text), TextLines(text)
        count = source.line_count
        asked = [int(k) for k in rng.integers(1, count + 3, 300)] + list(range(1, min(count, 4000) + 2))
        asked += [int(k) for k in np.sort(rng.integers(1, count + 3, 300))]  # forward, far apart
        for line in asked:
            assert lines.line_text(line) == source.line_text(line), (text[:20], line)


# --- the bulk text is the scalar text ---------------------------------------------------------

def _awkward(rng: np.random.Generator, count: int) -> np.ndarray:
    pool = np.concatenate([np.round(rng.uniform(-1e4, 1e4, count), 6), rng.uniform(-2, 2, count // 4),
                           [0.0, -0.0, 1e7, -9999999.5, np.nan, np.inf, -np.inf, 1e-9, 123456.1234567]])
    return rng.choice(pool, count)


@pytest.mark.parametrize("decimals", [4, 6])
@pytest.mark.parametrize("counters", [False, True])
def test_bulk_list_lines_are_the_scalar_lines(decimals: int, counters: bool) -> None:
    rng = np.random.default_rng(decimals + counters)
    for width in (2, 3):
        values = _awkward(rng, 3000 * width).reshape(-1, width)
        values[::7] = np.round(values[::7], 2)  # chunks with and without misfits
        options = dict(decimals=decimals, indent="  ", counters=counters, gap="   ", newline="\r\n")
        bulk = b"".join(rows.list_lines(values, **options)).decode()
        assert bulk == rows.slow_list(values, 0, **options)
    colors = np.round(rng.uniform(0, 300, (500, 4)))
    colors[::3, 3] = np.nan  # rows of three
    colors[::5, 1] = 0.5
    options = dict(decimals=decimals, indent="", counters=counters, gap=" ", newline="\n", colors=True)
    assert b"".join(rows.list_lines(colors, **options)).decode() == rows.slow_list(colors, 0, **options)


@pytest.mark.parametrize("maya", [False, True])
def test_bulk_polygon_lines_are_the_scalar_lines(maya: bool) -> None:
    rng = np.random.default_rng(int(maya))
    counts = rng.integers(0, 9, 2000)
    v = [list(rng.integers(0, 10**9 if k % 97 == 0 else 5000, c)) for k, c in enumerate(counts)]
    polygons = rtglint.Polygons.from_lists(v, n=[x[::-1] for x in v], t=v)
    if not maya:
        polygons.normal = _awkward(rng, 6000).reshape(-1, 3)
        polygons.normal[::4] = np.nan
        polygons.texture = rng.integers(-1, 4, 2000)
        polygons.color = np.round(rng.uniform(0, 255, (2000, 3)))
        polygons.color[polygons.texture >= 0] = np.nan
    options = dict(decimals=6 if maya else 4, counters=not maya, num_verts=not maya, trailing_space=maya,
                   newline="\r\n" if maya else "\n")
    bulk = b"".join(rows.polygon_lines(polygons, **options)).decode()
    assert bulk == rows.slow_polygons(polygons, 0, len(polygons), **options)


def test_fixed_text_reads_back_exactly() -> None:
    rng = np.random.default_rng(3)
    for value in _awkward(rng, 2000).tolist():
        text = fixed_text(value, 6)
        assert "e" not in text
        assert float(text) == value or value != value


# --- the command ------------------------------------------------------------------------------

def _run(*args: str, stdin: bytes | None = None, cwd: Path | None = None) -> subprocess.CompletedProcess[bytes]:
    return subprocess.run([sys.executable, "-m", "rtglint", *args], input=stdin, capture_output=True,
                          env=ENV, timeout=120, cwd=cwd)


def test_the_command_writes_a_dump_and_a_file(tmp_path: Path) -> None:
    plane = EXAMPLES / "rtg20" / "plane_maya.rtg"
    dump = tmp_path / "plane.json"
    assert _run("dump", str(plane), "-o", str(dump)).returncode == 0
    done = _run("write", str(dump), "-o", str(tmp_path / "plane.rtg"))
    assert done.returncode == 0, done.stderr
    assert (tmp_path / "plane.rtg").read_bytes() == plane.read_bytes()
    converted = _run("write", str(plane), "-o", "-", "--profile", "poweranimator", "--newline", "lf")
    assert converted.returncode == 0 and converted.stdout.startswith(b"HEADER_TITLE Alias|Wavefront")
    assert b"\r" not in converted.stdout
    piped = _run("write", "-", "-o", "-", stdin=dump.read_bytes())
    assert piped.stdout == plane.read_bytes()


@pytest.mark.parametrize(("content", "message"), [
    (b'{"schemaVersion": "1"}', "is a required property"),
    (b"{not json", "not JSON"),
    (json.dumps({"schemaVersion": "7"}).encode(), "schema version 1"),
])
def test_the_command_refuses_a_bad_dump_in_one_line(content: bytes, message: str, tmp_path: Path) -> None:
    bad = tmp_path / "bad.json"
    bad.write_bytes(content)
    done = _run("write", str(bad), "-o", str(tmp_path / "out.rtg"))
    assert done.returncode == 2 and done.stdout == b""
    err = done.stderr.decode()
    assert err.count("\n") == 1 and message in err and "Traceback" not in err
    assert not (tmp_path / "out.rtg").exists()


def test_the_command_refuses_what_the_dialect_cannot_hold(tmp_path: Path) -> None:
    done = _run("write", str(EXAMPLES / "rtg20" / "robot_poweranimator.rtg"), "-o", str(tmp_path / "r.rtg"),
                "--dialect", "rtg18")
    assert done.returncode == 2 and b"the animation (ANIMATION_LIST, 3 frames) is rtg20 only" in done.stderr
    assert list(tmp_path.iterdir()) == []
