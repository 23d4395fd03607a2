"""RTG6xx: geometry and values.

Every check here runs over the bulk row arrays of :mod:`rtglint.model.rows` with numpy and
builds a :class:`Finding` only for the rows it reports. Rows that did not parse (``valid``
False: a syntax error was reported) are skipped. A value that is not finite is RTG604's
alone: the other checks leave nan and inf out, so one bad token gives one finding.
"""

from __future__ import annotations

import math
from collections.abc import Iterator

import numpy as np

from rtglint.model.document import Document, Joined, ObjectSection, Real, TransformLine
from rtglint.model.joined import joined_polygons, joined_rows
from rtglint.model.rows import PolygonList, RowTable, unsigned
from rtglint.reading.dialect import Dialect
from rtglint.reading.findings import Finding, Related, pointer
from rtglint.reading.source import Span
from rtglint.rules.registry import RuleContext, Severity, rule

NORMAL_TOLERANCE = 1e-3
COLOR_MIN = 0.0
COLOR_MAX = 255.0

# The row lists of an object: (attribute, the list's tag, the pointer segment of its rows).
_ROW_LISTS = (
    ("vertex", "VERTEX", "vertices"),
    ("color", "COLOR", "colors"),
    ("normal", "NORMAL", "normals"),
    ("texcoord", "TEXCOORD", "texcoords"),
)
_AXES = "xyz"


# --- helpers ------------------------------------------------------------------------------------
def _tokens_span(doc: Document, line: int, first: int, last: int) -> Span:
    """From the ``first`` to the ``last`` whitespace token of ``line`` (0-based, inclusive)."""
    return doc.source.tokens_span(line, first, last)


def _row_values_span(doc: Document, rows: RowTable, row: int) -> Span:
    """A numeric row from its first value token to its last (the counter left out)."""
    width = max(int(rows.widths[row]), 1)
    first = rows.value_token(row, 0)
    return _tokens_span(doc, int(rows.lines[row]), first, first + width - 1)


def _polygon_tail_span(doc: Document, polygons: PolygonList, row: int, letter: str) -> Span:
    """The three values after a polygon's ``N`` or colour (``C``/``RGB``) tag."""
    line = int(polygons.lines[row])
    return _tokens_span(doc, line, polygons.token_index(row, letter, 0),
                        polygons.token_index(row, letter, 2))


def _token_text(doc: Document, span: Span) -> str:
    return doc.source.line_text(span.line)[span.column - 1 : span.end_column - 1]


def _object_name(obj: ObjectSection) -> str:
    return obj.name.text if obj.name is not None else f"object {obj.index}"


def _number(value: float) -> str:
    return f"{value:.6g}"


_CHUNK = 1 << 20  # rows or index entries at a time: bounded temporaries on a big list
_SORT_CHUNK = 1 << 17  # index entries at a time where each costs several int64 temporaries


def _repeated_vertices(polygons: PolygonList) -> tuple[np.ndarray, np.ndarray]:
    """Per polygon: how many ``v`` indices it writes and how many of them repeat an earlier
    one of the same polygon (``[0, 1, 2, 2]`` → 4 and 1). Polygons are taken a run of about
    :data:`_SORT_CHUNK` indices at a time (each polygon whole), so the sort keys stay small
    (five int64 temporaries of the run: 10 MiB)."""
    group = polygons.v
    lengths = group.lengths()
    count = len(polygons)
    repeats = np.zeros(count, dtype=np.int32)
    start = group.start
    first = 0
    while first < count:
        # the polygons from `first` whose indices fit in one chunk (at least one polygon)
        last = int(np.searchsorted(start, int(start[first]) + _SORT_CHUNK, side="right")) - 1
        last = min(max(last, first + 1), count)
        a, b = int(start[first]), int(start[last])
        if b > a:
            repeats[first:last] = _repeats(group.index[a:b], lengths[first:last])
        first = last
    return lengths, repeats


