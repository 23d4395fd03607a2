"""RTG4xx: flags and dialect consistency.

The flag lines (``OUTPUT_VERT_NORMS on``) and rtg18's ``TEXTURE_MODE`` selection say what a
file holds; these rules compare that promise with the sections, counters, polygon groups
and list counters that follow. A flag whose line is missing or whose value is not
``on``/``off`` is RTG409, and the checks that depend on it are skipped (its state is
unknown), except rtg18's optional OUTPUT_VERT_COLORS, whose absence means ``off``.

RTG411 is not in the original catalog: it is the Maya profile's variant of RTG404 (Maya
sets OUTPUT_POLY_NORMS on and never writes an ``N`` group), added as its own info code
because rules never set their own severity.

A flag that contradicts its content is fixed (unsafe: the flag or the content may be the
mistake) by setting it to match, when the whole file agrees: every object (polygon, row)
has what the flag announces, or none has (:func:`content_says`). Every finding the flag
causes carries the same fix.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence

import numpy as np

from rtglint.model.document import Document, FlagLine, HierarchyList, ObjectSection, RowList, Word
from rtglint.model.joined import joined_polygons, joined_rows
from rtglint.model.rows import IndexGroup, PolygonList
from rtglint.reading.dialect import Dialect
from rtglint.reading.findings import Edit, Finding, Fix, Related, pointer
from rtglint.reading.source import Span
from rtglint.rules.registry import RuleContext, Severity, engine_code, rule
from rtglint.support.records import record

engine_code(
    "RTG407", "foreign-dialect-feature", Severity.ERROR, "{message}",
    summary="A construct of another dialect (MATERIAL_LIST in rtg18; HEADER_DATE, TEXTURE_MODE, "
            "TEXTURE_TABLE or polygon T/C/RGB tails in rtg20).",
    why="""
    RTG 1.8 and RTG 2.0 differ: 2.0 dropped HEADER_DATE, TEXTURE_MODE, the texture table
    and the polygon texture/colour tails, and added materials and animation. A reader of
    one dialect stops at, or misreads, the other's constructs. Found by the parser: the
    construct is reported once and skipped (a foreign section as a whole).
    """,
    bad="HEADER_TITLE Alias Rtg Output\nHEADER_VERSION 4.04\nHEADER_DATE Tue Aug 15 21:58:15 1995",
    good="HEADER_TITLE Alias Rtg Output\nHEADER_VERSION 4.04",
    module=__name__,
    dialects=(Dialect.RTG18, Dialect.RTG20),
)

_BOTH = (Dialect.RTG18, Dialect.RTG20)

VERT_NORMS = "OUTPUT_VERT_NORMS"
VERT_COLORS = "OUTPUT_VERT_COLORS"
TEX_COORDS = "OUTPUT_TEX_COORDS"
POLY_NORMS = "OUTPUT_POLY_NORMS"
HIERARCHY = "OUTPUT_HIERARCHY"
INDEX_COUNTERS = "SHOW_INDEX_COUNTERS"
MATERIALS = "OUTPUT_MATERIALS"
ANIMATION = "OUTPUT_ANIMATION"
MAYA_EXTRA = ("OUTPUT_LOCAL", "OUTPUT_ALL_NODES", "OUTPUT_DECOMP", "OUTPUT_DEGREES")

# The flag lines each dialect (and profile) must write (RTG409), in their documented order.
RTG18_REQUIRED = (VERT_NORMS, TEX_COORDS, POLY_NORMS, HIERARCHY, INDEX_COUNTERS)
POWERANIMATOR_REQUIRED = (VERT_NORMS, VERT_COLORS, TEX_COORDS, POLY_NORMS, HIERARCHY,
                          INDEX_COUNTERS, MATERIALS, ANIMATION)
MAYA_REQUIRED = (VERT_NORMS, VERT_COLORS, TEX_COORDS, POLY_NORMS, HIERARCHY, "OUTPUT_LOCAL",
                 INDEX_COUNTERS, MATERIALS, ANIMATION, "OUTPUT_ALL_NODES", "OUTPUT_DECOMP",
                 "OUTPUT_DEGREES")
KNOWN_FLAGS = frozenset(POWERANIMATOR_REQUIRED + MAYA_EXTRA)
TEXTURE_MODES = ("color", "per_shader", "per_polygon")
# Modes in which a colour tail contradicts (RTG408). None: the manual says that with Texture
# per Polygon a polygon whose shader is only a colour gets "a single RGB color" instead of a
# texture, and per_shader creates textures only for some shaders, so colour tails are real
# output in both texture modes; flagging them would be a false alarm on real files.
TEXTURED_MODES: tuple[str, ...] = ()


# --- flag state -----------------------------------------------------------------------------
@record
class FlagState:
    """What a flag says: ``on`` True/False, or None when unknown (line missing or its value
    not on/off: RTG409). ``line`` is None when the line is absent."""

    name: str
    on: bool | None
    line: FlagLine | None

    @property
    def words(self) -> str:
        if self.line is None:
            return "absent (off)"
        return "on" if self.on else "off"

    def related(self) -> tuple[Related, ...]:
        if self.line is None:
            return ()
        return (Related(_flag_span(self.line), f"{self.name} is {self.words} here"),)


def flag_state(doc: Document, name: str) -> FlagState:
    states = doc.derived.flag_states
    state: FlagState | None = states.get(name)
    if state is None:
        state = states[name] = _flag_state(doc, name)
    return state


_VALUES = {"on": True, "off": False}


def _flag_state(doc: Document, name: str) -> FlagState:
    line = doc.flag(name)
    if line is None:
        # rtg18's OUTPUT_VERT_COLORS is new in v1.8: files before it lack the line (= off).
        off = name == VERT_COLORS and doc.dialect is Dialect.RTG18
        return FlagState(name, False if off else None, None)
    value = line.value.text if line.value is not None else None
    return FlagState(name, _VALUES.get(value or ""), line)


def _flag_span(line: FlagLine) -> Span:
    end = line.value.span if line.value is not None else line.name.span
    return Span(line.name.span.line, line.name.span.column, end.end_line, end.end_column)


def _object_label(obj: ObjectSection) -> str:
    return obj.name.text if obj.name is not None else f"#{obj.index}"


def _others(count: int, what: str, scope: str) -> str:
    """`` (and 1,233 more polygons of this object)`` or ''."""
    if count <= 0:
        return ""
    noun = what if count == 1 else what + "s"
    return f" (and {count:,} more {noun} of {scope})"


def _first_and_rest(mask: np.ndarray) -> tuple[int, int] | None:
    """The first True row of ``mask`` and how many other rows are True."""
    rows = mask.nonzero()[0]
    if rows.size == 0:
        return None
    return int(rows[0]), int(rows.size - 1)


# --- what the content says (the fixes) ---------------------------------------------------------
class Tally:
    """How many of the places a flag speaks for have what it announces, of how many. (A
    plain class: made only when a fix is looked for, it need not cost a record at import.)"""

    __slots__ = ("present", "places")

    def __init__(self, present: int, places: int) -> None:
        self.present = present
        self.places = places

    def __add__(self, other: Tally) -> Tally:
        return Tally(self.present + other.present, self.places + other.places)

    @classmethod
    def of(cls, values: Sequence[bool]) -> Tally:
        return cls(sum(values), len(values))

    @property
    def verdict(self) -> bool | None:
        """True: all have it; False: none has; None: some have it, or there is no place."""
        if not self.places or 0 < self.present < self.places:
            return None
        return self.present == self.places


def _polygon_tally(doc: Document, letter: str) -> Tally:
    total = Tally(0, 0)
    for joined in joined_polygons(doc):
        rows = joined.rows
        present = _group_presence(rows, letter)
        total += Tally(int(np.count_nonzero(rows.valid & present)), int(np.count_nonzero(rows.valid)))
    return total


def _counter_tally(doc: Document) -> Tally:
    """The rows (of every list and the texture table) that carry an index counter."""
    total = Tally(0, 0)
    for attribute, _ in _ROW_LISTS:
        for joined in joined_rows(doc, attribute):
            table = joined.rows
            total += Tally(int(np.count_nonzero(table.valid & table.has_counter)),
                           int(np.count_nonzero(table.valid)))
    for polygons_joined in joined_polygons(doc):
        rows = polygons_joined.rows
        total += Tally(int(np.count_nonzero(rows.valid & rows.has_counter)), int(np.count_nonzero(rows.valid)))
    for table_section in doc.texture_tables:
        total += Tally.of([entry.index is not None for entry in table_section.entries])
    return total


def _tally(doc: Document, name: str) -> Tally:
    objects = doc.objects
    for attribute, _, flag in _OBJECT_LISTS:
        if flag == name:
            tally = Tally.of([getattr(obj, attribute) is not None for obj in objects])
            letter = {VERT_NORMS: "n", TEX_COORDS: "t"}.get(name)
            if letter is not None:
                tally += Tally.of([obj.counter(letter) is not None for obj in objects])
                tally += _polygon_tally(doc, letter)
            return tally if objects else Tally(0, 0)
    if name == POLY_NORMS:
        return _polygon_tally(doc, "N")
    if name == HIERARCHY:
        return Tally.of([bool(doc.hierarchy_lists)])
    if name == MATERIALS:
        return Tally.of([bool(doc.material_lists)]) + Tally.of([o.uses_material is not None for o in objects])
    if name == ANIMATION:
        return Tally.of([bool(doc.animation_lists)])
    if name == INDEX_COUNTERS:
        return _counter_tally(doc)
    return Tally(0, 0)


def content_says(doc: Document, name: str) -> bool | None:
    """Whether the whole file holds what flag ``name`` announces (True), holds none of it
    (False), or neither (None)."""
    verdicts = doc.derived.content_verdicts
    if name not in verdicts:
        verdicts[name] = _tally(doc, name).verdict
    return verdicts[name]


def _flag_fix(doc: Document, state: FlagState) -> Fix | None:
    """The unsafe fix that sets the flag to what the whole file says, if it says one thing
    and the flag says the other."""
    line = state.line
    if line is None or line.value is None or state.on is None:
        return None
    if content_says(doc, state.name) is not (not state.on):
        return None
    word = "off" if state.on else "on"
    return Fix.unsafe(f"set {state.name} {word}", (Edit(line.value.span, word),))


# --- expected places (RTG401) -----------------------------------------------------------------
# Where a missing section should have been: the tag of the first section that is present
# and comes after it in the documented order. Inside an object the order is USES_MATERIAL,
# VERTEX, COLOR, NORMAL, TEXCOORD, POLYGON, OBJECT_END; in a file (rtg20) MATERIAL_LIST,
# HIERARCHY_LIST, the objects, ANIMATION_LIST, or (rtg18) HIERARCHY_LIST, the objects,
# TEXTURE_TABLE. When nothing follows: inside an object its OBJECT_END tag (the OBJECT_START
# tag when that is missing too), in a file its last line.
_OBJECT_ORDER = ("uses_material", "vertex", "color", "normal", "texcoord", "polygon")


def _object_part_span(obj: ObjectSection, part: str) -> Span | None:
    if part == "uses_material":
        return obj.uses_material.tag.span if obj.uses_material is not None else None
    if part == "polygon":
        return obj.polygon.tag.span if obj.polygon is not None else None
    found: RowList | None = getattr(obj, part)
    return found.tag.span if found is not None else None


def _expected_in_object(obj: ObjectSection, part: str) -> Span:
    later = _OBJECT_ORDER[_OBJECT_ORDER.index(part) + 1:]
    spans = [s for s in (_object_part_span(obj, p) for p in later) if s is not None]
    if spans:
        return min(spans, key=lambda s: (s.line, s.column))
    if obj.end is not None:
        return obj.end.span
    return obj.start.span


def _document_parts(doc: Document) -> list[tuple[str, Span | None]]:
    first_object = doc.objects[0].start.span if doc.objects else None
    hierarchy = doc.hierarchy.tag.span if doc.hierarchy is not None else None
    if doc.dialect is Dialect.RTG18:
        table = doc.texture_table.tag.span if doc.texture_table is not None else None
        return [("hierarchy", hierarchy), ("objects", first_object), ("texture_table", table)]
    materials = doc.material_list.tag.span if doc.material_list is not None else None
    animation = doc.animation.tag.span if doc.animation is not None else None
    return [("materials", materials), ("hierarchy", hierarchy), ("objects", first_object),
            ("animation", animation)]


def _expected_in_document(doc: Document, part: str) -> Span:
    parts = _document_parts(doc)
    names = [name for name, _ in parts]
    spans = [span for _, span in parts[names.index(part) + 1:] if span is not None]
    if spans:
        return min(spans, key=lambda s: (s.line, s.column))
    return doc.source.line_span(doc.source.last_line())


# Per-object lists and the flag that announces each.
_OBJECT_LISTS = (
    ("normal", "NORMAL", VERT_NORMS),
    ("texcoord", "TEXCOORD", TEX_COORDS),
    ("color", "COLOR", VERT_COLORS),
)


def _maya_flat_hierarchy(hierarchy: HierarchyList) -> bool:
    """Maya's flat list: info level H and every node at level 0."""
    return (hierarchy.info_level is not None and hierarchy.info_level.text == "H"
            and all(node.level.value == 0 for node in hierarchy.nodes))


