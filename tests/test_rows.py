"""The bulk row decoders: the vectorised fast path gives exactly what the row-by-row path
gives, chunking changes nothing, and bad rows keep their place."""

from __future__ import annotations

import dataclasses
import random

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from rtglint.model.rows import PolygonList, RowTable
from rtglint.parse.grammars import row_pattern
from rtglint.parse.rows import pieces, polygons, routes, vectors
from rtglint.parse.rows.pieces import RowBlock, RowCheck, RowForm, RowPiece
from rtglint.reading.dialect import Dialect
from rtglint.reading.findings import Issue
from rtglint.reading.source import SourceText
from rtglint.support import tuning


def _check(text: str, tag: str, terminal: str, dialect: Dialect = Dialect.RTG20) -> tuple[RowCheck, list[Issue]]:
    issues: list[Issue] = []
    return RowCheck(tag, row_pattern(dialect, terminal), dialect, SourceText(text), issues.append), issues


def _form(counters: bool, dtype: type[np.floating] = np.float64, width: int = 3) -> RowForm:
    return RowForm(width, width, counters, dtype, Dialect.RTG20)


def _polygon_form(counters: bool, dialect: Dialect = Dialect.RTG20) -> RowForm:
    return RowForm(0, 0, counters, np.float64, dialect)


def _vectors(piece: RowPiece, counters: bool, dtype: type[np.floating] = np.float64) -> RowTable | None:
    """A block of VERTEX rows by the bulk decoders, in the routes' order."""
    return routes.decode_block("VERTEX", piece, _form(counters, dtype))  # type: ignore[return-value]


def _polygons(piece: RowPiece, counters: bool, dialect: Dialect) -> PolygonList | None:
    """A block of POLYGON rows by the bulk decoders, in the routes' order."""
    return routes.decode_block("POLYGON", piece, _polygon_form(counters, dialect))  # type: ignore[return-value]


def decode_rows(pieces: list[RowPiece], width: int, *, counters_on: bool, check: RowCheck) -> RowTable:
    assert width == 3
    return routes.decode_list("VERTEX", pieces, check, counters_on=counters_on)  # type: ignore[return-value]


def decode_polygons(pieces: list[RowPiece], *, counters_on: bool, check: RowCheck) -> PolygonList:
    return routes.decode_list("POLYGON", pieces, check, counters_on=counters_on)  # type: ignore[return-value]


def _equal(a: object, b: object) -> None:
    for field in dataclasses.fields(a):  # type: ignore[arg-type]
        left, right = getattr(a, field.name), getattr(b, field.name)
        if dataclasses.is_dataclass(left):
            _equal(left, right)
        else:
            assert np.array_equal(np.asarray(left), np.asarray(right), equal_nan=True), field.name


VERTICES = "".join(f"  {i * 0.5:f} {-i:f} {i % 7}.25\n" + ("\n" if i % 13 == 0 else "") for i in range(400))
COUNTED = "".join(f"{i}   {i * 0.5:f} {-i:f} 1e-3\n" for i in range(300))
MAYA_POLYGONS = "".join(
    (f"v {i} {i + 1} {i + 2} n {3 * i} {3 * i + 1} {3 * i + 2} t {i} {i + 1} {i + 2} \n" if i % 5 else
     f"v {i} {i + 1} {i + 2} {i + 3} {i + 4} n 0 1 2 3 4 t 0 1 2 3 4\n") for i in range(500))
PA_POLYGONS = "".join(f"{i} 3 v 0 1 2 N 0.0 0.0 1.0\n" for i in range(200))
RTG18_POLYGONS = "".join(
    (f"{i} 4 v 0 1 2 3 t 0 1 2 3 N 0.0 1.0 0.0 T {i % 3}\n" if i % 2 else
     f"{i} 3 v 0 1 2 RGB {i % 256} 0 255\n") for i in range(300))


@pytest.mark.parametrize("block, counters", [(VERTICES, False), (COUNTED, True)])
def test_numeric_fast_path_equals_row_by_row(block: str, counters: bool) -> None:
    check, issues = _check(block, "VERTEX", "VEC3_ROW")
    fast = _vectors(RowPiece(block, 10), counters)
    assert fast is not None
    slow = vectors.rows_one_by_one([RowPiece(block, 10)], _form(counters), check)
    _equal(fast, slow)
    assert not issues


@pytest.mark.parametrize("block, counters, dialect", [
    (MAYA_POLYGONS, False, Dialect.RTG20), (PA_POLYGONS, True, Dialect.RTG20),
    (RTG18_POLYGONS, True, Dialect.RTG18)])
def test_polygon_fast_path_equals_row_by_row(block: str, counters: bool, dialect: Dialect) -> None:
    check, issues = _check(block, "POLYGON", "POLYGON_ROW", dialect)
    fast = _polygons(RowPiece(block, 3), counters, dialect)
    assert fast is not None
    slow = polygons.polygons_one_by_one([RowPiece(block, 3)], _polygon_form(counters, check.dialect), check)
    _equal(fast, slow)
    assert not issues


