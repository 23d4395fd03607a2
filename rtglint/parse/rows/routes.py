"""Which decoders a row list goes through: the one table of routes.

Every VERTEX, NORMAL, TEXCOORD, COLOR and POLYGON list the builder meets is handed to
:meth:`DocumentLists.add`, which sends it on its route by its size in the file (the
thresholds are :mod:`rtglint.support.tuning`'s, with the measurement behind each):

1. **gathered** — one rows token below ``GATHER_BELOW`` bytes: decoded with the document's
   other small lists of its kind, joined (:mod:`rtglint.parse.rows.gathered`);
2. **now, in two processes** — ``SPLIT_AT`` bytes or more: decoded at once, its chunks
   shared with a forked child (:mod:`rtglint.parse.rows.chunks_in_two`; VERTEX, NORMAL and
   TEXCOORD rows of an elided file written straight into one shared table);
3. **shared** — the rest, decoded once the document is read: list by list with a forked
   child where two or more add up to ``SHARE_AT`` bytes
   (:mod:`rtglint.parse.rows.lists_in_two`), else here;

and every list decoded on its own (2, 3, and a gathered list its kind's bulk decoders
decline) is decoded ``CHUNK`` bytes at a time, each chunk by the bulk decoders of its kind
in the order :data:`KINDS` declares (each gives exactly what the next would, or declines),
and a chunk they all decline, or one below ``SMALL`` bytes, row by row, where every bad row
is reported at its token (a small numeric block whose rows all match, one a line and without
counters, in one go: ``vectors._plain_rows``)::

    VERTEX, NORMAL, TEXCOORD, COLOR   fixed-point rows -> full rows -> token scan -> row by row
                                      (rtglint.parse.rows.vectors)
    POLYGON                           tag-led -> plain -> tailed -> token scan -> row by row
                                      (rtglint.parse.rows.polygons)

Every route gives a list the table it would get decoded alone, row by row
(``tests/test_rows.py``, ``tests/test_small_lists.py``, ``tests/test_big_files.py``).
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Sequence
from typing import Any, Protocol

import numpy as np

from rtglint.parse.rows import polygons, vectors
from rtglint.parse.rows.gathered import GatheredLists, gatherable
from rtglint.parse.rows.pieces import (
    RowBlock,
    RowCheck,
    RowForm,
    RowPiece,
    Table,
    Waiting,
    chunks,
    from_file,
    size_in_file,
)
from rtglint.reading.file_bytes import trim_heap
from rtglint.support import forking, tuning
from rtglint.support.records import record

BlockDecoder = Callable[[RowBlock, RowForm], "Table | None"]


class Merge(Protocol):
    """What puts the tables of a list's chunks together (:class:`vectors.TableMerge`,
    :class:`polygons.PolygonMerge`)."""

    def add(self, table: Any, scale: float) -> None: ...

    def result(self) -> Table: ...


@record(eq=False)
class ListKind:
    """How the lists of one tag decode: ``width`` values a row (up to ``max_width``; 0:
    POLYGON), the bulk decoders in the order they are tried, the row-by-row decoder, how
    chunks are put together, the table of no rows, and whether a big list's rows may be
    written straight into one shared table (:func:`chunks_in_two.placed_in_two`)."""

    tag: str
    width: int
    max_width: int
    blocks: tuple[BlockDecoder, ...]
    one_by_one: Callable[[Sequence[RowPiece], RowForm, RowCheck], Table]
    merge: Callable[[], Merge]
    empty: Callable[[RowForm], Table]
    placed_in_two: bool


_VECTORS = (vectors.fixed_point_rows, vectors.full_rows, vectors.token_rows)
_POLYGONS = (polygons.tag_led_polygons, polygons.plain_polygons, polygons.tailed_polygons, polygons.token_polygons)
KINDS: dict[str, ListKind] = {kind.tag: kind for kind in (
    #        tag, width, max_width, bulk decoders, row by row, chunks put together, no rows, placed in two
    ListKind("VERTEX", 3, 3, _VECTORS, vectors.rows_one_by_one, vectors.TableMerge, vectors.no_rows, True),
    ListKind("NORMAL", 3, 3, _VECTORS, vectors.rows_one_by_one, vectors.TableMerge, vectors.no_rows, True),
    ListKind("TEXCOORD", 2, 2, _VECTORS, vectors.rows_one_by_one, vectors.TableMerge, vectors.no_rows, True),
    ListKind("COLOR", 3, 4, _VECTORS, vectors.rows_one_by_one, vectors.TableMerge, vectors.no_rows, False),
    ListKind("POLYGON", 0, 0, _POLYGONS, polygons.polygons_one_by_one, polygons.PolygonMerge,
             polygons.no_polygons, False),
)}


def form_of(tag: str, check: RowCheck, counters_on: bool, dtype: type[np.floating] | None = None) -> RowForm:
    """The form of a ``tag`` list's rows (values as ``dtype``, else as ``check`` keeps them)."""
    kind = KINDS[tag]
    return RowForm(kind.width, kind.max_width, counters_on, dtype or check.value_dtype, check.dialect)


def decode_block(tag: str, piece: RowPiece, form: RowForm) -> Table | None:
    """The rows of ``piece`` by the first of the kind's bulk decoders that takes them all,
    or None where none does (some row needs a closer look)."""
    block = RowBlock(piece)
    for decoder in KINDS[tag].blocks:
        table = decoder(block, form)
        if table is not None:
            return table
    return None