# --- RTG401 ---------------------------------------------------------------------------------
@rule(
    "RTG401", "flag-section-missing", Severity.ERROR, "{flag} is on but {missing}",
    summary="A flag is `on` but the data it announces is absent.",
    bad="""
    OUTPUT_VERT_NORMS on
    ...
    OBJECT_START tri v3 n3 p1
    VERTEX world
    ...
    POLYGON
    3 v 0 1 2 n 0 1 2
    """,
    good="""
    OUTPUT_VERT_NORMS on
    ...
    OBJECT_START tri v3 n3 p1
    VERTEX world
    ...
    NORMAL
    ...
    POLYGON
    3 v 0 1 2 n 0 1 2
    """,
    dialects=_BOTH,
    fix="unsafe",
)
def flag_section_missing(doc: Document, ctx: RuleContext) -> Iterator[Finding]:
    """
    Readers trust the flags: with OUTPUT_VERT_NORMS on they read a NORMAL list after the
    VERTEX list (OUTPUT_TEX_COORDS: TEXCOORD, OUTPUT_VERT_COLORS: COLOR, in every object;
    OUTPUT_HIERARCHY: HIERARCHY_LIST; OUTPUT_MATERIALS: MATERIAL_LIST and a USES_MATERIAL
    line in every object; OUTPUT_ANIMATION: ANIMATION_LIST). A missing section makes them
    read the next section as if it were the missing one. The finding points at the place
    the section should have started: the tag of the first section that is present after
    it in the documented order (for a missing NORMAL list: the TEXCOORD tag, else the
    POLYGON tag); the flag line is related. Write the section, or turn the flag off
    (`--unsafe-fixes` does when no part of the file has the section).
    """
    for attribute, tag, name in _OBJECT_LISTS:
        state = flag_state(doc, name)
        if state.on is not True:
            continue
        for obj in doc.objects:
            if getattr(obj, attribute) is None:
                yield Finding(_expected_in_object(obj, attribute),
                              {"flag": name, "missing": f"object {_object_label(obj)} has no {tag} list"},
                              pointer=obj.pointer, related=state.related(), fix=_flag_fix(doc, state))
    hierarchy = flag_state(doc, HIERARCHY)
    if hierarchy.on is True and doc.hierarchy is None:
        yield Finding(_expected_in_document(doc, "hierarchy"),
                      {"flag": HIERARCHY, "missing": "the file has no HIERARCHY_LIST"},
                      pointer=pointer("hierarchy"), related=hierarchy.related(), fix=_flag_fix(doc, hierarchy))
    if doc.dialect is not Dialect.RTG20:
        return
    materials = flag_state(doc, MATERIALS)
    if materials.on is True:
        if doc.material_list is None:
            yield Finding(_expected_in_document(doc, "materials"),
                          {"flag": MATERIALS, "missing": "the file has no MATERIAL_LIST"},
                          pointer=pointer("materials"), related=materials.related(), fix=_flag_fix(doc, materials))
        for obj in doc.objects:
            if obj.uses_material is None:
                yield Finding(_expected_in_object(obj, "uses_material"),
                              {"flag": MATERIALS,
                               "missing": f"object {_object_label(obj)} has no USES_MATERIAL line"},
                              pointer=obj.pointer, related=materials.related(), fix=_flag_fix(doc, materials))
    animation = flag_state(doc, ANIMATION)
    if animation.on is True and doc.animation is None:
        yield Finding(_expected_in_document(doc, "animation"),
                      {"flag": ANIMATION, "missing": "the file has no ANIMATION_LIST"},
                      pointer=pointer("animation"), related=animation.related(), fix=_flag_fix(doc, animation))


