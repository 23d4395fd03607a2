"""The Asset as JSON (``schemas/document.schema.json``) and a dump read back into an Asset.

The dump is the asset's content in the format's own words: numbers as JSON numbers,
written with the shortest text that reads back as the same float64 (so a dump read back
holds exactly the same arrays), rows as lists (``vertices`` ``[[x, y, z], ...]``), polygon
groups in CSR form (``offsets``, ``indices``). JSON has no NaN or infinity: NaN (a row that
did not parse, a channel a stream line does not write) is ``null``, infinities the strings
``"inf"`` and ``"-inf"``. Without ``arrays`` the bulk data is left out (counts stay), for a
look at a big file's structure; such a dump cannot be read back. With ``spans`` each
element says where it is in the file (1-based lines and columns, end exclusive); with
``layout`` each element (and the asset) holds its layout trivia
(:mod:`rtglint.asset.layout`: the white space of its lines where it is not the profile's),
so that a dump read back writes the file back byte for byte. Derived
values (a node's ``level``, ``local`` and ``world`` matrices, an object's ``node``, counts)
help readers of the JSON and are ignored when a dump is read back.

A dump read back is checked first: its shape against the schema (the arrays left out, so
that a big dump is checked in a moment), then each array's numbers and shape. Anything
wrong is a :class:`~rtglint.asset.errors.LoadError` whose message names the place
(``/objects/0/vertices: ...``), never a traceback.
"""

from __future__ import annotations

import base64
import math
from typing import TYPE_CHECKING, Any

import numpy as np

from rtglint.asset.errors import LoadError
from rtglint.asset.layout import LineLayout
from rtglint.asset.model import (
    CRLF,
    LF,
    Animation,
    Asset,
    Frame,
    FrameRecord,
    Header,
    Hierarchy,
    HierarchyNode,
    Indices,
    Material,
    Polygons,
    RtgObject,
    Stream,
    TextureEntry,
    TextureFile,
    TextureTable,
)
from rtglint.reading.source import Span

if TYPE_CHECKING:
    from rtglint.asset.layout import Laid, Layout

SCHEMA = "document.schema.json"
SCHEMA_VERSION = "1"
_NEWLINES = {CRLF: "crlf", LF: "lf"}
_VECTORS = (("tran", "tran"), ("rot", "rot"), ("scal", "scal"), ("s_piv", "sPiv"), ("r_piv", "rPiv"))
_MATRICES = (("ltm", "ltm"), ("local_tm", "localTM"), ("world_tm", "worldTM"))
_COLOURS = ("ambient", "diffuse", "specular", "emission")


# --- writing --------------------------------------------------------------------------------
def dump(asset: Asset, *, arrays: bool = True, spans: bool = False, layout: bool = False) -> dict[str, Any]:
    """The asset as a JSON-ready dict (``schemas/document.schema.json``)."""
    return _Dumper(arrays, spans, layout).asset(asset)


def _number(value: float) -> float | str | None:
    if math.isfinite(value):
        return value
    return None if math.isnan(value) else ("inf" if value > 0 else "-inf")


def _numbers(array: np.ndarray | None) -> Any:
    """An array as nested lists of JSON numbers (NaN null, infinities strings)."""
    if array is None:
        return None
    values = np.asarray(array, dtype=np.float64)
    if np.isfinite(values).all():
        return values.tolist()
    flat = [_number(v) for v in values.reshape(-1).tolist()]
    if values.ndim == 1:
        return flat
    width = values.shape[-1] if values.shape[-1] else 1
    rows = [flat[k : k + width] for k in range(0, len(flat), width)]
    if values.ndim == 3:
        inner = values.shape[1]
        return [rows[k : k + inner] for k in range(0, len(rows), inner)]
    return rows


def _span(span: Span | None) -> dict[str, int] | None:
    if span is None:
        return None
    return {"line": span.line, "column": span.column, "endLine": span.end_line, "endColumn": span.end_column}


def _layout(layout: Layout | None) -> dict[str, dict[str, Any]] | None:
    if layout is None:
        return None
    out: dict[str, dict[str, Any]] = {}
    for key, kept in layout.items():
        line: dict[str, Any] = {}
        for name in ("leading", "indent", "gaps", "trailing"):
            value = getattr(kept, name)
            if value is not None:
                line[name] = list(value) if isinstance(value, tuple) else value
        out[key] = line
    return out


