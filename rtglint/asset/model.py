"""An RTG asset as Python objects: what ``rtglint.load`` returns and ``rtglint.write`` writes.

The names are the format's own (``OBJECT_START`` objects, ``MATERIAL_LIST`` materials, the
``HIERARCHY_LIST`` nodes with their ``tran:``/``rot:``/``scal:`` lines, the rtg18
``TEXTURE_TABLE``, the rtg20 ``ANIMATION_LIST``, an AnimRTG stream), and bulk data is numpy
arrays with plain attribute names, as in trimesh (``obj.vertices``, ``obj.polygons.v``):

* values are float64, exactly the numbers the file writes (``0.497426`` is the double
  nearest 0.497426, whatever the linter keeps internally);
* indices and offsets are int64; polygons are in CSR form, one :class:`Indices` per group
  (``v``, ``n``, ``t``): polygon ``i`` has ``indices[offsets[i]:offsets[i + 1]]``;
* a list or group the file does not have is ``None``; an empty one is an empty array.

Everything is mutable: arrays are writable and owned by the asset, lists of objects,
materials and nodes can be edited, and an asset can be built from nothing
(``Asset(dialect="rtg20", profile="maya")``). What the file only *declares* is not kept:
counts (``NUMBER_OF_OBJECTS``, ``v26``, ``MATERIAL_LIST 2``, ``3 entries``), index
counters and ``num_verts`` are written from the content. Where the file writes something
the content cannot say (the newline style, the hierarchy's info level, the ``.bin``
header text), the asset keeps it. ``span`` fields say where an element was in the file it
was loaded from (None for an element made in Python); ``layout`` fields keep the white space
of its lines where it is not the profile's (:mod:`rtglint.asset.layout`; None for an element
made in Python, and for one laid out as its exporter lays it out). Neither is part of its
value.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Sequence
from dataclasses import field
from typing import TYPE_CHECKING

import numpy as np

from rtglint.reading.dialect import Dialect, Profile
from rtglint.reading.source import Span
from rtglint.support.records import record

if TYPE_CHECKING:
    from rtglint.asset.layout import Laid, Layout
    from rtglint.results.diagnostics import Diagnostic

CRLF = "\r\n"
LF = "\n"
MAYA_FLAGS = (
    "OUTPUT_VERT_NORMS", "OUTPUT_VERT_COLORS", "OUTPUT_TEX_COORDS", "OUTPUT_POLY_NORMS",
    "OUTPUT_HIERARCHY", "OUTPUT_LOCAL", "SHOW_INDEX_COUNTERS", "OUTPUT_MATERIALS",
    "OUTPUT_ANIMATION", "OUTPUT_ALL_NODES", "OUTPUT_DECOMP", "OUTPUT_DEGREES",
)
POWERANIMATOR_FLAGS = (
    "OUTPUT_VERT_NORMS", "OUTPUT_VERT_COLORS", "OUTPUT_TEX_COORDS", "OUTPUT_POLY_NORMS",
    "OUTPUT_HIERARCHY", "SHOW_INDEX_COUNTERS", "OUTPUT_MATERIALS", "OUTPUT_ANIMATION",
)
RTG18_FLAGS = (
    "OUTPUT_VERT_NORMS", "OUTPUT_VERT_COLORS", "OUTPUT_TEX_COORDS", "OUTPUT_POLY_NORMS",
    "OUTPUT_HIERARCHY", "SHOW_INDEX_COUNTERS",
)


def _floats(values: object, width: int | None = None) -> np.ndarray:
    """``values`` as an owned, writable, C-ordered float64 array (``(n, width)`` when
    ``width`` is given)."""
    array = np.array(values, dtype=np.float64, order="C", copy=True)
    if width is not None:
        array = array.reshape(-1, width)
    return array


def _vector(values: object, size: int) -> np.ndarray | None:
    if values is None:
        return None
    array = _floats(values)
    if array.shape != (size,):
        raise ValueError(f"expected {size} numbers, got shape {array.shape}")
    return array


# --- header ---------------------------------------------------------------------------------
@record(frozen=False, eq=False)
class Header:
    """``HEADER_TITLE``, ``HEADER_VERSION`` and (rtg18) ``HEADER_DATE``: the text after the
    tag, None where the line is absent."""

    title: str | None = None
    version: str | None = None
    date: str | None = None


# --- materials (rtg20) ----------------------------------------------------------------------
@record(frozen=False, eq=False)
class TextureFile:
    """A material's texture path: Maya's ``TEXTURE_FILENAME <path>`` (``channel`` None) or
    PowerAnimator's ``FILENAME <channel> file <path>``."""

    path: str
    channel: str | None = None


