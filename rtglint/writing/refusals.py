"""What a dialect cannot hold: an asset is refused, part by part, before anything is written.

rtg18 has no materials and no animation; rtg20 has no texture table, no per-polygon ``T``
and colour tails, no ``TEXTURE_MODE`` and no ``HEADER_DATE``; an AnimRTG stream is only a
stream, and only AnimRTG holds one. Every dialect needs names without white space (a
name is one token), text without line ends, and layout trivia of spaces and TABs only.
"""

from __future__ import annotations

import re

import numpy as np

from rtglint.asset.layout import layout_faults
from rtglint.asset.model import Asset, RtgObject
from rtglint.reading.dialect import Dialect

_BLANK = re.compile(r"[ \t\r\n]")
_LINE_END = re.compile(r"[\r\n]")


class WriteError(ValueError):
    """An asset cannot be written as asked: the message names each part that cannot be
    (``parts``), and nothing has been written."""

    def __init__(self, message: str, parts: list[str] | None = None) -> None:
        super().__init__(message)
        self.parts = parts or [message]


def check_writable(asset: Asset, dialect: Dialect) -> None:
    """Raise :class:`WriteError` naming every part of ``asset`` that ``dialect`` cannot hold
    (its header is the target exporter's when the dialect is not its own: not refused)."""
    parts = refusals(asset, dialect)
    if parts:
        raise WriteError(f"cannot write the asset as {dialect.value}: " + "; ".join(parts), parts)


def refusals(asset: Asset, dialect: Dialect) -> list[str]:
    """Each part of ``asset`` that ``dialect`` cannot hold, as a sentence."""
    out: list[str] = []
    if dialect is Dialect.ANIMRTG:
        held = [what for what, present in (
            ("objects", bool(asset.objects)), ("materials", bool(asset.materials)),
            ("a hierarchy", asset.hierarchy is not None), ("a texture table", asset.texture_table is not None),
            ("an animation", asset.animation is not None), ("flags", bool(asset.flags)),
        ) if present]
        if held:
            out.append(f"an AnimRTG stream holds only its lines, not {', '.join(held)}")
        if asset.stream is None:
            out.append("the asset has no stream to write as AnimRTG")
        else:
            for name in asset.stream.channels:
                if not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", name):
                    out.append(f"the channel name {name!r} is not a word (letters, digits, _)")
        return out
    if asset.stream is not None:
        out.append(f"the AnimRTG stream ({len(asset.stream)} lines) can only be written as animrtg")
    if dialect is Dialect.RTG18:
        table = asset.texture_table
        if table is not None and table.header is None and asset.header.date is None:
            out.append(f"the header of {table.bin_name} is written from HEADER_VERSION and HEADER_DATE, "
                       "and the asset has no HEADER_DATE (asset.header.date)")
        if asset.materials:
            out.append(f"the materials ({len(asset.materials)}, MATERIAL_LIST) are rtg20 only")
        if asset.animation is not None:
            out.append(f"the animation (ANIMATION_LIST, {len(asset.animation.frames)} frames) is rtg20 only")
        for k, obj in enumerate(asset.objects):
            if obj.material is not None:
                out.append(f"object {k} ({obj.name}) uses a material (USES_MATERIAL), which is rtg20 only")
            if Dialect(asset.dialect) is not Dialect.RTG18 and len(obj.polygons):
                bare = _without_tail(obj)
                if bare:
                    out.append(f"object {k} ({obj.name}): {bare} of its {len(obj.polygons)} polygons have "
                               "neither a T texture index nor a colour, one of which every rtg18 polygon has")
    else:
        if asset.texture_table is not None:
            out.append(f"the texture table ({asset.texture_table.bin_name}, TEXTURE_TABLE) is rtg18 only")
        if asset.texture_mode is not None and Dialect(asset.dialect) is Dialect.RTG20:
            out.append("TEXTURE_MODE is rtg18 only")
        if asset.header.date is not None and Dialect(asset.dialect) is Dialect.RTG20:
            out.append("HEADER_DATE is rtg18 only")
        for k, obj in enumerate(asset.objects):
            tails = [what for what, values in (("T texture", obj.polygons.texture), ("colour", obj.polygons.color))
                     if values is not None]
            if tails:
                out.append(f"object {k} ({obj.name}) has polygon {' and '.join(tails)} tails, which are rtg18 only")
    out += _text_faults(asset)
    return out


