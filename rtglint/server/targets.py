"""What an index under the cursor names: the row of the object's VERTEX, NORMAL or TEXCOORD
list a polygon's ``v``/``n``/``t`` index selects, the TEXTURE_TABLE entry of a polygon's
``T k`` (rtg18), the MATERIAL of ``USES_MATERIAL i`` (rtg20). Hovers describe it and
go-to-definition jumps to it. References are resolved as the rules resolve them
(:mod:`rtglint.rules.references`): row indices by position in the object's own list,
material and texture indices by the index each entry writes (its position where none is
written). Everything is read from the lint's :class:`~rtglint.model.document.Document` and its
source; nothing is parsed again.
"""

from __future__ import annotations

import bisect
from typing import TYPE_CHECKING

from rtglint.model.document import Document, Material, ObjectSection, RowList, TextureEntry
from rtglint.reading.source import Span
from rtglint.rules.references import materials_by_index, textures_by_index
from rtglint.support.records import record

if TYPE_CHECKING:
    from rtglint.server.analysis import Kept

_LISTS = {"v": ("vertex", "VERTEX"), "n": ("normal", "NORMAL"), "t": ("texcoord", "TEXCOORD")}


@record
class Target:
    """The token under the cursor (``span``) and what it names: a sentence of Markdown
    (``text``) and where the thing named is (``location``; None when nothing is there)."""

    span: Span
    text: str
    location: Span | None


def _object_at(document: Document, line: int, kept: Kept | None) -> ObjectSection | None:
    """The object whose lines hold ``line``."""
    starts = kept.object_starts if kept is not None else None
    if starts is None:
        starts = [obj.start.span.line for obj in document.objects]
        if kept is not None:
            kept.object_starts = starts
    at = bisect.bisect_right(starts, line) - 1
    if at < 0:
        return None
    obj = document.objects[at]
    if obj.end is not None and line > obj.end.span.line:
        return None
    return obj


def target_at(document: Document, line: int, column: int, kept: Kept | None = None) -> Target | None:
    """What the token at RTG ``line:column`` names, if it is an index (``kept``: what the
    analysed version of ``document`` keeps for every request)."""
    token = document.source.token_at(line, column)
    if token is None:
        return None
    index, span = token
    obj = _object_at(document, line, kept)
    if obj is None:
        return None
    uses = obj.uses_material
    if uses is not None and uses.index is not None and uses.index.span == span:
        return _material(document, uses.index.value, span)
    polygon = obj.polygon
    if polygon is None or polygon.count == 0 or line <= polygon.tag.span.line:
        return None
    rows = polygon.rows
    import numpy as np

    row = int(np.searchsorted(rows.lines, line))
    if row >= len(rows) or int(rows.lines[row]) != line:
        return None
    part = rows.token_at(row, index)
    if part is None or part[1] < 0:
        return None
    letter, k = part
    if letter in _LISTS:
        group = rows.group(letter)
        value = int(group.index[int(group.start[row]) + k])
        attribute, tag = _LISTS[letter]
        return _row(document, getattr(obj, attribute), tag, letter, value, span)
    if letter == "T":
        return _texture(document, int(rows.texture[row]), span)
    return None


def _row(document: Document, found: RowList | None, tag: str, letter: str, index: int,
         span: Span) -> Target:
    if found is None:
        return Target(span, f"`{letter} {index}`: the object has no {tag} list", None)
    if not 0 <= index < found.count:
        return Target(span, f"`{letter} {index}`: no such row, {tag} has {found.count} rows", None)
    line = int(found.rows.lines[index])
    written = document.source.line_text(line).strip()
    return Target(span, f"`{letter} {index}`: {tag} row {index} (line {line})\n\n```\n{written}\n```",
                  document.source.line_span(line))


def _material(document: Document, index: int | None, span: Span) -> Target:
    if index is None:
        return Target(span, "`USES_MATERIAL`: the index is not a number", None)
    material = materials_by_index(document).get(index)
    if material is None:
        where = ("the file has no MATERIAL_LIST" if document.material_list is None
                 else f"MATERIAL_LIST has {len(document.material_list.materials)} materials")
        return Target(span, f"`USES_MATERIAL {index}` names no material: {where}", None)
    return Target(span, _describe_material(document, material), _material_span(material))


def _material_span(material: Material) -> Span:
    last = material.name.span if material.name is not None else material.index.span
    return Span(material.tag.span.line, material.tag.span.column, last.end_line, last.end_column)


def _describe_material(document: Document, material: Material) -> str:
    name = material.name.text if material.name is not None else "(no NAME)"
    lines = [f"MATERIAL {material.index.text} `{name}` (line {material.tag.span.line})", "", "```"]
    for line in (p.tag.span.line for p in material.properties):
        lines.append(document.source.line_text(line).strip())
    if material.texture_name is not None:
        lines.append(document.source.line_text(material.texture_name.span.line).strip())
    for texture in material.texture_paths:
        lines.append(document.source.line_text(texture.tag.span.line).strip())
    return "\n".join([*lines, "```"])


def _texture(document: Document, index: int, span: Span) -> Target:
    entry: TextureEntry | None = textures_by_index(document).get(index)
    if entry is None:
        table = document.texture_table
        where = ("the file has no TEXTURE_TABLE" if table is None
                 else f"TEXTURE_TABLE has {len(table.entries)} entries")
        return Target(span, f"`T {index}` names no texture: {where}", None)
    text = (f"`T {index}`: TEXTURE_TABLE entry {index} (line {entry.span.line}): "
            f"{entry.pixel_format.text}, {entry.x_res.text} × {entry.y_res.text}, "
            f"shader `{entry.shader.text}`, {entry.byte_size.text} bytes")
    return Target(span, text, entry.span)
