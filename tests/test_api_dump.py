"""The Asset as JSON: ``rtglint dump``, ``rtglint.dump``/``dumps`` and ``load_dump``.

Every dump validates against ``schemas/document.schema.json`` (JSON Schema 2020-12, a
description on every property); a dump read back holds exactly the same content; a bad
dump is a ``LoadError`` whose one-line message names the place.
"""

from __future__ import annotations

import io
import json
import os
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from asset_inputs import EXAMPLE_FILES, EXAMPLES, ROOT, bench_files, corpus_files
from jsonschema import Draft202012Validator

import rtglint
from rtglint.asset.compare import differences

SCHEMA_PATH = ROOT / "schemas" / "document.schema.json"
SCHEMA = json.loads(SCHEMA_PATH.read_text(encoding="utf-8"))
VALIDATOR = Draft202012Validator(SCHEMA)
PLANE = EXAMPLES / "rtg20" / "plane_maya.rtg"
ENV = {**os.environ, "PYTHONPATH": str(ROOT)}


def _valid(document: dict[str, Any], what: str) -> None:
    errors = sorted(VALIDATOR.iter_errors(document), key=lambda e: list(map(str, e.absolute_path)))
    assert not errors, f"{what}: {errors[0].message} at /{'/'.join(map(str, errors[0].absolute_path))}"


def _check(path: Path) -> None:
    asset = rtglint.load(path, strict=False)
    for options in ({}, {"arrays": False}, {"spans": True}, {"layout": True, "spans": True}):
        _valid(json.loads(rtglint.dumps(asset, **options)), f"{path.name} {options}")
    back = rtglint.load_dump(rtglint.dumps(asset, spans=True))
    assert differences(asset, back) == [], path.name
    kept = rtglint.load_dump(rtglint.dumps(asset, layout=True))
    assert [s.layout for s in kept.sections()] == [s.layout for s in asset.sections()], path.name


def test_the_schema_is_a_2020_12_schema_with_a_description_on_every_property() -> None:
    Draft202012Validator.check_schema(SCHEMA)
    assert SCHEMA["$schema"] == "https://json-schema.org/draft/2020-12/schema"
    missing: list[str] = []

    def walk(node: Any, where: str) -> None:
        if isinstance(node, dict):
            for name, value in node.get("properties", {}).items():
                if not (isinstance(value, dict) and value.get("description")):
                    missing.append(f"{where}/properties/{name}")
            for key, value in node.items():
                walk(value, f"{where}/{key}")
        elif isinstance(node, list):
            for k, value in enumerate(node):
                walk(value, f"{where}/{k}")

    walk(SCHEMA, "#")
    assert not missing, missing
    for name, definition in SCHEMA["$defs"].items():
        assert definition.get("description"), name


@pytest.mark.parametrize("path", EXAMPLE_FILES, ids=lambda p: p.name)
def test_every_example_validates_and_reads_back(path: Path) -> None:
    _check(path)


def test_every_corpus_file_validates_and_reads_back() -> None:
    for path in corpus_files():
        _check(path)


def test_every_bench_dialect_validates_and_reads_back(tmp_path: Path) -> None:
    files = bench_files(tmp_path)
    assert {p.name.split("_")[0] for p in files} == {"maya", "pa20", "rtg18", "anim"}
    for path in files:
        _check(path)


def test_the_acceptance_line_passes() -> None:
    """`rtglint dump examples/rtg20/plane_maya.rtg | python -m jsonschema schemas/document.schema.json`,
    through the jsonschema API, and as the shell pipeline where jsonschema still has its CLI."""
    done = subprocess.run([sys.executable, "-m", "rtglint", "dump", "examples/rtg20/plane_maya.rtg"],
                          cwd=ROOT, capture_output=True, text=True, env=ENV, timeout=120)
    assert done.returncode == 0, done.stderr
    _valid(json.loads(done.stdout), "plane_maya.rtg")
    import importlib.util

    if importlib.util.find_spec("jsonschema.cli") is None:  # deprecated, due to go
        return
    pipeline = (f'"{sys.executable}" -m rtglint dump examples/rtg20/plane_maya.rtg | '
                f'"{sys.executable}" -W ignore -m jsonschema schemas/document.schema.json')
    shell = subprocess.run(["bash", "-o", "pipefail", "-c", pipeline], cwd=ROOT, capture_output=True,
                           text=True, env=ENV, timeout=120)
    assert shell.returncode == 0, shell.stderr


