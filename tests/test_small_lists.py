"""Small lists decoded together (``rtglint/parse/rows/gathered.py``) give each list the table
it gets alone, and the same issues.

Every input is built twice: as rtglint builds it (small lists of one kind decoded in one
bulk call, then cut back per list) and with every list decoded on its own. The documents
must be equal field by field, every array with its dtype, shape and values.
"""

from __future__ import annotations

import dataclasses

import pytest
from equivalence import GROUPS, check_group
from hypothesis import given
from test_blocks import same_document
from test_fuzz_properties import DIALECTS, campaign, mutated_documents

from rtglint.model.document import Document
from rtglint.parse import builder as document
from rtglint.parse.rows import routes
from rtglint.reading.decode import decode
from rtglint.reading.dialect import Dialect, sniff_dialect, sniff_profile
from rtglint.reading.findings import Issue


def _build(data: bytes, dialect: Dialect | None) -> Document | None:
    source = decode(data, "x.rtg").source
    if source is None:
        return None
    dialect = dialect or sniff_dialect(source.text) or Dialect.RTG20
    return document.parse_document(source, dialect, sniff_profile(source.text, dialect))


def _issue_key(issue: Issue) -> tuple[int, int, str, str]:
    return issue.finding.span.line, issue.finding.span.column, issue.code, repr(issue.finding.args)


def _sorted_issues(doc: Document) -> Document:
    key = _issue_key
    return dataclasses.replace(doc, issues=tuple(sorted(doc.issues, key=key)))


def assert_same_document(data: bytes, dialect: Dialect | None = None) -> None:
    together = _build(data, dialect)
    saved = routes.gatherable
    routes.gatherable = lambda pieces, source: False  # type: ignore[assignment]
    try:
        alone = _build(data, dialect)
    finally:
        routes.gatherable = saved  # type: ignore[assignment]
    if together is None or alone is None:
        assert together is alone
        return
    # the issues of lists decoded later are reported later: the report sorts them anyway
    same_document(_sorted_issues(together), _sorted_issues(alone))


@pytest.mark.parametrize("group", GROUPS)
def test_known_inputs(group):
    check_group(group, assert_same_document)


@campaign(400)
@given(data=mutated_documents(), dialect=DIALECTS)
def test_mutated_documents(data, dialect):
    assert_same_document(data, dialect)


def _objects(bodies: list[bytes], counters: str = "off") -> bytes:
    pre = (b"HEADER_TITLE t\nHEADER_VERSION v1.0\nNUMBER_OF_OBJECTS %d\nSHOW_INDEX_COUNTERS %s\n"
           % (len(bodies), counters.encode()))
    return pre + b"".join(b"OBJECT_START o%d\n%sOBJECT_END o%d\n" % (k, body, k) for k, body in enumerate(bodies))


def test_one_bad_row_among_many_lists():
    good = b"VERTEX\n0 0 0\n\n1 0 0\n  0 1 0\nPOLYGON\n3 v 0 1 2\n"
    bad = b"VERTEX\n0 0 0\n1 x 0\n0 1 0\nPOLYGON\n3 v 0 1 q\n"
    assert_same_document(_objects([good] * 37 + [bad] + [good] * 20))


def test_counters_rgba_and_ngons_among_many_lists():
    body = (b"VERTEX\n0 0 0 0\n1 1 0 0\n2 0 1 0\n3 1 1 0\nCOLOR\n0 255 0 0\n1 0 255 0 255\n"
            b"NORMAL\n0 0 0 1\nTEXCOORD\n0 0.5 0.5\nPOLYGON\n0 4 v 0 1 3 2 n 0 0 0 0 t 0 0 0 0\n")
    assert_same_document(_objects([body] * 25, counters="on"))


def _medium_body(rows: int, odd: bytes = b"") -> bytes:
    """An object with lists of a few KB: above the row-by-row path's size, gathered still."""
    vertex = b"".join(b"%d.500000 %d.250000 -0.125000\n" % (k, k % 7) for k in range(rows))
    texcoord = b"".join(b"0.%06d 0.500000\n" % k for k in range(rows))
    polygon = b"".join(b"3 v %d %d %d t %d %d %d\n" % (k, k + 1, k + 2, k, k + 1, k + 2) for k in range(rows - 2))
    return b"VERTEX\n" + vertex + odd + b"TEXCOORD\n" + texcoord + b"POLYGON\n" + polygon


def test_lists_of_a_few_kilobytes_keep_the_dtype_they_get_alone():
    from rtglint.support import tuning

    body = _medium_body(120)
    assert tuning.SMALL < body.index(b"TEXCOORD") < tuning.GATHER_BELOW  # the VERTEX list: gathered, not small
    data = _objects([body] * 30 + [_medium_body(20)] * 5)
    assert_same_document(data)
    doc = _build(data, None)
    assert doc is not None
    assert doc.objects[0].vertex is not None and doc.objects[0].vertex.rows.values.dtype.name == "float32"
    assert doc.objects[-1].vertex is not None and doc.objects[-1].vertex.rows.values.dtype.name == "float64"


def test_a_value_float32_cannot_hold_among_gathered_lists():
    big = _medium_body(120, odd=b"1e39 0.000000 0.000000\n")
    data = _objects([_medium_body(120)] * 20 + [big] + [_medium_body(120)] * 20)
    assert_same_document(data)
    doc = _build(data, None)
    assert doc is not None
    dtypes = [obj.vertex.rows.values.dtype.name for obj in doc.objects if obj.vertex is not None]
    assert dtypes == ["float32"] * 20 + ["float64"] + ["float32"] * 20


def test_the_lists_of_a_kind_are_joined_in_blocks_of_at_most_joined_characters(monkeypatch):
    from rtglint.support import tuning

    body = (b"VERTEX\n0 0 0\n1 0 0\n0 1 0\nNORMAL\n0 0 1\n0 0 1\n0 0 1\n"
            b"POLYGON\n3 v 0 1 2 n 0 1 2\n")
    bad = b"VERTEX\n0 0 0\n1 x 0\n0 1 0\nPOLYGON\n3 v 0 1 q\n"
    data = _objects([body] * 40 + [bad] + [body] * 40)
    whole = _build(data, None)
    monkeypatch.setattr(tuning, "JOINED", 100)  # a few lists a block
    assert_same_document(data)
    doc = _build(data, None)
    assert doc is not None and whole is not None
    same_document(_sorted_issues(doc), _sorted_issues(whole))
    blocks = doc.decoded_together["vertex"]
    assert len(blocks) > 10  # (with the default, one block holds them all)
    assert len(whole.decoded_together["vertex"]) < 10
    assert max(len(block.objects) for block in blocks) == 100 // len(b"0 0 0\n1 0 0\n0 1 0\n")