@record(frozen=False, eq=False)
class Material:
    """One ``MATERIAL`` of the ``MATERIAL_LIST``. Colours are three floats each (the file's
    ``EMMISION`` is ``emission``); a property the file leaves out is None."""

    name: str | None = None
    ambient: np.ndarray | None = None
    diffuse: np.ndarray | None = None
    specular: np.ndarray | None = None
    emission: np.ndarray | None = None
    shininess: float | None = None
    transparency: float | None = None
    texture_name: str | None = None
    texture_files: list[TextureFile] = field(default_factory=list)
    span: Span | None = None
    layout: Layout | None = None

    @property
    def texture_file(self) -> str | None:
        """The path of the first texture file, None when there is none."""
        return self.texture_files[0].path if self.texture_files else None

    @classmethod
    def make(cls, name: str, *, ambient: Sequence[float] = (0.0, 0.0, 0.0),
             diffuse: Sequence[float] = (0.8, 0.8, 0.8), specular: Sequence[float] = (0.0, 0.0, 0.0),
             emission: Sequence[float] = (0.0, 0.0, 0.0), shininess: float = 0.0,
             transparency: float = 0.0, texture_name: str | None = None,
             texture_file: str | None = None, texture_channel: str | None = None) -> Material:
        """A material with every property line (as Maya writes them all)."""
        files = [TextureFile(texture_file, texture_channel)] if texture_file is not None else []
        return cls(name=name, ambient=_vector(ambient, 3), diffuse=_vector(diffuse, 3),
                   specular=_vector(specular, 3), emission=_vector(emission, 3),
                   shininess=float(shininess), transparency=float(transparency),
                   texture_name=texture_name, texture_files=files)


# --- transforms (hierarchy nodes and animation records) -------------------------------------
TRANSFORM_TAGS = {"tran": "tran:", "rot": "rot:", "scal": "scal:", "s_piv": "sPiv:", "r_piv": "rPiv:"}


class _Transforms:
    """The transform lines a hierarchy node or an animation record may carry: the five
    vectors (``tran:`` ``rot:`` ``scal:`` ``sPiv:`` ``rPiv:``, each three floats or None),
    Maya's ``ltm0:``..``ltm3:`` rows and the 1.x readers' ``localTM:``/``worldTM:`` (each a
    4×4 array of the rows *as written*, in the file's row-vector convention, or None)."""

    __slots__ = ()
    tran: np.ndarray | None
    rot: np.ndarray | None
    scal: np.ndarray | None
    s_piv: np.ndarray | None
    r_piv: np.ndarray | None
    ltm: np.ndarray | None
    local_tm: np.ndarray | None
    world_tm: np.ndarray | None

    @property
    def has_transforms(self) -> bool:
        return any(getattr(self, name) is not None for name in TRANSFORM_TAGS)

    @property
    def has_pivots(self) -> bool:
        return self.s_piv is not None or self.r_piv is not None

    def local_matrix(self, degrees: bool = False) -> np.ndarray:
        """The local 4×4 matrix in the column convention (:mod:`rtglint.model.transforms`):
        the file's own rows (``ltm`` or ``localTM``, transposed) when it has them, else the
        manual's formula from the five vectors (``rot`` in degrees when ``degrees``:
        OUTPUT_DEGREES on; missing vectors mean no change)."""
        from rtglint.model.transforms import compose_trs

        given = self.ltm if self.ltm is not None else self.local_tm
        if given is not None:
            return np.array(given, dtype=np.float64).T.copy()
        zero = np.zeros(3)
        rot = self.rot if self.rot is not None else zero
        return compose_trs(
            self.tran if self.tran is not None else zero,
            np.radians(rot) if degrees else np.asarray(rot, dtype=np.float64),
            self.scal if self.scal is not None else np.ones(3),
            self.s_piv if self.s_piv is not None else zero,
            self.r_piv if self.r_piv is not None else zero,
        )


