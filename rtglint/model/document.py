"""One RTG or AnimRTG file as rtglint understands it.

Every element a diagnostic can point at carries a :class:`~rtglint.reading.source.Span`; every
section carries its structural ``pointer`` (``/objects/2``). Numeric rows live in
:mod:`rtglint.model.rows` as bulk arrays, never as per-number Python objects.
"""

from __future__ import annotations

import re
from collections.abc import Iterator, Sequence
from dataclasses import field
from typing import TYPE_CHECKING, Any, Generic, TypeVar

import numpy as np

from rtglint.model.rows import IndexGroup, PolygonList, RowTable
from rtglint.reading.dialect import Dialect, Profile
from rtglint.reading.findings import Issue
from rtglint.reading.source import SourceText, Span
from rtglint.support.records import record

_TOKEN = re.compile(r"[^ \t\r\n]+")  # as SourceText.token_span reads tokens
T = TypeVar("T", RowTable, PolygonList)


@record
class Word:
    """One token as written, with where it is."""

    text: str
    span: Span


@record
class Count:
    """An integer token (a counter, an index, a level). ``value`` is None when it does not
    parse or does not fit in 32 bits (RTG106 was reported)."""

    text: str
    value: int | None
    span: Span


@record
class Real:
    text: str
    value: float
    span: Span


# --- preamble -------------------------------------------------------------------------------
@record
class HeaderLine:
    """HEADER_TITLE / HEADER_VERSION / HEADER_DATE and the text after it."""

    tag: Word
    value: Word | None


@record
class CounterLine:
    """NUMBER_OF_OBJECTS <n>."""

    tag: Word
    value: Count


@record
class FlagLine:
    """``OUTPUT_VERT_NORMS on``: the flag name and its value word (None when missing)."""

    name: Word
    value: Word | None

    @property
    def on(self) -> bool:
        return self.value is not None and self.value.text == "on"


@record
class SelectionLine:
    """TEXTURE_MODE color|per_shader|per_polygon (rtg18)."""

    tag: Word
    value: Word | None


# --- materials (rtg20) ----------------------------------------------------------------------
@record
class MaterialProperty:
    """AMBIENT/DIFFUSE/SPECULAR/EMMISION (3 reals), SHININESS/TRANSPARENCY (1 real)."""

    tag: Word
    values: tuple[Real, ...]


@record
class TexturePath:
    """TEXTURE_FILENAME <path> (Maya) or FILENAME <channel> file <path> (PowerAnimator)."""

    tag: Word
    channel: Word | None
    path: Word


@record
class Material:
    tag: Word
    index: Count
    name: Word | None
    properties: tuple[MaterialProperty, ...]
    texture_name: Word | None
    texture_paths: tuple[TexturePath, ...]
    pointer: str


@record
class MaterialList:
    tag: Word
    count: Count | None
    materials: tuple[Material, ...]
    end: Word | None  # None: END_MATERIAL_LIST missing (RTG102 reported)
    pointer: str


# --- hierarchy ------------------------------------------------------------------------------
@record
class TransformLine:
    """``tran: x y z`` and its kin, ``ltm0: a b c d``, ``localTM:`` + 16 numbers."""

    tag: Word
    values: tuple[Real, ...]


@record
class HierarchyNode:
    level: Count
    kind: Word  # G or P
    name: Word
    transforms: tuple[TransformLine, ...]
    pointer: str

    @property
    def span(self) -> Span:
        return Span(self.level.span.line, self.level.span.column, self.name.span.end_line,
                    self.name.span.end_column)

    def transform(self, tag: str) -> TransformLine | None:
        for line in self.transforms:
            if line.tag.text == tag:
                return line
        return None


@record
class HierarchyList:
    tag: Word
    info_level: Word | None  # H, HX, HXP, MAT4x4
    top_level_count: Count | None
    descriptor: Word | None  # top_level
    nodes: tuple[HierarchyNode, ...]
    end: Word | None
    pointer: str


# --- objects --------------------------------------------------------------------------------
@record
class ObjectCounter:
    """``v26``: the letter, the declared count, and the token."""

    letter: str
    value: int | None
    span: Span
    text: str


@record
class UsesMaterial:
    tag: Word
    index: Count | None
    name: Word | None