def _without_tail(obj: RtgObject) -> int:
    """How many polygons have neither a ``T`` index nor a colour."""
    has = np.zeros(len(obj.polygons), dtype=bool)
    if obj.polygons.texture is not None:
        has |= np.asarray(obj.polygons.texture) >= 0
    if obj.polygons.color is not None:
        has |= ~np.isnan(np.asarray(obj.polygons.color, dtype=np.float64)).all(axis=1)
    return int((~has).sum())


def _text_faults(asset: Asset) -> list[str]:
    out = []

    def name(what: str, value: str | None, *, required: bool = True) -> None:
        if value is None:
            if required:
                out.append(f"{what} has no name")
        elif not value or _BLANK.search(value):
            out.append(f"{what} is named {value!r}: a name is one word, without white space")

    def text(what: str, value: str | None) -> None:
        if value is not None and (_LINE_END.search(value) or not value.strip()):
            out.append(f"{what} {value!r} must be text on one line")

    text("HEADER_TITLE", asset.header.title)
    text("HEADER_VERSION", asset.header.version)
    text("HEADER_DATE", asset.header.date)
    for flag in asset.flags:
        if not re.fullmatch(r"(OUTPUT_[A-Z0-9_]+|SHOW_INDEX_COUNTERS)", flag):
            out.append(f"the flag {flag!r} is not a flag name (OUTPUT_..., SHOW_INDEX_COUNTERS)")
    for k, material in enumerate(asset.materials):
        name(f"material {k}", material.name, required=False)
        name(f"material {k}'s TEXTURE_NAME", material.texture_name, required=False)
        for item in material.texture_files:
            text(f"material {k}'s texture path", item.path)
            name(f"material {k}'s texture channel", item.channel, required=False)
    if asset.hierarchy is not None:
        for k, node in enumerate(asset.hierarchy.nodes):
            name(f"node {k}", node.name)
            if node.kind not in ("G", "P"):
                out.append(f"node {k} ({node.name}) is of kind {node.kind!r}: G or P")
            if node.parent is not None and not 0 <= node.parent < k:
                out.append(f"node {k} ({node.name}) has parent {node.parent}: a node comes after its parent")
    for k, obj in enumerate(asset.objects):
        name(f"object {k}", obj.name)
        if obj.space not in (None, "world", "local"):
            out.append(f"object {k} ({obj.name}) has VERTEX space {obj.space!r}: world or local")
        for group, what in ((obj.polygons.n, "n"), (obj.polygons.t, "t")):
            if group is not None and len(group) != len(obj.polygons.v):
                out.append(f"object {k} ({obj.name}): its {what} group has {len(group)} polygons, "
                           f"its v group {len(obj.polygons.v)}")
        for what, rows, width in (("vertices", obj.vertices, (3,)), ("normals", obj.normals, (3,)),
                                  ("texcoords", obj.texcoords, (2,)), ("colors", obj.colors, (3, 4))):
            if rows is not None and (rows.ndim != 2 or rows.shape[1] not in width) and rows.size:
                out.append(f"object {k} ({obj.name}): {what} has shape {rows.shape}, not (n, {width[-1]})")
    if asset.texture_table is not None:
        name("the texture table's .bin", asset.texture_table.bin_name)
        for k, entry in enumerate(asset.texture_table.entries):
            name(f"texture entry {k}'s shader", entry.shader)
            name(f"texture entry {k}'s pixel format", entry.pixel_format)
    if asset.animation is not None:
        for k, frame in enumerate(asset.animation.frames):
            for j, item in enumerate(frame.records):
                name(f"frame {k}'s record {j}", item.name, required=False)
    for section in asset.sections():
        if section.layout:
            out += layout_faults(section.layout, _section_name(asset, section))
    return out


def _section_name(asset: Asset, section: object) -> str:
    """How a refusal names a section with a layout."""
    for what, items in (("material", asset.materials), ("object", asset.objects),
                        ("node", asset.hierarchy.nodes if asset.hierarchy else []),
                        ("texture entry", asset.texture_table.entries if asset.texture_table else []),
                        ("frame", asset.animation.frames if asset.animation else [])):
        for k, item in enumerate(items):
            if item is section:
                return f"{what} {k}"
    return "the asset" if section is asset else type(section).__name__