@record(frozen=False, eq=False)
class HierarchyNode(_Transforms):
    """One node line of the ``HIERARCHY_LIST`` (``<level> <G|P> <name>``) and its transform
    lines. ``parent`` is the index of the parent node in :attr:`Hierarchy.nodes` (None for a
    top-level node); the level written is the node's depth. ``kind`` is ``G`` (a group) or
    ``P`` (polygonal data: an object of the same name)."""

    name: str
    kind: str = "P"
    parent: int | None = None
    tran: np.ndarray | None = None
    rot: np.ndarray | None = None
    scal: np.ndarray | None = None
    s_piv: np.ndarray | None = None
    r_piv: np.ndarray | None = None
    ltm: np.ndarray | None = None
    local_tm: np.ndarray | None = None
    world_tm: np.ndarray | None = None
    span: Span | None = None
    layout: Layout | None = None


@record(frozen=False, eq=False)
class Hierarchy:
    """The ``HIERARCHY_LIST``: its nodes in file order (every node after its parent) and the
    info level the file writes (``H``, ``HX``, ``HXP`` or ``MAT4x4``; None: chosen from the
    nodes' lines when written)."""

    nodes: list[HierarchyNode] = field(default_factory=list)
    info_level: str | None = None
    span: Span | None = None
    layout: Layout | None = None

    def levels(self) -> list[int]:
        """Each node's depth (0 for a top-level node)."""
        levels: list[int] = []
        for node in self.nodes:
            parent = node.parent
            levels.append(0 if parent is None or not 0 <= parent < len(levels) else levels[parent] + 1)
        return levels

    def index(self, name: str, kind: str | None = None) -> int | None:
        """The index of the first node called ``name`` (of ``kind`` when given), or None."""
        for k, node in enumerate(self.nodes):
            if node.name == name and (kind is None or node.kind == kind):
                return k
        return None

    def add(self, name: str, kind: str = "P", parent: int | None = None, **transforms: object) -> int:
        """Append a node (``tran=(x, y, z)``, ``rot=...`` as keyword arguments) and return
        its index. A node must come after its parent."""
        if parent is not None and not 0 <= parent < len(self.nodes):
            raise IndexError(f"parent {parent} is not a node of the hierarchy")
        values: dict[str, np.ndarray | None] = {}
        for key, value in transforms.items():
            if key in TRANSFORM_TAGS:
                values[key] = _vector(value, 3)
            elif key in ("ltm", "local_tm", "world_tm"):
                values[key] = None if value is None else _floats(value, 4)
            else:
                raise TypeError(f"unknown transform {key!r}")
        self.nodes.append(HierarchyNode(name, kind, parent, **values))  # type: ignore[arg-type]
        return len(self.nodes) - 1


# --- objects --------------------------------------------------------------------------------
@record(frozen=False, eq=False)
class Indices:
    """One index group of every polygon (``v``, ``n`` or ``t``), in CSR form: polygon ``i``
    has ``indices[offsets[i]:offsets[i + 1]]`` (int64 both; ``offsets`` has one more entry
    than there are polygons)."""

    offsets: np.ndarray
    indices: np.ndarray

    def __len__(self) -> int:
        return int(self.offsets.shape[0]) - 1

    @property
    def counts(self) -> np.ndarray:
        """How many indices each polygon has."""
        return np.diff(self.offsets)

    def of(self, polygon: int) -> np.ndarray:
        """The indices of one polygon (a view)."""
        return self.indices[self.offsets[polygon] : self.offsets[polygon + 1]]

    def lists(self) -> list[list[int]]:
        """Every polygon's indices as Python lists (for small objects and tests)."""
        flat = self.indices.tolist()
        bounds = self.offsets.tolist()
        return [flat[a:b] for a, b in zip(bounds, bounds[1:], strict=False)]

    @classmethod
    def from_lists(cls, lists: Iterable[Sequence[int]]) -> Indices:
        """The group of polygons given as lists of indices, one list per polygon."""
        rows = [list(map(int, row)) for row in lists]
        offsets = np.zeros(len(rows) + 1, dtype=np.int64)
        np.cumsum([len(row) for row in rows], out=offsets[1:])
        flat = np.fromiter((i for row in rows for i in row), dtype=np.int64, count=int(offsets[-1]))
        return cls(offsets, flat)