@pytest.mark.parametrize("row", [
    "v 0 - 1 2", "v 0 + 1 2", "v -0 +1 2", "v 0 1 2-3", "v 0 1 --2", "v 0 1 99999999999999999999",
    "v 0 1 2147483648", "v 0 1 -2147483648", "v 007 1 2", "3 v 0 1 2 n - 0 1", "v 0 1 2 t +"])
def test_integer_polygons_decode_as_row_by_row(row: str) -> None:
    """Polygons without N or C tails are read with the integer parser; a lone sign, a sign
    inside a number or a value past 32 bits must not be read differently from the slow path."""
    block = MAYA_POLYGONS[:400] + row + "\n" + MAYA_POLYGONS[400:800]
    block = block[: block.rfind("\n") + 1]
    check, issues = _check(block, "POLYGON", "POLYGON_ROW")
    slow = polygons.polygons_one_by_one([RowPiece(block, 3)], _polygon_form(False, check.dialect), check)
    fast = _polygons(RowPiece(block, 3), False, Dialect.RTG20)
    if issues:
        assert fast is None  # the slow path reports the row
    else:
        assert fast is not None
        _equal(fast, slow)


def test_small_lists_take_the_row_by_row_path_with_the_same_result(monkeypatch: pytest.MonkeyPatch) -> None:
    block = MAYA_POLYGONS[:900]
    block = block[: block.rfind("\n") + 1]
    check, _ = _check(block, "POLYGON", "POLYGON_ROW")
    small = decode_polygons([RowPiece(block, 1)], counters_on=False, check=check)
    monkeypatch.setattr(tuning, "SMALL", 0)
    _equal(decode_polygons([RowPiece(block, 1)], counters_on=False, check=check), small)


def test_chunking_changes_nothing(monkeypatch: pytest.MonkeyPatch) -> None:
    text = "\n\n" + VERTICES
    piece = RowPiece(text, 5, False, 2, len(text))
    check, _ = _check(text, "VERTEX", "VEC3_ROW")
    whole = decode_rows([piece], 3, counters_on=False, check=check)
    polygons_piece = RowPiece(MAYA_POLYGONS, 1)
    pcheck, _ = _check(MAYA_POLYGONS, "POLYGON", "POLYGON_ROW")
    polygons = decode_polygons([polygons_piece], counters_on=False, check=pcheck)
    monkeypatch.setattr(tuning, "CHUNK", 97)
    assert len(list(pieces.chunks([piece]))) > 10
    _equal(decode_rows([piece], 3, counters_on=False, check=check), whole)
    _equal(decode_polygons([polygons_piece], counters_on=False, check=pcheck), polygons)


def test_a_bad_row_keeps_its_place_and_is_reported() -> None:
    block = "  0 0 0\n  1 x 1\n  2 2 2\n"
    check, issues = _check(block, "VERTEX", "VEC3_ROW")
    table: RowTable = decode_rows([RowPiece(block, 20)], 3, counters_on=False, check=check)
    assert table.valid.tolist() == [True, False, True]
    assert table.lines.tolist() == [20, 21, 22]
    assert table.values[2].tolist() == [2.0, 2.0, 2.0]
    assert [(i.code, i.finding.span.line) for i in issues] == [("RTG101", 21)]


def test_polygon_tails_in_rtg20_are_rtg407_at_the_tail() -> None:
    block = "3 v 0 1 2 T 0\n3 v 0 1 2\n"
    check, issues = _check(block, "POLYGON", "POLYGON_ROW")
    table: PolygonList = decode_polygons([RowPiece(block, 1)], counters_on=False, check=check)
    assert table.valid.tolist() == [False, True]
    assert [(i.code, i.finding.span.line, i.finding.span.column) for i in issues] == [("RTG407", 1, 11)]


@pytest.mark.parametrize("raw", [b"", b"\n", b"1 2 3\n", b"1 2 3", b"  1 2\r\n\r\n3\n\n", b"\t1\t 2 \n 3", b"1 2\n\n"])
def test_tokens_per_line_counts_what_a_scan_finds(raw: bytes) -> None:
    from rtglint.parse.rows import block_tokens

    lines = raw.split(b"\n")
    if raw.endswith(b"\n") or not raw:  # no line after the last newline, none in nothing
        lines.pop()
    assert block_tokens.tokens_per_line(raw).tolist() == [len(line.split()) for line in lines]


def _record(monkeypatch: pytest.MonkeyPatch, module: object, name: str) -> list[bool]:
    """From now on, whether each call of ``module.<name>`` decoded its block (not None)."""
    taken: list[bool] = []
    real = getattr(module, name)

    def recorded(*args):  # type: ignore[no-untyped-def]
        result = real(*args)
        taken.append(result is not None)
        return result

    monkeypatch.setattr(module, name, recorded)
    return taken


