"""Rules over the joined tables of many objects (``rtglint/model/joined.py``) report what
they report object by object.

Every input is linted twice: as rtglint lints it (small lists decoded together, per-row
rules over joined tables) and with every object on its own (no list decoded with another,
every object a joined table of its own). The diagnostics must be the same, field by field. Inputs:
files of many objects with a defect of every per-row rule spread over them, the examples,
the corpus, and the fuzzing campaign's mutations.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from equivalence import GROUPS, check_group
from hypothesis import given
from test_fuzz_properties import DIALECTS, campaign, mutated_documents

from rtglint.config.options import LintOptions
from rtglint.engine.file import lint_bytes
from rtglint.model import joined
from rtglint.model.document import Document, RowCut
from rtglint.model.rows import PolygonList, RowTable
from rtglint.parse.rows import routes
from rtglint.reading.dialect import Dialect

_GOOD = b"VERTEX\n0 0 0\n1 0 0\n0 1 0\nNORMAL\n0 0 1\n0 0 1\n0 0 1\nPOLYGON\n3 v 0 1 2 n 0 1 2\n"
# one defect of each per-row rule, each in an object of its own
_DEFECTS = (
    b"VERTEX\n0 0 0\n1 0 0\n0 1 0\nNORMAL\n0 0 1\n0 0 1\n0 0 1\nPOLYGON\n4 v 0 1 1 2 n 0 1 1 2\n",  # RTG601
    b"VERTEX\n0 0 0\n1 0 0\nNORMAL\n0 0 1\n0 0 1\nPOLYGON\n2 v 0 1 n 0 1\n",  # RTG602
    b"VERTEX\n0 0 0\n1 0 0\n0 1 0\nNORMAL\n0 0 2\n0 0 1\n0 0 0\nPOLYGON\n3 v 0 1 2 n 0 1 2\n",  # RTG603
    b"VERTEX\n0 nan 0\n1 0 0\n0 1 inf\nNORMAL\n0 0 1\n0 0 1\n0 0 1\nPOLYGON\n3 v 0 1 2 n 0 1 2\n",  # RTG604
    b"VERTEX\n0 0 0\n1 0 0\n0 1 0\n5 5 5\nNORMAL\n0 0 1\n0 0 1\n0 0 1\nPOLYGON\n3 v 0 1 2 n 0 1 2\n",  # RTG605
    b"VERTEX\n0 0 0\n1 0 0\n0 1 0\nCOLOR\n300 0 0\n0 -1 0\n0 0 0\nNORMAL\n0 0 1\n0 0 1\n0 0 1\n"
    b"POLYGON\n3 v 0 1 2 n 0 1 2\n",  # RTG607
    b"VERTEX\n0 0 0\n1 0 0\n0 1 0\nNORMAL\n0 0 1\n0 0 1\n0 0 1\nPOLYGON\n4 v 0 1 2 n 0 1 2\n",  # RTG208
    b"VERTEX\n0 0 0\n1 0 0\n0 1 0\nNORMAL\n0 0 1\n0 0 1\n0 0 1\nPOLYGON\n3 v 0 1 7 n 0 -1 9\n",  # RTG301/302
    b"VERTEX\n0 0 0\n1 0 0\n0 1 0\nNORMAL\n0 0 1\n0 0 1\n0 0 1\nPOLYGON\n3 v 0 1 2\n3 v 0 2 1\n",  # RTG404
    b"VERTEX\n0 0 0 0\n1 1 0 0\n0 1 0\nNORMAL\n0 0 1\n0 0 1\n0 0 1\nPOLYGON\n3 v 0 1 2 n 0 1 2\n",  # RTG405
    b"VERTEX\n0 0 0\n1 0 x\n0 1 0\nNORMAL\n0 0 1\n0 0 1\n0 0 1\nPOLYGON\n3 v 0 1 2 n 0 1 2\n",  # RTG101
)


def many_objects(counters: bool, count: int = 240) -> bytes:
    """``count`` objects, every 7th with a defect (in turn), the others clean."""
    head = (b"HEADER_TITLE t\nHEADER_VERSION v1.0\nNUMBER_OF_OBJECTS %d\nOUTPUT_VERT_NORMS on\n"
            b"SHOW_INDEX_COUNTERS %s\n" % (count, b"on" if counters else b"off"))
    bodies = []
    for k in range(count):
        body = _DEFECTS[(k // 7) % len(_DEFECTS)] if k % 7 == 3 else _GOOD
        if counters:
            body = b"\n".join(b"%d %s" % (i, row) if row[:1].isdigit() or row[:1] == b"v" else row
                              for i, row in _numbered(body.split(b"\n")))
            if k % 11 == 5:  # RTG307: a counter out of sequence
                body = body.replace(b"VERTEX\n0 0 0 0\n1 ", b"VERTEX\n0 0 0 0\n4 ", 1)
            if k % 13 == 6:  # RTG405: a row without its counter
                body = body.replace(b"NORMAL\n0 0 0 1\n", b"NORMAL\n0 0 1\n", 1)
        bodies.append(b"OBJECT_START o%d v3 n3 p1\n%sOBJECT_END o%d\n" % (k, body, k))
    return head + b"".join(bodies)


def _numbered(rows: list[bytes]) -> list[tuple[int, bytes]]:
    out, i = [], 0
    for row in rows:
        if row[:1].isalpha() and row[:1] != b"v":
            i = 0
            out.append((0, row))
        else:
            out.append((i, row))
            i += 1
    return out


def _lint(data: bytes, dialect: Dialect | None) -> list[str]:
    result = lint_bytes(data, "x.rtg", LintOptions(dialect=dialect))
    return sorted(repr(d) for d in result.diagnostics)


def assert_same_lint(data: bytes, dialect: Dialect | None = None) -> list[str]:
    together = _lint(data, dialect)
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(routes, "gatherable", lambda pieces, source: False)
        patch.setattr(joined, "ALONE_ROWS", 1)
        alone = _lint(data, dialect)
    assert together == alone
    return together


@pytest.mark.parametrize("counters", [False, True])
def test_many_objects_with_defects(counters):
    found = assert_same_lint(many_objects(counters), Dialect.RTG20)
    codes = {d.split("code=")[1][1:7] for d in found}
    assert {"RTG601", "RTG602", "RTG603", "RTG604", "RTG605", "RTG607", "RTG208", "RTG301",
            "RTG302", "RTG404", "RTG101"} <= codes, codes
    if counters:
        assert {"RTG405", "RTG307"} <= codes, codes


def _built(data: bytes) -> Document:
    from rtglint.parse.builder import parse_document
    from rtglint.reading.decode import decode

    source = decode(data, "x.rtg").source
    assert source is not None
    return parse_document(source, Dialect.RTG20, None)


def test_the_builders_joined_tables_are_the_rules_joined_tables():
    """The fast path is taken: the builder's joined tables are what the rules check."""
    doc = _built(many_objects(False))
    vertex = joined.joined_rows(doc, "vertex")
    together = doc.decoded_together["vertex"]
    assert all(made is built for made, built in zip(vertex, together, strict=False)) and together
    assert len(vertex) < len(doc.objects) // 4  # the lists with bad rows are split off
    assert sorted(o.index for table in vertex for o in table.objects) == [o.index for o in doc.objects]


