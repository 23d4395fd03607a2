"""An rtg18 or rtg20 asset as text, in a :class:`~rtglint.writing.layouts.Layout`, streamed.

Sections come in the order the exporters write them: the header, ``NUMBER_OF_OBJECTS``,
the flags (and rtg18's ``TEXTURE_MODE``), the ``MATERIAL_LIST``, the ``HIERARCHY_LIST``,
the objects, then rtg20's ``ANIMATION_LIST`` or rtg18's ``TEXTURE_TABLE``. What the file
only declares is written from the content: the counts, the counters on ``OBJECT_START``,
index counters, ``num_verts``, the top-level count. A flag the asset does not set is
written from the content (``OUTPUT_VERT_NORMS`` on when an object has normals); the
info level and ``TEXTURE_MODE`` likewise when the asset has none. Small sections are
lines of Python text; row lists and polygons come in chunks from :mod:`rtglint.writing.rows`.
The text goes to ``write`` a chunk at a time (a few hundred KiB), never as one string.

Each keyword line goes to the sink (:class:`Text`) with the section it belongs to and its
key there, so that the sink lays it out as the section's layout trivia say
(:mod:`rtglint.asset.layout`), and so that :mod:`rtglint.writing.trivia` can hold the same
lines against a file just read to find those trivia.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from typing import TYPE_CHECKING

import numpy as np

from rtglint.asset.layout import END_OF_FILE, ENTRY, NODE, laid_out, path_key
from rtglint.asset.model import (
    MAYA_FLAGS,
    POWERANIMATOR_FLAGS,
    RTG18_FLAGS,
    Asset,
    FrameRecord,
    HierarchyNode,
    RtgObject,
)
from rtglint.reading.dialect import Dialect, Profile
from rtglint.writing.layouts import Layout
from rtglint.writing.numbers import color_text, fixed_text
from rtglint.writing.rows import list_lines, polygon_lines

if TYPE_CHECKING:
    from rtglint.asset.layout import Laid

FLUSH_AT = 1 << 18  # small lines are handed on in blocks of about this many characters
_COLOURS = (("AMBIENT", "ambient"), ("DIFFUSE", "diffuse"), ("SPECULAR", "specular"), ("EMMISION", "emission"))
KNOWN_FLAGS = frozenset((*MAYA_FLAGS, *POWERANIMATOR_FLAGS, *RTG18_FLAGS))
ANNOUNCING = frozenset({"OUTPUT_VERT_NORMS", "OUTPUT_VERT_COLORS", "OUTPUT_TEX_COORDS", "OUTPUT_POLY_NORMS",
                        "OUTPUT_HIERARCHY", "OUTPUT_LOCAL", "OUTPUT_MATERIALS", "OUTPUT_ANIMATION"})
_VECTORS = (("tran:", "tran"), ("rot:", "rot"), ("scal:", "scal"), ("sPiv:", "s_piv"), ("rPiv:", "r_piv"))


def converted(asset: Asset, layout: Layout) -> bool:
    """Whether the asset is written in another dialect or profile than its own."""
    return (Dialect(asset.dialect), Profile(asset.profile) if asset.profile else None) != (
        layout.dialect, layout.profile)


def written_header(asset: Asset, layout: Layout) -> tuple[str | None, str | None, str | None]:
    """HEADER_TITLE, HEADER_VERSION and HEADER_DATE as written. The header names the
    exporter: an asset written in another dialect or profile than its own, or one that has
    no header at all, gets the layout's (and keeps its date only in rtg18)."""
    header = asset.header
    date = header.date if layout.dialect is Dialect.RTG18 else None
    if converted(asset, layout) or (header.title is None and header.version is None and header.date is None):
        return layout.title, layout.version, date
    return header.title, header.version, header.date


def written_flags(asset: Asset, layout: Layout) -> dict[str, bool]:
    """The flags as written: the layout's in its order (each as the asset sets it, else from
    the content; an optional one only when set or needed), then the asset's others (in
    another dialect or profile, without the flags of its own that this one does not have)."""
    derived = content_flags(asset, layout)
    other = converted(asset, layout)
    out: dict[str, bool] = {}
    for name in layout.flags:
        if other and name in ANNOUNCING:  # in another exporter's layout, as that one would
            if name not in layout.optional_flags or derived.get(name):
                out[name] = derived.get(name, False)
        elif name in asset.flags:
            out[name] = bool(asset.flags[name])
        elif name not in layout.optional_flags or derived.get(name):
            out[name] = derived.get(name, False)
    foreign = KNOWN_FLAGS if converted(asset, layout) else frozenset()
    for name, value in asset.flags.items():
        if name not in foreign:
            out.setdefault(name, bool(value))
    return out


