"""RTG3xx: indices and references between sections."""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator, Sequence

import numpy as np

from rtglint.model.document import (
    Count,
    Document,
    HierarchyNode,
    Joined,
    Material,
    RowList,
    TextureEntry,
    Word,
)
from rtglint.model.joined import joined_polygons, joined_rows
from rtglint.model.rows import PolygonList, RowTable, unsigned
from rtglint.reading.dialect import Dialect
from rtglint.reading.findings import Edit, Finding, Fix, Related, pointer
from rtglint.rules.registry import RuleContext, Severity, rule

_BOTH = (Dialect.RTG18, Dialect.RTG20)


# --- polygon indices ---------------------------------------------------------------------------
def _index_out_of_range(doc: Document, letter: str, tag: str, attribute: str) -> Iterator[Finding]:
    """One finding per index of group ``letter`` outside its object's ``attribute`` list
    (valid polygons only). A missing list is reported by the count and flag rules; its
    indices are not checked."""
    for joined in joined_polygons(doc):
        polygons = joined.rows
        group = polygons.group(letter)
        if group.index.size == 0:
            continue
        lists: list[RowList | None] = [getattr(obj, attribute) for obj in joined.objects]
        index = group.index
        counts = [found.count if found is not None else -1 for found in lists]
        if len(counts) == 1:  # one object: one comparison
            if counts[0] < 0:
                continue
            bad = (unsigned(index) >= counts[0]).nonzero()[0]
        else:
            limit = joined.per_entry(group, counts)
            bad = ((limit >= 0) & ((index < 0) | (index >= limit))).nonzero()[0]
        if bad.size == 0:  # (every index in range: nothing to place)
            continue
        owners = np.searchsorted(group.start, bad, side="right") - 1  # the polygon of each
        keep = polygons.valid[owners]
        bad, owners = bad[keep], owners[keep]
        if bad.size == 0:
            continue
        for entry, (obj, row, at) in zip(bad.tolist(), joined.locate(owners), strict=True):
            found = getattr(obj, attribute)
            k = entry - int(group.start[at])
            line = int(polygons.lines[at])
            yield Finding(doc.source.token_span(line, polygons.token_index(at, letter, k)),
                          {"index": int(index[entry]), "rows": found.count},
                          pointer=pointer("objects", obj.index, "polygons", row, letter, k),
                          related=(Related(found.tag.span, f"{tag} list starts here"),))


@rule(
    "RTG301", "vertex-index-out-of-range", Severity.ERROR,
    "v index {index} is out of range: VERTEX has {rows} rows",
    summary="A polygon's `v` index is negative or not below the object's vertex rows.",
    bad="""
    OBJECT_START tri v3 p1
    ...(3 vertices)
    POLYGON
    3 v 0 1 3 RGB 255 0 0
    """,
    good="""
    OBJECT_START tri v3 p1
    ...(3 vertices)
    POLYGON
    3 v 0 1 2 RGB 255 0 0
    """,
    dialects=_BOTH,
)
def vertex_index_out_of_range(doc: Document, ctx: RuleContext) -> Iterator[Finding]:
    """Vertex indices are 0-based into the object's own VERTEX list. An index outside it
    makes C readers read past the end of the vertex array (a crash or garbage geometry);
    it usually means vertices were deleted by hand or objects were spliced. Indices are
    checked against the rows actually present, not the `v<N>` counter."""
    yield from _index_out_of_range(doc, "v", "VERTEX", "vertex")


@rule(
    "RTG302", "normal-index-out-of-range", Severity.ERROR,
    "n index {index} is out of range: NORMAL has {rows} rows",
    summary="A polygon's `n` index is outside the object's NORMAL rows.",
    bad="""
    NORMAL
      0 0 1
    POLYGON
    3 v 0 1 2 n 0 0 1 RGB 255 0 0
    """,
    good="""
    NORMAL
      0 0 1
    POLYGON
    3 v 0 1 2 n 0 0 0 RGB 255 0 0
    """,
    dialects=_BOTH,
)
def normal_index_out_of_range(doc: Document, ctx: RuleContext) -> Iterator[Finding]:
    """Normal indices are 0-based into the object's NORMAL list, which may be longer or
    shorter than VERTEX (Maya writes one normal per face-vertex). An index outside it reads
    past the normal array in C readers and lights the polygon with garbage."""
    yield from _index_out_of_range(doc, "n", "NORMAL", "normal")