def decode_list(tag: str, pieces: Sequence[RowPiece], check: RowCheck, *, counters_on: bool) -> Table:
    """The table of a ``tag`` list decoded on its own: chunk by chunk (in two processes from
    ``tuning.SPLIT_AT`` bytes on), each chunk by its bulk decoders or else row by row."""
    kind = KINDS[tag]
    form = form_of(tag, check, counters_on)
    pieces = from_file(pieces, check.source)
    total = sum(p.stop - p.start for p in pieces)

    def fast(piece: RowPiece) -> Table | None:
        return decode_block(tag, piece, form)

    if kind.placed_in_two and len(pieces) == 1 and _in_two(pieces[0]):
        from rtglint.parse.rows import chunks_in_two

        placed = chunks_in_two.placed_in_two(pieces[0], form, check, fast, vectors.rows_one_by_one)
        if placed is not None:
            return placed
    first: Table | None = None
    merge: Merge | None = None
    done = 0
    for piece, decoded, size in _decoded(pieces, fast):
        done += size
        part = decoded if decoded is not None else kind.one_by_one([piece], form, check)
        if first is None:
            first = part
            continue
        if merge is None:
            merge = kind.merge()
            merge.add(first, total / done)
        merge.add(part, total / done)
    if first is None:
        return kind.empty(form)
    if merge is None:
        return first
    del first
    table = merge.result()
    if total >= tuning.SPLIT_AT:  # once per big list: a trim costs a pass over the heap
        trim_heap()
    return table


def _in_two(piece: RowPiece) -> bool:
    """Whether a piece's chunks are shared with a child: a range of a file's bytes of
    ``tuning.SPLIT_AT`` bytes or more, where a child may be forked."""
    return (piece.data is not None and piece.end >= 0 and piece.stop - piece.start >= tuning.SPLIT_AT
            and forking.usable())


def _decoded(pieces: Sequence[RowPiece], fast: Callable[[RowPiece], Table | None]
             ) -> Iterator[tuple[RowPiece, Table | None, int]]:
    """Each chunk of the pieces with its bulk decoding (None: the chunk needs the row-by-row
    path, or is a skipped row) and its size."""
    for piece in pieces:
        if _in_two(piece):
            from rtglint.parse.rows import chunks_in_two

            yield from chunks_in_two.decoded_in_two(piece, fast)
            continue
        small = piece.stop - piece.start < tuning.SMALL  # (not a small last chunk of a big piece: it
        for chunk in chunks([piece]):  # would make the list's values float64, as the row-by-row path keeps them)
            yield chunk, None if chunk.bad or small else fast(chunk), chunk.stop - chunk.start


def _decode_waiting(waiting: Waiting, check: RowCheck | None = None) -> Table:
    return decode_list(waiting.tag, waiting.pieces, check or waiting.check, counters_on=waiting.form.counters_on)


class DocumentLists:
    """The row lists of one document, each sent on its route as the builder hands it over;
    :meth:`decode` fills the tables of those that wait."""

    def __init__(self) -> None:
        self.gathered = GatheredLists()
        self.shared: list[Waiting] = []  # the lists neither small nor big
        # the forms of the lists so far, by tag, counter flag and dtype (one each for 10^5 lists)
        self._forms: dict[tuple[str, bool, type[np.floating]], RowForm] = {}

    @property
    def joined(self) -> dict[str, list[tuple[Table, list[Waiting], np.ndarray]]]:
        """The tables of small lists decoded together, per kind (vertex … polygon): each
        joined table, its lists and the first row of each."""
        return self.gathered.joined

    def add(self, tag: str, pieces: Sequence[RowPiece], check: RowCheck, counters_on: bool, owner: int) -> Waiting:
        """A ``tag`` list of object ``owner``; its ``table`` is there after :meth:`decode`."""
        if gatherable(pieces, check.source):
            piece = pieces[0]
            dtype = np.float64 if piece.stop - piece.start < tuning.SMALL else check.value_dtype  # (as alone)
            key = (tag, counters_on, dtype)
            form = self._forms.get(key) or self._forms.setdefault(key, form_of(tag, check, counters_on, dtype))
            waiting = Waiting(tag, pieces, form, check, owner)
            self.gathered.add(key, waiting)
            return waiting
        key = (tag, counters_on, check.value_dtype)
        form = self._forms.get(key) or self._forms.setdefault(key, form_of(tag, check, counters_on))
        waiting = Waiting(tag, pieces, form, check, owner, size_in_file(pieces, check.source))
        if waiting.size >= tuning.SPLIT_AT:  # big enough to be split on its own: decoded now
            waiting.table = _decode_waiting(waiting)
        else:
            self.shared.append(waiting)
        return waiting

    def decode(self) -> None:
        self.gathered.decode(decode_block, _decode_waiting)
        lists = self.shared
        if len(lists) >= 2 and sum(w.size for w in lists) >= tuning.SHARE_AT and forking.usable():
            from rtglint.parse.rows import lists_in_two

            lists_in_two.decode_lists(lists, _decode_waiting)
            return
        for waiting in lists:
            waiting.table = _decode_waiting(waiting)