@record(frozen=False, eq=False)
class Polygons:
    """The ``POLYGON`` list of an object: the ``v`` group of every polygon, the ``n`` and
    ``t`` groups (None where the file writes none), and per polygon the ``N`` polygon normal
    (``normal``, ``(p, 3)``), the rtg18 ``T k`` texture index (``texture``, ``(p,)``, -1
    where a polygon has none) and the rtg18 ``RGB``/``C`` colour (``color``, ``(p, 3)``,
    NaN where a polygon has none; ``color_tag`` is the tag written). RTG has no material
    per polygon: every polygon of an object uses the object's material
    (:meth:`RtgObject.polygon_materials`)."""

    v: Indices
    n: Indices | None = None
    t: Indices | None = None
    normal: np.ndarray | None = None
    texture: np.ndarray | None = None
    color: np.ndarray | None = None
    color_tag: str = "RGB"

    def __len__(self) -> int:
        return len(self.v)

    @property
    def counts(self) -> np.ndarray:
        """How many vertices each polygon has."""
        return self.v.counts

    @classmethod
    def from_lists(cls, v: Iterable[Sequence[int]], *, n: Iterable[Sequence[int]] | None = None,
                   t: Iterable[Sequence[int]] | None = None, normal: object = None,
                   texture: object = None, color: object = None, color_tag: str = "RGB") -> Polygons:
        """Polygons from lists of indices, one list per polygon and group."""
        return cls(
            v=Indices.from_lists(v),
            n=Indices.from_lists(n) if n is not None else None,
            t=Indices.from_lists(t) if t is not None else None,
            normal=_floats(normal, 3) if normal is not None else None,
            texture=np.array(texture, dtype=np.int64) if texture is not None else None,
            color=_floats(color, 3) if color is not None else None,
            color_tag=color_tag,
        )

    @classmethod
    def empty(cls) -> Polygons:
        return cls(Indices(np.zeros(1, dtype=np.int64), np.zeros(0, dtype=np.int64)))


@record(frozen=False, eq=False)
class RtgObject:
    """One object section (``OBJECT_START <name>`` … ``OBJECT_END``): its rows as float64
    arrays (``vertices`` ``(n, 3)``, ``normals`` ``(n, 3)``, ``texcoords`` ``(n, 2)``,
    ``colors`` ``(n, 3)`` or ``(n, 4)`` with NaN where a row has no fourth value; None where
    the object has no such list), its ``polygons``, the index of the material it uses
    (``USES_MATERIAL``; None without one), and the space word of its ``VERTEX`` line
    (``"world"``, ``"local"`` or None): :meth:`Asset.vertex_space` says what it means."""

    name: str
    vertices: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    normals: np.ndarray | None = None
    texcoords: np.ndarray | None = None
    colors: np.ndarray | None = None
    polygons: Polygons = field(default_factory=Polygons.empty)
    material: int | None = None
    space: str | None = None
    span: Span | None = None
    layout: Layout | None = None

    def triangle_corners(self) -> np.ndarray:
        """The polygons cut into triangles, as ``(k, 3)`` positions into the flat corner
        arrays (``polygons.v.indices``, and ``n``/``t`` where their counts match): a fan
        for a convex polygon, ear clipping for a concave one (:mod:`rtglint.asset.triangles`).
        A polygon of fewer than three corners gives none."""
        from rtglint.asset.triangles import triangle_corners

        return triangle_corners(self.vertices, self.polygons.v.offsets, self.polygons.v.indices)

    def triangles(self) -> np.ndarray:
        """The triangles as ``(k, 3)`` vertex indices (rows of :attr:`vertices`)."""
        return self.polygons.v.indices[self.triangle_corners()]

    def polygon_materials(self) -> np.ndarray:
        """The material index of every polygon (the object's, -1 without one)."""
        return np.full(len(self.polygons), -1 if self.material is None else self.material,
                       dtype=np.int64)