def _polygons_three_ways(monkeypatch: pytest.MonkeyPatch, block: str, path: str, counters: bool,
                         dialect: Dialect) -> list[bool]:
    """The block by ``path`` (a marker path of ``polygons``), by the token path and row by row:
    the marker path gives what the token path gives (or leaves the block to it), and the
    row-by-row path agrees. Whether the marker path decoded the block, each time."""
    taken = _record(monkeypatch, polygons, path)
    fast = _polygons(RowPiece(block, 3), counters, dialect)
    assert taken, f"{path} was not tried"
    monkeypatch.setattr(polygons, path, lambda *args: None)
    general = _polygons(RowPiece(block, 3), counters, dialect)
    check, _ = _check(block, "POLYGON", "POLYGON_ROW", dialect)
    slow = polygons.polygons_one_by_one([RowPiece(block, 3)], _polygon_form(counters, check.dialect), check)
    if general is None:
        assert fast is None
    else:
        assert fast is not None
        _equal(fast, general)
        _equal(fast, slow)
    return taken


PLAIN_ROWS = [
    "v 0 1 2", "3 v 0 1 2", "7 3 v 0 1 2", "1 2 3 v 0 1 2", "v 0 1 2 n 0 1 2 t 0 1 2", "v 0 1 2 t 0 1 2",
    "v 0 1 2 t 0 1 2 n 0 1 2", "v 0 1 2 v 3", "n 0 1 2", "v", "v 0 1 n", "0 1 2", "v0 1 2", "vv 1 2",
    "v 1 2n", "", "   \t", "v 0 1 2\r", "v 0 1 2147483648", "v 0 1 99999999999999999999", "v 00 01 2",
    "\tv\t0 1 2 ", "v 0 1 2 n t 4", "2 v 0 1 2 n 0 1 2 t 0 1 2"]


@pytest.mark.parametrize("counters", [False, True])
@pytest.mark.parametrize("row", PLAIN_ROWS)
@pytest.mark.parametrize("final_newline", [True, False])
def test_plain_polygon_blocks_decode_as_the_token_path(monkeypatch: pytest.MonkeyPatch, row: str,
                                                       counters: bool, final_newline: bool) -> None:
    """Blocks of digits and v/n/t only take the marker path (where the tag-led path does
    not: here it never does); it must give what the token path gives (or leave the block
    to it), and the row-by-row path agrees with both."""
    monkeypatch.setattr(polygons, "_tag_led_polygons", lambda *args: None)
    lines = MAYA_POLYGONS.split("\n")
    block = "\n".join(lines[:8] + [row] + lines[8:16] + [row]) + ("\n" if final_newline else "")
    taken = _polygons_three_ways(monkeypatch, block, "_plain_polygons", counters, Dialect.RTG20)
    if row in ("v 0 1 2", "3 v 0 1 2", "v 0 1 2 n 0 1 2 t 0 1 2", "", "v 0 1 2\r", "\tv\t0 1 2 "):
        assert taken == [True]  # the common rows do not fall back


@pytest.mark.parametrize("row", ["0 3 v 0 1 2n N 0.0 0.0 1.0", "0 3 v 0 1 2 N 0.0 0.0 1.0t", "0 3n v 0 1 2",
                                 "0 3 v 0 1 2 N 0.0 0.0 1.0"])
def test_a_tag_letter_glued_to_a_number_is_left_to_the_row_by_row_path(row: str) -> None:
    """Regression: "2n" lost its letter in the bulk parse and passed as 2."""
    block = "\n".join(PA_POLYGONS.split("\n")[:5] + [row] + PA_POLYGONS.split("\n")[5:])
    check, issues = _check(block, "POLYGON", "POLYGON_ROW")
    slow = polygons.polygons_one_by_one([RowPiece(block, 3)], _polygon_form(True, check.dialect), check)
    fast = _polygons(RowPiece(block, 3), True, Dialect.RTG20)
    if issues:
        assert fast is None
    else:
        assert fast is not None
        _equal(fast, slow)


_FLOATS = st.floats(min_value=-1e6, max_value=1e6, allow_nan=False, allow_infinity=False)


@settings(max_examples=300, deadline=None)
@given(st.lists(_FLOATS, min_size=1, max_size=60), st.integers(min_value=1, max_value=9),
       st.sampled_from(["\n", "\r\n"]), st.sampled_from(["", "  ", "\t"]))
def test_fixed_point_numbers_are_strtods_to_the_bit(values: list[float], decimals: int, end: str,
                                                    indent: str) -> None:
    rows_of_three = [values[k : k + 3] for k in range(0, len(values), 3)]
    raw = "".join(indent + " ".join(f"{v:.{decimals}f}" for v in row) + end for row in rows_of_three).encode()
    count = len(raw.split())
    parsed = vectors._fixed_point(raw, count)
    assert parsed is not None
    assert parsed.tobytes() == np.fromstring(raw, dtype=np.float64, sep=" ").tobytes()