@rule(
    "RTG303", "texcoord-index-out-of-range", Severity.ERROR,
    "t index {index} is out of range: TEXCOORD has {rows} rows",
    summary="A polygon's `t` index is outside the object's TEXCOORD rows.",
    bad="""
    TEXCOORD
      0 0
      1 0
    POLYGON
    3 v 0 1 2 t 0 1 2 RGB 255 0 0
    """,
    good="""
    TEXCOORD
      0 0
      1 0
    POLYGON
    3 v 0 1 2 t 0 1 1 RGB 255 0 0
    """,
    dialects=_BOTH,
)
def texcoord_index_out_of_range(doc: Document, ctx: RuleContext) -> Iterator[Finding]:
    """Texture-coordinate indices are 0-based into the object's TEXCOORD list. An index
    outside it reads past the array in C readers and maps the texture with garbage
    coordinates."""
    yield from _index_out_of_range(doc, "t", "TEXCOORD", "texcoord")


def entry_keys(counts: Iterable[Count | None]) -> dict[int, int]:
    """Map each entry's index (its counter when written, else its position) to its position."""
    keys: dict[int, int] = {}
    for position, count in enumerate(counts):
        key = count.value if count is not None and count.value is not None else position
        keys.setdefault(key, position)
    return keys


@rule(
    "RTG304", "texture-index-out-of-range", Severity.ERROR,
    "T {index} names no texture: {table}",
    summary="A polygon's `T k` has no TEXTURE_TABLE entry k.",
    bad="""
    POLYGON
    3 v 0 1 2 T 1
    OBJECT_END tri
    TEXTURE_TABLE tri.bin 1 entries (header: 82 bytes)
    RGBA 32 32 Shader#2 4096
    END_TEXTURE_TABLE tri.bin
    """,
    good="""
    POLYGON
    3 v 0 1 2 T 0
    OBJECT_END tri
    TEXTURE_TABLE tri.bin 1 entries (header: 82 bytes)
    RGBA 32 32 Shader#2 4096
    END_TEXTURE_TABLE tri.bin
    """,
    dialects=(Dialect.RTG18,),
)
def texture_index_out_of_range(doc: Document, ctx: RuleContext) -> Iterator[Finding]:
    """`T k` selects entry k of the TEXTURE_TABLE at the end of the file, and through it
    the pixels in the .bin. An index with no entry makes the 1.x readers index past their
    texture array; a polygon that uses T in a file without a texture table cannot be
    textured at all. Entries are identified by their index counter where written, else by
    their position."""
    table = doc.texture_table
    keys = textures_by_index(doc)
    if table is None:
        described = "the file has no TEXTURE_TABLE"
        related: tuple[Related, ...] = ()
    else:
        described = f"TEXTURE_TABLE has {len(table.entries)} entries"
        related = (Related(table.tag.span, "TEXTURE_TABLE starts here"),)
    known = np.array(sorted(keys), dtype=np.int64)
    for joined in joined_polygons(doc):
        polygons = joined.rows
        used = polygons.valid & polygons.has_texture
        if not used.any():
            continue
        bad = (used & ~np.isin(polygons.texture, known)).nonzero()[0]
        for obj, row, at in joined.locate(bad):
            line = int(polygons.lines[at])
            yield Finding(doc.source.token_span(line, polygons.token_index(at, "T", 0)),
                          {"index": int(polygons.texture[at]), "table": described},
                          pointer=pointer("objects", obj.index, "polygons", row), related=related)


def textures_by_index(doc: Document) -> dict[int, TextureEntry]:
    """The first TEXTURE_TABLE's entries by the index ``T k`` names them by (their index
    counter where written, else their position)."""
    table = doc.texture_table
    if table is None:
        return {}
    keys = entry_keys(entry.index for entry in table.entries)
    return {key: table.entries[position] for key, position in keys.items()}


# --- materials ---------------------------------------------------------------------------------
def materials_by_index(doc: Document) -> dict[int, Material]:
    """The first MATERIAL_LIST's materials by their index (their position where the index
    did not parse)."""
    materials = doc.material_list
    if materials is None:
        return {}
    keys = entry_keys(material.index for material in materials.materials)
    return {key: materials.materials[position] for key, position in keys.items()}