def test_the_dump_says_what_the_file_says() -> None:
    document = rtglint.dump(rtglint.load(PLANE), spans=True)
    obj = document["objects"][0]
    assert obj["name"] == "pPlane1" and obj["vertexCount"] == 4 and obj["vertices"][2] == [1.0, 1.0, 0.0]
    assert obj["polygons"]["v"] == {"indexCount": 6, "offsets": [0, 3, 6], "indices": [0, 1, 2, 0, 2, 3]}
    assert obj["span"] == {"line": 35, "column": 1, "endLine": 35, "endColumn": 13}
    assert document["materials"][0]["diffuse"] == [0.8, 0.8, 0.8]
    assert document["hierarchy"]["nodes"][0]["world"][0] == [1.0, 0.0, 0.0, 0.0]
    assert document["newline"] == "crlf" and document["profile"] == "maya"
    bare = rtglint.dump(rtglint.load(PLANE), arrays=False)
    assert "vertices" not in bare["objects"][0] and bare["objects"][0]["normalCount"] == 6
    assert "span" not in bare["objects"][0] and bare["arrays"] is False


def test_nan_and_infinity_are_null_and_strings_and_read_back() -> None:
    asset = rtglint.load(PLANE)
    obj = asset.objects[0]
    obj.vertices[0] = [np.nan, np.inf, -np.inf]
    document = rtglint.dump(asset)
    assert document["objects"][0]["vertices"][0] == [None, "inf", "-inf"]
    text = rtglint.dumps(asset)
    assert "NaN" not in text and "Infinity" not in text
    back = rtglint.load_dump(text)
    assert differences(asset, back) == []


def test_a_dump_file_and_bytes_read_back(tmp_path: Path) -> None:
    asset = rtglint.load(EXAMPLES / "rtg18" / "box_textured.rtg")
    out = tmp_path / "box.json"
    out.write_text(rtglint.dumps(asset), encoding="utf-8")
    for source in (out, str(out), out.read_bytes()):
        back = rtglint.load_dump(source)
        assert differences(asset, back) == []
    # the pixels travel in the dump: the copy needs no .bin
    assert back.texture_table.entries[0].pixels is not None
    assert np.array_equal(back.pixels(0), asset.pixels(0))


@pytest.mark.parametrize(("change", "message"), [
    (lambda d: d.update(schemaVersion="9"), "schema version 1"),
    (lambda d: d.update(dialect="rtg99"), "/dialect: 'rtg99' is not one of"),
    (lambda d: d["objects"][0].pop("polygons"), "/objects/0: 'polygons' is a required property"),
    (lambda d: d["objects"][0].update(vertices=[[0.0, 1.0]]), "/objects/0/vertices: expected rows of 3 numbers"),
    (lambda d: d["objects"][0].update(vertices=[["x", 0.0, 1.0]]), "/objects/0/vertices: expected numbers"),
    (lambda d: d["objects"][0]["polygons"]["v"].update(indices=[0.5]), "/objects/0/polygons/v/indices: expected a list of integers"),
    (lambda d: d["objects"][0]["polygons"]["v"].update(offsets=[0, 3]), "/objects/0/polygons/v/offsets: expected offsets"),
    (lambda d: d["hierarchy"]["nodes"][0].update(parent=3), "/hierarchy/nodes/0/parent: 3 is not a node before"),
    (lambda d: d.update(arrays=False), "without arrays"),
])
def test_a_bad_dump_is_a_load_error_naming_the_place(change: Any, message: str) -> None:
    document = rtglint.dump(rtglint.load(PLANE))
    change(document)
    with pytest.raises(rtglint.LoadError) as caught:
        rtglint.load_dump(document)
    assert message in str(caught.value) and "\n" not in str(caught.value)


def _written(asset: rtglint.Asset) -> bytes:
    out = io.BytesIO()
    rtglint.write(asset, out)
    return out.getvalue()


def test_a_dump_with_its_layout_writes_the_file_back_byte_for_byte() -> None:
    edited = PLANE.read_bytes().replace(b"    NAME lambert2\r\n", b"\tNAME  lambert2 \r\n\r\n")
    files = {path.name: path.read_bytes() for path in corpus_files()} | {"edited plane": edited}
    for name, data in files.items():
        asset = rtglint.loads(data)
        document = rtglint.dump(asset, layout=True)
        _valid(document, name)
        assert rtglint.dump(asset)["objects"][0].keys() == document["objects"][0].keys() - {"layout"}
        assert _written(rtglint.load_dump(json.dumps(document))) == data, name
    document = rtglint.dump(rtglint.loads(edited), layout=True)
    assert document["materials"][0]["layout"] == {"NAME": {"indent": "\t", "gaps": ["  "], "trailing": " "},
                                                  "AMBIENT": {"leading": [""]}}
    assert document["layout"] is None and document["objects"][0]["layout"] is None
    assert _written(rtglint.load_dump(rtglint.dumps(rtglint.loads(edited)))) == PLANE.read_bytes()


