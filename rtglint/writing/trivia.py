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
from typing import TYPE_CHECKING

from rtglint.asset.layout import END_OF_FILE, ENTRY, NODE, LineLayout, line_layout, path_key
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

if TYPE_CHECKING:
    from rtglint.asset.layout import Laid

Lines = dict[str, int]  # a section's keys -> the line (1-based) each is on in the source


def read_layout(asset: Asset, document: Document) -> None:
    """Set the ``layout`` of every section of ``asset`` (built from ``document`` by
    :func:`rtglint.asset.build.asset_of`, so its sections are the document's, in order)
    whose lines in the source are not laid out as the writer lays them out."""
    if asset.stream is not None or document.dialect is Dialect.ANIMRTG:
        return  # a stream is lines of rows only
    dialect = Dialect(asset.dialect)
    profile = Profile(asset.profile) if asset.profile is not None else None
    recorder = Recorder(document.source, dict(_sections(asset, document)), asset.newline or "\n")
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


NEAR = 64  # lines further ahead than this are skipped by counting line ends a chunk at a time
CHUNK = 1 << 16
NARROW = 1 << 12  # the stretch of a chunk whose line ends are listed to find one of them
BACK = 4096  # lines further back than this are found again from the top


class TextLines:
    """The lines of a text that holds every line of its file, asked for near one another
    (as the writer's lines come, in the file's order): the start of the line last found is
    kept, and the next is found from there: over a long stretch of rows, by line ends
    counted with numpy a chunk at a time (the chunk that holds the line halved by counting
    until a few KB are left; about a millisecond for 20 MB), over a short one by a search
    for each."""

    def __init__(self, text: str) -> None:
        self.text = text
        self.line = 1
        self.start = 0

    def start_of(self, line: int) -> int | None:
        """The offset of the start of ``line`` (1-based), None past the last line."""
        text = self.text
        if line < self.line:
            if line < 1:
                return None
            if self.line - line > BACK:
                self.line, self.start = 1, 0
            else:
                start = self.start
                for _ in range(self.line - line):
                    start = text.rfind("\n", 0, start - 1) + 1
                self.line, self.start = line, start
                return start
        ahead = line - self.line
        start = self.start
        if ahead > NEAR:
            import numpy as np

            average = start // max(self.line, 1)
            size = min(CHUNK, ahead * (average + average // 4 + 8))  # lines as long as those so far
            while True:
                chunk = text[start : start + size]
                size = CHUNK
                if not chunk:
                    return None
                ends = np.frombuffer(chunk.encode("latin-1"), dtype=np.uint8) == 10
                count = int(np.count_nonzero(ends))
                if count >= ahead:  # halved down to a few KB by counting, then found
                    low, high = 0, len(ends)
                    while high - low > NARROW:
                        middle = (low + high) // 2
                        left = int(np.count_nonzero(ends[low:middle]))
                        if left >= ahead:
                            high = middle
                        else:
                            ahead -= left
                            low = middle
                    start += low + int(np.flatnonzero(ends[low:high])[ahead - 1]) + 1
                    break
                ahead -= count
                start += len(chunk)
            ahead = 0
        for _ in range(ahead):
            end = text.find("\n", start)
            if end < 0:
                return None
            start = end + 1
        if start >= len(text) and line > 1:
            return None  # a final line end does not open a line
        self.line, self.start = line, start
        return start

    def line_text(self, line: int) -> str:
        """``line`` without its line end ('' past the last line), as
        :meth:`SourceText.line_text` reads it."""
        start = self.start_of(line)
        if start is None:
            return ""
        end = self.text.find("\n", start)
        return self.text[start : end if end >= 0 else len(self.text)].rstrip("\r")


class Recorder(Text):
    """The writer's lines held against the source's: writes nothing, and sets the layout of
    each section whose lines differ.

    A line as written is first looked for at its own line of the source's text
    (:meth:`_as_written`): there after exactly as many empty lines as the writer writes
    before it, it is as the profile writes it, which is what most lines of most files are.
    Only a line not found so is split into words and white space and compared. A text
    that stands for big lists by one line each (a hollowed text, its ``data`` the file's
    bytes) has its lines read with :meth:`SourceText.line_text`."""

    def __init__(self, source: SourceText, sections: dict[int, tuple[Laid, object]], newline: str) -> None:
        super().__init__(lambda _: None, newline, keep=False)
        self.source = source
        self.text = source.text
        self.whole = TextLines(source.text) if source.data is None else None
        self.sections = sections
        self.owner: int | None = None
        self.lines: Lines = {}
        self.interned: dict[LineLayout, LineLayout] = {}
        self.next_line = 0  # the line after the last line found as written, and where it starts
        self.next_start = 0
        self.known = 0  # the last keyword line read: not blank

    def line(self, text: str, owner: Laid, key: str) -> None:
        blanks, self.blanks = self.blanks, 0
        where = self._lines(owner).get(key)
        if where is None or self._as_written(where, text, blanks):
            return
        read = self._line_text(where)
        leading = self._blank_lines_before(where)
        self.known = where
        self._keep(owner, key, line_layout(read, text, leading, blanks))

    def chunks(self, chunks: Iterable[bytes]) -> None:
        self.blanks = 0  # the rows are not formatted: their generator is never run

    def end(self, owner: Laid) -> None:
        blanks, self.blanks = self.blanks, 0
        leading = self._blank_lines_at_end()
        if len(leading) != blanks or any(leading):
            self._keep(owner, END_OF_FILE, LineLayout(leading=leading))

    def _as_written(self, where: int, text: str, blanks: int) -> bool:
        """Whether line ``where`` of the source is ``text``, after exactly ``blanks`` empty
        lines, all with the file's line end."""
        if self.whole is None:
            return False
        first = where - blanks  # the first of the blank lines, or the line
        wanted = self.newline * blanks + text + self.newline if blanks else text + self.newline
        if first == self.next_line:  # right after the line found last, which is not blank
            start = self.next_start
            if not self.text.startswith(wanted, start):
                return False
        else:
            found = self.whole.start_of(first)
            if found is None or not self.text.startswith(wanted, found):
                return False
            start = found
            if first > 1:
                previous = self.text.rfind("\n", 0, start - 1) + 1
                if not self.text[previous:start].strip(" \t\r\n"):
                    return False  # more blank lines than written
        self.next_line, self.next_start = where + 1, start + len(wanted)
        self.known = where
        return True

    def _line_text(self, line: int) -> str:
        return self.whole.line_text(line) if self.whole is not None else self.source.line_text(line)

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
        """The blank lines right before ``line``, each as its white space (none are read
        before the last keyword line read, which is not blank)."""
        found: list[str] = []
        k = line - 1
        stop = self.known if self.known < line else 0
        while k > stop:
            text = self._line_text(k)
            if text.strip(" \t"):
                break
            found.append(text)
            k -= 1
        found.reverse()
        return tuple(found)

    def _blank_lines_at_end(self) -> tuple[str, ...]:
        """The blank lines after the file's last line that is not blank (read from the
        text's end, which is the file's: a list left out of the text is followed by the
        line that closes its object)."""
        source = self.text
        end = len(source) - 1 if source.endswith("\n") else len(source)
        found: list[str] = []
        while end > 0:
            start = source.rfind("\n", 0, end) + 1
            text = source[start:end].rstrip("\r")
            if text.strip(" \t") or start == 0:
                break
            found.append(text)
            end = start - 1
        found.reverse()
        return tuple(found)