class _Dumper:
    def __init__(self, arrays: bool, spans: bool, layout: bool = False) -> None:
        self.arrays = arrays
        self.spans = spans
        self.layout = layout

    def with_span(self, out: dict[str, Any], span: Span | None, section: Laid | None = None) -> dict[str, Any]:
        if self.spans:
            out["span"] = _span(span)
        if self.layout and section is not None:
            out["layout"] = _layout(section.layout)
        return out

    def asset(self, asset: Asset) -> dict[str, Any]:
        hierarchy = asset.hierarchy
        out: dict[str, Any] = {
            "schemaVersion": SCHEMA_VERSION,
            "arrays": self.arrays,
            "dialect": str(asset.dialect),
            "profile": str(asset.profile) if asset.profile is not None else None,
            "newline": _NEWLINES.get(asset.newline) if asset.newline is not None else None,
            "source": asset.path,
            "header": {"title": asset.header.title, "version": asset.header.version, "date": asset.header.date},
            "flags": dict(asset.flags),
            "textureMode": asset.texture_mode,
            "materials": [self.material(m) for m in asset.materials],
            "hierarchy": self.hierarchy(asset) if hierarchy is not None else None,
            "objects": [self.object(asset, obj) for obj in asset.objects],
            "textureTable": self.texture_table(asset) if asset.texture_table is not None else None,
            "animation": self.animation(asset.animation) if asset.animation is not None else None,
            "stream": self.stream(asset.stream) if asset.stream is not None else None,
            "diagnostics": [self.diagnostic(d) for d in asset.diagnostics],
        }
        if self.layout:
            out["layout"] = _layout(asset.layout)
        return out

    def material(self, material: Material) -> dict[str, Any]:
        out: dict[str, Any] = {"name": material.name}
        for name in _COLOURS:
            out[name] = _numbers(getattr(material, name))
        out["shininess"] = _number(material.shininess) if material.shininess is not None else None
        out["transparency"] = _number(material.transparency) if material.transparency is not None else None
        out["textureName"] = material.texture_name
        out["textureFiles"] = [{"path": f.path, "channel": f.channel} for f in material.texture_files]
        return self.with_span(out, material.span, material)

    def transforms(self, item: HierarchyNode | FrameRecord, out: dict[str, Any]) -> dict[str, Any]:
        for attribute, key in (*_VECTORS, *_MATRICES):
            out[key] = _numbers(getattr(item, attribute))
        return out

    def hierarchy(self, asset: Asset) -> dict[str, Any]:
        hierarchy = asset.hierarchy
        assert hierarchy is not None
        levels = hierarchy.levels()
        worlds = asset.world_matrices()
        nodes = []
        for k, node in enumerate(hierarchy.nodes):
            out = self.transforms(node, {"name": node.name, "kind": node.kind, "parent": node.parent,
                                         "level": levels[k]})
            out["local"] = _numbers(node.local_matrix(asset.degrees))
            out["world"] = _numbers(worlds[k])
            nodes.append(self.with_span(out, node.span, node))
        return self.with_span({"infoLevel": hierarchy.info_level, "nodes": nodes}, hierarchy.span, hierarchy)

    def rows(self, out: dict[str, Any], key: str, count_key: str, array: np.ndarray | None) -> None:
        out[count_key] = int(array.shape[0]) if array is not None else None
        if self.arrays:
            out[key] = _numbers(array)

    def object(self, asset: Asset, obj: RtgObject) -> dict[str, Any]:
        out: dict[str, Any] = {"name": obj.name, "material": obj.material, "space": obj.space,
                               "node": asset.node_index(obj)}
        self.rows(out, "vertices", "vertexCount", obj.vertices)
        self.rows(out, "normals", "normalCount", obj.normals)
        self.rows(out, "texcoords", "texcoordCount", obj.texcoords)
        self.rows(out, "colors", "colorCount", obj.colors)
        out["polygons"] = self.polygons(obj.polygons)
        return self.with_span(out, obj.span, obj)

    def group(self, group: Indices | None) -> dict[str, Any] | None:
        if group is None:
            return None
        out: dict[str, Any] = {"indexCount": int(group.indices.shape[0])}
        if self.arrays:
            out["offsets"] = np.asarray(group.offsets, dtype=np.int64).tolist()
            out["indices"] = np.asarray(group.indices, dtype=np.int64).tolist()
        return out

    def polygons(self, polygons: Polygons) -> dict[str, Any]:
        out: dict[str, Any] = {"count": len(polygons), "v": self.group(polygons.v),
                               "n": self.group(polygons.n), "t": self.group(polygons.t),
                               "colorTag": polygons.color_tag}
        if self.arrays:
            out["normal"] = _numbers(polygons.normal)
            out["texture"] = (np.asarray(polygons.texture, dtype=np.int64).tolist()
                              if polygons.texture is not None else None)
            out["color"] = _numbers(polygons.color)
        else:
            out["hasNormal"] = polygons.normal is not None
            out["hasTexture"] = polygons.texture is not None
            out["hasColor"] = polygons.color is not None
        return out

    def texture_table(self, asset: Asset) -> dict[str, Any]:
        table = asset.texture_table
        assert table is not None
        entries = []
        for k, entry in enumerate(table.entries):
            out: dict[str, Any] = {"pixelFormat": entry.pixel_format, "width": entry.width,
                                   "height": entry.height, "shader": entry.shader, "byteSize": entry.byte_size}
            if self.arrays:
                out["pixels"] = self.pixels(asset, k)
            entries.append(self.with_span(out, entry.span, entry))
        header = table.header.decode("latin-1") if table.header is not None else None
        return self.with_span({"bin": table.bin_name, "headerBytes": table.header_bytes, "header": header,
                               "entries": entries}, table.span, table)

    @staticmethod
    def pixels(asset: Asset, index: int) -> str | None:
        """An entry's pixels as the ``.bin`` stores them (rows from the bottom), base64;
        None when they cannot be read."""
        from rtglint.asset.pixels import image_to_stored

        try:
            image = asset.pixels(index)
        except LookupError:
            return None
        return base64.b64encode(image_to_stored(image)).decode("ascii")

    def animation(self, animation: Animation) -> dict[str, Any]:
        frames = []
        for frame in animation.frames:
            records = [self.with_span(self.transforms(r, {"name": r.name}), r.span, r) for r in frame.records]
            frames.append(self.with_span({"number": _number(frame.number), "records": records}, frame.span, frame))
        return self.with_span({"frames": frames}, animation.span, animation)

    def stream(self, stream: Stream) -> dict[str, Any]:
        out: dict[str, Any] = {"lineCount": len(stream), "channelNames": list(stream.channels)}
        if self.arrays:
            out["frames"] = _numbers(stream.frames)
            out["channels"] = {name: _numbers(values) for name, values in stream.channels.items()}
        return out

    @staticmethod
    def diagnostic(d: Any) -> dict[str, Any]:
        return {"code": d.code, "name": d.name, "severity": d.severity.value, "message": d.message,
                "line": d.span.line, "column": d.span.column, "endLine": d.span.end_line,
                "endColumn": d.span.end_column}