# --- RTG402 ---------------------------------------------------------------------------------
@rule(
    "RTG402", "section-without-flag", Severity.ERROR, "{present} although {flag} is {state}",
    summary="Data is present while the flag that announces it is `off`.",
    bad="""
    OUTPUT_TEX_COORDS off
    ...
    TEXCOORD
      0.0 0.0
    """,
    good="""
    OUTPUT_TEX_COORDS on
    ...
    TEXCOORD
      0.0 0.0
    """,
    dialects=_BOTH,
    fix="unsafe",
)
def section_without_flag(doc: Document, ctx: RuleContext) -> Iterator[Finding]:
    """
    A reader that trusts the flags does not expect the section: it reads the NORMAL tag
    where it wants POLYGON, or never looks for the HIERARCHY_LIST, and stops or skips data.
    Points at the section's tag; the flag line is related. In rtg18 a missing
    OUTPUT_VERT_COLORS line means off (files before v1.8 lack it). Under the Maya profile
    a flat `H` hierarchy (every node at level 0) with OUTPUT_HIERARCHY off is what Maya
    always writes and is not reported. Turn the flag on, or remove the section
    (`--unsafe-fixes` turns it on when every part of the file has the section).
    """
    for attribute, tag, name in _OBJECT_LISTS:
        state = flag_state(doc, name)
        if state.on is not False:
            continue
        for obj in doc.objects:
            found: RowList | None = getattr(obj, attribute)
            if found is not None:
                yield Finding(found.tag.span, {"present": f"object {_object_label(obj)} has a {tag} list",
                                               "flag": name, "state": state.words},
                              pointer=obj.pointer, related=state.related(), fix=_flag_fix(doc, state))
    hierarchy = flag_state(doc, HIERARCHY)
    if hierarchy.on is False:
        for listed in doc.hierarchy_lists:
            if ctx.maya and _maya_flat_hierarchy(listed):
                continue
            yield Finding(listed.tag.span, {"present": "the file has a HIERARCHY_LIST", "flag": HIERARCHY,
                                            "state": hierarchy.words},
                          pointer=listed.pointer, related=hierarchy.related(), fix=_flag_fix(doc, hierarchy))
    if doc.dialect is not Dialect.RTG20:
        return
    materials = flag_state(doc, MATERIALS)
    if materials.on is False:
        for listed_materials in doc.material_lists:
            yield Finding(listed_materials.tag.span,
                          {"present": "the file has a MATERIAL_LIST", "flag": MATERIALS, "state": materials.words},
                          pointer=listed_materials.pointer, related=materials.related(),
                          fix=_flag_fix(doc, materials))
        for obj in doc.objects:
            if obj.uses_material is not None:
                yield Finding(obj.uses_material.tag.span,
                              {"present": f"object {_object_label(obj)} has a USES_MATERIAL line",
                               "flag": MATERIALS, "state": materials.words},
                              pointer=obj.pointer, related=materials.related(), fix=_flag_fix(doc, materials))
    animation = flag_state(doc, ANIMATION)
    if animation.on is False:
        for listed_animation in doc.animation_lists:
            yield Finding(listed_animation.tag.span,
                          {"present": "the file has an ANIMATION_LIST", "flag": ANIMATION, "state": animation.words},
                          pointer=listed_animation.pointer, related=animation.related(),
                          fix=_flag_fix(doc, animation))