@pytest.mark.parametrize(("layout", "message"), [
    ({"NAME": {"indent": "x"}}, "/materials/0/layout/NAME/indent: 'x' does not match"),
    ({"NAME": {"leading": ["", "a"]}}, "/materials/0/layout/NAME/leading/1: 'a' does not match"),
    ({"NAME": {"margin": " "}}, "/materials/0/layout/NAME: Additional properties are not allowed"),
    ({"NAME": " "}, "/materials/0/layout/NAME: ' ' is not of type 'object'"),
])
def test_a_layout_that_is_not_white_space_is_a_load_error(layout: dict[str, Any], message: str) -> None:
    document = rtglint.dump(rtglint.load(PLANE), layout=True)
    document["materials"][0]["layout"] = layout
    with pytest.raises(rtglint.LoadError) as caught:
        rtglint.load_dump(document)
    assert message in str(caught.value), str(caught.value)


def test_the_commands_keep_a_layout_through_a_dump(tmp_path: Path) -> None:
    edited = tmp_path / "edited.rtg"
    edited.write_bytes(PLANE.read_bytes().replace(b"OBJECT_END\r\n", b"  OBJECT_END\t\r\n"))
    dump = tmp_path / "edited.json"
    for args in (["dump", "--layout", str(edited), "-o", str(dump)],
                 ["write", str(dump), "-o", str(tmp_path / "back.rtg")],
                 ["write", str(edited), "-o", str(tmp_path / "direct.rtg")],
                 ["write", "--canonical", str(edited), "-o", str(tmp_path / "canonical.rtg")]):
        done = subprocess.run([sys.executable, "-m", "rtglint", *args], capture_output=True, text=True, env=ENV,
                              timeout=120)
        assert done.returncode == 0, done.stderr
    assert (tmp_path / "back.rtg").read_bytes() == edited.read_bytes()
    assert (tmp_path / "direct.rtg").read_bytes() == edited.read_bytes()
    assert (tmp_path / "canonical.rtg").read_bytes() == PLANE.read_bytes()


@pytest.mark.parametrize("text", [b"not json", b"[1, 2]", b"{}"])
def test_what_is_not_a_dump_is_a_load_error(text: bytes) -> None:
    with pytest.raises(rtglint.LoadError):
        rtglint.load_dump(text)


def test_the_command_writes_to_a_file_and_refuses_unreliable_input(tmp_path: Path) -> None:
    out = tmp_path / "plane.json"
    done = subprocess.run([sys.executable, "-m", "rtglint", "dump", str(PLANE), "-o", str(out), "--spans"],
                          capture_output=True, text=True, env=ENV, timeout=120)
    assert done.returncode == 0 and done.stdout == "", done.stderr
    _valid(json.loads(out.read_text(encoding="utf-8")), "plane.json")
    broken = EXAMPLES / "rtg20" / "broken_maya.rtg"
    refused = subprocess.run([sys.executable, "-m", "rtglint", "dump", str(broken)], capture_output=True,
                             text=True, env=ENV, timeout=120)
    assert refused.returncode == 2 and refused.stdout == ""
    assert refused.stderr.count("\n") == 1 and "RTG104" in refused.stderr and "Traceback" not in refused.stderr
    lenient = subprocess.run([sys.executable, "-m", "rtglint", "dump", "--lenient", str(broken)],
                             capture_output=True, text=True, env=ENV, timeout=120)
    assert lenient.returncode == 0
    codes = [d["code"] for d in json.loads(lenient.stdout)["diagnostics"]]
    assert "RTG104" in codes and "RTG202" in codes


def test_the_command_reads_standard_input() -> None:
    done = subprocess.run([sys.executable, "-m", "rtglint", "dump", "--no-arrays", "-"], input=PLANE.read_bytes(),
                          capture_output=True, env=ENV, timeout=120)
    assert done.returncode == 0
    assert json.loads(done.stdout)["objects"][0]["vertexCount"] == 4