@rule(
    "RTG305", "material-index-out-of-range", Severity.ERROR,
    "USES_MATERIAL {index} names no material: {materials}",
    summary="A USES_MATERIAL index has no MATERIAL in the MATERIAL_LIST.",
    bad="""
    MATERIAL_LIST 1
        MATERIAL 0
        NAME lambert1
    ...
    OBJECT_START box v8 p6
    USES_MATERIAL 1 lambert1
    """,
    good="""
    MATERIAL_LIST 1
        MATERIAL 0
        NAME lambert1
    ...
    OBJECT_START box v8 p6
    USES_MATERIAL 0 lambert1
    """,
    dialects=(Dialect.RTG20,),
)
def material_index_out_of_range(doc: Document, ctx: RuleContext) -> Iterator[Finding]:
    """Readers look the object's material up by the USES_MATERIAL index (RTGlib indexes its
    material array with it unchecked). An index with no MATERIAL block reads past the table
    and shades the object with garbage, or crashes. Point the index at an existing MATERIAL
    (the name after it says which one was meant)."""
    materials = doc.material_list
    by_index = materials_by_index(doc)
    for obj in doc.objects:
        uses = obj.uses_material
        if uses is None or uses.index is None or uses.index.value in (None, *by_index):
            continue
        index = uses.index
        if materials is None:
            described = "the file has no MATERIAL_LIST"
            related: tuple[Related, ...] = ()
        else:
            described = f"MATERIAL_LIST has {len(materials.materials)} materials"
            related = (Related(materials.tag.span, "MATERIAL_LIST starts here"),)
        yield Finding(index.span, {"index": index.value, "materials": described},
                      pointer=obj.pointer, related=related)


@rule(
    "RTG306", "material-name-mismatch", Severity.WARNING,
    "USES_MATERIAL names '{name}' but MATERIAL {index} is named '{material}'",
    summary="The USES_MATERIAL name differs from the NAME of the material its index selects.",
    bad="""
    MATERIAL_LIST 1
        MATERIAL 0
        NAME lambert1
    ...
    USES_MATERIAL 0 blinn1
    """,
    good="""
    MATERIAL_LIST 1
        MATERIAL 0
        NAME lambert1
    ...
    USES_MATERIAL 0 lambert1
    """,
    dialects=(Dialect.RTG20,),
)
def material_name_mismatch(doc: Document, ctx: RuleContext) -> Iterator[Finding]:
    """USES_MATERIAL writes both the index and the name of the material. Readers use one or
    the other, so when they disagree two readers shade the object differently; it usually
    means materials were reordered or deleted by hand. Make the index and the name agree."""
    by_index = materials_by_index(doc)
    for obj in doc.objects:
        uses = obj.uses_material
        if uses is None or uses.index is None or uses.index.value is None or uses.name is None:
            continue
        material = by_index.get(uses.index.value)
        if material is None or material.name is None or material.name.text == uses.name.text:
            continue
        index = uses.index
        yield Finding(uses.name.span,
                      {"name": uses.name.text, "index": index.value, "material": material.name.text},
                      pointer=obj.pointer,
                      related=(Related(material.name.span, f"MATERIAL {index.value} is named here"),))


# --- index counters ----------------------------------------------------------------------------
RENUMBER_LIMIT = 10_000  # a list with more wrong counters than this gets no fix (its edits)


def _renumbered(what: str, edits: list[Edit]) -> Fix | None:
    if not edits or len(edits) > RENUMBER_LIMIT:
        return None
    return Fix.safe(f"renumber the {what} index counters 0, 1, 2, …", edits)


def _first_bad_count(what: str, numbered: Sequence[tuple[Count | None, str]],
                     used: Callable[[], Iterable[int]]) -> Iterator[Finding]:
    """The first written index (MATERIAL k, a texture entry's index) that is not its
    position. References find an entry by its written index, so the fix (renumbering the
    list) is offered only when every reference (``used()``) finds the same entry after it."""
    counts = [count for count, _ in numbered]
    for position, (count, where) in enumerate(numbered):
        if count is not None and count.value is not None and count.value != position:
            keys = entry_keys(counts)
            same = all(keys.get(k) == (k if 0 <= k < len(counts) else None) for k in set(used()))
            edits = [Edit(c.span, str(k)) for k, c in enumerate(counts)
                     if c is not None and c.value is not None and c.value != k] if same else []
            yield Finding(count.span, {"list": what, "actual": count.value, "expected": position},
                          pointer=where, fix=_renumbered(what, edits))
            return