def test_what_the_checks_derive_is_made_once_into_named_fields():
    doc = _built(many_objects(False))
    derived = doc.derived
    assert derived.joined_polygons is None and not derived.joined_rows and derived.skipped_lines is None
    polygons = joined.joined_polygons(doc)
    assert derived.joined_polygons is polygons and joined.joined_polygons(doc) is polygons
    normal = joined.joined_rows(doc, "normal")
    assert derived.joined_rows == {"normal": normal} and joined.joined_rows(doc, "normal") is normal
    assert all(isinstance(table.rows, PolygonList) for table in polygons)
    assert all(isinstance(table.rows, RowTable) for table in normal)


def test_a_list_decoded_together_is_cut_out_once_and_its_section_does_not_change():
    doc = _built(many_objects(False))
    listed = next(obj.vertex for obj in doc.objects
                  if obj.vertex is not None and isinstance(obj.vertex.table, RowCut))
    cut = listed.table
    assert isinstance(cut, RowCut) and cut._rows is None  # nothing cut while building
    before = hash(listed)
    rows = listed.rows
    assert listed.rows is rows and listed.table is cut  # the cut is kept by the RowCut
    assert hash(listed) == before and len(rows) == listed.count == len(cut)
    assert np.array_equal(rows.values, cut.whole.values[cut.start:cut.stop], equal_nan=True)
    with pytest.raises(dataclasses.FrozenInstanceError):
        listed.table = rows  # type: ignore[misc]


@pytest.mark.parametrize("group", GROUPS)
def test_known_inputs(group):
    check_group(group, assert_same_lint)


@campaign(300)
@given(data=mutated_documents(), dialect=DIALECTS)
def test_mutated_documents(data, dialect):
    assert_same_lint(data, dialect)


@pytest.mark.parametrize("counters", [False, True])
def test_geometry_in_small_chunks_reports_the_same(counters):
    """RTG601/605/608, RTG603 and RTG307 take big lists a chunk at a time: with chunks of 2
    rows or indices (every polygon across a boundary) the findings are the same."""
    from rtglint.rules import geometry, references

    data = many_objects(counters)
    whole = _lint(data, Dialect.RTG20)
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(geometry, "_CHUNK", 2)
        patch.setattr(geometry, "_SORT_CHUNK", 2)
        patch.setattr(references, "_COUNTER_CHUNK", 2)
        chunked = _lint(data, Dialect.RTG20)
    assert chunked == whole
    assert any("RTG601" in d for d in whole) and any("RTG603" in d for d in whole)
    assert not counters or any("RTG307" in d for d in whole)
