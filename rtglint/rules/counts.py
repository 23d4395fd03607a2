"""RTG2xx: declared counts against what the file holds.

A wrong count is fixed (safe) by setting it to what the file holds, where that is certain:
the list it counts is there, and no syntax problem the parser skipped lines for (RTG101,
RTG102, RTG104, RTG105, RTG407) lies in the section it counts, since skipped lines may be
the rows the count was right about.
"""

from __future__ import annotations

import bisect
from collections.abc import Callable, Iterator
from typing import TYPE_CHECKING

from rtglint.model.document import Count, Document, ObjectSection, PolygonSection, RowList, Word
from rtglint.model.joined import joined_polygons
from rtglint.model.rows import NO_NUM_VERTS, IndexGroup
from rtglint.reading.dialect import Dialect
from rtglint.reading.findings import Edit, Finding, Fix, Related, pointer
from rtglint.reading.source import Span
from rtglint.rules.registry import RuleContext, Severity, rule

if TYPE_CHECKING:
    import numpy as np

_BOTH = (Dialect.RTG18, Dialect.RTG20)

# Codes of problems the parser skipped lines for: a count over a region holding one is not
# fixed (the skipped lines may be what the count counted).
SKIPPING_CODES = frozenset({"RTG101", "RTG102", "RTG104", "RTG105", "RTG407"})


def _skipped_lines(doc: Document) -> list[int]:
    """The lines of the document's problems that made the parser skip lines, sorted."""
    derived = doc.derived
    found = derived.skipped_lines
    if found is None:
        found = derived.skipped_lines = sorted(
            issue.finding.span.line for issue in doc.issues if issue.code in SKIPPING_CODES)
    return found


def undisturbed(doc: Document, first: int, last: int | None = None) -> bool:
    """Whether no line from ``first`` to ``last`` (default: the end of the file) held a
    problem the parser skipped lines for."""
    lines = _skipped_lines(doc)
    at = bisect.bisect_left(lines, first)
    return at == len(lines) or (last is not None and lines[at] > last)


def _object_end(obj: ObjectSection) -> int | None:
    """The OBJECT_END line (None: the object runs to the end of the file)."""
    return obj.end.span.line if obj.end is not None else None


def set_count(span: Span, text: str, what: str) -> Fix:
    """The safe fix that writes ``text`` over the count at ``span``."""
    return Fix.safe(f"set {what} to {text}", (Edit(span, text),))


@rule(
    "RTG201", "object-count-mismatch", Severity.ERROR,
    "NUMBER_OF_OBJECTS declares {declared} but the file has {actual} OBJECT_START sections",
    summary="NUMBER_OF_OBJECTS differs from the number of OBJECT_START sections "
            "(Maya: or from the number of hierarchy nodes).",
    bad="""
    NUMBER_OF_OBJECTS 2
    ...
    OBJECT_START box v8 p6
    ...
    OBJECT_END box
    """,
    good="""
    NUMBER_OF_OBJECTS 1
    ...
    OBJECT_START box v8 p6
    ...
    OBJECT_END box
    """,
    dialects=_BOTH,
    fix="safe",
)
def object_count_mismatch(doc: Document, ctx: RuleContext) -> Iterator[Finding]:
    """Readers that trust NUMBER_OF_OBJECTS allocate and loop by it: a count that is too
    high reads past the last object, one that is too low drops objects silently. Maya's
    rtgExport counts every hierarchy node (G and P) instead of the OBJECT_START blocks,
    so under the Maya profile a count equal to the number of hierarchy nodes is accepted.
    Fix the count, or restore the missing objects. `--fix` sets the count as the profile
    counts (the hierarchy nodes under Maya when there is a hierarchy, else the OBJECT_START
    sections) when no line of the file was skipped as a syntax problem."""
    for line in doc.counters:
        if line.tag.text != "NUMBER_OF_OBJECTS" or line.value.value is None:
            continue
        declared = line.value.value
        actual = len(doc.objects)
        if declared == actual:
            continue
        if ctx.maya and doc.hierarchy is not None and declared == len(doc.hierarchy.nodes):
            continue
        fix = None
        if undisturbed(doc, 1):
            counted = len(doc.hierarchy.nodes) if ctx.maya and doc.hierarchy is not None else actual
            fix = set_count(line.value.span, str(counted), "NUMBER_OF_OBJECTS")
        yield Finding(line.value.span, {"declared": declared, "actual": actual},
                      pointer=pointer("counters", "NUMBER_OF_OBJECTS"), fix=fix)