_COUNTER_CHUNK = 1 << 20  # rows at a time: a big list's expected counters are never one array


def _wrong_counters(joined: Joined[RowTable] | Joined[PolygonList]) -> np.ndarray:
    """For each row of the joined table: whether it is valid, has a counter, and the counter is
    not the row's index in its object's list."""
    rows = joined.rows
    local = joined.local_rows() if len(joined.objects) > 1 else None
    wrong = np.empty(len(rows), dtype=bool)
    for a in range(0, len(rows), _COUNTER_CHUNK):
        b = min(len(rows), a + _COUNTER_CHUNK)
        expected = np.arange(a, b) if local is None else local[a:b]
        wrong[a:b] = rows.valid[a:b] & rows.has_counter[a:b] & (rows.counters[a:b] != expected)
    return wrong


@rule(
    "RTG307", "index-counter-sequence", Severity.ERROR,
    "{list} index counter {actual} stands where {expected} is expected",
    summary="A list's index counters (or MATERIAL k, texture entry index) are not 0, 1, 2, …",
    bad="""
    VERTEX world
    0   0.0 0.0 0.0
    2   1.0 0.0 0.0
    """,
    good="""
    VERTEX world
    0   0.0 0.0 0.0
    1   1.0 0.0 0.0
    """,
    dialects=_BOTH,
    fix="safe",
)
def index_counter_sequence(doc: Document, ctx: RuleContext) -> Iterator[Finding]:
    """The manual: "index counters start at 0 for the first entry of a list and increment
    by 1 for each entry". Readers skip the counter (the Java loader drops the first token
    of each line), so a wrong counter is invisible to them but means rows were deleted,
    duplicated or reordered by hand, and a human reading the indices is misled. Only the
    first offending counter of each list is reported; renumber the list. `--fix` does
    (safe; up to 10,000 wrong counters a list). MATERIAL and texture entry indices are
    what USES_MATERIAL and `T k` name, so they are renumbered only when every reference
    still names the same entry afterwards."""
    lists = (("VERTEX", "vertices", "vertex"), ("NORMAL", "normals", "normal"),
             ("TEXCOORD", "texcoords", "texcoord"), ("COLOR", "colors", "color"),
             ("POLYGON", "polygons", "polygon"))
    for tag, part, attribute in lists:
        joins: Sequence[Joined[RowTable]] | Sequence[Joined[PolygonList]] = (
            joined_polygons(doc) if attribute == "polygon" else joined_rows(doc, attribute))
        for joined in joins:
            rows = joined.rows
            if not rows.has_counter.any():
                continue
            wrong = _wrong_counters(joined)
            for obj, row, at, rest in joined.first_per_object(wrong):
                fix = None
                if rest < RENUMBER_LIMIT:
                    first = at - row  # the object's first row in the joined table
                    last = first + getattr(obj, attribute).count
                    fix = _renumbered(tag, [
                        Edit(doc.source.token_span(int(rows.lines[r]), 0), str(r - first))
                        for r in (np.flatnonzero(wrong[first:last]) + first).tolist()])
                yield Finding(doc.source.token_span(int(rows.lines[at]), 0),
                              {"list": tag, "actual": int(rows.counters[at]), "expected": row},
                              pointer=pointer("objects", obj.index, part, row), fix=fix)
    for number, materials in enumerate(doc.material_lists):  # references name the first list's
        yield from _first_bad_count("MATERIAL", [(m.index, m.pointer) for m in materials.materials],
                                    (lambda: _material_uses(doc)) if number == 0 else tuple)
    for number, table in enumerate(doc.texture_tables):
        yield from _first_bad_count("TEXTURE_TABLE entry", [(e.index, e.pointer) for e in table.entries],
                                    (lambda: _texture_uses(doc)) if number == 0 else tuple)