def content_flags(asset: Asset, layout: Layout) -> dict[str, bool]:
    """What the content says each flag should be."""
    objects = asset.objects
    nodes = asset.hierarchy.nodes if asset.hierarchy is not None else []
    records = [r for frame in asset.animation.frames for r in frame.records] if asset.animation else []
    structured = any(n.parent is not None or n.has_transforms or n.ltm is not None for n in nodes)
    return {
        "OUTPUT_VERT_NORMS": any(o.normals is not None for o in objects),
        "OUTPUT_VERT_COLORS": any(o.colors is not None for o in objects),
        "OUTPUT_TEX_COORDS": any(o.texcoords is not None for o in objects),
        "OUTPUT_POLY_NORMS": any(o.polygons.normal is not None for o in objects),
        "OUTPUT_HIERARCHY": asset.hierarchy is not None and (structured or not layout.objects_count_nodes),
        "OUTPUT_LOCAL": any(x.ltm is not None for x in [*nodes, *records]),
        "SHOW_INDEX_COUNTERS": False,
        "OUTPUT_MATERIALS": bool(asset.materials),
        "OUTPUT_ANIMATION": asset.animation is not None,
    }


def info_level(nodes: list[HierarchyNode]) -> str:
    """The info level the nodes' lines call for: HXP with pivots (or Maya's ltm rows), HX
    with transforms, MAT4x4 with localTM matrices only, else H."""
    if any(n.has_pivots or n.ltm is not None for n in nodes):
        return "HXP"
    if any(n.has_transforms for n in nodes):
        return "HX"
    if any(n.local_tm is not None or n.world_tm is not None for n in nodes):
        return "MAT4x4"
    return "H"


class Text:
    """The lines written, gathered into blocks and handed to ``write`` as bytes. Each keyword
    line comes with its section (``owner``) and its key there; when ``keep``, it is laid
    out as the section's ``layout`` keeps it (:mod:`rtglint.asset.layout`), its blank lines
    before it included. Blank lines wait for the line after them, which may keep others."""

    def __init__(self, write: Callable[[bytes], object], newline: str, keep: bool = True) -> None:
        self.write = write
        self.newline = newline
        self.keep = keep
        self.parts: list[str] = []
        self.size = 0
        self.blanks = 0  # the profile's blank lines before the next line

    def line(self, text: str, owner: Laid, key: str) -> None:
        layout = owner.layout
        if layout is not None and self.keep:
            kept = layout.get(key)
            if kept is not None:
                text = laid_out(text, kept)
                if kept.leading is not None:
                    self.blanks = 0
                    self.parts.extend(kept.leading)
        if self.blanks:
            self.parts.extend([""] * self.blanks)
            self.blanks = 0
        self.parts.append(text)
        self.size += len(text) + 2
        if self.size >= FLUSH_AT:
            self.flush()

    def blank(self, wanted: bool = True) -> None:
        if wanted:
            self.blanks += 1

    def flush(self) -> None:
        if self.parts:
            self.write((self.newline.join(self.parts) + self.newline).encode("latin-1"))
            self.parts = []
            self.size = 0

    def chunks(self, chunks: Iterable[bytes]) -> None:
        if self.blanks:
            self.parts.extend([""] * self.blanks)
            self.blanks = 0
        self.flush()
        for chunk in chunks:
            self.write(chunk)

    def end(self, owner: Laid) -> None:
        """The end of the file: the blank lines after its last line, and everything said."""
        kept = owner.layout.get(END_OF_FILE) if owner.layout is not None and self.keep else None
        if kept is not None and kept.leading is not None:
            self.parts.extend(kept.leading)
        else:
            self.parts.extend([""] * self.blanks)
        self.blanks = 0
        self.flush()


def write_document(asset: Asset, write: Callable[[bytes], object], layout: Layout, newline: str,
                   keep: bool = True) -> None:
    """Write ``asset`` (checked writable) as ``layout`` says, to ``write``; with ``keep``,
    its sections' layout trivia too where it is written in its own dialect and profile."""
    write_lines(asset, Text(write, newline, keep and not converted(asset, layout)), layout)