# --- reading --------------------------------------------------------------------------------
_ARRAY_KEYS = frozenset({"vertices", "normals", "texcoords", "colors", "offsets", "indices", "normal",
                         "texture", "color", "frames", "channels"})


def load_dump(data: dict[str, Any] | str | bytes, *, name: str = "<dump>") -> Asset:
    """The asset a dump describes (the dict, or its JSON text). Raises
    :class:`~rtglint.asset.errors.LoadError` for anything that is not a dump of a
    version this rtglint reads, or a dump made without arrays."""
    if isinstance(data, (str, bytes, bytearray)):
        import json

        try:
            data = json.loads(data)
        except ValueError as error:
            raise LoadError(f"{name}: not JSON: {error}", path=name) from None
    if not isinstance(data, dict):
        raise LoadError(f"{name}: a dump is a JSON object, not {type(data).__name__}", path=name)
    _validate(data, name)
    if not data.get("arrays", True):
        raise LoadError(f"{name}: the dump was made without arrays (--no-arrays): it holds no rows to "
                        "read back", path=name)
    return _Reader(name).asset(data)


def _skeleton(node: Any, key: str | None = None, parent: str | None = None) -> Any:
    """``node`` with every bulk array replaced by an empty one (what the schema checks;
    the reader checks the arrays' numbers and shapes itself)."""
    bulk = key in _ARRAY_KEYS and not (key == "frames" and parent == "animation")
    if bulk and isinstance(node, (list, dict)):
        return type(node)()
    if isinstance(node, dict):
        return {k: _skeleton(v, k, key) for k, v in node.items()}
    if isinstance(node, list):
        return [_skeleton(v, None, key) for v in node]
    return node