def _repeats(index: np.ndarray, lengths: np.ndarray) -> np.ndarray:
    """How many of each polygon's indices repeat an earlier one (its indices in a row in
    ``index``, ``lengths`` of them per polygon)."""
    count = int(lengths.shape[0])
    owner = np.repeat(np.arange(count, dtype=np.int64), lengths)
    index = index.astype(np.int64)
    low = int(index.min())
    spread = int(index.max()) - low + 1
    if count * spread < 2**62:  # one sort of a combined (polygon, index) key
        keys = np.sort(owner * spread + (index - low))
        same = keys[1:] == keys[:-1]
        owner_sorted = keys // spread
    else:
        order = np.lexsort((index, owner))
        owner_sorted = owner[order]
        index_sorted = index[order]
        same = (owner_sorted[1:] == owner_sorted[:-1]) & (index_sorted[1:] == index_sorted[:-1])
    return np.bincount(owner_sorted[1:][same], minlength=count)


# Squared lengths inside this band are within the tolerance beyond any doubt of rounding
# (the band is narrowed by 1e-9, far more than the squares' rounding): only the rows
# outside it get the exact test, on their length.
_INSIDE = ((1 - NORMAL_TOLERANCE) ** 2 * (1 + 1e-9), (1 + NORMAL_TOLERANCE) ** 2 * (1 - 1e-9))