@settings(max_examples=500, deadline=None)
@given(st.text(alphabet="0123456789.-+eE \n", min_size=1, max_size=80))
def test_fixed_point_takes_only_what_strtod_reads_alike(text: str) -> None:
    raw = (text + "\n").encode()
    parsed = vectors._fixed_point(raw, len(raw.split()))
    if parsed is not None:
        assert parsed.tobytes() == np.fromstring(raw, dtype=np.float64, sep=" ").tobytes()


def test_a_value_too_large_for_float32_keeps_its_block_float64_without_a_warning() -> None:
    """Regression: the narrowing cast printed 'RuntimeWarning: overflow' on stderr."""
    import warnings

    block = "".join(f"  {i}.5 0.0 1.0\n" for i in range(100)) + "  1e39 0.0 0.0\n"
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        table = _vectors(RowPiece(block, 1), False, np.float32)
    assert table is not None and table.values.dtype == np.float64 and table.values[100, 0] == 1e39


def test_index_counters_past_float32_precision_stay_exact() -> None:
    """Regression: counters were read from the values narrowed to float32, so 16777217
    came out as 16777216 (and RTG307 saw the sequence broken: an error on a good file)."""
    block = "".join(f"{16_777_200 + i} {i}.5 0.0 1.0\n" for i in range(100))
    table = _vectors(RowPiece(block, 1), True, np.float32)
    assert table is not None
    assert table.counters.tolist() == [16_777_200 + i for i in range(100)]
    assert table.values.dtype == np.float32


@pytest.mark.parametrize("row", ["5 1.0 2.0 3.0", "1.0 1.0 2.0 3.0", "1e3 1.0 2.0 3.0", "2147483648 1.0 2.0 3.0",
                                 "-5 1.0 2.0 3.0", "+5 1.0 2.0 3.0", "   7 1.0 2.0 3.0", "\t8 1.0 2.0 3.0",
                                 "1234567890123 1.0 2.0 3.0", "- 1.0 2.0 3.0", "007 1.0 2.0 3.0",
                                 "5 1.0 2.0", "5 1.0 2.0 3.0 4.0", "5 1e39 2.0 3.0"])
@pytest.mark.parametrize("final_newline", [True, False])
def test_counted_rows_decode_as_the_token_path(monkeypatch: pytest.MonkeyPatch, row: str,
                                               final_newline: bool) -> None:
    """Rows of a counter and three numbers take the tokens-per-line path; it must give what
    the token path gives (or leave the block to it), and the row-by-row path agrees."""
    lines = COUNTED.split("\n")[:-1]
    block = "\n".join(lines[:40] + [row] + lines[40:80]) + ("\n" if final_newline else "")
    taken = _record(monkeypatch, vectors, "_counted_rows")
    fast = _vectors(RowPiece(block, 10), True, np.float32)
    wide = _vectors(RowPiece(block, 10), True, np.float64)  # as the row-by-row path keeps
    monkeypatch.setattr(vectors, "_full_rows", lambda *args, **kwargs: None)
    general = _vectors(RowPiece(block, 10), True, np.float32)
    check, issues = _check(block, "VERTEX", "VEC3_ROW")
    slow = vectors.rows_one_by_one([RowPiece(block, 10)], _form(True), check)
    if general is None:
        assert fast is None
    else:
        assert fast is not None
        _equal(fast, general)
        assert fast.values.dtype == general.values.dtype
        if not issues:
            assert wide is not None
            _equal(wide, slow)
    if row in ("5 1.0 2.0 3.0", "   7 1.0 2.0 3.0", "\t8 1.0 2.0 3.0", "007 1.0 2.0 3.0", "-5 1.0 2.0 3.0"):
        assert taken == [True, True]