# --- texture table (rtg18) ------------------------------------------------------------------
@record(frozen=False, eq=False)
class TextureEntry:
    """One entry of the ``TEXTURE_TABLE``: ``<pixel_format> <X_res> <Y_res> <shader>
    <byte_size>``. ``byte_size`` None is written as ``width × height × 4``. ``pixels``, when
    set, is the texture as an image (``(height, width, 4)`` uint8, the first row the top
    one) and is what a writer puts into the ``.bin``; otherwise the pixels are read from
    the ``.bin`` the asset was loaded with (:meth:`Asset.pixels`)."""

    width: int
    height: int
    shader: str
    pixel_format: str = "RGBA"
    byte_size: int | None = None
    pixels: np.ndarray | None = None
    span: Span | None = None
    layout: Layout | None = None

    @property
    def size(self) -> int:
        """The entry's byte size: as written, else ``width × height × 4``."""
        return int(self.byte_size) if self.byte_size is not None else self.width * self.height * 4


@record(frozen=False, eq=False)
class TextureTable:
    """The rtg18 ``TEXTURE_TABLE <bin> <count> entries (header: <bytes> bytes)``: the name
    of the ``.bin``, its header bytes as read from the ``.bin`` (``header``; None when the
    ``.bin`` could not be read) and the count the line declares (``header_bytes``), and the
    entries."""

    bin_name: str
    entries: list[TextureEntry] = field(default_factory=list)
    header: bytes | None = None
    header_bytes: int | None = None
    span: Span | None = None
    layout: Layout | None = None

    def offset(self, entry: TextureEntry | int) -> int:
        """Where an entry's pixels start in the ``.bin``: after the header and the entries
        before it."""
        index = entry if isinstance(entry, int) else self.entries.index(entry)
        header = self.header_bytes if self.header_bytes is not None else len(self.header or b"")
        return header + sum(e.size for e in self.entries[:index])


# --- animation (rtg20) ----------------------------------------------------------------------
@record(frozen=False, eq=False)
class FrameRecord(_Transforms):
    """One node's transform inside a ``FRAME``: Maya's ``OBJECT <name>`` and its lines
    (``name`` None: transform lines with no node line before them)."""

    name: str | None = None
    tran: np.ndarray | None = None
    rot: np.ndarray | None = None
    scal: np.ndarray | None = None
    s_piv: np.ndarray | None = None
    r_piv: np.ndarray | None = None
    ltm: np.ndarray | None = None
    local_tm: np.ndarray | None = None
    world_tm: np.ndarray | None = None
    span: Span | None = None
    layout: Layout | None = None


@record(frozen=False, eq=False)
class Frame:
    """``FRAME <number>`` and its records."""

    number: float
    records: list[FrameRecord] = field(default_factory=list)
    span: Span | None = None
    layout: Layout | None = None

    def record(self, name: str) -> FrameRecord | None:
        """The record of the node called ``name`` in this frame, or None."""
        for item in self.records:
            if item.name == name:
                return item
        return None


@record(frozen=False, eq=False)
class Animation:
    """The ``ANIMATION_LIST``: its frames in file order."""

    frames: list[Frame] = field(default_factory=list)
    span: Span | None = None
    layout: Layout | None = None

    def node_transforms(self, name: str) -> list[tuple[float, FrameRecord]]:
        """The frames that hold a record of node ``name``: (frame number, record)."""
        found = []
        for frame in self.frames:
            item = frame.record(name)
            if item is not None:
                found.append((frame.number, item))
        return found