class RowCut(Generic[T]):
    """Rows ``start:stop`` of ``whole``, a table decoded together with other lists' rows
    (:mod:`rtglint.parse.rows.gathered`): a list's table until a rule asks for the list's
    own, which :meth:`rows` cuts out (``whole.part``) then and keeps. Most rules check the
    joined table (:mod:`rtglint.model.joined`), so 10^5 small objects do not make 10^5 sets
    of array views. The kept cut is this object's only change; the list that holds it does
    not change. Two cuts are equal when they are the same rows of the same table."""

    __slots__ = ("whole", "start", "stop", "_rows")

    def __init__(self, whole: T, start: int, stop: int) -> None:
        self.whole = whole
        self.start = start
        self.stop = stop
        self._rows: T | None = None

    def rows(self) -> T:
        rows = self._rows
        if rows is None:
            rows = self._rows = self.whole.part(self.start, self.stop)
        return rows

    def __len__(self) -> int:
        return self.stop - self.start

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, RowCut):
            return NotImplemented
        return self.whole is other.whole and self.start == other.start and self.stop == other.stop

    def __hash__(self) -> int:
        return hash((id(self.whole), self.start, self.stop))

    def __repr__(self) -> str:
        return f"RowCut({type(self.whole).__name__} of {len(self.whole)} rows, {self.start}, {self.stop})"


class _ListRows:
    """A list's ``rows`` (its own table, cut out on first use: :class:`RowCut`) and
    ``count``."""

    __slots__ = ()
    table: Any

    @property
    def rows(self) -> Any:
        table = self.table
        return table.rows() if isinstance(table, RowCut) else table

    @property
    def count(self) -> int:
        """The number of rows, without cutting them out."""
        return len(self.table)


@record
class RowList(_ListRows):
    """VERTEX / COLOR / NORMAL / TEXCOORD: the tag line and its rows (``rows``: a RowTable)."""

    tag: Word
    space: Word | None  # VERTEX local|world
    table: RowTable | RowCut[RowTable]

    if TYPE_CHECKING:
        @property
        def rows(self) -> RowTable: ...


@record
class PolygonSection(_ListRows):
    """POLYGON: the tag line and its rows (``rows``: a PolygonList)."""

    tag: Word
    table: PolygonList | RowCut[PolygonList]

    if TYPE_CHECKING:
        @property
        def rows(self) -> PolygonList: ...


@record
class ObjectSection:
    start: Word  # the OBJECT_START tag
    name: Word | None
    counters: tuple[ObjectCounter, ...]
    uses_material: UsesMaterial | None
    vertex: RowList | None
    color: RowList | None
    normal: RowList | None
    texcoord: RowList | None
    polygon: PolygonSection | None
    end: Word | None  # the OBJECT_END tag; None when missing (RTG102 / RTG101 reported)
    end_name: Word | None
    pointer: str
    index: int

    def counter(self, letter: str) -> ObjectCounter | None:
        for counter in self.counters:
            if counter.letter == letter:
                return counter
        return None


# --- texture table (rtg18) ------------------------------------------------------------------
@record
class TextureEntry:
    index: Count | None  # only with SHOW_INDEX_COUNTERS on
    pixel_format: Word
    x_res: Count
    y_res: Count
    shader: Word
    byte_size: Count
    pointer: str

    @property
    def span(self) -> Span:
        first = self.index.span if self.index else self.pixel_format.span
        return Span(first.line, first.column, self.byte_size.span.end_line,
                    self.byte_size.span.end_column)


@record
class TextureTable:
    tag: Word
    bin_name: Word
    count: Count
    header_bytes: Count
    entries: tuple[TextureEntry, ...]
    end: Word | None
    end_name: Word | None
    pointer: str

    @property
    def span(self) -> Span:
        return self.tag.span


# --- animation ------------------------------------------------------------------------------
@record
class FrameRecord:
    """One node's transform inside a FRAME: Maya ``OBJECT <name>`` + lines, a PowerAnimator
    hierarchy-style node line + lines, or bare transform lines (name None)."""

    name: Word | None
    transforms: tuple[TransformLine, ...]
    pointer: str


@record
class Frame:
    tag: Word
    number: Real | None
    records: tuple[FrameRecord, ...]
    pointer: str


@record
class AnimationList:
    tag: Word
    frames: tuple[Frame, ...]
    end: Word | None
    pointer: str