def _count_mismatch(doc: Document, letter: str, tag: str,
                    section: Callable[[ObjectSection], RowList | PolygonSection | None],
                    ) -> Iterator[Finding]:
    """A counter `<letter><N>` on OBJECT_START against the rows of the object's list (a
    missing list has 0 rows). The fix sets the counter to the rows of a list that is there
    (a missing list is more likely the defect than its counter)."""
    for obj in doc.objects:
        counter = obj.counter(letter)
        if counter is None or counter.value is None:
            continue
        found = section(obj)
        actual = 0 if found is None else found.count
        if counter.value == actual:
            continue
        related = () if found is None else (Related(found.tag.span, f"{tag} list starts here"),)
        fix = None
        if found is not None and undisturbed(doc, obj.start.span.line, _object_end(obj)):
            fix = set_count(counter.span, f"{letter}{actual}", f"the {letter} counter")
        yield Finding(counter.span, {"declared": counter.value, "actual": actual},
                      pointer=obj.pointer, related=related, fix=fix)


@rule(
    "RTG202", "vertex-count-mismatch", Severity.ERROR,
    "OBJECT_START declares v{declared} but VERTEX has {actual} rows",
    summary="`v<N>` on OBJECT_START differs from the rows in VERTEX.",
    bad="""
    OBJECT_START tri v4 p1
    VERTEX world
      0 0 0
      1 0 0
      0 1 0
    """,
    good="""
    OBJECT_START tri v3 p1
    VERTEX world
      0 0 0
      1 0 0
      0 1 0
    """,
    dialects=_BOTH,
    fix="safe",
)
def vertex_count_mismatch(doc: Document, ctx: RuleContext) -> Iterator[Finding]:
    """Readers size the vertex array from `v<N>` and then read that many rows: with a count
    that is too high they read the next list's tag as a vertex, with one too low they stop
    early and take the remaining vertices for the next list. Either way every later index
    points at the wrong place. A missing VERTEX list counts as 0 rows. Fix the counter or
    restore the rows; `--fix` sets the counter to the rows of a VERTEX list that is there."""
    yield from _count_mismatch(doc, "v", "VERTEX", lambda obj: obj.vertex)


@rule(
    "RTG203", "normal-count-mismatch", Severity.ERROR,
    "OBJECT_START declares n{declared} but NORMAL has {actual} rows",
    summary="`n<N>` on OBJECT_START differs from the rows in NORMAL.",
    bad="""
    OBJECT_START tri v3 n3 p1
    ...
    NORMAL
      0 0 1
      0 0 1
    """,
    good="""
    OBJECT_START tri v3 n2 p1
    ...
    NORMAL
      0 0 1
      0 0 1
    """,
    dialects=_BOTH,
    fix="safe",
)
def normal_count_mismatch(doc: Document, ctx: RuleContext) -> Iterator[Finding]:
    """Readers read exactly `n<N>` normal rows, so a wrong count shifts every list after
    NORMAL. The normal count is independent of the vertex count (Maya writes one normal per
    face-vertex: `n12699` with `v2131`), so only the NORMAL rows are compared. A missing
    NORMAL list counts as 0 rows. `--fix` sets the counter to the rows of a NORMAL list
    that is there."""
    yield from _count_mismatch(doc, "n", "NORMAL", lambda obj: obj.normal)


