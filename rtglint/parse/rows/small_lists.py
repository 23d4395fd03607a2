"""The small lists of a document, decoded together.

A list of a few hundred rows costs more in numpy's set-up (about 0.1 ms a list) than in
its rows, and the row-by-row path costs a Python loop per row; a file of 10^5 one-polygon
objects has 2·10^5 such lists. So the builder hands every single-token list below
:data:`GATHER_BELOW` to :class:`SmallLists` and the
lists of one kind (same width, same counter flag) are decoded in one bulk call over their
rows joined end to end (each list's text ends at a line end, so no row runs into the
next), then cut back into one table per list (when a rule first asks for it: ``RowCut``), each
row keeping its own line. The joined
tables are kept too (``Document.decoded_together``): the per-row rules check them as they are
(:mod:`rtglint.model.joined`). When the bulk
decoder declines (some row needs a closer look), the lists are split in halves and each
half tried again; a single list it declines is decoded on its own, row by row, where every
bad row is reported at its token. The result is the table each list would have got alone
(``tests/test_small_lists.py`` compares the documents).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import field, replace

import numpy as np

from rtglint.model.document import RowCut
from rtglint.model.rows import PolygonList, RowTable
from rtglint.parse.rows.numeric import (
    CHUNK,
    RowCheck,
    RowPiece,
    _decode_block,
    _small,
    decode_rows,
)
from rtglint.parse.rows.polygons import _decode_polygon_block, decode_polygons
from rtglint.reading.dialect import Dialect
from rtglint.support.records import record

Table = RowTable | PolygonList
_FEW = 8  # lists the bulk decoder declined together are decoded each alone below this many
# Lists below 16 KiB are gathered: decoded alone, such a list costs about as much in set-up
# as in its rows (10^4 objects of 10 polygons: 1.95 -> 1.41 s; 100 objects of 120: 89 -> 54
# ms; lists of 25 KB and more, gathered, were no faster).
GATHER_BELOW = 1 << 14
# The lists of one kind are joined in blocks of at most 1 MiB, as big lists are decoded in
# chunks of that size: the temporaries of a joined block stay bounded (10^4 objects of
# 100 polygons, 26 MB: peak RSS 255 -> 191 MB, in the same time)
JOINED = CHUNK


@record(frozen=False)
class GatheredList:
    """One small list gathered to be decoded with the others of its kind: its rows token,
    how its rows are checked, its object, and its table once decoded (None until then)."""

    piece: RowPiece
    check: RowCheck
    owner: int  # the index of its object
    table: Table | RowCut | None = None


@record(frozen=False)
class _Kind:
    name: str  # vertex, color, normal, texcoord, polygon
    width: int  # 0: POLYGON
    max_width: int
    counters_on: bool
    # the values' dtype the list gets alone: float64 below SMALL (the row-by-row path), else
    # float32 for VERTEX and TEXCOORD (the bulk decoders, when every value fits)
    dtype: type[np.floating]
    lists: list[GatheredList] = field(default_factory=list)


def gatherable(pieces: Sequence[RowPiece]) -> bool:
    """A list of one rows token, small enough that decoding it alone costs mostly set-up
    (and not the stand-in of a big list left out of a hollowed text: ``\x00``)."""
    if len(pieces) != 1:
        return False
    piece = pieces[0]
    return (not piece.bad and piece.stop - piece.start < GATHER_BELOW
            and piece.text.find("\x00", piece.start, piece.stop) < 0)


def _groups(lists: list[GatheredList]) -> list[list[GatheredList]]:
    """The lists in runs of at most :data:`JOINED` characters each (one list at least): a
    joined block's temporaries stay a few times that size, however many lists a file has."""
    groups: list[list[GatheredList]] = []
    size = JOINED
    for gathered in lists:
        length = gathered.piece.stop - gathered.piece.start
        if size + length > JOINED:
            groups.append([])
            size = 0
        groups[-1].append(gathered)
        size += length
    return groups


class SmallLists:
    """Collects small lists while the document is built; :meth:`decode` fills their tables."""

    def __init__(self, dialect: Dialect) -> None:
        self.dialect = dialect
        self.kinds: dict[tuple[str, int, int, bool, type[np.floating]], _Kind] = {}
        # per list kind: each table decoded in one go, its lists, and the first row of each
        self.joined: dict[str, list[tuple[Table, list[GatheredList], np.ndarray]]] = {}

    def rows(self, name: str, piece: RowPiece, width: int, max_width: int, counters_on: bool,
             check: RowCheck, owner: int) -> GatheredList:
        """A ``name`` list (vertex, color, normal, texcoord) of object ``owner``."""
        dtype = np.float64 if _small(piece) else check.value_dtype
        return self._add((name, width, max_width, counters_on, dtype), piece, check, owner)

    def polygons(self, piece: RowPiece, counters_on: bool, check: RowCheck, owner: int) -> GatheredList:
        return self._add(("polygon", 0, 0, counters_on, np.float64), piece, check, owner)

    def _add(self, key: tuple[str, int, int, bool, type[np.floating]], piece: RowPiece, check: RowCheck,
             owner: int) -> GatheredList:
        kind = self.kinds.get(key)
        if kind is None:
            kind = self.kinds[key] = _Kind(*key)
        gathered = GatheredList(piece, check, owner)
        kind.lists.append(gathered)
        return gathered

    def decode(self) -> None:
        for kind in self.kinds.values():
            for group in _groups(kind.lists):
                self._decode(kind, group)

    # -- one kind --------------------------------------------------------------------------
    def _decode(self, kind: _Kind, lists: list[GatheredList]) -> None:
        if len(lists) == 1:
            self._alone(kind, lists[0])
            return
        texts = [p.piece.body for p in lists]
        joined = RowPiece("".join(texts), 0)
        whole: Table | None
        if kind.width:
            whole = _decode_block(joined, kind.width, kind.max_width, kind.counters_on, kind.dtype)
            if whole is not None and whole.values.dtype != kind.dtype:
                whole = None  # a value float32 cannot hold: that list alone keeps float64
        else:
            whole = _decode_polygon_block(joined, kind.counters_on, self.dialect)
        if whole is None or len(whole) == 0:
            if len(lists) <= _FEW:
                for gathered in lists:
                    self._alone(kind, gathered)
                return
            half = len(lists) // 2
            self._decode(kind, lists[:half])
            self._decode(kind, lists[half:])
            return
        newlines = np.fromiter((t.count("\n") for t in texts), dtype=np.int64, count=len(texts))
        first_line = np.zeros(len(texts), dtype=np.int64)  # each list's first line in the join
        np.cumsum(newlines[:-1], out=first_line[1:])
        joined_lines = whole.lines
        owner = np.searchsorted(first_line, joined_lines, side="right") - 1
        written = np.fromiter((p.piece.line for p in lists), dtype=np.int64, count=len(lists))
        lines = joined_lines + (written - first_line)[owner]
        starts = np.searchsorted(owner, np.arange(len(lists) + 1))
        whole = replace(whole, lines=lines)
        self.joined.setdefault(kind.name, []).append((whole, lists, starts))
        bounds = starts.tolist()
        for k, gathered in enumerate(lists):
            gathered.table = RowCut(whole, bounds[k], bounds[k + 1])

    def _alone(self, kind: _Kind, gathered: GatheredList) -> None:
        if kind.width:
            gathered.table = decode_rows([gathered.piece], kind.width, counters_on=kind.counters_on,
                                        check=gathered.check, max_width=kind.max_width)
        else:
            gathered.table = decode_polygons([gathered.piece], counters_on=kind.counters_on,
                                            check=gathered.check)