TAILED_ROWS = [
    "7 4 v 0 1 2 3 t 0 1 2 3 N 0.0 1.0 0.0 T 2", "7 3 v 0 1 2 RGB 255 0 0", "7 3 v 0 1 2 C 0.5 0.5 0.5",
    "7 3 v 0 1 2 C 0.5 0.5 0.5 T 1", "7 3 v 0 1 2 T 1 C 0.5 0.5 0.5", "7 3 v 0 1 2 N -0.0 -1.0 1e-3",
    "7 3 v 0 1 2 N 0.0 1.0", "7 3 v 0 1 2 T 1.5", "7 3 v 0 1.0 2 N 0 0 1", "7.0 3 v 0 1 2", "7 3 v 0 1 2 RG 1 2 3",
    "7 3 v 0 1 2 RGBR 1 2 3", "7 3 v 0 1 2 N 0 0 1 N 0 0 1", "7 3 v 0 1 2 C 1 1 1 T 1 C 1 1 1",
    "7 3 v 0 1 2 N 1e300 0 0", "7 3 v 0 1 2 N 0 0 9e300", "7 3 v 0 1 2e5", "7 3 v 0 1 2 N 0 0 1e",
    "7 3 v -1 +1 2 N .5 0 0", "7 3 v 0 1 2 N - 0 0", "7 3 v 0 1 2 T 2147483648", "N 0 0 1", "",
    "7 3 v 0 1 2 N 0 0 1\r", "7 3 v 0 1 2 GB 1", "7 3 v 0 1 2Nt 0 0 1", "7 3 v 0 1 2 t 4 5 6 n 1 2 3",
    "7 3 v 0 1 2 N 1000000001 0 0", "7 3 v 0 1 1500000000 T 1", "1000000009 3 v 0 1 2",
    "7 3 v 0 1 2 N -0.0 0.0 -1.0", "7 3 v 0 1 2 N 0.00 0.0 1.0", "7 3 v 0 1 2 N 0 0 1", "7 3 v -0 1 2",
    "7 3 v 0 1 2 N -0 0 1", "7 3 v 0 1 2 N 12345678901234.5 0 0", "7 3 v 0 1 2 RGB 0 -0 255 T 1"]


@pytest.mark.parametrize("dialect", [Dialect.RTG18, Dialect.RTG20])
@pytest.mark.parametrize("row", TAILED_ROWS)
def test_tailed_polygon_blocks_decode_as_the_token_path(monkeypatch: pytest.MonkeyPatch, row: str,
                                                        dialect: Dialect) -> None:
    """Blocks with N, T, C or RGB tails take the float-marker path; it must give what the
    token path gives (or leave the block to it), and the row-by-row path agrees."""
    lines = RTG18_POLYGONS.split("\n")[:-1]
    block = "\n".join(lines[:40] + [row] + lines[40:80]) + "\n"
    taken = _polygons_three_ways(monkeypatch, block, "_tailed_polygons", True, dialect)
    if dialect is Dialect.RTG18 and row in TAILED_ROWS[:6]:
        assert taken == [True]


def _random_tailed_block(rng: random.Random) -> str:
    decimals = rng.choice([1, 4, 6])  # one number of decimals for the block, mostly

    def number(real: bool) -> str:
        if real:
            text = f"{rng.uniform(-2, 2) * rng.choice([1, 1, 0, -0.0]):.{decimals}f}"
            if rng.random() < 0.02:
                return rng.choice(["-0.0", "0", "-0", "1e-3", "0.25"])
            return text
        return rng.choice(["-0", "-1", "+2", "007"]) if rng.random() < 0.03 else str(rng.randint(0, 3000))

    def row(i: int) -> str:
        parts = [str(i), "4", "v", *(number(False) for _ in range(4))]
        if rng.random() < 0.5:
            parts += ["t", *(number(False) for _ in range(4))]
        if rng.random() < 0.7:
            parts += ["N", *(number(True) for _ in range(3))]
        tails = []
        if rng.random() < 0.5:
            tails.append(["T", number(False)])
        if rng.random() < 0.4:
            tails.append([rng.choice(["C", "RGB"]), *(number(rng.random() < 0.5) for _ in range(3))])
        rng.shuffle(tails)
        return " ".join(parts + [token for tail in tails for token in tail])

    return "".join(row(i) + "\n" for i in range(rng.randint(5, 60)))


def test_random_tailed_blocks_decode_to_the_bits_of_the_token_path(monkeypatch: pytest.MonkeyPatch) -> None:
    """Seeded random rtg18 blocks (fixed-point and other reals, negative zeros, colours
    before and after textures): the marker paths give the token path's arrays bit for bit."""
    rng = random.Random(7)
    real = polygons._tailed_polygons
    fixed_point = 0
    for _ in range(300):
        block = _random_tailed_block(rng)
        fixed_point += polygons._tail_decimals(block.encode(), np.frombuffer(block.encode(), np.uint8)) is not None
        monkeypatch.setattr(polygons, "_tailed_polygons", real)
        fast = _polygons(RowPiece(block, 3), True, Dialect.RTG18)
        monkeypatch.setattr(polygons, "_tailed_polygons", lambda *args: None)
        general = _polygons(RowPiece(block, 3), True, Dialect.RTG18)
        assert (fast is None) == (general is None), block
        if fast is None or general is None:
            continue
        for field in dataclasses.fields(fast):
            left, right = getattr(fast, field.name), getattr(general, field.name)
            if dataclasses.is_dataclass(left):
                _equal(left, right)
            else:
                a, b = np.ascontiguousarray(left), np.ascontiguousarray(right)
                assert a.shape == b.shape and a.tobytes() == b.astype(a.dtype).tobytes(), (field.name, block)
    assert fixed_point > 100  # the integer reading of the reals was exercised