@rule(
    "RTG204", "texcoord-count-mismatch", Severity.ERROR,
    "OBJECT_START declares t{declared} but TEXCOORD has {actual} rows",
    summary="`t<N>` on OBJECT_START differs from the rows in TEXCOORD.",
    bad="""
    OBJECT_START tri v3 t3 p1
    ...
    TEXCOORD
      0 0
      1 0
    """,
    good="""
    OBJECT_START tri v3 t2 p1
    ...
    TEXCOORD
      0 0
      1 0
    """,
    dialects=_BOTH,
    fix="safe",
)
def texcoord_count_mismatch(doc: Document, ctx: RuleContext) -> Iterator[Finding]:
    """Readers read exactly `t<N>` texture coordinate rows, so a wrong count shifts the
    POLYGON list that follows. The count is independent of the vertex count (`t443` with
    `v243` is normal). A missing TEXCOORD list counts as 0 rows. `--fix` sets the counter
    to the rows of a TEXCOORD list that is there."""
    yield from _count_mismatch(doc, "t", "TEXCOORD", lambda obj: obj.texcoord)


@rule(
    "RTG205", "polygon-count-mismatch", Severity.ERROR,
    "OBJECT_START declares p{declared} but POLYGON has {actual} rows",
    summary="`p<N>` on OBJECT_START differs from the rows in POLYGON.",
    bad="""
    OBJECT_START tri v3 p2
    ...
    POLYGON
    3 v 0 1 2 RGB 255 0 0
    OBJECT_END tri
    """,
    good="""
    OBJECT_START tri v3 p1
    ...
    POLYGON
    3 v 0 1 2 RGB 255 0 0
    OBJECT_END tri
    """,
    dialects=_BOTH,
    fix="safe",
)
def polygon_count_mismatch(doc: Document, ctx: RuleContext) -> Iterator[Finding]:
    """Readers loop `p<N>` times over polygon lines: a count that is too high reads
    OBJECT_END (and the next object) as polygons, one too low leaves polygons behind that
    the reader then takes for the next section. A missing POLYGON list counts as 0 rows.
    `--fix` sets the counter to the rows of a POLYGON list that is there."""
    yield from _count_mismatch(doc, "p", "POLYGON", lambda obj: obj.polygon)


def _declared_count(doc: Document, count: Count | None, actual: int, where: str, *, what: str,
                    end: Word | None, certain: bool = True) -> Iterator[Finding]:
    """A section's declared count against what it holds (nothing when the count is unknown);
    fixed when ``actual`` is ``certain`` and nothing was skipped from the count's line to
    the section's ``end`` tag (the end of the file where it is missing)."""
    if count is not None and count.value is not None and count.value != actual:
        last = end.span.line if end is not None else None
        fix = None
        if certain and undisturbed(doc, count.span.line, last):
            fix = set_count(count.span, str(actual), what)
        yield Finding(count.span, {"declared": count.value, "actual": actual}, pointer=where, fix=fix)


@rule(
    "RTG206", "material-count-mismatch", Severity.ERROR,
    "MATERIAL_LIST declares {declared} materials but {actual} MATERIAL blocks follow",
    summary="The MATERIAL_LIST count differs from the MATERIAL blocks in it.",
    bad="""
    MATERIAL_LIST 2
        MATERIAL 0
        NAME lambert1
        ...
    END_MATERIAL_LIST
    """,
    good="""
    MATERIAL_LIST 1
        MATERIAL 0
        NAME lambert1
        ...
    END_MATERIAL_LIST
    """,
    dialects=(Dialect.RTG20,),
    fix="safe",
)
def material_count_mismatch(doc: Document, ctx: RuleContext) -> Iterator[Finding]:
    """Readers allocate the material table from the MATERIAL_LIST count (RTGlib holds at
    most 128) and may stop reading after that many blocks, or leave slots empty that a
    USES_MATERIAL index then points at. Fix the count to the number of MATERIAL blocks
    (`--fix` does)."""
    for materials in doc.material_lists:
        yield from _declared_count(doc, materials.count, len(materials.materials), materials.pointer,
                                   what="the MATERIAL_LIST count", end=materials.end)


