"""POLYGON rows decoded into :class:`~rtglint.model.rows.PolygonList` arrays, every row
checked against ``POLYGON_ROW``: ``[index] [num_verts] v … [n …] [t …] [N x y z] [T k] [C r g b]``.

The bulk decoders, which :mod:`rtglint.parse.rows.routes` tries in this order on a block of
rows, each giving exactly what the next would give or declining (None):

* :func:`tag_led_polygons`: every line a row that starts with ``v`` and holds ``n`` and
  ``t`` at most once, in order (what Maya writes), in one integer parse with the tags blanked;
* :func:`plain_polygons`: digits, blanks and the tags ``v``, ``n`` and ``t`` only, in one
  integer parse, the tags and line ends turned into markers;
* :func:`tailed_polygons`: rows with tails (``N``, ``T``, ``C``, ``RGB``) the same way with
  digit-only markers, their real numbers read as fixed-point integers where they all are;
* :func:`token_polygons`: any other well-formed block, token by token with numpy.

A block they all decline is decoded row by row (:func:`polygons_one_by_one`), where every
bad row is reported at its token.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import fields

import numpy as np

from rtglint.model.rows import NO_NUM_VERTS, IndexGroup, PolygonList
from rtglint.parse.rows import block_tokens as bulk
from rtglint.parse.rows.columns import (
    Column,
    add_columns,
    constant,
    is_constant,
    line_numbers,
    repeated,
)
from rtglint.parse.rows.numbers import (
    FRACTION_BYTES,
    INT32_MAX,
    POWERS_OF_TEN,
    decimals_of,
    fromstring,
    fromstring_integers,
)
from rtglint.parse.rows.pieces import (
    IssueSink,
    RowBlock,
    RowCheck,
    RowForm,
    RowPiece,
    invalid_number,
)
from rtglint.reading.dialect import Dialect
from rtglint.reading.source import SourceText
from rtglint.support.records import record

_TAGS = frozenset(("v", "n", "t", "N", "T", "C", "RGB"))
_POLYGON_BYTES = bulk.byte_table(b"0123456789.+-eE \t\r\nvntNTCRGB")
_NUMBER_START = bulk.byte_table(b"0123456789.+-")


# --- the bulk decoders, in the order they are tried ------------------------------------------
def tag_led_polygons(block: RowBlock, form: RowForm) -> PolygonList | None:
    """Maya's rows, every line led by ``v`` (:func:`_tag_led_polygons`); rows with integers
    before ``v``, as PowerAnimator writes them, never are."""
    if block.raw[:1] != b"v":
        return None
    return _tag_led_polygons(block.piece, block.raw, form.counters_on)


def plain_polygons(block: RowBlock, form: RowForm) -> PolygonList | None:
    """Digits, blanks and the tags ``v``, ``n`` and ``t`` only (:func:`_plain_polygons`)."""
    if not block.only(_PLAIN_POLYGON):
        return None
    return _plain_polygons(block.piece, block.raw, form.counters_on)


def tailed_polygons(block: RowBlock, form: RowForm) -> PolygonList | None:
    """Rows with tails, real numbers among them (:func:`_tailed_polygons`); not a plain
    block (:func:`plain_polygons`'s), nor one with a byte no polygon row holds."""
    if block.only(_PLAIN_POLYGON) or not block.only(_ALL_POLYGON):
        return None
    return _tailed_polygons(block.piece, block.raw, form.counters_on, form.dialect)


def token_polygons(block: RowBlock, form: RowForm) -> PolygonList | None:
    """Any block of well-formed rows, token by token; None when any row needs a closer look
    (then the row-by-row path checks and reports row by row)."""
    if not (block.only(_PLAIN_POLYGON) or block.only(_ALL_POLYGON)):
        return None  # a byte no polygon row holds
    piece, raw, counters_on, dialect = block.piece, block.raw, form.counters_on, form.dialect
    tokens = bulk.scan(raw)
    rows = int(tokens.per_row.size)
    if rows == 0:
        return None
    data = tokens.data
    length = tokens.lengths()
    head = tokens.first_bytes()
    kind = np.where(length == 1, _TAG_KIND[head], -1)
    rgb = (length == 3) & (head == ord("R"))
    if rgb.any():
        at = tokens.starts[rgb]
        rgb_ok = (data[at + 1] == ord("G")) & (data[at + 2] == ord("B"))
        if not rgb_ok.all():
            return None
        kind[rgb] = _COLOR
    is_tag = kind >= 0
    if len(raw) - len(raw.translate(None, _TAG_LETTERS)) != int(length[is_tag].sum()):
        return None  # a tag letter inside a number ("2n"), which the parse below would drop
    if dialect is not Dialect.RTG18 and (is_tag & (kind >= _TEXTURE)).any():
        return None  # rtg18 tails in another dialect: RTG407, row by row
    # every other token is a number that must start like one
    if not _NUMBER_START[head[~is_tag]].all():
        return None
    index = np.arange(tokens.count)
    last_tag = np.maximum.accumulate(np.where(is_tag, index, -1))
    row_first = tokens.first[tokens.row_of]
    group = np.where(last_tag >= row_first, kind[np.maximum(last_tag, 0)], _LEAD)
    group[is_tag] = -1
    # each tag at most once per row, v present, tags in the manual's order
    tag_rows = tokens.row_of[is_tag]
    tag_kinds = kind[is_tag]
    seen = np.bincount(tag_rows * 7 + tag_kinds, minlength=rows * 7).reshape(rows, 7)
    if (seen > 1).any() or (seen[:, _V] != 1).any():
        return None
    same_row = tag_rows[1:] == tag_rows[:-1]
    ordered = tag_kinds[1:] > tag_kinds[:-1]
    colour_first = (tag_kinds[:-1] == _COLOR) & (tag_kinds[1:] == _TEXTURE)
    if (same_row & ~(ordered | colour_first)).any():
        return None
    number = ~is_tag
    counts = np.bincount(tokens.row_of[number] * 7 + group[number], minlength=rows * 7).reshape(rows, 7)
    if (counts[:, _LEAD] > 2).any():
        return None
    for tag, need in ((_NORMAL, 3), (_TEXTURE, 1), (_COLOR, 3)):
        if ((seen[:, tag] == 1) & (counts[:, tag] != need)).any():
            return None
    integral = number & (group != _NORMAL) & (group != _COLOR)
    if _has_fraction_char(raw) and bulk.token_flags(tokens, FRACTION_BYTES)[integral].any():
        return None  # (a block without '.', 'e' or 'E' anywhere needs no look at each token)
    cleaned = raw.translate(_TAGS_TO_SPACE)
    if (seen[:, _NORMAL] | seen[:, _COLOR]).any():
        numbers = fromstring(cleaned)
    else:  # integers only (checked above): the integer parser is four times as fast
        if ((length == 1) & ((head == ord("+")) | (head == ord("-")))).any():
            return None  # a lone sign, read as the sign of the next number (and a count short)
        numbers = fromstring_integers(cleaned)
    if numbers is None or numbers.size != int(number.sum()):
        return None
    values = np.zeros(tokens.count, dtype=numbers.dtype)
    values[number] = numbers
    if (np.abs(values[integral]) > INT32_MAX).any():
        return None  # RTG106, row by row
    return _polygons_from_tokens(piece, _Layout.of(tokens), group, values, seen, counts, counters_on, tokens)


# --- row by row -----------------------------------------------------------------------------
def polygons_one_by_one(pieces: Sequence[RowPiece], form: RowForm, check: RowCheck) -> PolygonList:
    """Every row matched against ``POLYGON_ROW``, a bad one reported and kept as an invalid
    placeholder row."""
    counters_on = form.counters_on
    columns = _PolygonColumns()
    for piece in pieces:
        if piece.bad:
            columns.add(piece.line, False, (), counters_on, {}, None, None, None, 0)
            continue
        for line, tokens in check.rows(piece):
            if tokens is None:
                columns.add(line, False, (), counters_on, {}, None, None, None, 0)
            else:
                _decode_polygon_row(tokens, line, counters_on, columns, check.source, check.report)
    return columns.build()


def no_polygons(form: RowForm) -> PolygonList:
    """The table of a POLYGON list without rows."""
    return _PolygonColumns().build()


class _PolygonColumns:
    """Column lists while decoding; turned into arrays once."""

    def __init__(self) -> None:
        self.lines: list[int] = []
        self.valid: list[bool] = []
        self.has_counter: list[bool] = []
        self.counters: list[int] = []
        self.num_verts: list[int] = []
        self.lead: list[int] = []
        self.groups: dict[str, tuple[list[int], list[int], list[bool]]] = {
            g: ([], [0], []) for g in "vnt"
        }
        self.has_normal: list[bool] = []
        self.normal: list[tuple[float, float, float]] = []
        self.has_texture: list[bool] = []
        self.texture: list[int] = []
        self.color_tag: list[int] = []
        self.color: list[tuple[float, float, float]] = []
        self.tail_order: list[int] = []

    def add(
        self,
        line: int,
        valid: bool,
        lead: Sequence[int],
        counters_on: bool,
        groups: dict[str, list[int]],
        normal: tuple[float, float, float] | None,
        texture: int | None,
        color: tuple[int, tuple[float, float, float]] | None,
        tail_order: int,
    ) -> None:
        self.lines.append(line)
        self.valid.append(valid)
        counter, num_verts = _leading(lead, counters_on)
        self.has_counter.append(counter is not None)
        self.counters.append(counter if counter is not None else 0)
        self.num_verts.append(num_verts if num_verts is not None else NO_NUM_VERTS)
        self.lead.append(len(lead))
        for name, (flat, start, present) in self.groups.items():
            indices = groups.get(name)
            present.append(indices is not None)
            if indices:
                flat.extend(indices)
            start.append(len(flat))
        self.has_normal.append(normal is not None)
        self.normal.append(normal or (0.0, 0.0, 0.0))
        self.has_texture.append(texture is not None)
        self.texture.append(texture if texture is not None else 0)
        self.color_tag.append(color[0] if color else 0)
        self.color.append(color[1] if color else (0.0, 0.0, 0.0))
        self.tail_order.append(tail_order)

    def build(self) -> PolygonList:
        def group(name: str) -> IndexGroup:
            flat, start, present = self.groups[name]
            return IndexGroup(
                index=np.array(flat, dtype=np.int64),
                start=np.array(start, dtype=np.int64),
                present=np.array(present, dtype=bool),
            )

        return PolygonList(
            lines=np.array(self.lines, dtype=np.int64),
            valid=np.array(self.valid, dtype=bool),
            has_counter=np.array(self.has_counter, dtype=bool),
            counters=np.array(self.counters, dtype=np.int64),
            num_verts=np.array(self.num_verts, dtype=np.int64),
            lead=np.array(self.lead, dtype=np.int64),
            v=group("v"),
            n=group("n"),
            t=group("t"),
            has_normal=np.array(self.has_normal, dtype=bool),
            normal=np.array(self.normal, dtype=np.float64).reshape(-1, 3),
            has_texture=np.array(self.has_texture, dtype=bool),
            texture=np.array(self.texture, dtype=np.int64),
            color_tag=np.array(self.color_tag, dtype=np.int8),
            color=np.array(self.color, dtype=np.float64).reshape(-1, 3),
            tail_order=np.array(self.tail_order, dtype=np.int8),
        )


def _leading(lead: Sequence[int], counters_on: bool) -> tuple[int | None, int | None]:
    """The catalog's reading of the integers before ``v``: (counter, num_verts)."""
    if len(lead) >= 2:
        return lead[0], lead[1]
    if len(lead) == 1:
        return (lead[0], None) if counters_on else (None, lead[0])
    return None, None


# --- putting a list's chunks together -------------------------------------------------------
def _shared(array: np.ndarray, groups: dict[str, IndexGroup], field: str) -> np.ndarray:
    """``array``, or the equal array of another group: Maya writes as many ``n`` and ``t``
    indices as ``v`` ones (one offsets array serves the three), and ``t`` indices are often
    the ``v`` ones (one index array serves both). The arrays are never written to."""
    for other in groups.values():
        mine = getattr(other, field)
        if mine.shape == array.shape and mine.dtype == array.dtype and np.array_equal(mine, array):
            return mine  # type: ignore[no-any-return]
    return array


def _offsets(start: np.ndarray, last: int | None = None) -> np.ndarray:
    """CSR offsets as int32 where the last one fits (and as one broadcast value where all
    are equal: a group no polygon writes)."""
    last = int(start[-1]) if last is None and start.size else (last or 0)
    if last <= INT32_MAX and start.dtype != np.int32:
        start = start.astype(np.int32)
    return constant(start)


def _indices(values: np.ndarray) -> np.ndarray:
    """Polygon indices (integers of at most 32 bits, checked) as int32, half the memory of
    int64, unless their spread does not fit in int32 (the rules subtract the smallest)."""
    if values.size and int(values.max()) - int(values.min()) > INT32_MAX:
        return values.astype(np.int64)
    return values if values.dtype == np.int32 else values.astype(np.int32)


_PLAIN_COLUMNS = tuple(f.name for f in fields(PolygonList) if f.name not in ("v", "n", "t"))


class PolygonMerge:
    """The chunks of one POLYGON list put together column by column (:class:`Column`)."""

    def __init__(self) -> None:
        self.columns = {name: Column() for name in _PLAIN_COLUMNS}
        self.groups = {letter: (Column(), Column(), Column()) for letter in "vnt"}
        self.entries = dict.fromkeys("vnt", 0)

    def add(self, part: PolygonList, scale: float) -> None:
        add_columns(self.columns, part, scale)
        for letter, (index, start, present) in self.groups.items():
            group = part.group(letter)
            index.add(group.index, scale)
            offsets = group.start[:-1]
            if is_constant(offsets):
                offsets = repeated(int(offsets[0]) + self.entries[letter], offsets.shape, np.int64)
            else:
                offsets = offsets.astype(np.int64) + self.entries[letter]
            start.add(_offsets(offsets, self.entries[letter] + int(group.index.shape[0])), scale)
            present.add(group.present, scale)
            self.entries[letter] += int(group.index.shape[0])

    def result(self) -> PolygonList:
        groups: dict[str, IndexGroup] = {}
        for letter, (index, start, present) in self.groups.items():
            end = self.entries[letter]
            # (as a broadcast: the offsets of a group no polygon writes stay one value)
            start.add(repeated(end, (1,), np.int32 if end <= INT32_MAX else np.int64))
            groups[letter] = IndexGroup(index=_shared(_indices(index.result()), groups, "index"),
                                        start=_shared(start.result(), groups, "start"),
                                        present=present.result())
        return PolygonList(**{name: column.result() for name, column in self.columns.items()}, **groups)


# --- the token path ---------------------------------------------------------------------------
def _has_fraction_char(raw: bytes) -> bool:
    return b"." in raw or b"e" in raw or b"E" in raw


# token kinds of a polygon row, in the order the manual writes the groups
_LEAD, _V, _N, _T, _NORMAL, _TEXTURE, _COLOR = range(7)
_TAG_KIND = np.full(256, -1, dtype=np.int64)
for _char, _kind in ((b"v", _V), (b"n", _N), (b"t", _T), (b"N", _NORMAL), (b"T", _TEXTURE), (b"C", _COLOR)):
    _TAG_KIND[_char[0]] = _kind
_ALL_POLYGON = bytes(b for b in range(256) if _POLYGON_BYTES[b])


_TAG_LETTERS = b"vntNTCRGB"
_TAGS_TO_SPACE = bytes.maketrans(_TAG_LETTERS, b"         ")

# --- plain polygon blocks: digits, blanks and the tags v, n and t, nothing else (Maya's rows) ---
_PLAIN_POLYGON = b"0123456789vnt \t\r\n"
_LINE_END = 9  # the marker kind of a line's end
_MARKERS = ((b"\n", b" -9\n"), (b"v", b"-1"), (b"n", b"-2"), (b"t", b"-3"))  # _V, _N, _T, _LINE_END


# the tag-led path's parse: the tags blanked, any byte a plain block does not hold made a letter
_LED_TEXT = bytes(b if b in _PLAIN_POLYGON else ord("x") for b in range(256)).translate(
    bytes.maketrans(b"vnt", b"   "))


def _alone(data: np.ndarray, letters: np.ndarray) -> bool:
    """Whether each one-byte tag at ``letters`` in ``data`` is a token of its own (blanks,
    or the block's ends, on both sides)."""
    size = data.size
    before = data[np.maximum(letters - 1, 0)]
    after = data[np.minimum(letters + 1, size - 1)]
    return bool((((letters == 0) | (before <= 32)) & ((letters == size - 1) | (after <= 32))).all())


def _tag_led_polygons(piece: RowPiece, raw: bytes, counters_on: bool) -> PolygonList | None:
    """A plain block (digits, blanks and the tags ``v``, ``n``, ``t``) whose every line is a
    row that starts with ``v`` (no indentation, no integers before it, no blank line) and
    holds ``n`` and ``t`` at most once each, in that order: what Maya writes. The tags'
    places among the tokens give each group's size, so one integer parse of the block with
    the tags blanked reads it (no markers, no look at each row's order of groups); a byte
    no plain block holds becomes a letter there, which the parse refuses. None for any
    other block."""
    data = np.frombuffer(raw, dtype=np.uint8)
    size = data.size
    letters = np.flatnonzero(data > 64)
    kind = data[letters]
    if not size or not ((kind == 118) | (kind == 110) | (kind == 116)).all():
        return None  # (a letter that is no tag: the parse would refuse it)
    if not _alone(data, letters):
        return None  # a tag inside a word
    ends = np.flatnonzero(data == 10)  # (a last line without one holds a v too many, or no token)
    rows = int(ends.size)
    if not rows:
        return None
    heads = letters[kind == 118]  # v
    if heads.size != rows or int(heads[0]) != 0 or not (heads[1:] == ends[:-1] + 1).all():
        return None  # a line that does not start with v, or holds another v
    code = np.where(kind == 118, _V, np.where(kind == 110, _N, _T))
    row_of = np.cumsum(kind == 118) - 1  # the row of each tag
    if not ((code[1:] > code[:-1]) | (row_of[1:] != row_of[:-1])).all():
        return None  # t before n, or a tag twice
    starts = bulk.token_starts(data)
    # the tokens from each tag (a token of its own: checked) up to the next: the tag and its integers
    sizes = np.add.reduceat(starts.view(np.uint8), letters, dtype=np.int32).astype(np.int64) - 1
    values = fromstring_integers(raw.translate(_LED_TEXT))
    if values is None or values.size != int(sizes.sum()):
        return None  # a byte no plain block holds (never expected else: a token of digits is one integer)
    per_row = np.bincount(row_of, weights=sizes, minlength=rows).astype(np.int64)
    if (per_row == 0).any():
        return None  # a row of tags alone: the token path places it
    if values.size and int(values.max()) > INT32_MAX:
        return None  # RTG106, row by row
    seen = np.zeros((rows, 7), dtype=np.int64)
    seen[row_of, code] = 1
    counts = np.zeros((rows, 7), dtype=np.int64)
    counts[row_of, code] = sizes
    first = np.zeros(rows, dtype=np.int64)
    np.cumsum(per_row[:-1], out=first[1:])
    layout = _Layout(np.arange(rows), None, first, int(values.size))
    return _polygons_from_tokens(piece, layout, np.repeat(code, sizes), values, seen, counts, counters_on)


def _plain_polygons(piece: RowPiece, raw: bytes, counters_on: bool) -> PolygonList | None:
    """A plain block in one integer parse and no look at single tokens: with no sign in the
    block, each tag becomes a negative marker and each line end one more, and the numbers
    between markers are the groups. None for anything the general path must look at (a
    tag inside a word, a row without ``v``, tags out of order or twice, more than two
    leading integers, a value past 32 bits, a row of tags alone)."""
    data = np.frombuffer(raw, dtype=np.uint8)
    size = data.size
    if size == 0:
        return None
    letters = np.flatnonzero(data > 64)  # v, n and t are the only bytes above the digits
    if letters.size and not _alone(data, letters):
        return None  # a tag inside a word
    text = raw
    for old, new in _MARKERS:
        text = text.replace(old, new)
    if data[-1] != 10:
        text += b" -9"  # the last line ends too
    values = fromstring_integers(text)
    if values is None:
        return None
    tokens = int(np.count_nonzero(bulk.token_starts(data)))
    ends = int(np.count_nonzero(data == 10)) + (data[-1] != 10)
    negative = values < 0
    marks = np.flatnonzero(negative)
    if values.size != tokens + ends or marks.size != letters.size + ends:
        return None  # never expected: each token one value, each line end one marker
    return _polygons_from_markers(piece, -values[marks], marks, values[~negative], counters_on, Dialect.RTG20)


# --- polygon blocks with tails (rtg18's N, T, C and RGB; PowerAnimator's N) ------------------
def _marked_values(raw: bytes, data: np.ndarray, integers: bool) -> np.ndarray | None:
    """The numbers of a tailed block, its tags and line ends as markers; ``integers``: with
    the points left out, read by the integer parser (see :func:`_real_numbers`)."""
    text = raw.translate(None, b".") if integers else raw
    for old, new in _TAIL_MARKERS:
        text = text.replace(old, new)
    if data[-1] != 10:
        text += b" 1000000009"  # the last line ends too
    return fromstring_integers(text) if integers else fromstring(text)


def _tail_decimals(raw: bytes, data: np.ndarray) -> int | None:
    """The number of decimals of every real number of a tailed block when they are all
    written ``[-]digits.digits`` alike and nothing has an exponent (None: read as floats)."""
    if b"e" in raw or b"E" in raw:
        return None
    dots = np.flatnonzero(data == 46)
    return decimals_of(data, dots) if dots.size else 0


def _real_numbers(data: np.ndarray, values: np.ndarray, starts: np.ndarray, newlines: np.ndarray,
                  decimals: int) -> np.ndarray | None:
    """The marked values of a tailed block read as integers with the points left out, as
    float64: each token that had a point divided by 10**decimals (for an integer below
    2**53, correctly rounded: the bits strtod gives), each "-0" a negative zero. A token's
    value is its index among the tokens plus the line ends before it (one marker each)."""
    token_count = np.cumsum(starts, dtype=np.int32)  # tokens begun up to each byte

    def value_of(positions: np.ndarray) -> np.ndarray:
        return (token_count[positions] - 1) + np.searchsorted(newlines, positions)

    out = values.astype(np.float64)
    dots = np.flatnonzero(data == 46)
    if dots.size and decimals:
        at = value_of(dots)
        if int(np.abs(values[at]).max()) >= 1 << 53:
            return None
        out[at] = values[at] / POWERS_OF_TEN[decimals]
    minus = np.flatnonzero(data == 45)
    if minus.size:
        at = value_of(minus)
        out[at[values[at] == 0]] = -0.0
    return out


# markers 1000000001 … 1000000009 (digits only: strtod reads them fast, unlike 1e300)
_TAIL_MARKERS = ((b"\n", b" 1000000009\n"), (b"RGB", b"1000000008"), (b"v", b"1000000001"),
                 (b"n", b"1000000002"), (b"t", b"1000000003"), (b"N", b"1000000004"), (b"T", b"1000000005"),
                 (b"C", b"1000000006"))
_MARKED = 1e9  # a number this large in a row (a marker's size) is left to the token path
_TAIL_KIND = np.array([-1, _V, _N, _T, _NORMAL, _TEXTURE, _COLOR, -1, _COLOR, _LINE_END], dtype=np.int64)
_TAIL_NEED = ((_NORMAL, 3), (_TEXTURE, 1), (_COLOR, 3))


def _tailed_polygons(piece: RowPiece, raw: bytes, counters_on: bool, dialect: Dialect) -> PolygonList | None:
    """A block with real numbers in its rows (``N`` normals, ``C``/``RGB`` colours) in one
    float parse, as :func:`_plain_polygons` does with integers: each tag becomes a marker
    of 1000000001 and up (a row holding a number that large breaks the count of markers
    and goes to the token path), each line end another. The bytes '.', 'e' and 'E' may stand only in an N or colour
    group. None for anything the token path must look at."""
    data = np.frombuffer(raw, dtype=np.uint8)
    size = data.size
    if size == 0:
        return None
    high = np.flatnonzero(data > 64)
    letters = high[(data[high] != 101) & (data[high] != 69)]  # the tags' bytes (not e or E)
    byte = data[letters]
    red = letters[byte == 82]
    if int(np.count_nonzero(byte == 71)) != red.size or int(np.count_nonzero(byte == 66)) != red.size:
        return None
    if red.size and (int(red[-1]) + 2 >= size or not ((data[red + 1] == 71) & (data[red + 2] == 66)).all()):
        return None  # G and B only in RGB
    heads = letters[(byte != 71) & (byte != 66)]  # each tag's first byte
    ends = heads + np.where(data[heads] == 82, 3, 1)
    before = data[np.maximum(heads - 1, 0)]
    after = data[np.minimum(ends, size - 1)]
    if not (((heads == 0) | (before <= 32)) & ((ends >= size) | (after <= 32))).all():
        return None  # a tag inside a word
    newlines = np.flatnonzero(data == 10)
    fraction = np.concatenate((np.flatnonzero(data == 46), high[(data[high] == 101) | (data[high] == 69)]))
    if fraction.size:  # only in an N or colour group: after such a tag, on its line
        owner = np.searchsorted(heads, fraction) - 1
        if (owner < 0).any():
            return None
        tag_byte = data[heads[owner]]
        if not ((tag_byte == 78) | (tag_byte == 67) | (tag_byte == 82)).all():
            return None
        if (np.searchsorted(newlines, heads[owner]) != np.searchsorted(newlines, fraction)).any():
            return None
    decimals = _tail_decimals(raw, data)
    values = _marked_values(raw, data, decimals is not None)
    if values is None:
        return None
    starts = bulk.token_starts(data)
    tokens = int(np.count_nonzero(starts))
    line_ends = newlines.size + (data[-1] != 10)
    if decimals is not None and values.size == tokens + line_ends:
        values = _real_numbers(data, values, starts, newlines, decimals)
        if values is None:
            return None
    marked = values >= _MARKED
    marks = np.flatnonzero(marked)
    if values.size != tokens + line_ends or marks.size != heads.size + line_ends:
        return None  # a number as large as a marker, or one token read as two
    code = (values[marks] - _MARKED).astype(np.int64)
    if ((code < 1) | (code > 9)).any():
        return None
    kind = _TAIL_KIND[code]
    if (kind < 0).any():
        return None
    return _polygons_from_markers(piece, kind, marks, values[~marked], counters_on, dialect, code)


def _polygons_from_markers(piece: RowPiece, kind: np.ndarray, marks: np.ndarray, numbers: np.ndarray,
                           counters_on: bool, dialect: Dialect, code: np.ndarray | None = None
                           ) -> PolygonList | None:
    """The polygon list of a block read through markers (:func:`_plain_polygons`,
    :func:`_tailed_polygons`): ``kind`` of each marker (a tag, or ``_LINE_END``), their
    places ``marks`` among the values, the other values ``numbers``, and (tails) each
    marker's ``code`` (8: RGB). None for any row the token path must look at: tags out of
    the manual's order or twice, no ``v`` first, more than two leading integers, integers
    without a tag, a tail in the wrong dialect or with the wrong count, an integer past 32
    bits, a row of tags alone."""
    if not numbers.size:
        return None
    before_mark = np.diff(marks, prepend=-1) - 1  # numbers just before each marker
    opener = np.empty_like(kind)  # what the numbers before each marker follow
    opener[0] = _LINE_END
    opener[1:] = kind[:-1]
    tag = kind != _LINE_END
    follows_tag = opener != _LINE_END
    # tags rise in a row, but for a colour before a texture; v first, after at most two integers
    rising = (kind > opener) | ((opener == _COLOR) & (kind == _TEXTURE))
    if (follows_tag & ~rising).any():
        return None
    starts_line = ~follows_tag
    if (starts_line & (before_mark > 2)).any():
        return None
    if (starts_line & ~tag & (before_mark > 0)).any() or (starts_line & tag & (kind != _V)).any():
        return None  # integers without v, or a line that starts with another tag
    if dialect is not Dialect.RTG18 and (tag & (kind >= _TEXTURE)).any():
        return None  # rtg18 tails in another dialect: RTG407, row by row
    has_row = starts_line & tag  # the v of each row
    line_of = np.cumsum(~tag) - ~tag  # the block line of each marker
    row_lines = line_of[has_row]
    rows = int(row_lines.size)
    row_of_mark = np.cumsum(has_row) - 1  # each marker's row (-1: a blank line before any)
    group = np.where(follows_tag, opener, _LEAD)
    seen = np.bincount(row_of_mark[tag] * 7 + kind[tag], minlength=rows * 7).reshape(rows, 7)
    if (seen > 1).any():
        return None  # a tag twice (a colour, then a texture, then a colour)
    numbered = before_mark > 0
    per_group = np.bincount(row_of_mark[numbered] * 7 + group[numbered], weights=before_mark[numbered],
                            minlength=rows * 7).astype(np.int64).reshape(rows, 7)
    for tail, need in _TAIL_NEED:
        if ((seen[:, tail] == 1) & (per_group[:, tail] != need)).any():
            return None
    per_row = np.bincount(row_of_mark[numbered], weights=before_mark[numbered], minlength=rows).astype(np.int64)
    if (per_row == 0).any():
        return None  # a row of tags alone: the token path places it
    number_group = np.repeat(group, before_mark)
    reals = bool((seen[:, _NORMAL] | seen[:, _COLOR]).any())
    integers = numbers[(number_group != _NORMAL) & (number_group != _COLOR)] if reals else numbers
    if integers.size and (int(integers.max()) > INT32_MAX or int(integers.min()) < -INT32_MAX):
        return None  # RTG106, row by row
    first = np.zeros(rows, dtype=np.int64)
    np.cumsum(per_row[:-1], out=first[1:])
    # the row of each number is asked for only where rows have leading integers
    row_of = np.repeat(np.arange(rows), per_row) if per_group[:, _LEAD].any() else None
    layout = _Layout(row_lines, row_of, first, int(numbers.size))
    colours = None
    colour = kind == _COLOR
    if colour.any():
        assert code is not None
        colour_tag = np.zeros(rows, dtype=np.int8)
        tail_order = np.zeros(rows, dtype=np.int8)
        colour_tag[row_of_mark[colour]] = np.where(code[colour] == 8, 2, 1)
        texture = kind == _TEXTURE
        colour_at = np.full(rows, -1, dtype=np.int64)
        texture_at = np.full(rows, -1, dtype=np.int64)
        colour_at[row_of_mark[colour]] = np.flatnonzero(colour)
        texture_at[row_of_mark[texture]] = np.flatnonzero(texture)
        both = (colour_at >= 0) & (texture_at >= 0)
        tail_order[both] = (colour_at[both] < texture_at[both]).astype(np.int8)
        colours = (colour_tag, tail_order)
    return _polygons_from_tokens(piece, layout, number_group, numbers, seen, per_group, counters_on,
                                 colours=colours)


@record(eq=False)
class _Layout:
    """Where a block's rows are: the block line of each row, the row of each token, each
    row's first token, and the number of tokens (those ``group`` and ``values`` describe)."""

    lines: np.ndarray
    row_of: np.ndarray | None  # None: not needed (no row has leading integers or a colour)
    first: np.ndarray
    count: int

    @classmethod
    def of(cls, tokens: bulk.BlockTokens) -> _Layout:
        return cls(tokens.rows, tokens.row_of, tokens.first, tokens.count)


def _polygons_from_tokens(
    piece: RowPiece,
    layout: _Layout,
    group: np.ndarray,
    values: np.ndarray,
    seen: np.ndarray,
    counts: np.ndarray,
    counters_on: bool,
    tokens: bulk.BlockTokens | None = None,
    colours: tuple[np.ndarray, np.ndarray] | None = None,
) -> PolygonList:
    """The polygon list of a block from its tokens (``tokens``: needed only where a row has
    a colour, to tell ``C`` from ``RGB`` and colour-before-texture, unless ``colours``
    gives them: each row's colour tag and whether its colour comes before its texture)."""
    rows = int(layout.lines.size)
    row_of = layout.row_of

    def csr(kind: int) -> IndexGroup:
        mask = group == kind
        start = np.zeros(rows + 1, dtype=np.int64)
        np.cumsum(counts[:, kind], out=start[1:])
        return IndexGroup(index=_indices(values[mask]), start=_offsets(start),
                          present=constant(seen[:, kind] == 1))

    def per_row(kind: int, width: int) -> np.ndarray:
        mask = group == kind
        if not mask.any():
            return repeated(np.zeros(width), (rows, width))
        out = np.zeros((rows, width))
        out[seen[:, kind] == 1] = values[mask].reshape(-1, width)
        return out

    lead = counts[:, _LEAD]
    lead_mask = group == _LEAD
    lead_values = np.zeros((rows, 2), dtype=np.int64)
    if lead_mask.any():
        assert row_of is not None
        position = np.arange(layout.count) - layout.first[row_of]
        lead_values[row_of[lead_mask], position[lead_mask]] = values[lead_mask].astype(np.int64)
    has_counter = (lead == 2) | ((lead == 1) & counters_on)
    counters = np.where(has_counter, lead_values[:, 0], 0).astype(np.int32)  # checked to fit
    num_verts = np.where(lead == 2, lead_values[:, 1],
                         np.where((lead == 1) & ~counters_on, lead_values[:, 0], NO_NUM_VERTS))
    texture = per_row(_TEXTURE, 1)[:, 0].astype(np.int64)
    colour_tag = np.zeros(rows, dtype=np.int8)
    tail_order = np.zeros(rows, dtype=np.int8)
    if colours is not None:
        colour_tag, tail_order = colours
    elif (seen[:, _COLOR] == 1).any():
        assert tokens is not None and row_of is not None
        colour_tag[seen[:, _COLOR] == 1] = _colour_tags(tokens, group, row_of, rows)[seen[:, _COLOR] == 1]
        both = (seen[:, _COLOR] == 1) & (seen[:, _TEXTURE] == 1)
        if both.any():
            tail_order[both] = _colour_before_texture(tokens, group, row_of, rows)[both]
    return PolygonList(
        lines=line_numbers(piece.line, layout.lines),
        valid=repeated(True, (rows,)),
        has_counter=constant(has_counter),
        counters=constant(counters),
        num_verts=constant(num_verts),
        lead=constant(lead),
        v=csr(_V),
        n=csr(_N),
        t=csr(_T),
        has_normal=constant(seen[:, _NORMAL] == 1),
        normal=per_row(_NORMAL, 3),
        has_texture=constant(seen[:, _TEXTURE] == 1),
        texture=constant(texture),
        color_tag=constant(colour_tag),
        color=per_row(_COLOR, 3),
        tail_order=constant(tail_order),
    )


def _colour_tags(tokens: bulk.BlockTokens, group: np.ndarray, row_of: np.ndarray, rows: int) -> np.ndarray:
    """1 where a row's colour tag is ``C``, 2 where it is ``RGB``."""
    out = np.zeros(rows, dtype=np.int8)
    tags = (tokens.lengths() == 1) & (tokens.first_bytes() == ord("C"))
    rgb = (tokens.lengths() == 3) & (tokens.first_bytes() == ord("R"))
    out[row_of[tags]] = 1
    out[row_of[rgb]] = 2
    return out


def _colour_before_texture(tokens: bulk.BlockTokens, group: np.ndarray, row_of: np.ndarray,
                           rows: int) -> np.ndarray:
    head = tokens.first_bytes()
    length = tokens.lengths()
    colour_at = np.full(rows, -1, dtype=np.int64)
    texture_at = np.full(rows, -1, dtype=np.int64)
    index = np.arange(tokens.count)
    colour = ((length == 1) & (head == ord("C"))) | ((length == 3) & (head == ord("R")))
    texture = (length == 1) & (head == ord("T"))
    colour_at[row_of[colour]] = index[colour]
    texture_at[row_of[texture]] = index[texture]
    return (colour_at < texture_at).astype(np.int8)


def _decode_polygon_row(
    tokens: list[str],
    line: int,
    counters_on: bool,
    columns: _PolygonColumns,
    source: SourceText,
    report: IssueSink,
) -> None:
    valid = True

    def integer(position: int) -> int:
        nonlocal valid
        value = int(tokens[position])
        if abs(value) > INT32_MAX:
            valid = False
            report(invalid_number(source, line, position,
                                   f"the index {tokens[position]} does not fit in 32 bits"))
            return 0
        return value

    position = 0
    lead: list[int] = []
    while tokens[position] != "v":
        lead.append(integer(position))
        position += 1
    groups: dict[str, list[int]] = {}
    normal: tuple[float, float, float] | None = None
    texture: int | None = None
    color: tuple[int, tuple[float, float, float]] | None = None
    tail_order = 0
    while position < len(tokens):
        tag = tokens[position]
        position += 1
        if tag in ("v", "n", "t"):
            indices: list[int] = []
            while position < len(tokens) and tokens[position] not in _TAGS:
                indices.append(integer(position))
                position += 1
            groups[tag] = indices
        elif tag == "N":
            normal = (float(tokens[position]), float(tokens[position + 1]), float(tokens[position + 2]))
            position += 3
        elif tag == "T":
            texture = integer(position)
            position += 1
        else:  # C or RGB
            rgb = (float(tokens[position]), float(tokens[position + 1]), float(tokens[position + 2]))
            color = (1 if tag == "C" else 2, rgb)
            if texture is None:
                tail_order = 1
            position += 3
    if color is None or texture is None:
        tail_order = 0
    columns.add(line, valid, lead, counters_on, groups, normal, texture, color, tail_order)