def write_lines(asset: Asset, out: Text, layout: Layout) -> None:
    """Every line of ``asset`` as ``layout`` says, to ``out``, then its end."""
    blanks = layout.blank_lines
    title, version, date = written_header(asset, layout)
    for tag, value in (("HEADER_TITLE", title), ("HEADER_VERSION", version), ("HEADER_DATE", date)):
        if value is not None:
            out.line(f"{tag} {value}", asset, tag)
    out.blank(blanks)
    counted = len(asset.objects)
    if layout.objects_count_nodes and asset.hierarchy is not None and asset.hierarchy.nodes:
        counted = len(asset.hierarchy.nodes)
    out.line(f"NUMBER_OF_OBJECTS {counted}", asset, "NUMBER_OF_OBJECTS")
    out.blank(blanks)
    flags = written_flags(asset, layout)
    widths = dict(zip(layout.flags, layout.flag_widths, strict=True))
    for name, on in flags.items():
        width = widths.get(name, layout.flag_widths[0] if layout.flag_widths else 0)
        out.line(f"{name.ljust(max(width, len(name) + 1)) if width else name + ' '}{'on' if on else 'off'}",
                 asset, name)
    if layout.name == "rtg18":
        out.line(f"TEXTURE_MODE {asset.texture_mode or _texture_mode(asset)}", asset, "TEXTURE_MODE")
    out.blank(blanks)
    if asset.materials or flags.get("OUTPUT_MATERIALS", False) and layout.name != "rtg18":
        _materials(out, asset, layout)
    if asset.hierarchy is not None:
        _hierarchy(out, asset, layout)
    counters = flags.get("SHOW_INDEX_COUNTERS", False)
    for obj in asset.objects:
        _object(out, asset, obj, layout, counters, out.newline)
    if asset.animation is not None:
        _animation(out, asset, layout)
    if asset.texture_table is not None:
        _texture_table(out, asset, flags.get("SHOW_INDEX_COUNTERS", False))
    out.end(asset)


def _texture_mode(asset: Asset) -> str:
    textured = asset.texture_table is not None or any(o.polygons.texture is not None for o in asset.objects)
    return "per_shader" if textured else "color"


def _reals(values: object, decimals: int) -> str:
    return " ".join(fixed_text(v, decimals) for v in np.asarray(values, dtype=np.float64).reshape(-1).tolist())


def _materials(out: Text, asset: Asset, layout: Layout) -> None:
    pad = layout.material_indent
    materials = asset.materials
    out.line(f"MATERIAL_LIST {len(materials)}", asset, "MATERIAL_LIST")
    for k, material in enumerate(materials):
        out.line(f"{pad}MATERIAL {k}", material, "MATERIAL")
        if material.name is not None:
            out.line(f"{pad}NAME {material.name}", material, "NAME")
        for tag, attribute in _COLOURS:
            value = getattr(material, attribute)
            if value is not None:
                out.line(f"{pad}{tag} {_reals(value, layout.decimals)}", material, tag)
        for tag, scalar in (("SHININESS", material.shininess), ("TRANSPARENCY", material.transparency)):
            if scalar is not None:
                out.line(f"{pad}{tag} {fixed_text(scalar, layout.decimals)}", material, tag)
        if material.texture_name is not None:
            out.line(f"{pad}TEXTURE_NAME {material.texture_name}", material, "TEXTURE_NAME")
        for j, item in enumerate(material.texture_files):
            if item.channel is None:
                out.line(f"{pad}TEXTURE_FILENAME {item.path}", material, path_key("TEXTURE_FILENAME", j))
            else:
                out.line(f"{pad}FILENAME {item.channel} file {item.path}", material, path_key("FILENAME", j))
        out.blank(layout.blank_lines)
    out.line("END_MATERIAL_LIST", asset, "END_MATERIAL_LIST")
    out.blank(layout.blank_lines)


def _transforms(out: Text, item: HierarchyNode | FrameRecord, pad: str, layout: Layout) -> None:
    decimals = layout.transform_decimals
    written = False
    for tag, attribute in _VECTORS:
        value = getattr(item, attribute)
        if value is not None:
            out.line(f"{pad}{tag} {_reals(value, decimals)}", item, tag)
            written = True
    out.blank(layout.blank_lines and written)
    if item.ltm is not None:
        for k, row in enumerate(np.asarray(item.ltm, dtype=np.float64).tolist()):
            out.line(f"{pad}ltm{k}: {_reals(row, decimals)}", item, f"ltm{k}:")
        out.blank(layout.blank_lines)
    for tag, value in (("localTM:", item.local_tm), ("worldTM:", item.world_tm)):
        if value is not None:
            out.line(f"{pad}{tag} {_reals(value, decimals)}", item, tag)