@rule(
    "RTG207", "top-level-count-mismatch", Severity.ERROR,
    "HIERARCHY_LIST declares {declared} top-level nodes but {actual} nodes are at level 0",
    summary="The HIERARCHY_LIST top-level count differs from the level-0 node lines.",
    bad="""
    HIERARCHY_LIST H 2 top_level
    0 P box
    END_HIERARCHY_LIST
    """,
    good="""
    HIERARCHY_LIST H 1 top_level
    0 P box
    END_HIERARCHY_LIST
    """,
    dialects=_BOTH,
    fix="safe",
)
def top_level_count_mismatch(doc: Document, ctx: RuleContext) -> Iterator[Finding]:
    """The top-level count tells a reader how many trees to build; RTGlib distrusts it and
    counts the lines that start with level 0 instead, other readers rely on it and lose or
    invent root nodes. Every real Maya file has it right. Fix the count to the number of
    level-0 nodes (`--fix` does, when every level parsed)."""
    for hierarchy in doc.hierarchy_lists:
        actual = sum(1 for node in hierarchy.nodes if node.level.value == 0)
        # (a level that did not parse, RTG106, may have been a 0)
        certain = all(node.level.value is not None for node in hierarchy.nodes)
        yield from _declared_count(doc, hierarchy.top_level_count, actual, hierarchy.pointer,
                                   what="the top-level count", end=hierarchy.end, certain=certain)


def _wrong_lengths(group: IndexGroup, vertices: np.ndarray) -> np.ndarray:
    """Per polygon: the group is written and its length is not ``vertices``. A group no
    polygon writes costs no array of lengths: its answer is one broadcast False."""
    if not group.present.any():
        return group.present  # (all False, one per polygon)
    return group.present & (group.lengths() != vertices)


@rule(
    "RTG208", "polygon-arity-mismatch", Severity.ERROR,
    "the polygon's {mismatch} but its v list has {vertices} indices",
    summary="A polygon's num_verts, or its n/t index lists, differ from its number of v indices.",
    bad="""
    POLYGON
    4 v 0 1 2 n 0 1 2 RGB 255 0 0
    """,
    good="""
    POLYGON
    3 v 0 1 2 n 0 1 2 RGB 255 0 0
    """,
    dialects=_BOTH,
    fix="safe",
)
def polygon_arity_mismatch(doc: Document, ctx: RuleContext) -> Iterator[Finding]:
    """The manual says num_verts, the `n` list and the `t` list each hold as many entries
    as the `v` list. Readers that trust num_verts (the 3Dfx reader) read the wrong number
    of indices and lose their place in the line; readers that pair `v`, `n` and `t` by
    position attach normals or coordinates to the wrong corners. Maya writes no num_verts;
    then only the `n`/`t` lists are compared. A num_verts that alone disagrees is fixed
    (safe) to the number of `v` indices; a short or long `n`/`t` list is not."""
    for joined in joined_polygons(doc):
        rows = joined.rows
        vertices = rows.v.lengths()
        wrong_count = (rows.num_verts != NO_NUM_VERTS) & (rows.num_verts != vertices)
        wrong_normals = _wrong_lengths(rows.n, vertices)
        wrong_texcoords = _wrong_lengths(rows.t, vertices)
        bad = (rows.valid & (wrong_count | wrong_normals | wrong_texcoords)).nonzero()[0]
        for obj, row, r in joined.locate(bad):
            parts = []
            if wrong_count[r]:
                parts.append(f"num_verts is {int(rows.num_verts[r])}")
            if wrong_normals[r]:
                parts.append(f"n list has {rows.n.of(r).shape[0]} indices")
            if wrong_texcoords[r]:
                parts.append(f"t list has {rows.t.of(r).shape[0]} indices")
            line = int(rows.lines[r])
            fix = None
            if len(parts) == 1 and wrong_count[r]:  # num_verts alone: it counts the v list
                fix = set_count(doc.source.token_span(line, int(rows.lead[r]) - 1),
                                str(int(vertices[r])), "num_verts")
            yield Finding(doc.source.line_span(line),
                          {"mismatch": " and ".join(parts), "vertices": int(vertices[r])},
                          pointer=pointer("objects", obj.index, "polygons", row), fix=fix)