# --- RTG403 ---------------------------------------------------------------------------------
@rule(
    "RTG403", "counter-flag-mismatch", Severity.ERROR, "object {object} {relation} although {flag} is {state}",
    summary="OBJECT_START has an `n`/`t` counter with its flag off, or lacks it with the flag on.",
    bad="OUTPUT_VERT_NORMS off\n...\nOBJECT_START tri v3 n3 p1",
    good="OUTPUT_VERT_NORMS off\n...\nOBJECT_START tri v3 p1",
    dialects=_BOTH,
    fix="unsafe",
)
def counter_flag_mismatch(doc: Document, ctx: RuleContext) -> Iterator[Finding]:
    """
    The manual drops the `n` counter from OBJECT_START when OUTPUT_VERT_NORMS is off and
    the `t` counter when OUTPUT_TEX_COORDS is off. Readers such as the 3Dfx loader size
    their arrays from these counters, so a counter that contradicts its flag allocates a
    list that never comes, or none for one that does. Points at the counter, or at the
    OBJECT_START tag when the counter is missing. Make the counters follow the flags, or
    the flag follow the content: `--unsafe-fixes` sets the flag when every object (its
    list, its counter, its polygons' group) agrees.
    """
    for letter, name in (("n", VERT_NORMS), ("t", TEX_COORDS)):
        state = flag_state(doc, name)
        if state.on is None:
            continue
        for obj in doc.objects:
            counter = obj.counter(letter)
            if state.on and counter is None:
                yield Finding(obj.start.span, {"object": _object_label(obj),
                                               "relation": f"has no {letter} counter", "flag": name,
                                               "state": state.words},
                              pointer=obj.pointer, related=state.related(),
                              fix=_flag_fix(doc, state) or _counter_fix(obj, letter, state))
            elif not state.on and counter is not None:
                yield Finding(counter.span, {"object": _object_label(obj),
                                             "relation": f"has the counter {counter.text}", "flag": name,
                                             "state": state.words},
                              pointer=obj.pointer, related=state.related(),
                              fix=_flag_fix(doc, state) or _counter_fix(obj, letter, state))


_COUNTER_ORDER = "vntp"  # the manual's order of the OBJECT_START counters