@record
class Stream:
    """The lines of an AnimRTG stream (``0001.0: X_Rotate 1.58 Y_Rotate 0.928``), column by
    column: for line ``k`` its line in the file (``lines[k]``) and its frame (``frames[k]``),
    and its channel/value pairs at ``start[k]:start[k + 1]`` of ``channels`` (codes into
    ``names``, in the order they first appear) and ``values``. A stream of many frames is
    a few arrays, not records per line; the text and span of a token are read back from
    the source (:meth:`frame`, :meth:`channel`, :meth:`value`) for the few a finding names.
    """

    lines: np.ndarray  # int64
    frames: np.ndarray  # float64
    start: np.ndarray  # int64, one more than the lines
    channels: np.ndarray  # int32
    values: np.ndarray  # float64
    names: tuple[str, ...]

    def __len__(self) -> int:
        return int(self.lines.shape[0])

    @staticmethod
    def pointer(k: int) -> str:
        return f"/stream/{k}"  # pointer("stream", k), inline

    def line_channels(self, k: int) -> list[str]:
        """The channel names of line ``k``, in its order."""
        names = self.names
        return [names[code] for code in self.channels[self.start[k] : self.start[k + 1]].tolist()]

    def spans(self, k: int, source: SourceText) -> list[Span]:
        """The span of every token of line ``k``: its frame, then each channel and value."""
        line = int(self.lines[k])
        return [Span(line, m.start() + 1, line, m.end() + 1) for m in _TOKEN.finditer(source.line_text(line))]

    def frame(self, k: int, source: SourceText) -> Real:
        """The frame stamp of line ``k`` (``0001.0:``)."""
        text, span = _token(source, int(self.lines[k]), 0)
        return Real(text, float(self.frames[k]), span)

    def channel(self, k: int, j: int, source: SourceText) -> Word:
        """The ``j``-th channel name of line ``k``."""
        return Word(*_token(source, int(self.lines[k]), 1 + 2 * j))

    def value(self, k: int, j: int, source: SourceText) -> Real:
        """The ``j``-th value of line ``k``."""
        text, span = _token(source, int(self.lines[k]), 2 + 2 * j)
        return Real(text, float(self.values[int(self.start[k]) + j]), span)


def _token(source: SourceText, line: int, index: int) -> tuple[str, Span]:
    span = source.token_span(line, index)
    return source.line_text(line)[span.column - 1 : span.end_column - 1], span


# --- the rows of many objects taken together, and what checks derive once ---------------------
@record
class Joined(Generic[T]):
    """``rows`` holds the rows of ``objects``, object after object; ``starts[k]`` is the
    first row of ``objects[k]`` (and ``starts[-1]`` the number of rows)."""

    rows: T
    objects: tuple[ObjectSection, ...]
    starts: np.ndarray

    def locate(self, rows: np.ndarray) -> Iterator[tuple[ObjectSection, int, int]]:
        """For each joined row in ``rows`` (ascending): its object, its row in that object's
        list, and the joined row itself."""
        if len(self.objects) == 1:
            only = self.objects[0]
            for row in rows.tolist():
                yield only, row, row
            return
        owners = np.searchsorted(self.starts, rows, side="right") - 1
        starts = self.starts
        for owner, row in zip(owners.tolist(), rows.tolist(), strict=True):
            yield self.objects[owner], row - int(starts[owner]), row

    def local_rows(self) -> np.ndarray:
        """For each joined row, its row in its object's list."""
        sizes = self.starts[1:] - self.starts[:-1]
        return np.arange(int(self.starts[-1]), dtype=np.int64) - np.repeat(self.starts[:-1], sizes)

    def per_row(self, values: Sequence[int]) -> np.ndarray:
        """One value per object (in ``objects`` order) spread to each of its joined rows."""
        return np.repeat(np.asarray(values, dtype=np.int64), self.starts[1:] - self.starts[:-1])

    def per_entry(self, group: IndexGroup, values: Sequence[int]) -> np.ndarray:
        """One value per object spread to each index of ``group`` (this table's polygons'
        ``v``, ``n`` or ``t`` group). A joined table of one object gets a read-only broadcast of
        its value: a big object costs no array the size of its indices."""
        if len(self.objects) == 1:
            return np.broadcast_to(np.int64(values[0]), group.index.shape)
        return self.per_row(values)[group.rows_of_entries()]

    def first_per_object(self, mask: np.ndarray) -> Iterator[tuple[ObjectSection, int, int, int]]:
        """For each object with a True row in ``mask`` (one bool per joined row): the object,
        its first such row, that row in the joined table, and how many other rows of it are True."""
        rows = mask.nonzero()[0]
        if not rows.size:
            return
        owners = np.searchsorted(self.starts, rows, side="right") - 1
        first = np.flatnonzero(np.concatenate(([True], owners[1:] != owners[:-1])))
        counts = np.diff(np.append(first, rows.size))
        for k, count in zip(first.tolist(), counts.tolist(), strict=True):
            owner, at = int(owners[k]), int(rows[k])
            yield self.objects[owner], at - int(self.starts[owner]), at, count - 1