FIXED_ROWS = "".join(f"  {i * 0.5:f} {-i / 7:f} {(i % 11) - 5:f}\r\n" for i in range(300))
# rows the fixed-point block path must take alike, or leave to the path before it
FIXED_EDGE_ROWS = [
    "  1.000000 2.000000 3.000000", "-1.000000 -0.000000 -2.500000", "  .500000 -.500000 1.000000",
    "\t1.000000\t2.000000 3.000000  ", "  1.       2.000000 3.000000", "  1.00 0000 2.000000 3.000000",
    "  1.000000.000000 2.000000", "  5 1.000000 2.000000", "  --1.000000 2.000000 3.000000",
    "  1.000-00 2.000000 3.000000", "  1.000000- 2.000000 3.000000", "  - 1.000000 2.000000 3.000000",
    "  1.000000 2.000000", "  1.000000 2.000000 3.000000 4.000000", "", "   ", "  1.0000000 2.000000 3.000000",
    "  1.00000 2.000000 3.000000", "  1.000000 2.000000 3.000000e", "  +1.000000 2.000000 3.000000",
    "  12345678901.000000 2.000000 3.000000", "  1.000000 2.000000 -", "  1.000000 2..000000 3.000000",
    "  00001.000000 2.000000 3.000000", "  1.000000 2.000000 3.000000 .", "  1.000000 2-.000000 3.000000",
    "  5 1.000000 2.000000 3.000000", "  1.000000 2.000000 3.000000 7", "  1.000000 2.000000 3.00000 0",
    "  1.000000 2.000000 3.000000-", "  1.000000 2.000000 3.-00000", "  .-00000 2.000000 3.000000",
    "  1.0.0000 5 2.000000", "  1.000000 2.000000 3.000000 4.000000\r\n  1.000000 2.000000", "  7", "  -",
    "\r\n\r\n"]


@pytest.mark.parametrize("row", FIXED_EDGE_ROWS)
@pytest.mark.parametrize("where", ["first", "middle", "last"])
def test_fixed_point_blocks_decode_as_before(monkeypatch: pytest.MonkeyPatch, row: str, where: str) -> None:
    """``_fixed_rows`` checks less than the paths before it (no tokens per line, no look at
    each decimal); where it takes a block it must give their table to the bit, and the
    row-by-row path agrees."""
    lines = FIXED_ROWS.split("\r\n")[:-1]
    at = {"first": 0, "middle": 150, "last": len(lines)}[where]
    block = "\r\n".join(lines[:at] + [row] + lines[at:]) + "\r\n"
    taken = _record(monkeypatch, vectors, "_fixed_rows")
    fast = _vectors(RowPiece(block, 4), False, np.float64)
    monkeypatch.setattr(vectors, "_fixed_rows", lambda *args: None)
    before = _vectors(RowPiece(block, 4), False, np.float64)
    if taken[0]:
        assert before is not None and fast is not None
        _equal(fast, before)
        assert fast.values.tobytes() == before.values.tobytes()  # negative zeros too
        check, issues = _check(block, "NORMAL", "VEC3_ROW")
        slow = vectors.rows_one_by_one([RowPiece(block, 4)], _form(False), check)
        assert not issues
        _equal(fast, slow)
    else:
        assert (fast is None) == (before is None)
        if fast is not None and before is not None:
            _equal(fast, before)
    plain = row in FIXED_EDGE_ROWS[:4] or row == "  00001.000000 2.000000 3.000000" \
        or not row.strip()  # blank lines among the rows (small lists joined) or after them
    assert taken == [plain], "the fixed-point path took a block it must leave, or left a plain one"


@settings(max_examples=500, deadline=None)
@given(st.text(alphabet="0123456789.- \t\n", min_size=1, max_size=90), st.sampled_from([1, 2, 3]))
def test_the_fixed_point_block_path_takes_only_what_the_full_path_reads_alike(text: str, width: int) -> None:
    raw = (text + "\n").encode()
    fixed = vectors._fixed_rows(RowBlock(RowPiece("", 1, False, 0, -1, raw)), width, np.float64)
    if fixed is not None:
        full = vectors._full_rows(RowPiece("", 1, False, 0, -1, raw), raw, width, np.float64)
        assert full is not None
        _equal(fixed, full)
        assert fixed.values.tobytes() == full.values.tobytes()
        assert fixed.values.tobytes() == np.fromstring(raw, dtype=np.float64, sep=" ").tobytes()


@st.composite
def _edited_fixed_blocks(draw: st.DrawFn) -> bytes:
    """A block of fixed-point rows with a few bytes replaced, put in or left out."""
    values = draw(st.lists(_FLOATS, min_size=3, max_size=30))
    decimals = draw(st.integers(min_value=1, max_value=8))
    text = bytearray("".join(" " + " ".join(f"{v:.{decimals}f}" for v in values[k : k + 3]) + "\n"
                             for k in range(0, len(values) - 2, 3)).encode())
    for _ in range(draw(st.integers(min_value=0, max_value=3))):
        at = draw(st.integers(min_value=0, max_value=len(text) - 1))
        byte = draw(st.sampled_from(b"0123456789.- \t\n"))
        how = draw(st.sampled_from(["replace", "insert", "delete"]))
        if how == "replace":
            text[at] = byte
        elif how == "insert":
            text.insert(at, byte)
        else:
            del text[at]
    return bytes(text)


