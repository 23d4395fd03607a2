"""The layout trivia of a file read: where its keyword lines are not as the writer writes them.

:func:`read_layout` runs the writer over the asset just built from a document
(:func:`rtglint.writing.document.write_lines`), but into a :class:`Recorder` that writes
nothing: each keyword line the writer would write is held against the line of the same
section and key in the source (found through the document's token positions), and where
the two differ in white space, or in the blank lines before them, the difference goes into
the section's ``layout`` (:mod:`rtglint.asset.layout`). The writer is the one judge of
what the profile's layout is, so a file in its exporter's layout gets no layout at all.
Rows and polygons are never formatted here (their chunks are not iterated), so the cost
is that of the keyword lines: a few microseconds each, nothing per row.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator

from rtglint.asset.layout import END_OF_FILE, ENTRY, NODE, Laid, LineLayout, line_layout, path_key
from rtglint.asset.model import Asset
from rtglint.model.document import (
    AnimationList,
    Document,
    Frame,
    HierarchyList,
    HierarchyNode,
    Material,
    ObjectSection,
    TextureEntry,
    TextureTable,
    TransformLine,
)
from rtglint.model.document import FrameRecord as DocumentRecord
from rtglint.reading.dialect import Dialect, Profile
from rtglint.reading.source import SourceText
from rtglint.writing.document import Text, write_lines
from rtglint.writing.layouts import layout_for

Lines = dict[str, int]  # a section's keys -> the line (1-based) each is on in the source


def read_layout(asset: Asset, document: Document) -> None:
    """Set the ``layout`` of every section of ``asset`` (built from ``document`` by
    :func:`rtglint.asset.build.asset_of`, so its sections are the document's, in order)
    whose lines in the source are not laid out as the writer lays them out."""
    if asset.stream is not None or document.dialect is Dialect.ANIMRTG:
        return  # a stream is lines of rows only
    dialect = Dialect(asset.dialect)
    profile = Profile(asset.profile) if asset.profile is not None else None
    recorder = Recorder(document.source, dict(_sections(asset, document)))
    write_lines(asset, recorder, layout_for(dialect, profile))


def _sections(asset: Asset, document: Document) -> Iterator[tuple[int, tuple[Laid, object]]]:
    """id(section of the asset) -> (the section, what the document says of it)."""
    yield id(asset), (asset, document)
    listed = document.material_list
    if listed is not None:
        for material, source in zip(asset.materials, listed.materials, strict=False):
            yield id(material), (material, source)
    if asset.hierarchy is not None and document.hierarchy is not None:
        yield id(asset.hierarchy), (asset.hierarchy, document.hierarchy)
        for node, source_node in zip(asset.hierarchy.nodes, document.hierarchy.nodes, strict=False):
            yield id(node), (node, source_node)
    for obj, section in zip(asset.objects, document.objects, strict=False):
        yield id(obj), (obj, section)
    table = document.texture_table
    if asset.texture_table is not None and table is not None:
        yield id(asset.texture_table), (asset.texture_table, table)
        for entry, source_entry in zip(asset.texture_table.entries, table.entries, strict=False):
            yield id(entry), (entry, source_entry)
    animation = document.animation
    if asset.animation is not None and animation is not None:
        yield id(asset.animation), (asset.animation, animation)
        for frame, source_frame in zip(asset.animation.frames, animation.frames, strict=False):
            yield id(frame), (frame, source_frame)
            for item, source_record in zip(frame.records, source_frame.records, strict=False):
                yield id(item), (item, source_record)


def _transform_lines(transforms: tuple[TransformLine, ...], lines: Lines) -> Lines:
    for line in transforms:
        lines.setdefault(line.tag.text, line.tag.span.line)
    return lines


def source_lines(source: object) -> Lines:
    """The line of each keyword line of a section of the document, by key (the first of
    two lines of the same key, as the asset keeps the first)."""
    lines: Lines = {}
    if isinstance(source, Document):
        for header in source.headers:
            lines.setdefault(header.tag.text, header.tag.span.line)
        for counter in source.counters:
            lines.setdefault(counter.tag.text, counter.tag.span.line)
        for flag in source.flags:
            lines.setdefault(flag.name.text, flag.name.span.line)
        for selection in source.selections:
            lines.setdefault(selection.tag.text, selection.tag.span.line)
        listed = source.material_list
        if listed is not None:
            lines["MATERIAL_LIST"] = listed.tag.span.line
            if listed.end is not None:
                lines["END_MATERIAL_LIST"] = listed.end.span.line
    elif isinstance(source, Material):
        lines["MATERIAL"] = source.tag.span.line
        if source.name is not None:
            lines["NAME"] = source.name.span.line
        for prop in source.properties:
            lines.setdefault(prop.tag.text, prop.tag.span.line)
        if source.texture_name is not None:
            lines["TEXTURE_NAME"] = source.texture_name.span.line
        for k, path in enumerate(source.texture_paths):
            lines[path_key(path.tag.text, k)] = path.tag.span.line
    elif isinstance(source, HierarchyNode):
        lines[NODE] = source.level.span.line
        _transform_lines(source.transforms, lines)
    elif isinstance(source, ObjectSection):
        lines["OBJECT_START"] = source.start.span.line
        if source.uses_material is not None:
            lines["USES_MATERIAL"] = source.uses_material.tag.span.line
        for listed_rows in (source.vertex, source.color, source.normal, source.texcoord, source.polygon):
            if listed_rows is not None:
                lines[listed_rows.tag.text] = listed_rows.tag.span.line
        if source.end is not None:
            lines["OBJECT_END"] = source.end.span.line
    elif isinstance(source, DocumentRecord):
        if source.name is not None:
            lines["OBJECT"] = source.name.span.line
        _transform_lines(source.transforms, lines)
    elif isinstance(source, TextureEntry):
        lines[ENTRY] = source.span.line
    elif isinstance(source, Frame):
        lines["FRAME"] = source.tag.span.line
    elif isinstance(source, (HierarchyList, TextureTable, AnimationList)):
        lines[source.tag.text] = source.tag.span.line
        if source.end is not None:
            lines[source.end.text] = source.end.span.line
    return lines


class Recorder(Text):
    """The writer's lines held against the source's: writes nothing, and sets the layout of
    each section whose lines differ."""

    def __init__(self, source: SourceText, sections: dict[int, tuple[Laid, object]]) -> None:
        super().__init__(lambda _: None, "\n", keep=False)
        self.source = source
        self.sections = sections
        self.owner: int | None = None
        self.lines: Lines = {}
        self.interned: dict[LineLayout, LineLayout] = {}

    def line(self, text: str, owner: Laid, key: str) -> None:
        blanks, self.blanks = self.blanks, 0
        where = self._lines(owner).get(key)
        if where is None:
            return
        read = self.source.line_text(where)
        leading = self._blank_lines_before(where)
        self._keep(owner, key, line_layout(read, text, leading, blanks))

    def chunks(self, chunks: Iterable[bytes]) -> None:
        self.blanks = 0  # the rows are not formatted: their generator is never run

    def end(self, owner: Laid) -> None:
        blanks, self.blanks = self.blanks, 0
        last = self.source.line_count
        leading = self._blank_lines_before(last + 1)
        if len(leading) != blanks or any(leading):
            self._keep(owner, END_OF_FILE, LineLayout(leading=leading))

    def _keep(self, owner: Laid, key: str, kept: LineLayout | None) -> None:
        if kept is None:
            return
        kept = self.interned.setdefault(kept, kept)  # a file indented by TABs throughout has a few of them
        if owner.layout is None:
            owner.layout = {}
        owner.layout[key] = kept

    def _lines(self, owner: Laid) -> Lines:
        if id(owner) != self.owner:
            found = self.sections.get(id(owner))
            self.owner = id(owner)
            self.lines = source_lines(found[1]) if found is not None and found[0] is owner else {}
        return self.lines

    def _blank_lines_before(self, line: int) -> tuple[str, ...]:
        """The blank lines right before ``line``, each as its white space."""
        found: list[str] = []
        k = line - 1
        while k >= 1:
            text = self.source.line_text(k)
            if text.strip(" \t"):
                break
            found.append(text)
            k -= 1
        found.reverse()
        return tuple(found)