def _counter_fix(obj: ObjectSection, letter: str, state: FlagState) -> Fix | None:
    """The unsafe fix that makes the object's ``letter`` counter follow the flag, when the
    object's list and its polygons' groups already do: the counter written with the list's
    rows (flag on), or taken out (flag off)."""
    listed: RowList | None = obj.normal if letter == "n" else obj.texcoord
    groups = obj.polygon.rows.group(letter) if obj.polygon is not None and obj.polygon.count else None
    valid = obj.polygon.rows.valid if groups is not None and obj.polygon is not None else None
    if state.on:
        if listed is None or (groups is not None and valid is not None and not bool(groups.present[valid].all())):
            return None
        later = [c for c in obj.counters if _COUNTER_ORDER.find(c.letter) > _COUNTER_ORDER.find(letter)]
        text = f"{letter}{listed.count}"
        if later:
            at = later[0].span
            edit = Edit(Span(at.line, at.column, at.line, at.column), text + " ")
        elif obj.counters:
            at = obj.counters[-1].span
            edit = Edit(Span(at.end_line, at.end_column, at.end_line, at.end_column), " " + text)
        else:
            return None
        return Fix.unsafe(f"write the counter {text}", (edit,))
    counter = obj.counter(letter)
    if counter is None or listed is not None or (groups is not None and bool(groups.present.any())):
        return None
    position = obj.counters.index(counter)
    before = obj.counters[position - 1].span if position else (obj.name.span if obj.name else None)
    if before is None or before.end_line != counter.span.line:
        return None
    gap = Span(counter.span.line, before.end_column, counter.span.line, counter.span.end_column)
    return Fix.unsafe(f"take out the counter {counter.text}", (Edit(gap, ""),))


# --- RTG404 and RTG411 ----------------------------------------------------------------------
_POLYGON_MESSAGE = "polygon {polygon} {relation} although {flag} is {state}{others}"


def _group_presence(rows: PolygonList, letter: str) -> np.ndarray:
    if letter == "N":
        return rows.has_normal
    group: IndexGroup = rows.group(letter)
    return group.present


def _polygon_group_findings(doc: Document, ctx: RuleContext, maya_variant: bool) -> Iterator[Finding]:
    """RTG404 (``maya_variant`` False) or RTG411 (True) findings, one per object and group."""
    for letter, name in (("n", VERT_NORMS), ("t", TEX_COORDS), ("N", POLY_NORMS)):
        state = flag_state(doc, name)
        if state.on is None:
            continue
        maya_habit = ctx.maya and letter == "N" and state.on
        if maya_variant != maya_habit:
            continue
        relation = f"lacks its {letter} group" if state.on else f"has an {letter} group"
        for joined in joined_polygons(doc):
            rows = joined.rows
            present = _group_presence(rows, letter)
            offending = rows.valid & (~present if state.on else present)
            for obj, row, at, rest in joined.first_per_object(offending):
                yield Finding(doc.source.line_span(int(rows.lines[at])),
                              {"polygon": row, "relation": relation, "flag": name, "state": state.words,
                               "others": _others(rest, "polygon", "this object"), "object": _object_label(obj)},
                              pointer=pointer("objects", obj.index, "polygons", row), related=state.related(),
                              fix=None if maya_variant else _flag_fix(doc, state))


@rule(
    "RTG404", "polygon-group-flag-mismatch", Severity.ERROR, _POLYGON_MESSAGE,
    summary="A polygon's `n`/`t`/`N` group is present with its flag off, or absent with it on "
            "(the first polygon of each object, with the count of the others).",
    bad="OUTPUT_VERT_NORMS on\n...\nPOLYGON\n3 v 0 1 2",
    good="OUTPUT_VERT_NORMS on\n...\nPOLYGON\n3 v 0 1 2 n 0 1 2",
    dialects=_BOTH,
    fix="unsafe",
)
def polygon_group_flag_mismatch(doc: Document, ctx: RuleContext) -> Iterator[Finding]:
    """
    Each polygon carries an `n` index group when OUTPUT_VERT_NORMS is on, a `t` group when
    OUTPUT_TEX_COORDS is on and an `N x y z` polygon normal when OUTPUT_POLY_NORMS is on,
    and none of them when the flag is off. Readers that read by position (RTGlib counts
    the tokens between `v` and `n`) mis-assign indices when a group is missing or extra.
    One finding per object and group names the first offending polygon and counts the
    others (a file may hold a million polygons). Under the Maya profile a missing `N` with
    OUTPUT_POLY_NORMS on is Maya's habit and is reported as RTG411 (info) instead.
    `--unsafe-fixes` sets the flag when every polygon (and for `n`/`t` every object's list
    and counter) agrees.
    """
    yield from _polygon_group_findings(doc, ctx, maya_variant=False)


@rule(
    "RTG411", "polygon-normals-omitted", Severity.INFO, "Maya wrote no N group on polygon {polygon} although OUTPUT_POLY_NORMS is on{others}",
    summary="Maya profile: OUTPUT_POLY_NORMS is on but polygons have no `N` group (Maya's habit; "
            "the Maya variant of RTG404, added to the catalog).",
    bad="OUTPUT_POLY_NORMS   on\n...\nPOLYGON\nv 0 1 2 n 0 1 2 t 0 1 2",
    good="OUTPUT_POLY_NORMS   off\n...\nPOLYGON\nv 0 1 2 n 0 1 2 t 0 1 2",
    dialects=(Dialect.RTG20,),
)
def polygon_normals_omitted(doc: Document, ctx: RuleContext) -> Iterator[Finding]:
    """
    Maya's rtgExport writes OUTPUT_POLY_NORMS on but never an `N` group on a polygon, so
    the file does not hold the polygon normals it announces. This is the Maya variant of
    RTG404, kept apart so that it can be an information: the file is what Maya always
    writes, but a reader that trusts the flag will look for normals that are not there.
    Compute polygon normals from the vertices, or export with polygon normals off. One
    finding per object, naming its first polygon and counting the others.
    """
    if not ctx.maya:
        return
    yield from _polygon_group_findings(doc, ctx, maya_variant=True)


# --- RTG405 ---------------------------------------------------------------------------------
_ROW_LISTS = (("vertex", "vertices"), ("color", "colors"), ("normal", "normals"), ("texcoord", "texcoords"))


