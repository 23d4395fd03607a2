"""The outline and the folds: the document's sections as a tree, read from the lint's
:class:`~rtglint.model.document.Document`. The header (header lines, counters, flags), each
MATERIAL_LIST and its materials, each HIERARCHY_LIST with its nodes nested as the levels
say (:func:`rtglint.model.transforms.parent_indices`), each object with its USES_MATERIAL and
its lists, the TEXTURE_TABLE and its entries, the ANIMATION frames, an AnimRTG stream. The
same tree gives the document symbols and a folding range for every section of more than
one line.
"""

from __future__ import annotations

from collections.abc import Iterable

from lsprotocol import types

from rtglint.model.document import (
    AnimationList,
    Count,
    Document,
    HierarchyList,
    Material,
    MaterialList,
    ObjectSection,
    PolygonSection,
    RowList,
    TextureTable,
    Word,
)
from rtglint.model.transforms import parent_indices
from rtglint.reading.source import Span
from rtglint.server.analysis import Analysis
from rtglint.server.diagnostics import lsp_range
from rtglint.server.positions import END_OF_LINE
from rtglint.server.sections import Section

Kind = types.SymbolKind


def _last(*lines: int | None) -> int:
    return max(line for line in lines if line is not None)


def _word_line(word: Word | None) -> int | None:
    return word.span.line if word is not None else None


def _row_list(name: str, found: RowList | PolygonSection) -> Section:
    count = found.count
    last = int(found.rows.lines[-1]) if count else found.tag.span.line
    return Section(name, Kind.Array, found.tag.span.line, last, found.tag.span,
                   f"{count} row{'s' if count != 1 else ''}")


def _object(obj: ObjectSection) -> Section:
    children: list[Section] = []
    if obj.uses_material is not None:
        uses = obj.uses_material
        detail = " ".join(w.text for w in (uses.index, uses.name) if w is not None)
        children.append(Section("USES_MATERIAL", Kind.Property, uses.tag.span.line,
                                uses.tag.span.line, uses.tag.span, detail))
    for name in ("vertex", "color", "normal", "texcoord", "polygon"):
        found = getattr(obj, name)
        if found is not None:
            children.append(_row_list(found.tag.text, found))
    last = _last(obj.start.span.line, _word_line(obj.end), *(c.last for c in children))
    name = obj.name.text if obj.name is not None else "(unnamed object)"
    counters = " ".join(c.text for c in obj.counters)
    return Section(name, Kind.Class, obj.start.span.line, last,
                   obj.name.span if obj.name is not None else obj.start.span, counters, children)


def _material(material: Material) -> Section:
    lines = [material.tag.span.line, _word_line(material.name), _word_line(material.texture_name),
             *(p.tag.span.line for p in material.properties),
             *(t.tag.span.line for t in material.texture_paths)]
    name = material.name.text if material.name is not None else f"MATERIAL {material.index.text}"
    diffuse = next((p for p in material.properties if p.tag.text == "DIFFUSE"), None)
    detail = f"MATERIAL {material.index.text}"
    if diffuse is not None:
        detail += " DIFFUSE " + " ".join(value.text for value in diffuse.values)
    return Section(name, Kind.Object, material.tag.span.line, _last(*lines),
                   material.name.span if material.name is not None else material.tag.span, detail)


def _material_list(listed: MaterialList) -> Section:
    children = [_material(m) for m in listed.materials]
    last = _last(listed.tag.span.line, _word_line(listed.end), *(c.last for c in children))
    return Section("MATERIAL_LIST", Kind.Namespace, listed.tag.span.line, last, listed.tag.span,
                   f"{len(children)} materials", children)


def _hierarchy(listed: HierarchyList) -> Section:
    nodes: list[Section] = []
    for node in listed.nodes:
        last = _last(node.name.span.line, *(t.tag.span.line for t in node.transforms))
        nodes.append(Section(node.name.text, Kind.Namespace if node.kind.text == "G" else Kind.Object,
                             node.level.span.line, last, node.name.span,
                             f"{node.kind.text}, level {node.level.text}", []))
    top: list[Section] = []
    for section, parent in zip(nodes, parent_indices(listed), strict=True):
        if parent is None:
            top.append(section)
        else:
            held = nodes[parent].children
            assert held is not None
            held.append(section)
    _close(nodes)
    last = _last(listed.tag.span.line, _word_line(listed.end), *(n.last for n in nodes))
    detail = " ".join(w.text for w in (listed.info_level, listed.top_level_count, listed.descriptor)
                      if w is not None)
    return Section("HIERARCHY_LIST", Kind.Namespace, listed.tag.span.line, last, listed.tag.span,
                   detail, top)


def _close(sections: Iterable[Section]) -> None:
    """A node's lines run on to its last descendant's; a node without children has none."""
    for section in reversed(list(sections)):
        if section.children:
            section.last = max(section.last, *(c.last for c in section.children))
        else:
            section.children = None


