"""Objects read whole (``rtglint/parse/blocks.py``) give exactly the parse of the grammar.

Every input is parsed twice: as rtglint parses it (objects of the common shape read in one
OBJECT_BLOCK token, their subtree kept aside) and token by token through the LALR parser.
The trees must be the same, node for node and token for token with every position, and the
issues the same. Inputs: the examples, the real corpus (when ``../shared`` is there), every
rule fixture, generated files of every dialect and the fuzzing campaign's mutations.
"""

from __future__ import annotations

import contextlib
import tomllib
from collections.abc import Iterator
from pathlib import Path

import pytest
from hypothesis import given
from lark import Token, Tree
from test_fuzz_properties import DIALECTS, SEEDS, campaign, mutated_documents

from rtglint.dialect import Dialect, sniff_dialect
from rtglint.parse import blocks, recovery
from rtglint.parse.blocks import BLOCK
from rtglint.reading import decode

ROOT = Path(__file__).resolve().parents[1]
CORPUS = ROOT.parent / "shared" / "corpus" / "maya"


def _shape(node: object, kept: dict[int, Tree]) -> object:
    """A comparable form of a subtree, with OBJECT_BLOCK tokens replaced by their subtree."""
    if isinstance(node, Tree):
        return (str(node.data), [_shape(child, kept) for child in node.children])
    assert isinstance(node, Token)
    if node.type == BLOCK:
        return _shape(kept[node.start_pos or 0], kept)
    return (node.type, str(node), node.start_pos, node.line, node.column, node.end_line,
            node.end_column, node.end_pos)


def _parse(data: bytes, dialect: Dialect | None, whole: bool) -> tuple[object, object, int]:
    source = decode(data, "x.rtg").source
    if source is None:  # binary: nothing is parsed
        return [], [], 0
    dialect = dialect or sniff_dialect(source.text) or Dialect.RTG20
    if whole:
        result = recovery.parse_text(source, dialect)
    else:
        saved = recovery.collecting
        recovery.collecting = _token_by_token  # type: ignore[assignment]
        try:
            result = recovery.parse_text(source, dialect)
        finally:
            recovery.collecting = saved  # type: ignore[assignment]
        assert not result.blocks
    trees = [_shape(tree, result.blocks) for tree in result.trees]
    issues = [(i.code, i.finding.span, sorted(map(str, i.finding.args.items()))) for i in result.issues]
    return trees, issues, len(result.blocks)


@contextlib.contextmanager
def _token_by_token() -> Iterator[dict[int, Tree]]:
    yield {}  # the lexer is not told to read objects whole


def assert_same_parse(data: bytes, dialect: Dialect | None = None) -> int:
    whole_trees, whole_issues, read_whole = _parse(data, dialect, whole=True)
    trees, issues, _ = _parse(data, dialect, whole=False)
    assert whole_trees == trees
    assert whole_issues == issues
    return read_whole


def _fixture_texts() -> Iterator[tuple[str, str]]:
    for path in sorted((ROOT / "tests" / "fixtures" / "rules").glob("*.toml")):
        cases = tomllib.loads(path.read_text(encoding="utf-8"))
        for name, case in cases.items():
            if isinstance(case, dict):
                for key in ("source", "text", "input"):
                    if isinstance(case.get(key), str):
                        yield f"{path.stem}/{name}", case[key]
            elif isinstance(case, list):
                for k, item in enumerate(case):
                    if isinstance(item, dict):
                        for key in ("source", "text", "input"):
                            if isinstance(item.get(key), str):
                                yield f"{path.stem}/{name}/{k}", item[key]


EXAMPLES = sorted(p for p in (ROOT / "examples").rglob("*") if p.suffix in (".rtg", ".anim"))
FIXTURES = list(_fixture_texts())


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.name)
def test_examples(path):
    assert_same_parse(path.read_bytes())


def test_the_examples_are_read_whole():
    """The fast path is taken: every object of a clean example is one OBJECT_BLOCK."""
    read = sum(assert_same_parse(p.read_bytes()) for p in EXAMPLES)
    objects = sum(p.read_bytes().count(b"OBJECT_START") for p in EXAMPLES)
    assert objects and read == objects


@pytest.mark.skipif(not CORPUS.is_dir(), reason="../shared/corpus is not beside the project")
def test_real_corpus():
    files = sorted(CORPUS.glob("*.rtg"))
    assert files
    for path in files:
        data = path.read_bytes()
        assert assert_same_parse(data) == data.count(b"OBJECT_START"), path.name


def test_rule_fixtures():
    assert FIXTURES
    for name, text in FIXTURES:
        for dialect in (None, Dialect.RTG18, Dialect.RTG20):
            try:
                assert_same_parse(text.encode("latin-1", "replace"), dialect)
            except AssertionError as error:
                raise AssertionError(f"{name} ({dialect})") from error


@pytest.mark.parametrize("index", range(len(SEEDS)))
def test_generated_seeds(index):
    assert_same_parse(SEEDS[index])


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


def test_blocks_are_only_read_during_a_parse():
    assert blocks._BLOCKS.get() is None