@rule(
    "RTG405", "index-counter-flag-mismatch", Severity.ERROR,
    "{list} row {row}{where} {relation} although SHOW_INDEX_COUNTERS is {state}{others}",
    summary="List rows carry index counters with SHOW_INDEX_COUNTERS off, or lack them with it on "
            "(the first offending row of each list).",
    bad="SHOW_INDEX_COUNTERS off\n...\nVERTEX world\n0   0.0 0.0 0.0",
    good="SHOW_INDEX_COUNTERS off\n...\nVERTEX world\n  0.0 0.0 0.0",
    dialects=_BOTH,
    fix="unsafe",
)
def index_counter_flag_mismatch(doc: Document, ctx: RuleContext) -> Iterator[Finding]:
    """
    With SHOW_INDEX_COUNTERS on every row of VERTEX, COLOR, NORMAL, TEXCOORD, POLYGON and
    the texture table starts with its 0-based index; with it off none does. Readers skip
    (or do not skip) the first token of every row on the strength of this flag, so a
    mismatch shifts every value by one column (the Java loader always skips it). On a
    polygon row the leading integers are read against the flag as the catalog decides: with
    counters off one integer is `num_verts` and two are a counter and `num_verts`. One
    finding per list, at the first offending row's first token, with the count of others.
    `--unsafe-fixes` sets the flag when every row of every list agrees.
    """
    state = flag_state(doc, INDEX_COUNTERS)
    if state.on is None:
        return
    relation = "lacks its index counter" if state.on else "has an index counter"
    for attribute, segment in _ROW_LISTS:
        for joined in joined_rows(doc, attribute):
            table = joined.rows
            for obj, row, at, rest in joined.first_per_object(table.valid & (table.has_counter != state.on)):
                found: RowList | None = getattr(obj, attribute)
                assert found is not None
                yield Finding(doc.source.token_span(int(table.lines[at]), 0),
                              {"list": found.tag.text, "row": row, "where": f" of object {_object_label(obj)}",
                               "relation": relation, "state": state.words,
                               "others": _others(rest, "row", "this list")},
                              pointer=pointer("objects", obj.index, segment, row), related=state.related(),
                              fix=_flag_fix(doc, state))
    for polygons_joined in joined_polygons(doc):
        rows = polygons_joined.rows
        for obj, row, at, rest in polygons_joined.first_per_object(rows.valid & (rows.has_counter != state.on)):
            yield Finding(doc.source.token_span(int(rows.lines[at]), 0),
                          {"list": "POLYGON", "row": row, "where": f" of object {_object_label(obj)}",
                           "relation": relation, "state": state.words,
                           "others": _others(rest, "row", "this list")},
                          pointer=pointer("objects", obj.index, "polygons", row), related=state.related(),
                          fix=_flag_fix(doc, state))
    for table_section in doc.texture_tables:
        offending = [e for e in table_section.entries if (e.index is not None) != state.on]
        if offending:
            entry = offending[0]
            row = table_section.entries.index(entry)
            yield Finding(doc.source.token_span(entry.span.line, 0),
                          {"list": "TEXTURE_TABLE", "row": row, "where": "", "relation": relation,
                           "state": state.words, "others": _others(len(offending) - 1, "row", "this list")},
                          pointer=entry.pointer, related=state.related(), fix=_flag_fix(doc, state))


# --- RTG406 ---------------------------------------------------------------------------------
_VEC_TAGS = ("tran:", "rot:", "scal:")
_PIVOT_TAGS = ("sPiv:", "rPiv:")
_MATRIX_TAGS = ("localTM:", "worldTM:")
# What each info level announces: the transform lines every node has (ltm0:..ltm3: rows are
# not announced by any tag (Maya writes them under H and HXP alike) and are ignored).
_INFO_LEVELS: dict[str, tuple[str, ...]] = {
    "H": (),
    "HX": _VEC_TAGS,
    "HXP": _VEC_TAGS + _PIVOT_TAGS,
    "MAT4x4": _MATRIX_TAGS,
}
_CHECKED_TAGS = frozenset(_VEC_TAGS + _PIVOT_TAGS + _MATRIX_TAGS)


def _describe(tags: Sequence[str]) -> str:
    return " ".join(tags) if tags else "no transform lines"


@rule(
    "RTG406", "hierarchy-info-level-mismatch", Severity.ERROR,
    "HIERARCHY_LIST {level} announces {expected} per node but node {node} has {actual}{others}",
    summary="The H/HX/HXP/MAT4x4 info level does not match the transform, pivot or matrix lines "
            "that follow the nodes.",
    bad="HIERARCHY_LIST H 1 top_level\n0 P box\ntran: 0.0 0.0 0.0\nrot: 0.0 0.0 0.0\nscal: 1.0 1.0 1.0",
    good="HIERARCHY_LIST HX 1 top_level\n0 P box\ntran: 0.0 0.0 0.0\nrot: 0.0 0.0 0.0\nscal: 1.0 1.0 1.0",
    dialects=_BOTH,
    fix="unsafe",
)
def hierarchy_info_level_mismatch(doc: Document, ctx: RuleContext) -> Iterator[Finding]:
    """
    The info level tells a reader which lines follow each node line: none (H), `tran:`
    `rot:` `scal:` (HX), those and `sPiv:` `rPiv:` (HXP), or `localTM:` and `worldTM:`
    matrices (MAT4x4, read by the 1.x readers). A reader that trusts the tag reads a
    transform line as the next node, or a node as a transform. Only which lines a node has
    is compared (their order is not); Maya's `ltm0:`..`ltm3:` rows are allowed under every
    level, since no tag announces them. One finding per list, at the info-level tag, naming
    the first node that disagrees (related) and counting the others. Fix the tag, or
    export the transforms the tag promises. When every node has the same lines and they
    are what one level announces, `--unsafe-fixes` writes that level.
    """
    for listed in doc.hierarchy_lists:
        level = listed.info_level
        if level is None or level.text not in _INFO_LEVELS:
            continue
        expected = _INFO_LEVELS[level.text]
        wanted = frozenset(expected)
        disagreeing = []
        for node in listed.nodes:
            tags = [t.tag.text for t in node.transforms if t.tag.text in _CHECKED_TAGS]
            if frozenset(tags) != wanted:
                disagreeing.append((node, tags))
        if not disagreeing:
            continue
        node, tags = disagreeing[0]
        yield Finding(level.span, {"level": level.text, "expected": _describe(expected),
                                   "node": node.name.text, "actual": _describe(tags),
                                   "others": _others(len(disagreeing) - 1, "node", "this list")},
                      pointer=listed.pointer,
                      related=(Related(node.span, f"node {node.name.text} is the first that disagrees"),),
                      fix=_info_level_fix(listed, level))