def _material_uses(doc: Document) -> list[int]:
    """Every material index a USES_MATERIAL line names."""
    return [obj.uses_material.index.value for obj in doc.objects
            if obj.uses_material is not None and obj.uses_material.index is not None
            and obj.uses_material.index.value is not None]


def _texture_uses(doc: Document) -> list[int]:
    """Every texture index a polygon's ``T k`` names."""
    used: set[int] = set()
    for joined in joined_polygons(doc):
        polygons = joined.rows
        named = polygons.valid & polygons.has_texture
        if named.any():
            used.update(np.unique(polygons.texture[named]).tolist())
    return sorted(used)


# --- hierarchy ---------------------------------------------------------------------------------
@rule(
    "RTG308", "hierarchy-level-jump", Severity.ERROR,
    "the node is at level {level} but {previous}",
    summary="The first node is not at level 0, or a node is more than one level deeper than "
            "the node before it.",
    bad="""
    HIERARCHY_LIST H 1 top_level
    0 G body
    2 P arm
    END_HIERARCHY_LIST
    """,
    good="""
    HIERARCHY_LIST H 1 top_level
    0 G body
    1 P arm
    END_HIERARCHY_LIST
    """,
    dialects=_BOTH,
)
def hierarchy_level_jump(doc: Document, ctx: RuleContext) -> Iterator[Finding]:
    """The tree is written depth first: each node line's level says how deep it is, and a
    node's parent is the last node one level up. A first node below level 0, or a node two
    levels deeper than the one before it, has no parent, and readers attach it to the wrong
    node or drop it. Fix the level, or restore the missing group node."""
    for hierarchy in doc.hierarchy_lists:
        previous: int | None = None
        for node in hierarchy.nodes:
            level = node.level.value
            if level is None:
                continue
            if previous is None and level != 0:
                yield Finding(node.level.span, {"level": level, "previous": "the first node must be at level 0"},
                              pointer=node.pointer)
            elif previous is not None and level > previous + 1:
                yield Finding(node.level.span,
                              {"level": level, "previous": f"the node before it is at level {previous}"},
                              pointer=node.pointer)
            previous = level


@rule(
    "RTG309", "object-without-node", Severity.ERROR,
    "OBJECT_START {name} matches no P node of the HIERARCHY_LIST{detail}",
    summary="A hierarchy is present and an OBJECT_START name is not one of its P nodes.",
    bad="""
    HIERARCHY_LIST H 1 top_level
    0 P box
    END_HIERARCHY_LIST
    OBJECT_START lid v8 p6
    """,
    good="""
    HIERARCHY_LIST H 1 top_level
    0 P box
    END_HIERARCHY_LIST
    OBJECT_START box v8 p6
    """,
    dialects=_BOTH,
)
def object_without_node(doc: Document, ctx: RuleContext) -> Iterator[Finding]:
    """With a hierarchy, each object is the geometry of the P node of the same name, and
    readers place it by that node's transforms. RTGlib fails with "There is no node with
    name …" when an object has none. Maya always writes the hierarchy (a flat `H` list
    when OUTPUT_HIERARCHY is off), so there too every object must have its P node. Rename
    the object or add the node."""
    hierarchy = doc.hierarchy
    if hierarchy is None:
        return
    p_nodes = {node.name.text for node in hierarchy.nodes if node.kind.text == "P"}
    groups: dict[str, HierarchyNode] = {}
    for node in hierarchy.nodes:
        groups.setdefault(node.name.text, node)  # a name that is no P node is a G node
    for obj in doc.objects:
        if obj.name is None or obj.name.text in p_nodes:
            continue
        group = groups.get(obj.name.text)
        if group is None:
            detail, related = "", (Related(hierarchy.tag.span, "HIERARCHY_LIST starts here"),)
        else:
            detail, related = " (it is a G node)", (Related(group.span, "the G node"),)
        yield Finding(obj.name.span, {"name": obj.name.text, "detail": detail},
                      pointer=obj.pointer, related=related)