def _texture_table(table: TextureTable) -> Section:
    children = [Section(f"{entry.shader.text}", Kind.Object, entry.span.line, entry.span.line,
                        entry.shader.span,
                        f"{entry.pixel_format.text} {entry.x_res.text}x{entry.y_res.text}, "
                        f"{entry.byte_size.text} bytes")
                for entry in table.entries]
    last = _last(table.tag.span.line, _word_line(table.end), _word_line(table.end_name),
                 *(c.last for c in children))
    return Section("TEXTURE_TABLE", Kind.Namespace, table.tag.span.line, last, table.tag.span,
                   f"{table.bin_name.text}, {len(children)} entries", children)


def _animation(listed: AnimationList) -> Section:
    frames = []
    for frame in listed.frames:
        records = []
        for item in frame.records:
            lines = [t.tag.span.line for t in item.transforms]
            first = item.name.span.line if item.name is not None else min(lines, default=frame.tag.span.line)
            records.append(Section(item.name.text if item.name is not None else "(transform)",
                                   Kind.Field, first, _last(first, *lines),
                                   item.name.span if item.name is not None else frame.tag.span))
        number = frame.number.text if frame.number is not None else ""
        frames.append(Section(f"FRAME {number}".strip(), Kind.Event, frame.tag.span.line,
                              _last(frame.tag.span.line, *(r.last for r in records)), frame.tag.span,
                              f"{len(records)} nodes", records or None))
    last = _last(listed.tag.span.line, _word_line(listed.end), *(f.last for f in frames))
    return Section("ANIMATION", Kind.Namespace, listed.tag.span.line, last, listed.tag.span,
                   f"{len(frames)} frames", frames)


def _header(document: Document) -> Section | None:
    lines: list[tuple[Word, types.SymbolKind, Word | Count | None]] = [
        *((h.tag, Kind.String, h.value) for h in document.headers),
        *((c.tag, Kind.Number, c.value) for c in document.counters),
        *((f.name, Kind.Boolean, f.value) for f in document.flags),
        *((s.tag, Kind.EnumMember, s.value) for s in document.selections),
    ]
    if not lines:
        return None
    lines.sort(key=lambda item: (item[0].span.line, item[0].span.column))
    children = [Section(tag.text, kind, tag.span.line, tag.span.line, tag.span,
                        value.text if value is not None else "")
                for tag, kind, value in lines]
    detail = document.dialect.value + (f", {document.profile.value}" if document.profile else "")
    return Section("header", Kind.Module, children[0].first, max(c.last for c in children),
                   children[0].selection, detail, children)


def sections(document: Document) -> list[Section]:
    """The document's sections in file order."""
    found: list[Section] = []
    header = _header(document)
    if header is not None:
        found.append(header)
    found += [_material_list(m) for m in document.material_lists]
    found += [_hierarchy(h) for h in document.hierarchy_lists]
    found += [_object(o) for o in document.objects]
    found += [_texture_table(t) for t in document.texture_tables]
    found += [_animation(a) for a in document.animation_lists]
    stream = document.stream
    if stream is not None and len(stream):
        first, last = int(stream.lines[0]), int(stream.lines[-1])
        span = document.source.line_span(first)
        found.append(Section("stream", Kind.Event, first, last, span,
                             f"{len(stream)} lines, channels {' '.join(stream.names)}"))
    found.sort(key=lambda section: section.first)
    return found


def _tree(analysis: Analysis) -> list[Section]:
    kept = analysis.kept
    made = kept.sections
    if made is None:
        made = kept.sections = sections(analysis.document) if analysis.document is not None else []
    return made


def _walk(found: Iterable[Section]) -> Iterable[Section]:
    for section in found:
        yield section
        if section.children:
            yield from _walk(section.children)


def document_symbols(analysis: Analysis) -> list[types.DocumentSymbol]:
    tree = _tree(analysis)
    every = list(_walk(tree))
    bounds = iter(analysis.lines.ranges(
        [span for s in every for span in (Span(s.first, 1, s.last, END_OF_LINE), s.selection)]))
    made: dict[int, tuple[types.Range, types.Range]] = {}
    for section in every:
        whole, name = lsp_range(next(bounds)), lsp_range(next(bounds))
        made[id(section)] = (whole, name)

    def symbol(section: Section) -> types.DocumentSymbol:
        whole, name = made[id(section)]
        return types.DocumentSymbol(
            name=section.name or "(unnamed)", kind=section.kind, range=whole, selection_range=name,
            detail=section.detail or None,
            children=[symbol(c) for c in section.children] if section.children else None)

    return [symbol(section) for section in tree]


def folding_ranges(analysis: Analysis) -> list[types.FoldingRange]:
    return [types.FoldingRange(start_line=s.first - 1, end_line=s.last - 1,
                               kind=types.FoldingRangeKind.Region)
            for s in _walk(_tree(analysis)) if s.last > s.first]