def _hierarchy(out: Text, asset: Asset, layout: Layout) -> None:
    hierarchy = asset.hierarchy
    assert hierarchy is not None
    nodes = hierarchy.nodes
    level = hierarchy.info_level or info_level(nodes)
    top = sum(1 for n in nodes if n.parent is None)
    out.line(f"HIERARCHY_LIST {level} {top} top_level", hierarchy, "HIERARCHY_LIST")
    for node, depth in zip(nodes, hierarchy.levels(), strict=True):
        out.line(f"{layout.level_indent * depth}{depth} {node.kind} {node.name}", node, NODE)
        _transforms(out, node, layout.level_indent * (depth + 1), layout)
    out.line("END_HIERARCHY_LIST", hierarchy, "END_HIERARCHY_LIST")
    out.blank(layout.blank_lines)


def _object(out: Text, asset: Asset, obj: RtgObject, layout: Layout, counters: bool, newline: str) -> None:
    counted = [f"v{obj.vertices.shape[0]}"]
    if obj.normals is not None:
        counted.append(f"n{obj.normals.shape[0]}")
    if obj.texcoords is not None:
        counted.append(f"t{obj.texcoords.shape[0]}")
    counted.append(f"p{len(obj.polygons)}")
    out.line(f"OBJECT_START {obj.name} {' '.join(counted)}", obj, "OBJECT_START")
    if obj.material is not None:
        material = asset.material_of(obj)
        name = f" {material.name}" if material is not None and material.name is not None else ""
        out.line(f"USES_MATERIAL {obj.material}{name}", obj, "USES_MATERIAL")
    out.blank(layout.blank_lines)
    out.line(f"VERTEX {obj.space}" if obj.space is not None else "VERTEX", obj, "VERTEX")
    _rows(out, obj.vertices, layout, counters, newline)
    for tag, rows in (("COLOR", obj.colors), ("NORMAL", obj.normals), ("TEXCOORD", obj.texcoords)):
        if rows is not None:
            out.line(tag, obj, tag)
            _rows(out, rows, layout, counters, newline, colors=tag == "COLOR")
    out.line("POLYGON", obj, "POLYGON")
    out.chunks(polygon_lines(obj.polygons, decimals=layout.decimals, counters=counters,
                             num_verts=layout.num_verts, trailing_space=layout.trailing_space, newline=newline))
    out.line(f"OBJECT_END {obj.name}" if layout.object_end_name else "OBJECT_END", obj, "OBJECT_END")
    out.blank(layout.blank_lines)


def _rows(out: Text, rows: np.ndarray, layout: Layout, counters: bool, newline: str, colors: bool = False) -> None:
    if rows.shape[0]:
        out.chunks(list_lines(np.asarray(rows, dtype=np.float64), decimals=layout.decimals,
                              indent=layout.row_indent, counters=counters, gap=layout.counter_gap,
                              newline=newline, colors=colors))
    out.blank(layout.blank_lines)


def _animation(out: Text, asset: Asset, layout: Layout) -> None:
    animation = asset.animation
    assert animation is not None
    pad = layout.frame_indent
    out.line("ANIMATION_LIST", animation, "ANIMATION_LIST")
    for frame in animation.frames:
        out.line(f"{pad}FRAME {color_text(frame.number, layout.transform_decimals)}", frame, "FRAME")
        for item in frame.records:
            if item.name is not None:
                out.line(f"{pad * 2}OBJECT {item.name}", item, "OBJECT")
            _transforms(out, item, pad * 3, layout)
    out.line("END_ANIMATION_LIST", animation, "END_ANIMATION_LIST")
    out.blank(layout.blank_lines)


def _texture_table(out: Text, asset: Asset, counters: bool) -> None:
    table = asset.texture_table
    assert table is not None
    header = table.header_bytes if table.header_bytes is not None else len(bin_header(asset))
    out.line(f"TEXTURE_TABLE {table.bin_name} {len(table.entries)} entries (header: {header} bytes)",
             table, "TEXTURE_TABLE")
    for k, entry in enumerate(table.entries):
        lead = f"{k} " if counters else ""
        out.line(f"{lead}{entry.pixel_format} {entry.width} {entry.height} {entry.shader} {entry.size}",
                 entry, ENTRY)
    out.line(f"END_TEXTURE_TABLE {table.bin_name}", table, "END_TEXTURE_TABLE")


def bin_header(asset: Asset) -> bytes:
    """The header of the ``.bin``: as read from it, else the exporter's (``<title> ver
    <version> date <date>``) padded with spaces to the declared size."""
    table = asset.texture_table
    assert table is not None
    if table.header is not None:
        return table.header
    from rtglint.writing.layouts import RTG18

    _, version, date = written_header(asset, RTG18)
    raw = f"Alias|Wavefront RTG ver {version} date {date}".encode("latin-1")
    if table.header_bytes is None:
        return raw
    return raw[: table.header_bytes].ljust(table.header_bytes, b" ")