@rule(
    "RTG310", "node-without-object", Severity.ERROR,
    "P node {name} has no OBJECT_START",
    summary="A P node of the hierarchy has no OBJECT_START of the same name.",
    bad="""
    HIERARCHY_LIST H 2 top_level
    0 P box
    0 P lid
    END_HIERARCHY_LIST
    OBJECT_START box v8 p6
    """,
    good="""
    HIERARCHY_LIST H 2 top_level
    0 P box
    0 G lid
    END_HIERARCHY_LIST
    OBJECT_START box v8 p6
    """,
    dialects=_BOTH,
)
def node_without_object(doc: Document, ctx: RuleContext) -> Iterator[Finding]:
    """A P (polygonal) node stands for geometry: the OBJECT_START of the same name holds
    it. A P node without one means an object was lost (a truncated file, a deleted block)
    or renamed, and readers that build the scene from the hierarchy find no geometry for
    it. G nodes may have no object and no children (Maya writes such empty groups)."""
    hierarchy = doc.hierarchy
    if hierarchy is None:
        return
    objects = {obj.name.text for obj in doc.objects if obj.name is not None}
    for node in hierarchy.nodes:
        if node.kind.text == "P" and node.name.text not in objects:
            yield Finding(node.span, {"name": node.name.text}, pointer=node.pointer)


@rule(
    "RTG311", "duplicate-name", Severity.ERROR,
    "{what} name {name} is used a second time",
    summary="Two objects, two materials or two hierarchy nodes share a name.",
    bad="""
    OBJECT_START box v8 p6
    ...
    OBJECT_START box v8 p6
    """,
    good="""
    OBJECT_START box v8 p6
    ...
    OBJECT_START lid v8 p6
    """,
    dialects=_BOTH,
)
def duplicate_name(doc: Document, ctx: RuleContext) -> Iterator[Finding]:
    """Objects are matched to hierarchy nodes, and materials to USES_MATERIAL, by name;
    readers keep a name table and find the first (or the last) of two equal names, so the
    other object, node or material is never used. An object and its P node share a name
    by design; only names within one kind are compared. Rename one of the two."""
    yield from _duplicates("object", ((obj.name, obj.pointer) for obj in doc.objects))
    for materials in doc.material_lists:
        yield from _duplicates("material", ((m.name, m.pointer) for m in materials.materials))
    for hierarchy in doc.hierarchy_lists:
        yield from _duplicates("node", ((node.name, node.pointer) for node in hierarchy.nodes))


def _duplicates(what: str, named: Iterable[tuple[Word | None, str]]) -> Iterator[Finding]:
    first: dict[str, Word] = {}
    for word, where in named:
        if word is None:
            continue
        seen = first.setdefault(word.text, word)
        if seen is not word:
            yield Finding(word.span, {"what": what, "name": word.text}, pointer=where,
                          related=(Related(seen.span, f"first {what} named {word.text}"),))


# --- animation ---------------------------------------------------------------------------------
@rule(
    "RTG312", "animation-unknown-node", Severity.ERROR,
    "the ANIMATION_LIST record names {name}, which is not a node of the HIERARCHY_LIST",
    summary="An ANIMATION_LIST record names a node that is not in the hierarchy.",
    bad="""
    HIERARCHY_LIST H 1 top_level
    0 P box
    END_HIERARCHY_LIST
    ...
    ANIMATION_LIST
        FRAME 1
            OBJECT lid
    """,
    good="""
    HIERARCHY_LIST H 1 top_level
    0 P box
    END_HIERARCHY_LIST
    ...
    ANIMATION_LIST
        FRAME 1
            OBJECT box
    """,
    dialects=(Dialect.RTG20,),
)
def animation_unknown_node(doc: Document, ctx: RuleContext) -> Iterator[Finding]:
    """Each FRAME record carries the transforms of one hierarchy node, found by name.
    A record for a name the hierarchy does not hold animates nothing: readers drop it or
    stop with an error, and the node that was meant stays still. Without a HIERARCHY_LIST
    there is nothing to compare against (the missing list is reported by RTG401)."""
    hierarchy = doc.hierarchy
    if hierarchy is None:
        return
    names = {node.name.text for node in hierarchy.nodes}
    for animation in doc.animation_lists:
        for frame in animation.frames:
            for record in frame.records:
                if record.name is not None and record.name.text not in names:
                    yield Finding(record.name.span, {"name": record.name.text},
                                  pointer=record.pointer,
                                  related=(Related(hierarchy.tag.span, "HIERARCHY_LIST starts here"),))