def _info_level_fix(listed: HierarchyList, level: Word) -> Fix | None:
    """The unsafe fix that names the info level every node's lines agree on, if they agree."""
    found = {frozenset(t.tag.text for t in node.transforms if t.tag.text in _CHECKED_TAGS)
             for node in listed.nodes}
    if len(found) != 1:
        return None
    (tags,) = found
    for name, announced in _INFO_LEVELS.items():
        if frozenset(announced) == tags and name != level.text:
            return Fix.unsafe(f"write HIERARCHY_LIST {name}", (Edit(level.span, name),))
    return None


# --- RTG408 ---------------------------------------------------------------------------------
def _color_word(rows: PolygonList, row: int) -> str:
    """The colour tail with its article: ``a C`` or ``an RGB``."""
    return "a C" if int(rows.color_tag[row]) == 1 else "an RGB"


@rule(
    "RTG408", "texture-mode-mismatch", Severity.ERROR, "polygon {polygon} {problem}{others}",
    summary="rtg18: polygon T/colour tails contradict TEXTURE_MODE, or a polygon has both or neither "
            "(the first polygon of each object and kind, with the count of the others).",
    bad="TEXTURE_MODE color\n...\nPOLYGON\n3 v 0 1 2 T 0",
    good="TEXTURE_MODE color\n...\nPOLYGON\n3 v 0 1 2 RGB 255 0 0",
    dialects=(Dialect.RTG18,),
)
def texture_mode_mismatch(doc: Document, ctx: RuleContext) -> Iterator[Finding]:
    """
    In RTG 1.8 every polygon ends with exactly one of `T <index>` (a texture of the
    TEXTURE_TABLE) and a colour (`RGB r g b`, or `C r g b` as the manual writes it). In
    `color` mode no textures are generated, so a `T` tail contradicts the mode. In the
    texture modes (`per_shader`, `per_polygon`) a colour tail is legal: the manual says a
    polygon whose shader is only a colour gets "a single RGB color" instead of a texture.
    Readers such as the 3Dfx loader read one tail and then expect the next polygon, so a
    polygon with both tails or with neither is always wrong (with both, the tail written
    second is reported). Points at the offending tail token (the polygon line when it has no tail);
    one finding per object and kind of problem, with the count of the others.
    """
    mode_line = next((s for s in doc.selections if s.tag.text == "TEXTURE_MODE" and s.value is not None), None)
    mode = mode_line.value.text if mode_line is not None and mode_line.value is not None else None
    if mode not in TEXTURE_MODES:
        mode = None  # RTG409 reports it; only both/neither can be judged
    mode_related: tuple[Related, ...] = ()
    if mode_line is not None and mode_line.value is not None:
        mode_related = (Related(mode_line.value.span, f"TEXTURE_MODE {mode_line.value.text} here"),)
    for obj in doc.objects:
        if obj.polygon is None or obj.polygon.count == 0:
            continue
        rows = obj.polygon.rows
        texture = rows.valid & rows.has_texture
        colour = rows.valid & (rows.color_tag > 0)
        kinds: list[tuple[str, np.ndarray]] = [
            ("both", texture & colour),
            ("neither", rows.valid & ~texture & ~colour),
        ]
        if mode == "color":
            kinds.append(("texture", texture & ~colour))
        elif mode in TEXTURED_MODES:
            kinds.append(("colour", colour & ~texture))
        for kind, mask in kinds:
            hit = _first_and_rest(mask)
            if hit is None:
                continue
            row, rest = hit
            line = int(rows.lines[row])
            related: tuple[Related, ...] = ()
            if kind == "both":
                problem = f"has both a T and {_color_word(rows, row)} tail"
                if mode == "color":
                    letter = "T"
                elif mode in TEXTURED_MODES:
                    letter = "C"
                else:  # the tail written second
                    letter = "T" if int(rows.tail_order[row]) else "C"
                span = doc.source.token_span(line, rows.token_index(row, letter, -1))
            elif kind == "neither":
                problem = "has neither a T nor a colour tail"
                span = doc.source.line_span(line)
            elif kind == "texture":
                problem = "has a T tail although TEXTURE_MODE is color"
                span = doc.source.token_span(line, rows.token_index(row, "T", -1))
                related = mode_related
            else:
                problem = f"has {_color_word(rows, row)} tail although TEXTURE_MODE is {mode}"
                span = doc.source.token_span(line, rows.token_index(row, "C", -1))
                related = mode_related
            yield Finding(span, {"polygon": row, "problem": problem,
                                 "others": _others(rest, "polygon", "this object")},
                          pointer=pointer("objects", obj.index, "polygons", row), related=related)


# --- RTG409 ---------------------------------------------------------------------------------
def _required(doc: Document, ctx: RuleContext) -> tuple[str, ...]:
    if doc.dialect is Dialect.RTG18:
        return RTG18_REQUIRED
    return MAYA_REQUIRED if ctx.maya else POWERANIMATOR_REQUIRED