@rule(
    "RTG209", "texture-entry-count-mismatch", Severity.ERROR,
    "TEXTURE_TABLE declares {declared} entries but {actual} entry lines follow",
    summary="The TEXTURE_TABLE entry count differs from the entry lines.",
    bad="""
    TEXTURE_TABLE box.bin 2 entries (header: 82 bytes)
    RGBA 32 32 Shader#2 4096
    END_TEXTURE_TABLE box.bin
    """,
    good="""
    TEXTURE_TABLE box.bin 1 entries (header: 82 bytes)
    RGBA 32 32 Shader#2 4096
    END_TEXTURE_TABLE box.bin
    """,
    dialects=(Dialect.RTG18,),
    fix="safe",
)
def texture_entry_count_mismatch(doc: Document, ctx: RuleContext) -> Iterator[Finding]:
    """The 1.x readers read exactly the declared number of entry lines and then seek
    through the .bin by the entries' byte sizes: a wrong count reads END_TEXTURE_TABLE as an
    entry or leaves textures unread, and every texture after the gap is taken from the
    wrong offset. Fix the count to the number of entry lines (`--fix` does)."""
    for table in doc.texture_tables:
        yield from _declared_count(doc, table.count, len(table.entries), table.pointer,
                                   what="the entry count", end=table.end)


@rule(
    "RTG210", "color-count-mismatch", Severity.ERROR,
    "COLOR has {actual} rows but the object has {expected} {unit}",
    summary="COLOR rows differ from the vertex count (PowerAnimator) or the polygon corners (Maya).",
    bad="""
    OBJECT_START tri v3 p1
    VERTEX world
    ...(3 rows)
    COLOR
      255 0 0
      255 0 0
    """,
    good="""
    OBJECT_START tri v3 p1
    VERTEX world
    ...(3 rows)
    COLOR
      255 0 0
      255 0 0
      255 0 0
    """,
    dialects=_BOTH,
)
def color_count_mismatch(doc: Document, ctx: RuleContext) -> Iterator[Finding]:
    """PowerAnimator's COLOR list is "indexed in the same way as the vertex list": one row
    per vertex. Maya's rtgExport writes one row per polygon corner instead (624 colours
    for 208 triangles), with no counter and no colour index in the polygons, so the
    mapping is implicit and only holds when the count is exact. On Maya n-gon meshes
    3 × p is accepted too, since no real n-gon file with colours is known."""
    for obj in doc.objects:
        if obj.color is None:
            continue
        actual = obj.color.count
        if ctx.maya:
            yield from _maya_color_count(doc, obj, actual)
            continue
        if obj.vertex is not None:
            expected = obj.vertex.count
            related = (Related(obj.vertex.tag.span, "VERTEX list starts here"),)
        else:
            counter = obj.counter("v")
            if counter is None or counter.value is None:
                continue
            expected = counter.value
            related = (Related(counter.span, "vertex count declared here"),)
        if actual != expected:
            yield Finding(obj.color.tag.span, {"actual": actual, "expected": expected, "unit": "vertices"},
                          pointer=obj.pointer, related=related)


def _maya_color_count(doc: Document, obj: ObjectSection, actual: int) -> Iterator[Finding]:
    assert obj.color is not None
    polygons = obj.polygon.rows if obj.polygon is not None else None
    count = 0 if polygons is None else len(polygons)
    corners = 0 if polygons is None else int(polygons.v.lengths().sum())
    if actual in (corners, 3 * count):
        return
    if polygons is not None and not bool(polygons.valid.all()):
        return  # a polygon row did not parse: its corners are unknown
    related = () if obj.polygon is None else (Related(obj.polygon.tag.span, "POLYGON list starts here"),)
    yield Finding(obj.color.tag.span, {"actual": actual, "expected": corners, "unit": "polygon corners"},
                  pointer=obj.pointer, related=related)