def _off_unit(values: np.ndarray, valid: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The rows (indices) of finite, valid normals (n × 3) whose length is off 1 by more
    than the tolerance, and those lengths, :data:`_CHUNK` rows at a time (the squares of a
    million-row list at once would be its size again). The squares are added column by
    column, left to right: the same sums, to the bit, as ``sum(axis=1)`` of so few columns,
    without its slow reduction over short rows. A NaN length is never off."""
    found: list[np.ndarray] = []
    lengths: list[np.ndarray] = []
    size = min(values.shape[0], _CHUNK)
    total, square = np.empty(size, dtype=np.float64), np.empty(size, dtype=np.float64)
    valid = np.asarray(valid)
    with np.errstate(invalid="ignore", over="ignore"):
        for a in range(0, values.shape[0], _CHUNK):
            part = values[a : a + _CHUNK]
            rows = part.shape[0]
            np.multiply(part[:, 0], part[:, 0], out=total[:rows])
            for column in range(1, part.shape[1]):
                np.multiply(part[:, column], part[:, column], out=square[:rows])
                total[:rows] += square[:rows]
            sums = total[:rows]
            outside = ((sums < _INSIDE[0]) | (sums > _INSIDE[1])).nonzero()[0]
            if not outside.size:
                continue
            length = np.sqrt(sums[outside])
            off = np.abs(length - 1.0) > NORMAL_TOLERANCE
            outside, length = outside[off], length[off]
            keep = valid[a + outside] & np.isfinite(part[outside]).all(axis=1)
            found.append(a + outside[keep])
            lengths.append(length[keep])
    if not found:
        return np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.float64)
    return np.concatenate(found), np.concatenate(lengths)


def _repeat_findings(doc: Document, joined: Joined[PolygonList], rows: np.ndarray) -> Iterator[Finding]:
    """One finding per polygon (joined row in ``rows``): its line, which indices repeat, and
    the second occurrence of the first repeated index as related."""
    polygons = joined.rows
    for obj, row, at in joined.locate(rows):
        indices = polygons.v.of(at)
        seen: dict[int, int] = {}
        repeated: list[int] = []
        second: int | None = None
        for k, index in enumerate(indices.tolist()):
            if index in seen:
                if index not in repeated:
                    repeated.append(index)
                if second is None:
                    second = k
            else:
                seen[index] = k
        line = int(polygons.lines[at])
        related: tuple[Related, ...] = ()
        if second is not None:
            span = doc.source.token_span(line, polygons.token_index(at, "v", second))
            related = (Related(span, f"vertex {indices[second]} again"),)
        yield Finding(
            doc.source.line_span(line),
            {"polygon": row, "object": _object_name(obj), "corners": len(indices),
             "distinct": len(seen), "repeated": ", ".join(str(i) for i in repeated)},
            pointer=pointer("objects", obj.index, "polygons", row),
            related=related,
        )


def _quad_triangles(lengths: np.ndarray, repeats: np.ndarray) -> np.ndarray:
    """A 4-index polygon that repeats exactly one vertex once: three distinct corners."""
    return (lengths == 4) & (repeats == 1)


# --- RTG601 / RTG608 ----------------------------------------------------------------------------
@rule(
    "RTG601", "degenerate-polygon", Severity.WARNING,
    "polygon {polygon} of {object} lists {corners} vertex indices but only {distinct} "
    "distinct ones (repeated: {repeated})",
    summary="A polygon repeats a vertex index (a zero-area corner).",
    bad="POLYGON\n4 v 0 1 1 2",
    good="POLYGON\n4 v 0 1 2 3",
    dialects=(Dialect.RTG18, Dialect.RTG20),
)
def degenerate_polygon(doc: Document, ctx: RuleContext) -> Iterator[Finding]:
    """
    A polygon that names the same vertex twice has a zero-length edge: renderers draw a
    sliver or nothing, normal and tangent generation divides by zero, and strippers and
    collision builders reject it. Remove the repeated index (or the polygon) in the
    modeller and export again. Polygons with fewer than three indices are RTG602's only.
    The one known deliberate case, an RTG 1.8 "Quads Only" triangle written as a quad
    with one vertex twice, is RTG608 (info) instead.
    """
    for joined in joined_polygons(doc):
        polygons = joined.rows
        lengths, repeats = _repeated_vertices(polygons)
        offending = polygons.valid & (lengths >= 3) & (repeats > 0)
        if ctx.dialect is Dialect.RTG18:
            offending &= ~_quad_triangles(lengths, repeats)
        yield from _repeat_findings(doc, joined, offending.nonzero()[0])


@rule(
    "RTG608", "quad-written-as-triangle", Severity.INFO,
    "polygon {polygon} of {object} is a triangle written as a quad: {corners} vertex "
    "indices, {distinct} distinct (repeated: {repeated})",
    summary="RTG 1.8: a 4-vertex polygon repeating one vertex, a triangle from \"Quads Only\" "
            "(the RTG601 variant).",
    bad="POLYGON\n4 v 0 1 2 2",
    good="POLYGON\n3 v 0 1 2",
    dialects=(Dialect.RTG18,),
)
def quad_written_as_triangle(doc: Document, ctx: RuleContext) -> Iterator[Finding]:
    """
    The RTG 1.8 converter's "Quads Only" geometry mode writes every triangle as a
    degenerate quad, one of whose vertices appears twice. That is the mode working as
    documented, not damage, so this variant of RTG601 (degenerate-polygon) is only
    information: a reader that needs real quads gets a zero-length edge here. Export with
    "Tris & Quads" or "N-Sided" to get the triangle as a triangle. RTG 2.0 writes
    polygons as modelled, so there the same shape is an RTG601 warning.
    """
    for joined in joined_polygons(doc):
        lengths, repeats = _repeated_vertices(joined.rows)
        offending = joined.rows.valid & _quad_triangles(lengths, repeats)
        yield from _repeat_findings(doc, joined, offending.nonzero()[0])


# --- RTG602 -------------------------------------------------------------------------------------
@rule(
    "RTG602", "too-few-vertices", Severity.ERROR,
    "polygon {polygon} of {object} has {count} vertex indices; a polygon needs at least 3",
    summary="A polygon with fewer than 3 vertex indices.",
    bad="POLYGON\n2 v 0 1",
    good="POLYGON\n3 v 0 1 2",
    dialects=(Dialect.RTG18, Dialect.RTG20),
)
def too_few_vertices(doc: Document, ctx: RuleContext) -> Iterator[Finding]:
    """
    A polygon of one or two vertices (or none) has no area: it is a point or a line. The
    exporters never write one ("polygons with less than 3 vertices are NOT processed"), so
    it comes from a hand edit or a damaged file, and readers that triangulate as a fan
    read past the polygon's indices. Delete the line (and fix the object's `p` count).
    """
    for joined in joined_polygons(doc):
        polygons = joined.rows
        lengths = polygons.v.lengths()
        for obj, row, at in joined.locate((polygons.valid & (lengths < 3)).nonzero()[0]):
            yield Finding(doc.source.line_span(int(polygons.lines[at])),
                          {"polygon": row, "object": _object_name(obj), "count": int(lengths[at])},
                          pointer=pointer("objects", obj.index, "polygons", row))


# --- RTG603 -------------------------------------------------------------------------------------
@rule(
    "RTG603", "non-unit-normal", Severity.WARNING,
    "{what} of {object} has length {length}, not 1",
    summary="A vertex NORMAL row or polygon `N` normal whose length is off 1 by more than 1e-3 "
            "(zero normals included).",
    bad="NORMAL\n  0.000000 0.000000 0.000000",
    good="NORMAL\n  0.000000 1.000000 0.000000",
    dialects=(Dialect.RTG18, Dialect.RTG20),
)
def non_unit_normal(doc: Document, ctx: RuleContext) -> Iterator[Finding]:
    """
    Readers feed normals straight into lighting, which assumes unit length: a longer or
    shorter normal brightens or darkens the surface, and a zero normal (degenerate faces
    in the modeller, or a hand edit) gives black or NaN shading. The tolerance is 1e-3,
    far above the rounding of `%f` output. Recompute the normals in the modeller (or
    normalise them) and export again.
    """
    for joined in joined_rows(doc, "normal"):
        rows = joined.rows
        found, lengths = _off_unit(rows.values[:, :3], rows.valid)
        for (obj, row, at), length in zip(joined.locate(found), lengths.tolist(), strict=True):
            yield Finding(_row_values_span(doc, rows, at),
                          {"what": f"NORMAL row {row}", "object": _object_name(obj),
                           "length": _number(length)},
                          pointer=pointer("objects", obj.index, "normals", row))
    for polygons_joined in joined_polygons(doc):
        polygons = polygons_joined.rows
        if not polygons.has_normal.any():
            continue
        found, lengths = _off_unit(polygons.normal, polygons.valid & polygons.has_normal)
        for (obj, row, at), length in zip(polygons_joined.locate(found), lengths.tolist(), strict=True):
            yield Finding(_polygon_tail_span(doc, polygons, at, "N"),
                          {"what": f"the N normal of polygon {row}", "object": _object_name(obj),
                           "length": _number(length)},
                          pointer=pointer("objects", obj.index, "polygons", row))


# --- RTG604 -------------------------------------------------------------------------------------
def _non_finite_reals(values: tuple[Real, ...], where: str, path: str) -> Iterator[Finding]:
    for real in values:
        if not math.isfinite(real.value):
            yield Finding(real.span, {"value": real.text, "where": where}, pointer=path)


def _non_finite_transforms(lines: tuple[TransformLine, ...], owner: str, path: str) -> Iterator[Finding]:
    for line in lines:
        yield from _non_finite_reals(line.values, f"the {line.tag.text} line of {owner}", path)


@rule(
    "RTG604", "non-finite-number", Severity.ERROR,
    "{value} in {where} is not a finite number",
    summary="nan or inf anywhere: rows, polygon normals and colours, materials, transforms, "
            "animation values.",
    bad="VERTEX world\n  0.000000 nan 0.000000",
    good="VERTEX world\n  0.000000 0.000000 0.000000",
)
def non_finite_number(doc: Document, ctx: RuleContext) -> Iterator[Finding]:
    """
    `nan` and `inf` are what C's `printf("%f")` writes for a failed computation (a
    normal of a zero-area face, a division by a zero scale). `scanf` reads them back on
    some C libraries and not on others, and once read they spread through every matrix
    and bounding box they touch. Fix the source data (often a degenerate face or a zero
    scale in the scene) and export again.
    """
    source = doc.source
    for attribute, tag, segment in _ROW_LISTS:
        for joined in joined_rows(doc, attribute):
            rows: RowTable = joined.rows
            if np.isfinite(rows.values).all():
                continue  # a shortcut only: NaN pads short and invalid rows
            columns = np.arange(rows.values.shape[1])[None, :]
            present = rows.valid[:, None] & (columns < rows.widths.astype(np.int64)[:, None])
            bad_rows, bad_columns = np.nonzero(present & ~np.isfinite(rows.values))
            for (obj, row, at), k in zip(joined.locate(bad_rows), bad_columns.tolist(), strict=True):
                span = source.token_span(int(rows.lines[at]), rows.value_token(at, k))
                yield Finding(span, {"value": _token_text(doc, span),
                                     "where": f"{tag} row {row} of {_object_name(obj)}"},
                              pointer=pointer("objects", obj.index, segment, row))
    for polygons_joined in joined_polygons(doc):
        polygons = polygons_joined.rows
        for letter, present, values, label in (
            ("N", polygons.has_normal, polygons.normal, "the N normal"),
            ("C", polygons.color_tag > 0, polygons.color, "the colour"),
        ):
            if not present.any():
                continue  # (no such tail: its column is a broadcast of zeros)
            bad_rows, bad_columns = np.nonzero((polygons.valid & present)[:, None] & ~np.isfinite(values))
            for (obj, row, at), k in zip(polygons_joined.locate(bad_rows), bad_columns.tolist(), strict=True):
                span = source.token_span(int(polygons.lines[at]), polygons.token_index(at, letter, k))
                yield Finding(span, {"value": _token_text(doc, span),
                                     "where": f"{label} of polygon {row} of {_object_name(obj)}"},
                              pointer=pointer("objects", obj.index, "polygons", row))
    for materials in doc.material_lists:
        for material in materials.materials:
            label = material.name.text if material.name is not None else material.index.text
            for prop in material.properties:
                yield from _non_finite_reals(prop.values, f"{prop.tag.text} of MATERIAL {label}",
                                             material.pointer)
    for hierarchy in doc.hierarchy_lists:
        for node in hierarchy.nodes:
            yield from _non_finite_transforms(node.transforms, f"node {node.name.text}", node.pointer)
    for animation in doc.animation_lists:
        for frame in animation.frames:
            frame_label = frame.number.text if frame.number is not None else "?"
            if frame.number is not None:
                yield from _non_finite_reals((frame.number,), "a FRAME line", frame.pointer)
            for record in frame.records:
                owner = f"FRAME {frame_label}" + (f" record {record.name.text}" if record.name else "")
                yield from _non_finite_transforms(record.transforms, owner, record.pointer)
    stream = doc.stream
    if stream:  # a value per channel per frame: texts and spans only for a finding
        bad_frames = ~np.isfinite(stream.frames)
        bad_values = np.flatnonzero(~np.isfinite(stream.values))
        rows = np.searchsorted(stream.start, bad_values, side="right") - 1
        lines = np.union1d(np.flatnonzero(bad_frames), rows)
        firsts, ends = np.searchsorted(rows, lines, side="left"), np.searchsorted(rows, lines, side="right")
        for k, first, end in zip(lines.tolist(), firsts.tolist(), ends.tolist(), strict=True):
            frame = stream.frame(k, source)
            if bad_frames[k]:
                yield from _non_finite_reals((frame,), "a frame stamp", stream.pointer(k))
            channels = stream.line_channels(k)
            for position in bad_values[first:end].tolist():
                j = position - int(stream.start[k])
                yield from _non_finite_reals((stream.value(k, j, source),),
                                             f"{channels[j]} at frame {frame.text[:-1]}", stream.pointer(k))


# --- RTG605 -------------------------------------------------------------------------------------
@rule(
    "RTG605", "unused-vertex", Severity.INFO,
    "{count} of the {total} VERTEX rows of {object} are referenced by no polygon",
    summary="Vertex rows no polygon references (one finding per object, with the count).",
    bad="VERTEX world\n  0 0 0\n  1 0 0\n  0 1 0\n  5 5 5\nPOLYGON\n3 v 0 1 2",
    good="VERTEX world\n  0 0 0\n  1 0 0\n  0 1 0\nPOLYGON\n3 v 0 1 2",
    dialects=(Dialect.RTG18, Dialect.RTG20),
)
def unused_vertex(doc: Document, ctx: RuleContext) -> Iterator[Finding]:
    """
    Vertices no polygon uses cost memory and transform time in every reader, and skew
    bounding boxes and centroids computed from the VERTEX list. They are usually left
    over from deleted faces; clean the mesh ("delete unused vertices") and export again.
    An object with a polygon row that did not parse is left alone: that row may have used
    them.
    """
    # Each object's VERTEX rows are at one place of one joined VERTEX table: mark there what
    # the object's polygons use, table by table, then report each object's unused rows.
    vertex_joins = joined_rows(doc, "vertex")
    where: dict[int, tuple[int, int, int]] = {}  # object index -> (joined, first row, rows)
    for b, joined in enumerate(vertex_joins):
        for k, obj in enumerate(joined.objects):
            where[obj.index] = (b, int(joined.starts[k]), int(joined.starts[k + 1] - joined.starts[k]))
    used = [np.zeros(int(joined.starts[-1]), dtype=bool) for joined in vertex_joins]
    checked: set[int] = {obj.index for obj in doc.objects
                         if obj.vertex is not None and obj.polygon is not None and obj.index in where}
    for polygons_joined in joined_polygons(doc):
        polygons = polygons_joined.rows
        objects = polygons_joined.objects
        located = [where.get(obj.index, (-1, 0, 0)) for obj in objects]
        group = polygons.v
        index = group.index
        if len(objects) == 1:  # a big object: no array per polygon or per index beyond a chunk
            if not polygons.valid.all():
                checked.discard(objects[0].index)  # a polygon row did not parse: it may have used them
            b, first_row, size = located[0]
            if b >= 0:
                for a in range(0, index.shape[0], _CHUNK):  # bounded temporaries
                    part = index[a : a + _CHUNK]
                    used[b][first_row + part[unsigned(part) < size]] = True
            continue
        broken = np.bincount(polygons_joined.per_row(range(len(objects))), weights=~polygons.valid,
                             minlength=len(objects))
        for k in np.flatnonzero(broken).tolist():
            checked.discard(objects[k].index)  # a polygon row did not parse: it may have used them
        owner_join = polygons_joined.per_entry(group, [b for b, _, _ in located])
        first = polygons_joined.per_entry(group, [f for _, f, _ in located])
        size = polygons_joined.per_entry(group, [n for _, _, n in located])
        inside = (owner_join >= 0) & (index >= 0) & (index < size)
        for b in sorted({b for b, _, _ in located if b >= 0}):
            chosen = inside & (owner_join == b)
            used[b][first[chosen] + index[chosen]] = True
    for b, joined in enumerate(vertex_joins):
        vertices = joined.rows
        eligible = joined.per_row([obj.index in checked for obj in joined.objects]).astype(bool)
        for obj, first_unused, at, rest in joined.first_per_object(~used[b] & vertices.valid & eligible):
            assert obj.vertex is not None
            yield Finding(obj.vertex.tag.span,
                          {"count": rest + 1, "total": obj.vertex.count, "object": _object_name(obj),
                           "first": first_unused},
                          pointer=pointer("objects", obj.index, "vertices"),
                          related=(Related(_row_values_span(doc, vertices, at),
                                           f"VERTEX row {first_unused}, the first unused one"),))


# --- RTG606 -------------------------------------------------------------------------------------
def _zero_scales(lines: tuple[TransformLine, ...], owner: str, path: str) -> Iterator[Finding]:
    for line in lines:
        if line.tag.text != "scal:":
            continue
        for k, real in enumerate(line.values[:3]):
            if real.value == 0.0:
                yield Finding(real.span, {"axis": _AXES[k], "owner": owner}, pointer=path)


@rule(
    "RTG606", "zero-scale", Severity.WARNING,
    "the {axis} component of the scal: line of {owner} is 0",
    summary="A hierarchy or animation `scal:` component is 0 (a singular transform).",
    bad="0 P box\ntran: 0 0 0\nrot: 0 0 0\nscal: 1 0 1",
    good="0 P box\ntran: 0 0 0\nrot: 0 0 0\nscal: 1 1 1",
    dialects=(Dialect.RTG18, Dialect.RTG20),
)
def zero_scale(doc: Document, ctx: RuleContext) -> Iterator[Finding]:
    """
    A scale of 0 flattens the node and everything below it, and makes its matrix
    singular: readers that invert it (for normals, for skinning, for picking) divide by
    zero and get inf or NaN. An animated scale that passes through 0 is better keyed to a
    small value, or the node hidden instead.
    """
    for hierarchy in doc.hierarchy_lists:
        for node in hierarchy.nodes:
            yield from _zero_scales(node.transforms, f"node {node.name.text}", node.pointer)
    for animation in doc.animation_lists:
        for frame in animation.frames:
            label = frame.number.text if frame.number is not None else "?"
            for record in frame.records:
                owner = f"FRAME {label}" + (f" record {record.name.text}" if record.name else "")
                yield from _zero_scales(record.transforms, owner, record.pointer)


# --- RTG607 -------------------------------------------------------------------------------------
def _outside(values: np.ndarray) -> np.ndarray:
    with np.errstate(invalid="ignore"):
        return np.isfinite(values) & ((values < COLOR_MIN) | (values > COLOR_MAX))


@rule(
    "RTG607", "color-out-of-range", Severity.WARNING,
    "{what} of {object} is {color}, outside 0..255",
    summary="Colour components outside 0..255 (COLOR rows, RTG 1.8 polygon RGB/C tails).",
    bad="POLYGON\n3 v 0 1 2 RGB 300 0 0",
    good="POLYGON\n3 v 0 1 2 RGB 255 0 0",
    dialects=(Dialect.RTG18, Dialect.RTG20),
)
def color_out_of_range(doc: Document, ctx: RuleContext) -> Iterator[Finding]:
    """
    Colours are bytes: readers scan them with `%d` and divide by 255 or store them in an
    8-bit channel, so a negative value or one above 255 wraps around or saturates into a
    different colour. Maya writes alpha as `1` next to 0–255 RGB; any alpha in 0..255 is
    accepted. Clamp the colour in the scene and export again.
    """
    for joined in joined_rows(doc, "color"):
        rows = joined.rows
        columns = np.arange(rows.values.shape[1])[None, :]
        present = columns < rows.widths.astype(np.int64)[:, None]
        bad = rows.valid & (present & _outside(rows.values)).any(axis=1)
        for obj, row, at in joined.locate(bad.nonzero()[0]):
            width = int(rows.widths[at])
            color = " ".join(_number(float(v)) for v in rows.values[at, :width])
            yield Finding(_row_values_span(doc, rows, at),
                          {"what": f"COLOR row {row}", "object": _object_name(obj), "color": color},
                          pointer=pointer("objects", obj.index, "colors", row))
    for polygons_joined in joined_polygons(doc):
        polygons = polygons_joined.rows
        coloured = polygons.color_tag > 0
        if not coloured.any():
            continue  # (no colour tail: its column is a broadcast of zeros)
        bad = polygons.valid & coloured & _outside(polygons.color).any(axis=1)
        for obj, row, at in polygons_joined.locate(bad.nonzero()[0]):
            color = " ".join(_number(float(v)) for v in polygons.color[at])
            yield Finding(_polygon_tail_span(doc, polygons, at, "C"),
                          {"what": f"the colour of polygon {row}", "object": _object_name(obj),
                           "color": color},
                          pointer=pointer("objects", obj.index, "polygons", row))