class Derived:
    """What the checks derive from a document once, for all of them: each field is made by
    the function named beside it the first time a check asks, and kept (None, or empty,
    until then). The document itself does not change; this is the part of it that fills in
    as the rules run. (A plain slotted class, not a record: one fewer class to make at
    start-up, and nothing compares or prints it.)"""

    __slots__ = ("joined_rows", "joined_polygons", "flag_states", "content_verdicts", "skipped_lines")

    def __init__(self) -> None:
        # rtglint.model.joined.joined_rows: per list kind (vertex, color, normal, texcoord)
        self.joined_rows: dict[str, tuple[Joined[RowTable], ...]] = {}
        self.joined_polygons: tuple[Joined[PolygonList], ...] | None = None  # joined.joined_polygons
        # rtglint.rules.flags.flag_state: per flag name, what its line says (asked some twenty
        # times a file by the flag rules)
        self.flag_states: dict[str, Any] = {}
        # rtglint.rules.flags.content_says: per flag name, what the whole file's content says
        self.content_verdicts: dict[str, bool | None] = {}
        self.skipped_lines: list[int] | None = None  # rtglint.rules.counts.undisturbed: sorted


# --- the document ---------------------------------------------------------------------------
@record
class Document:
    dialect: Dialect
    profile: Profile | None
    source: SourceText
    headers: tuple[HeaderLine, ...] = ()
    counters: tuple[CounterLine, ...] = ()
    flags: tuple[FlagLine, ...] = ()
    selections: tuple[SelectionLine, ...] = ()
    material_lists: tuple[MaterialList, ...] = ()
    hierarchy_lists: tuple[HierarchyList, ...] = ()
    objects: tuple[ObjectSection, ...] = ()
    texture_tables: tuple[TextureTable, ...] = ()
    animation_lists: tuple[AnimationList, ...] = ()
    stream: Stream | None = None  # AnimRTG
    issues: tuple[Issue, ...] = ()  # found while reading and parsing (RTG0xx, RTG1xx)
    flag_map: dict[str, FlagLine] = field(default_factory=dict)
    # per list kind, the tables the builder decoded in one go (rtglint.parse.rows.gathered):
    # joined tables as they are (rtglint.model.joined)
    decoded_together: dict[str, tuple[Joined[Any], ...]] = field(default_factory=dict, compare=False,
                                                                 repr=False)
    derived: Derived = field(default_factory=Derived, compare=False, repr=False)

    # -- convenience ------------------------------------------------------------------------
    def flag(self, name: str) -> FlagLine | None:
        """The first line of flag ``name``."""
        return self.flag_map.get(name)

    def flag_on(self, name: str) -> bool:
        line = self.flag_map.get(name)
        return line is not None and line.on

    def header(self, tag: str) -> HeaderLine | None:
        for line in self.headers:
            if line.tag.text == tag:
                return line
        return None

    @property
    def material_list(self) -> MaterialList | None:
        return self.material_lists[0] if self.material_lists else None

    @property
    def hierarchy(self) -> HierarchyList | None:
        return self.hierarchy_lists[0] if self.hierarchy_lists else None

    @property
    def texture_table(self) -> TextureTable | None:
        return self.texture_tables[0] if self.texture_tables else None

    @property
    def animation(self) -> AnimationList | None:
        return self.animation_lists[0] if self.animation_lists else None

    @property
    def texture_mode(self) -> str | None:
        for line in self.selections:
            if line.tag.text == "TEXTURE_MODE" and line.value is not None:
                return line.value.text
        return None