@settings(max_examples=1000, deadline=None)
@given(_edited_fixed_blocks())
def test_edited_fixed_point_blocks_decode_as_the_full_path(raw: bytes) -> None:
    piece = RowPiece("", 1, False, 0, -1, raw)
    fixed = vectors._fixed_rows(RowBlock(piece), 3, np.float64)
    if fixed is not None:
        full = vectors._full_rows(piece, raw, 3, np.float64)
        assert full is not None
        _equal(fixed, full)
        assert fixed.values.tobytes() == full.values.tobytes()


# rows led by v that a plain block cannot hold: the tag-led path must leave them
NOT_PLAIN_ROWS = ["v 0 1 -2", "v 0 1 2.0", "v 0 1 2 N 0 0 1", "v 0 1 +2", "v 0 1 2 :", "v 0 1 2 \x7f",
                  "v 0 1 2 \x0b", "v 0 1 2 T 3", "v 0 1 1e3", "v 0 1 2 \xe9"]
TAG_LED_ROWS = [*PLAIN_ROWS, "v 0 1 2 n 0 1 2", "v 0 1 2 t", "v n 0 t 1", "v 0 1 2 n 0 1 2 t 0 1 2 n 3",
                "v 0 1 2 n 0 1 2 t 0 1 2 t 3", " v 0 1 2", "v 0 1 2 \r", "v 0 1 2  n  0 1 2  t 0 1 2   ",
                *NOT_PLAIN_ROWS]


@pytest.mark.parametrize("row", TAG_LED_ROWS)
@pytest.mark.parametrize("where", ["first", "middle", "last"])
@pytest.mark.parametrize("counters", [False, True])
def test_tag_led_polygon_blocks_decode_as_the_marker_path(monkeypatch: pytest.MonkeyPatch, row: str,
                                                         where: str, counters: bool) -> None:
    """Maya's rows (each line a row led by ``v``) are read from the tags' places among the
    tokens; that must give what the marker path and the token path give, to the bit."""
    lines = MAYA_POLYGONS.split("\n")[:-1]
    at = {"first": 0, "middle": 20, "last": len(lines)}[where]
    block = "\n".join(lines[:at] + [row] + lines[at:]) + "\n"
    taken = _record(monkeypatch, polygons, "_tag_led_polygons")
    fast = _polygons(RowPiece(block, 3), counters, Dialect.RTG20)
    monkeypatch.setattr(polygons, "_tag_led_polygons", lambda *args: None)
    markers = _polygons(RowPiece(block, 3), counters, Dialect.RTG20)
    assert (fast is None) == (markers is None)
    if fast is not None and markers is not None:
        _equal(fast, markers)
    led = row.startswith("v") and row not in ("v", "v0 1 2", "vv 1 2", "v 1 2n", "v 0 1 2 v 3",
                                              "v 0 1 2 t 0 1 2 n 0 1 2", "v 0 1 2 n 0 1 2 t 0 1 2 n 3",
                                              "v 0 1 2 n 0 1 2 t 0 1 2 t 3", "v 0 1 2147483648",
                                              "v 0 1 99999999999999999999", *NOT_PLAIN_ROWS)
    assert any(taken) == led, "the tag-led path took a block it must leave, or left a plain one"


def _random_maya_block(rng: random.Random) -> str:
    rows = []
    for _ in range(rng.randint(1, 60)):
        groups = ["v"] + [tag for tag in ("n", "t") if rng.random() < 0.8]
        if rng.random() < 0.01:
            rng.shuffle(groups)
        row = " ".join(f"{tag} " + " ".join(str(rng.randint(0, 5000)) for _ in range(rng.randint(0, 6)))
                       for tag in groups)
        if rng.random() < 0.01:
            row = rng.choice(["", "  ", "3 " + row, " " + row, row + " v 1"])
        rows.append(row + rng.choice(["", " ", "\r"]))
    return "\n".join(rows) + "\n"


def test_random_maya_blocks_decode_to_the_bits_of_the_marker_path(monkeypatch: pytest.MonkeyPatch) -> None:
    rng = random.Random(2026)
    real = polygons._tag_led_polygons
    taken = 0
    for _ in range(300):
        block = _random_maya_block(rng)
        monkeypatch.setattr(polygons, "_tag_led_polygons", real)
        fast = _polygons(RowPiece(block, 3), False, Dialect.RTG20)
        monkeypatch.setattr(polygons, "_tag_led_polygons", lambda *args: None)
        markers = _polygons(RowPiece(block, 3), False, Dialect.RTG20)
        assert (fast is None) == (markers is None), block
        if fast is not None and markers is not None:
            _equal(fast, markers)
            taken += real(RowPiece(block, 3), block.encode(), False) is not None
    assert taken > 100, "too few random blocks took the tag-led path"


