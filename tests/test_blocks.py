"""Objects and sections read whole (``rtglint/parse/whole_sections.py``) give exactly the document of the grammar.

Every input is parsed twice: as rtglint parses it (objects of the common shape read in one
OBJECT_BLOCK token, the preamble, material lists and hierarchy lists in one token each) and
token by token through the LALR parser. The documents must be the
same field by field (every word with its span, every array with its dtype and values), the
trees around the objects the same, and the issues the same. Inputs: the examples, the real corpus (when ``../shared`` is there), every
rule fixture, generated files of every dialect and the fuzzing campaign's mutations.
"""

from __future__ import annotations

import dataclasses
import functools

import numpy as np
import pytest
from equivalence import CORPUS, EXAMPLES, GROUPS, check_group
from hypothesis import given
from lark import Token, Tree
from test_fuzz_properties import DIALECTS, campaign, mutated_documents

from rtglint.parse import builder as document
from rtglint.parse import recovery
from rtglint.parse.grammars import parser
from rtglint.parse.lark_hooks import ReadToken
from rtglint.parse.whole_sections import BLOCK, SECTION_BLOCKS, SectionText
from rtglint.reading.decode import decode
from rtglint.reading.dialect import Dialect, sniff_dialect, sniff_profile
from rtglint.reading.source import SourceText


def same_document(a: object, b: object, where: str = "document") -> None:
    """``a`` and ``b`` are equal: dataclasses field by field, arrays by kind of dtype (an
    index may be int32 from the bulk decoder and int64 from the row-by-row one), shape and
    values (NaN equal to NaN)."""
    assert type(a) is type(b), f"{where}: {type(a).__name__} != {type(b).__name__}"
    if isinstance(a, np.ndarray):
        assert isinstance(b, np.ndarray)
        assert a.dtype.kind == b.dtype.kind and a.shape == b.shape, f"{where}: {a.dtype}{a.shape} != {b.dtype}{b.shape}"
        assert np.array_equal(a, b, equal_nan=a.dtype.kind == "f"), f"{where}: {a} != {b}"
    elif isinstance(a, SourceText):
        assert a.text == b.text  # type: ignore[attr-defined]
    elif dataclasses.is_dataclass(a):
        for f in dataclasses.fields(a):
            if not f.compare:
                continue
            name = "rows" if f.name == "table" and hasattr(a, "rows") else f.name  # a list's rows, cut or not
            same_document(getattr(a, name), getattr(b, name), f"{where}.{name}")
    elif isinstance(a, (tuple, list)):
        assert len(a) == len(b), f"{where}: {len(a)} != {len(b)}"  # type: ignore[arg-type]
        for k, (x, y) in enumerate(zip(a, b, strict=True)):  # type: ignore[call-overload]
            same_document(x, y, f"{where}[{k}]")
    elif isinstance(a, dict):
        assert a.keys() == b.keys(), where  # type: ignore[attr-defined]
        for key in a:
            same_document(a[key], b[key], f"{where}[{key!r}]")  # type: ignore[index]
    elif isinstance(a, float) and a != a:
        assert b != b, f"{where}: nan != {b!r}"
    else:
        assert a == b, f"{where}: {a!r} != {b!r}"


_SECTIONS = ("preamble", "material_list", "hierarchy_list")


def _outline(node: object) -> object:
    """The tree around the objects: rule names, tokens with their places, "object" for each
    run of objects and the rule of each section that may be read whole."""
    if isinstance(node, Tree):
        if str(node.data) == "object_section":
            return "object"
        if str(node.data) in _SECTIONS:
            return ("section", str(node.data))
        children: list[object] = []
        for child in node.children:  # a run of objects is one token when read whole
            shape = _outline(child)
            if not (shape == "object" and children and children[-1] == "object"):
                children.append(shape)
        return (str(node.data), children)
    assert isinstance(node, Token)
    if node.type == BLOCK:
        return "object"
    if node.type in SECTION_BLOCKS:
        return ("section", node.read.kind)  # type: ignore[attr-defined]
    return (node.type, str(node), node.start_pos, node.line, node.column, node.end_line,
            node.end_column, node.end_pos)