# --- AnimRTG --------------------------------------------------------------------------------
@record(frozen=False, eq=False)
class Stream:
    """An AnimRTG stream (``0001.0: X_Rotate 1.58 Y_Rotate 0.928``): the frame of every line
    (``frames``, float64) and one float64 array per channel, in the order the channels
    first appear, with a value for every line (NaN where a line does not write the
    channel)."""

    frames: np.ndarray = field(default_factory=lambda: np.zeros(0))
    channels: dict[str, np.ndarray] = field(default_factory=dict)

    def __len__(self) -> int:
        return int(self.frames.shape[0])


# --- the asset ------------------------------------------------------------------------------
@record(frozen=False, eq=False)
class Asset:
    """One RTG 1.8, RTG 2.0 or AnimRTG file (``dialect`` a :class:`Dialect` or its name,
    ``profile`` likewise, None outside rtg20).

    ``flags`` maps a flag name to on (True) or off (False); a writer writes a flag the
    asset does not set from the content (``OUTPUT_VERT_NORMS`` on when an object has
    normals, ...). ``texture_mode`` is rtg18's ``TEXTURE_MODE``. ``newline`` is the line end
    the file uses (``"\\r\\n"`` or ``"\\n"``; None: the profile's, CRLF for Maya). ``path``
    is the file it was loaded from (its folder holds the ``.bin``), and ``diagnostics`` are
    the linter's findings on it, exactly as ``rtglint check`` reports them.
    """

    dialect: Dialect = Dialect.RTG20
    profile: Profile | None = None
    header: Header = field(default_factory=Header)
    flags: dict[str, bool] = field(default_factory=dict)
    texture_mode: str | None = None
    materials: list[Material] = field(default_factory=list)
    hierarchy: Hierarchy | None = None
    objects: list[RtgObject] = field(default_factory=list)
    texture_table: TextureTable | None = None
    animation: Animation | None = None
    stream: Stream | None = None
    newline: str | None = None
    path: str | None = None
    diagnostics: tuple[Diagnostic, ...] = ()
    layout: Layout | None = None

    # -- finding things -------------------------------------------------------------------
    def sections(self) -> Iterator[Laid]:
        """Every part of the asset that keeps a ``layout`` (:mod:`rtglint.asset.layout`), in
        file order: the asset itself, its materials, the hierarchy and its nodes, the
        objects, the texture table and its entries, the animation, its frames and records."""
        yield self
        yield from self.materials
        if self.hierarchy is not None:
            yield self.hierarchy
            yield from self.hierarchy.nodes
        yield from self.objects
        if self.texture_table is not None:
            yield self.texture_table
            yield from self.texture_table.entries
        if self.animation is not None:
            yield self.animation
            for frame in self.animation.frames:
                yield frame
                yield from frame.records

    def reset_layout(self) -> None:
        """Forget the layout trivia of every section: the asset is then written in its
        profile's layout, as if it had been made in Python."""
        for section in self.sections():
            section.layout = None

    def object(self, name: str) -> RtgObject | None:
        """The first object called ``name``, or None."""
        for obj in self.objects:
            if obj.name == name:
                return obj
        return None

    def material_of(self, obj: RtgObject) -> Material | None:
        """The material an object uses, or None (no USES_MATERIAL, or an index out of range)."""
        if obj.material is None or not 0 <= obj.material < len(self.materials):
            return None
        return self.materials[obj.material]

    def node_index(self, obj: RtgObject) -> int | None:
        """The index of the hierarchy node an object belongs to: the ``P`` node of its name
        (the first of that name when there is no ``P`` node); None without a hierarchy or
        such a node."""
        if self.hierarchy is None:
            return None
        found = self.hierarchy.index(obj.name, "P")
        return found if found is not None else self.hierarchy.index(obj.name)

    def node_indices(self) -> list[int | None]:
        """:meth:`node_index` of every object, in object order, in one pass over the nodes
        (for exporters of assets with many objects)."""
        if self.hierarchy is None:
            return [None] * len(self.objects)
        first: dict[str, int] = {}
        first_p: dict[str, int] = {}
        for k, node in enumerate(self.hierarchy.nodes):
            first.setdefault(node.name, k)
            if node.kind == "P":
                first_p.setdefault(node.name, k)
        return [first_p.get(obj.name, first.get(obj.name)) for obj in self.objects]

    # -- geometry -------------------------------------------------------------------------
    @property
    def degrees(self) -> bool:
        """Whether rotations are in degrees (OUTPUT_DEGREES on) rather than radians."""
        return bool(self.flags.get("OUTPUT_DEGREES", False))

    def local_matrix(self, node: HierarchyNode | int) -> np.ndarray:
        """A node's local 4×4 matrix (column convention, :mod:`rtglint.model.transforms`)."""
        return self._node(node).local_matrix(self.degrees)

    def world_matrix(self, node: HierarchyNode | int) -> np.ndarray:
        """A node's world matrix: its parents' local matrices times its own, up to the top."""
        return self.world_matrices()[self._index(node)]

    def world_matrices(self) -> list[np.ndarray]:
        """The world matrix of every node, in node order."""
        nodes = self.hierarchy.nodes if self.hierarchy is not None else []
        out: list[np.ndarray] = []
        for k, node in enumerate(nodes):
            local = node.local_matrix(self.degrees)
            parent = node.parent
            out.append(local if parent is None or not 0 <= parent < k else out[parent] @ local)
        return out

    def vertex_space(self, obj: RtgObject) -> str:
        """``"local"`` when an object's vertices are in its node's space, else ``"world"``:
        the ``VERTEX`` line's word when it writes one, else local exactly when the file
        says OUTPUT_LOCAL on (Maya) and the object has a hierarchy node."""
        if obj.space in ("local", "world"):
            return obj.space
        local = bool(self.flags.get("OUTPUT_LOCAL", False)) and self.node_index(obj) is not None
        return "local" if local else "world"

    def world_vertices(self, obj: RtgObject) -> np.ndarray:
        """An object's vertices in world space: multiplied by its node's world matrix when
        they are local (and it has a node), else as they are (a copy)."""
        index = self.node_index(obj)
        if self.vertex_space(obj) != "local" or index is None:
            return obj.vertices.copy()
        matrix = self.world_matrix(index)
        return obj.vertices @ matrix[:3, :3].T + matrix[:3, 3]

    # -- textures -------------------------------------------------------------------------
    def pixels(self, entry: TextureEntry | int) -> np.ndarray:
        """A texture of the table as an image: ``(height, width, 4)`` uint8, the first row
        the top one (the ``.bin`` stores rows from the bottom). Read from ``entry.pixels``
        when set, else from the ``.bin`` beside :attr:`path` with the linter's safety rules
        (:mod:`rtglint.reading.companions`: inside the asset's folder, a regular file only).
        Raises :class:`LookupError` when they cannot be read."""
        table = self.texture_table
        if table is None:
            raise LookupError("the asset has no texture table")
        if isinstance(entry, int):
            entry = table.entries[entry]
        if entry.pixels is not None:
            return np.array(entry.pixels, dtype=np.uint8).reshape(entry.height, entry.width, 4)
        if self.path is None:
            raise LookupError(f"texture {entry.shader}: the asset was not loaded from a file, so "
                              f"there is no {table.bin_name} to read its pixels from")
        from rtglint.asset.pixels import read_pixels

        return read_pixels(self.path, table.bin_name, table.offset(entry), entry.width, entry.height,
                           entry.shader)

    # -- internals ------------------------------------------------------------------------
    def _index(self, node: HierarchyNode | int) -> int:
        if isinstance(node, int):
            return node
        assert self.hierarchy is not None
        for k, candidate in enumerate(self.hierarchy.nodes):
            if candidate is node:
                return k
        raise ValueError(f"node {node.name!r} is not in the hierarchy")

    def _node(self, node: HierarchyNode | int) -> HierarchyNode:
        if isinstance(node, HierarchyNode):
            return node
        if self.hierarchy is None:
            raise IndexError("the asset has no hierarchy")
        return self.hierarchy.nodes[node]