def _line_after_flags(doc: Document) -> Span:
    """The line after the last flag line (clamped to the file), or line 1 without flags."""
    if not doc.flags:
        line = 1
    else:
        line = min(max(f.name.span.line for f in doc.flags) + 1, doc.source.last_line())
    width = len(doc.source.line_text(line).rstrip())
    return Span.point(line, 1, max(width, 1))


def _close_flags(name: str) -> list[str]:
    """The known flags ``name`` is most probably a misspelling of, closest first (at most two:
    enough to say whether the nearest is the only one)."""
    import difflib  # only for a suggestion

    return difflib.get_close_matches(name, sorted(KNOWN_FLAGS), n=2, cutoff=0.85)


def _nearest_known(name: str) -> str | None:
    """The known flag ``name`` is most probably a misspelling of, if any."""
    close = _close_flags(name)
    return close[0] if close else None


def _near_miss(doc: Document, name: str) -> FlagLine | None:
    """An unknown flag line that is probably ``name`` misspelt."""
    for line in doc.flags:
        if line.name.text not in KNOWN_FLAGS and _nearest_known(line.name.text) == name:
            return line
    return None


@rule(
    "RTG409", "flag-invalid", Severity.ERROR, "{flag} {problem}",
    summary="A required flag line (or rtg18's TEXTURE_MODE line) is missing, or its value is not "
            "`on`/`off` (TEXTURE_MODE: color, per_shader or per_polygon).",
    bad="OUTPUT_VERT_NORMS yes",
    good="OUTPUT_VERT_NORMS on",
    dialects=_BOTH,
)
def flag_invalid(doc: Document, ctx: RuleContext) -> Iterator[Finding]:
    """
    Readers read the flag lines in a fixed order (the 3Dfx reader five flags and then
    TEXTURE_MODE, the Java loader all twelve Maya flags), so a missing line makes them
    misread what follows, and a value other than `on`/`off` (`ON`, `yes`, `1`) has no
    defined meaning: each reader guesses differently. Required: in
    rtg18 OUTPUT_VERT_NORMS, OUTPUT_TEX_COORDS, OUTPUT_POLY_NORMS, OUTPUT_HIERARCHY,
    SHOW_INDEX_COUNTERS and the TEXTURE_MODE line (OUTPUT_VERT_COLORS is optional, absent
    means off); in PowerAnimator rtg20 the eight documented flags; under the Maya profile
    all twelve that Maya writes. A missing line is reported at the line after the last flag
    line; a bad value at the value.
    """
    present = {f.name.text for f in doc.flags}
    for name in _required(doc, ctx):
        if name not in present:
            place = _line_after_flags(doc)
            near = _near_miss(doc, name)
            related = (Related(near.name.span, f"{near.name.text} may be {name} misspelt"),) if near else ()
            yield Finding(place, {"flag": name, "problem": "is missing (a required flag line)"},
                          pointer=pointer("flags", name), related=related)
    if doc.dialect is Dialect.RTG18 and not any(s.tag.text == "TEXTURE_MODE" for s in doc.selections):
        yield Finding(_line_after_flags(doc), {"flag": "TEXTURE_MODE", "problem": "is missing (a required selection line)"},
                      pointer=pointer("selections", "TEXTURE_MODE"))
    for line in doc.flags:
        if line.value is None:
            yield Finding(line.name.span, {"flag": line.name.text, "problem": "has no value; expected on or off"},
                          pointer=pointer("flags", line.name.text))
        elif line.value.text not in ("on", "off"):
            yield Finding(line.value.span, {"flag": line.name.text,
                                            "problem": f"is '{line.value.text}'; expected on or off"},
                          pointer=pointer("flags", line.name.text))
    if doc.dialect is not Dialect.RTG18:
        return
    for selection in doc.selections:
        if selection.tag.text != "TEXTURE_MODE":
            continue
        if selection.value is None:
            yield Finding(selection.tag.span, {"flag": "TEXTURE_MODE",
                                               "problem": "has no value; expected color, per_shader or per_polygon"},
                          pointer=pointer("selections", "TEXTURE_MODE"))
        elif selection.value.text not in TEXTURE_MODES:
            yield Finding(selection.value.span, {
                "flag": "TEXTURE_MODE",
                "problem": f"is '{selection.value.text}'; expected color, per_shader or per_polygon"},
                pointer=pointer("selections", "TEXTURE_MODE"))


# --- RTG410 ---------------------------------------------------------------------------------
@rule(
    "RTG410", "unknown-flag", Severity.INFO, "unknown flag {flag}{suggestion}",
    summary="A flag name rtglint does not know (the eight documented flags and Maya's "
            "OUTPUT_LOCAL, OUTPUT_ALL_NODES, OUTPUT_DECOMP and OUTPUT_DEGREES are known).",
    bad="OUTPUT_VERT_NORM on",
    good="OUTPUT_VERT_NORMS on",
    dialects=_BOTH,
    fix="unsafe",
)
def unknown_flag(doc: Document, ctx: RuleContext) -> Iterator[Finding]:
    """
    Readers look flags up by name; one they do not know is ignored, so whatever it was
    meant to announce goes unread. Most unknown flags are misspellings of a known one
    (then RTG409 also reports the real flag as missing); a few may come from exporter
    versions nobody has documented, which is why this is only an information. The
    nearest known flag is suggested; when it is the only close one and the file lacks it,
    `--unsafe-fixes` renames the line to it.
    """
    present = {line.name.text for line in doc.flags}
    for line in doc.flags:
        name: Word = line.name
        if name.text in KNOWN_FLAGS:
            continue
        close = _close_flags(name.text)
        suggestion = f" (did you mean {close[0]}?)" if close else ""
        fix = None
        if len(close) == 1 and close[0] not in present:
            fix = Fix.unsafe(f"write {close[0]}", (Edit(name.span, close[0]),))
        yield Finding(name.span, {"flag": name.text, "suggestion": suggestion}, pointer=pointer("flags", name.text),
                      fix=fix)