def test_the_routes_docstring_shows_each_kinds_decoders_in_their_order() -> None:
    """``rtglint/parse/rows/routes.py`` says at a glance which bulk decoders each list kind
    goes through: what it says is what KINDS declares."""
    names = {"fixed_point_rows": "fixed-point rows", "full_rows": "full rows", "token_rows": "token scan",
             "tag_led_polygons": "tag-led", "plain_polygons": "plain", "tailed_polygons": "tailed",
             "token_polygons": "token scan"}
    doc = routes.__doc__ or ""
    for tag, kind in routes.KINDS.items():
        line = next(line for line in doc.splitlines() if " -> " in line and tag in line.strip().split("  ")[0].split(", "))
        assert " -> ".join([*(names[d.__name__] for d in kind.blocks), "row by row"]) in line, tag


_SMALL_ROWS = st.lists(st.sampled_from([
    "0.5 1.0 -2.25", "  -0.000000 0.100000 3.000000", "1 2 3", "1e3 nan -inf", "7 0.1 0.2 0.3",
    "0.1 0.2", "0.1 0.2 0.3 0.4", "1.0 2.0 x", "", "   ", "\t1.5\t2.5 3.5  ", "+.5 -.5 5."]),
    min_size=1, max_size=12)


@settings(max_examples=400, deadline=None)
# (three counted rows and a blank line hold as many tokens as four plain rows)
@example(rows=["7 0.1 0.2 0.3", "", "7 0.1 0.2 0.3", "7 0.1 0.2 0.3"], end="\n", after="", counters=False, width=3)
@example(rows=["7 0.1 0.2 0.3", "   ", "7 0.1 0.2 0.3", "7 0.1 0.2 0.3"], end="\r\n", after="\n", counters=True,
         width=3)
@given(rows=_SMALL_ROWS, end=st.sampled_from(["\n", "\r\n"]), after=st.sampled_from(["", "\n", "\n\n  ", "\r\n    "]),
       counters=st.booleans(), width=st.sampled_from([2, 3]))
def test_small_plain_rows_are_the_row_by_row_rows(rows: list[str], end: str, after: str, counters: bool,
                                                   width: int) -> None:
    """A small block taken in one go (every row matching, no blank line inside, no counter)
    gives the table and the issues of the row-by-row loop; any other block is left to it."""
    text = end.join(rows) + end + after
    terminal = "VEC3_ROW" if width == 3 else "VEC2_ROW"
    check, issues = _check(text, "VERTEX" if width == 3 else "TEXCOORD", terminal)
    form = RowForm(width, width, counters, np.float64, Dialect.RTG20)
    fast = vectors.rows_one_by_one([RowPiece(text, 4)], form, check)
    found = list(issues)
    issues.clear()
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(vectors, "_plain_rows", lambda *args: None)
        slow = vectors.rows_one_by_one([RowPiece(text, 4)], form, check)
    _equal(fast, slow)
    assert [str(issue) for issue in found] == [str(issue) for issue in issues]
    for name in ("values", "widths", "has_counter", "counters", "lines", "valid"):
        assert getattr(fast, name).dtype == getattr(slow, name).dtype, name


@settings(max_examples=200, deadline=None)
@given(st.sampled_from([np.bool_, np.int8, np.int32, np.int64, np.float64]), st.integers(0, 40),
       st.integers(0, 4), st.integers(-3, 3))
def test_repeated_is_a_broadcast(dtype: type, rows: int, width: int, value: int) -> None:
    """``columns.repeated`` makes what ``np.broadcast_to`` makes of a value or a row: the same
    shape, dtype, values and stride 0, read-only."""
    from rtglint.parse.rows.columns import is_constant, repeated

    row = np.full(width, value, dtype=dtype) if width else np.array(value, dtype=dtype)
    shape = (rows, width) if width else (rows,)
    made, broadcast = repeated(row, shape), np.broadcast_to(row, shape)
    assert made.shape == broadcast.shape and made.dtype == broadcast.dtype
    # (a stride along an axis of one element or none is never used: numpy may give it any value)
    assert all(a == b for a, b, size in zip(made.strides, broadcast.strides, shape, strict=True) if size > 1)
    assert made.tobytes() == broadcast.tobytes()
    assert not made.flags.writeable and is_constant(made) == (rows > 0)
    with pytest.raises(ValueError):
        made[...] = 0
    row[...] = 1  # the made array keeps its own copy of the row
    assert made.tobytes() == np.broadcast_to(np.array(value, dtype=dtype), shape).tobytes()