def _read_whole(node: object) -> int:
    """The objects read whole in a tree (those its OBJECT_BLOCK tokens carry)."""
    if isinstance(node, Tree):
        return sum(_read_whole(child) for child in node.children)
    return len(node.read) if isinstance(node, ReadToken) and node.type == BLOCK else 0


def _sections_read_whole(node: object) -> list[str]:
    """The sections read whole in a tree, by rule."""
    if isinstance(node, Tree):
        return [kind for child in node.children for kind in _sections_read_whole(child)]
    return [node.read.kind] if isinstance(node, ReadToken) and isinstance(node.read, SectionText) else []


def _parse(data: bytes, dialect: Dialect | None, whole: bool) -> tuple[object, object, int]:
    source = decode(data, "x.rtg").source
    if source is None:  # binary: nothing is parsed
        return None, [], 0
    dialect = dialect or sniff_dialect(source.text) or Dialect.RTG20
    profile = sniff_profile(source.text, dialect)
    parse_text = functools.partial(recovery.parse_text, objects_whole=whole)
    result = parse_text(source, dialect)
    saved = document.parse_text
    document.parse_text = parse_text  # type: ignore[assignment]
    try:
        doc = document.parse_document(source, dialect, profile)
    finally:
        document.parse_text = saved  # type: ignore[assignment]
    read_whole = sum(_read_whole(tree) for tree in result.trees)
    if not whole:
        assert not read_whole and not any(_sections_read_whole(tree) for tree in result.trees)
    return doc, [_outline(tree) for tree in result.trees], read_whole


def assert_same_parse(data: bytes, dialect: Dialect | None = None) -> int:
    whole_doc, whole_outline, read_whole = _parse(data, dialect, whole=True)
    doc, outline, _ = _parse(data, dialect, whole=False)
    assert whole_outline == outline
    same_document(whole_doc, doc)
    return read_whole


@pytest.mark.parametrize("group", GROUPS)
def test_known_inputs(group):
    check_group(group, assert_same_parse)


def test_the_examples_are_read_whole():
    """The fast path is taken: every object of a clean example is read whole."""
    read = sum(assert_same_parse(p.read_bytes()) for p in EXAMPLES)
    objects = sum(p.read_bytes().count(b"OBJECT_START") for p in EXAMPLES)
    assert objects and read == objects


@pytest.mark.skipif(not CORPUS.is_dir(), reason="../shared/corpus is not beside the project")
def test_the_real_corpus_is_read_whole():
    """Every object, the preamble, the material list and the hierarchy list of each export."""
    for path in sorted(CORPUS.glob("*.rtg")):
        data = path.read_bytes()
        assert assert_same_parse(data) == data.count(b"OBJECT_START"), path.name
        source = decode(data, path.name).source
        assert source is not None
        trees = recovery.parse_text(source, Dialect.RTG20).trees
        assert [kind for tree in trees for kind in _sections_read_whole(tree)] == [
            "preamble", "material_list", "hierarchy_list"], path.name


@campaign(400)
@given(data=mutated_documents(), dialect=DIALECTS)
def test_mutated_documents(data, dialect):
    assert_same_parse(data, dialect)


def test_objects_that_are_not_of_the_common_shape_are_read_token_by_token():
    pre = (b"HEADER_TITLE t\nHEADER_VERSION v1.0\nNUMBER_OF_OBJECTS 3\nSHOW_INDEX_COUNTERS off\n")
    odd = (b"OBJECT_START a v3 p1 x2\nVERTEX\n0 0 0\n1 0 0\n0 1 0\nPOLYGON\n3 v 0 1 2\nOBJECT_END a\n"
           b"OBJECT_START b v3 p1\nNORMAL local\n0 0 1\nOBJECT_END b\n"
           b"OBJECT_START c v3\nVERTEX\n0 0 0\n")
    assert assert_same_parse(pre + odd, Dialect.RTG20) == 0


def test_objects_are_read_whole_only_in_a_parse_that_asks():
    """A parse with Lark's own ``parse`` (the parsers are shared) reads token by token."""
    source = decode(next(p for p in EXAMPLES if p.suffix == ".rtg").read_bytes(), "x.rtg").source
    assert source is not None
    dialect = sniff_dialect(source.text) or Dialect.RTG20
    assert _read_whole(recovery.parse_text(source, dialect).trees[0])  # taught once: it reads whole
    assert not _read_whole(parser(dialect).parse(source.text, start="start"))