def _validate(data: dict[str, Any], name: str) -> None:
    version = data.get("schemaVersion")
    if version != SCHEMA_VERSION:
        raise LoadError(f"{name}: not an rtglint dump of schema version {SCHEMA_VERSION} "
                        f"(schemaVersion is {version!r})", path=name)
    from jsonschema import Draft202012Validator

    from rtglint.support.package_data import schema

    validator = Draft202012Validator(schema(SCHEMA))
    errors = sorted(validator.iter_errors(_skeleton(data)), key=lambda e: list(map(str, e.absolute_path)))
    if errors:
        error = errors[0]
        where = "/" + "/".join(str(p) for p in error.absolute_path)
        more = f" (and {len(errors) - 1} more)" if len(errors) > 1 else ""
        raise LoadError(f"{name}: {where}: {error.message}{more}", path=name)


class _Reader:
    def __init__(self, name: str) -> None:
        self.name = name

    def fail(self, where: str, why: str) -> LoadError:
        return LoadError(f"{self.name}: {where}: {why}", path=self.name)

    def floats(self, value: Any, where: str, width: int | None, *, rows: bool = True) -> np.ndarray | None:
        if value is None:
            return None
        try:
            array = np.array(value, dtype=np.float64)
        except (TypeError, ValueError):
            raise self.fail(where, "expected numbers (null for NaN, \"inf\" or \"-inf\")") from None
        if not rows:
            if array.ndim != 1:
                raise self.fail(where, "expected a list of numbers")
            return array
        if array.size == 0:
            return np.zeros((0, width or 0))
        if array.ndim != 2 or (width is not None and array.shape[1] != width):
            raise self.fail(where, f"expected rows of {width} numbers" if width else "expected rows of numbers")
        return array

    def integers(self, value: Any, where: str) -> np.ndarray:
        array = np.array(value)
        if array.size == 0:
            return np.zeros(0, dtype=np.int64)
        if array.ndim != 1 or array.dtype.kind not in "iu":
            raise self.fail(where, "expected a list of integers")
        return array.astype(np.int64)

    def vector(self, value: Any, where: str, size: int) -> np.ndarray | None:
        if value is None:
            return None
        array = self.floats(value, where, None, rows=False)
        assert array is not None
        if array.shape != (size,):
            raise self.fail(where, f"expected {size} numbers")
        return array

    def matrix(self, value: Any, where: str) -> np.ndarray | None:
        array = self.floats(value, where, 4)
        if array is not None and array.shape != (4, 4):
            raise self.fail(where, "expected 4 rows of 4 numbers")
        return array

    def asset(self, data: dict[str, Any]) -> Asset:
        header = data["header"]
        newline = data.get("newline")
        asset = Asset(dialect=data["dialect"], profile=data.get("profile"),
                      header=Header(header.get("title"), header.get("version"), header.get("date")),
                      flags=dict(data.get("flags", {})), texture_mode=data.get("textureMode"),
                      newline={"crlf": CRLF, "lf": LF}.get(newline) if newline else None,
                      path=data.get("source"), layout=_read_layout(data))
        from rtglint.reading.dialect import Dialect, Profile

        asset.dialect = Dialect(asset.dialect)
        asset.profile = Profile(asset.profile) if asset.profile is not None else None
        asset.materials = [self.material(m, f"/materials/{k}") for k, m in enumerate(data.get("materials", []))]
        if data.get("hierarchy") is not None:
            asset.hierarchy = self.hierarchy(data["hierarchy"])
        asset.objects = [self.object(o, f"/objects/{k}") for k, o in enumerate(data.get("objects", []))]
        if data.get("textureTable") is not None:
            asset.texture_table = self.texture_table(data["textureTable"])
        if data.get("animation") is not None:
            asset.animation = self.animation(data["animation"])
        if data.get("stream") is not None:
            asset.stream = self.stream(data["stream"])
        return asset

    def material(self, data: dict[str, Any], where: str) -> Material:
        made = Material(name=data.get("name"), texture_name=data.get("textureName"), span=_read_span(data),
                        layout=_read_layout(data))
        for key in _COLOURS:
            setattr(made, key, self.vector(data.get(key), f"{where}/{key}", 3))
        for key in ("shininess", "transparency"):
            value = data.get(key)
            setattr(made, key, None if value is None else float(value))
        made.texture_files = [TextureFile(f["path"], f.get("channel")) for f in data.get("textureFiles", [])]
        return made

    def transforms(self, data: dict[str, Any], where: str) -> dict[str, np.ndarray | None]:
        out: dict[str, np.ndarray | None] = {}
        for attribute, key in _VECTORS:
            out[attribute] = self.vector(data.get(key), f"{where}/{key}", 3)
        for attribute, key in _MATRICES:
            out[attribute] = self.matrix(data.get(key), f"{where}/{key}")
        return out

    def hierarchy(self, data: dict[str, Any]) -> Hierarchy:
        nodes = []
        for k, node in enumerate(data.get("nodes", [])):
            where = f"/hierarchy/nodes/{k}"
            parent = node.get("parent")
            if parent is not None and not 0 <= parent < k:
                raise self.fail(f"{where}/parent", f"{parent} is not a node before this one")
            nodes.append(HierarchyNode(node["name"], node["kind"], parent, span=_read_span(node),
                                       layout=_read_layout(node),
                                       **self.transforms(node, where)))  # type: ignore[arg-type]
        return Hierarchy(nodes, data.get("infoLevel"), _read_span(data), _read_layout(data))

    def group(self, data: dict[str, Any] | None, where: str, polygons: int | None) -> Indices | None:
        if data is None:
            return None
        offsets = self.integers(data.get("offsets", []), f"{where}/offsets")
        indices = self.integers(data.get("indices", []), f"{where}/indices")
        if offsets.size == 0:
            offsets = np.zeros(1, dtype=np.int64)
        if (offsets[0] != 0 or offsets[-1] != indices.shape[0] or (np.diff(offsets) < 0).any()
                or (polygons is not None and offsets.shape[0] != polygons + 1)):
            raise self.fail(f"{where}/offsets", "expected offsets from 0, never decreasing, to the number "
                            "of indices, one more than there are polygons")
        return Indices(offsets, indices)

    def object(self, data: dict[str, Any], where: str) -> RtgObject:
        def rows(key: str, width: int | None) -> np.ndarray | None:
            return self.floats(data.get(key), f"{where}/{key}", width)

        vertices = rows("vertices", 3)
        colors = self.floats(data.get("colors"), f"{where}/colors", None)
        if colors is not None and colors.shape[0] and colors.shape[1] not in (3, 4):
            raise self.fail(f"{where}/colors", "expected rows of 3 or 4 numbers")
        polygons = data["polygons"]
        p = f"{where}/polygons"
        v = self.group(polygons["v"], f"{p}/v", None)
        assert v is not None
        count = len(v)
        made = Polygons(v, self.group(polygons.get("n"), f"{p}/n", count),
                        self.group(polygons.get("t"), f"{p}/t", count),
                        color_tag=polygons.get("colorTag") or "RGB")
        made.normal = self.per_polygon(polygons.get("normal"), f"{p}/normal", count, 3)
        made.color = self.per_polygon(polygons.get("color"), f"{p}/color", count, 3)
        if polygons.get("texture") is not None:
            texture = self.integers(polygons["texture"], f"{p}/texture")
            if texture.shape[0] != count:
                raise self.fail(f"{p}/texture", f"expected one index per polygon ({count})")
            made.texture = texture
        return RtgObject(
            name=data["name"], vertices=vertices if vertices is not None else np.zeros((0, 3)),
            normals=rows("normals", 3), texcoords=rows("texcoords", 2),
            colors=colors if colors is None or colors.shape[0] else np.zeros((0, 3)),
            polygons=made, material=data.get("material"), space=data.get("space"), span=_read_span(data),
            layout=_read_layout(data))

    def per_polygon(self, value: Any, where: str, count: int, width: int) -> np.ndarray | None:
        array = self.floats(value, where, width)
        if array is not None and array.shape[0] != count:
            raise self.fail(where, f"expected one row per polygon ({count})")
        return array

    def texture_table(self, data: dict[str, Any]) -> TextureTable:
        header = data.get("header")
        table = TextureTable(bin_name=data["bin"], header=header.encode("latin-1") if header is not None else None,
                             header_bytes=data.get("headerBytes"), span=_read_span(data),
                             layout=_read_layout(data))
        for k, entry in enumerate(data.get("entries", [])):
            made = TextureEntry(width=entry["width"], height=entry["height"], shader=entry["shader"],
                                pixel_format=entry.get("pixelFormat", "RGBA"), byte_size=entry.get("byteSize"),
                                span=_read_span(entry), layout=_read_layout(entry))
            if entry.get("pixels") is not None:
                from rtglint.asset.pixels import stored_to_image

                try:
                    raw = base64.b64decode(entry["pixels"], validate=True)
                except ValueError:
                    raise self.fail(f"/textureTable/entries/{k}/pixels", "not base64") from None
                if len(raw) != made.width * made.height * 4:
                    raise self.fail(f"/textureTable/entries/{k}/pixels",
                                    f"expected {made.width * made.height * 4} bytes, got {len(raw)}")
                made.pixels = stored_to_image(raw, made.width, made.height)
            table.entries.append(made)
        return table

    def animation(self, data: dict[str, Any]) -> Animation:
        frames = []
        for k, frame in enumerate(data.get("frames", [])):
            where = f"/animation/frames/{k}"
            number = frame.get("number")
            records = [FrameRecord(r.get("name"), span=_read_span(r), layout=_read_layout(r),
                                   **self.transforms(r, f"{where}/records/{j}"))  # type: ignore[arg-type]
                       for j, r in enumerate(frame.get("records", []))]
            value = float("nan") if number is None else float(number)
            frames.append(Frame(value, records, _read_span(frame), _read_layout(frame)))
        return Animation(frames, _read_span(data), _read_layout(data))

    def stream(self, data: dict[str, Any]) -> Stream:
        frames = self.floats(data.get("frames", []), "/stream/frames", None, rows=False)
        assert frames is not None
        channels: dict[str, np.ndarray] = {}
        for name, values in data.get("channels", {}).items():
            column = self.floats(values, f"/stream/channels/{name}", None, rows=False)
            assert column is not None
            if column.shape != frames.shape:
                raise self.fail(f"/stream/channels/{name}", f"expected one value per line ({frames.shape[0]})")
            channels[name] = column
        return Stream(frames, channels)


def _read_span(data: dict[str, Any]) -> Span | None:
    span = data.get("span")
    if not span:
        return None
    return Span(span["line"], span["column"], span["endLine"], span["endColumn"])


def _read_layout(data: dict[str, Any]) -> Layout | None:
    """A section's layout as the dump holds it (checked by the schema: white space only)."""
    layout = data.get("layout")
    if not layout:
        return None
    out: Layout = {}
    for key, line in layout.items():
        leading, gaps = line.get("leading"), line.get("gaps")
        out[key] = LineLayout(tuple(leading) if leading is not None else None, line.get("indent"),
                              tuple(gaps) if gaps is not None else None, line.get("trailing"))
    return out


def dumps(asset: Asset, *, arrays: bool = True, spans: bool = False, layout: bool = False,
          indent: int | None = None) -> str:
    """:func:`dump` as JSON text (compact unless ``indent``), ending with a newline."""
    import json

    return json.dumps(dump(asset, arrays=arrays, spans=spans, layout=layout), indent=indent,
                      allow_nan=False) + "\n"

