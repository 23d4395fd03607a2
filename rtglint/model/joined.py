"""The row tables of many objects taken together, for checks that look at one row at a time.

A check vectorised over one object's rows costs a few numpy calls per object, whatever its
size: over 10^5 objects of one polygon each that is most of the time of the whole lint. The
batches here hand such a check the rows of many objects at once: the objects that have a
list of that kind, in order, an object with many rows alone (its own table, not copied) and
runs of small ones joined into one table of at most :data:`BATCH_ROWS` rows. A check
computes its mask over the batch and asks :meth:`Batch.locate` which object, and which row
of it, each flagged batch row is. The tables the builder decoded in one go are batches as
they are; other joined tables are made once per document; both are kept in
``Document.derived`` for every check that asks. Batches are in no particular order of
objects; an object's rows of one kind are always in one batch.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from typing import Generic, TypeVar

import numpy as np

from rtglint.model.document import Document, ObjectSection
from rtglint.model.rows import IndexGroup, PolygonList, RowTable
from rtglint.support.records import record

ALONE_ROWS = 256  # an object with at least this many rows is a batch of its own (no copy)
BATCH_ROWS = 1 << 16  # small objects are joined up to this many rows

T = TypeVar("T", RowTable, PolygonList)


@record
class Batch(Generic[T]):
    """``rows`` holds the rows of ``objects``, object after object; ``starts[k]`` is the
    first row of ``objects[k]`` (and ``starts[-1]`` the number of rows)."""

    rows: T
    objects: tuple[ObjectSection, ...]
    starts: np.ndarray

    def locate(self, rows: np.ndarray) -> Iterator[tuple[ObjectSection, int, int]]:
        """For each batch row in ``rows`` (ascending): its object, its row in that object's
        list, and the batch row itself."""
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
        """For each batch row, its row in its object's list."""
        sizes = self.starts[1:] - self.starts[:-1]
        return np.arange(int(self.starts[-1]), dtype=np.int64) - np.repeat(self.starts[:-1], sizes)

    def per_row(self, values: Sequence[int]) -> np.ndarray:
        """One value per object (in ``objects`` order) spread to each of its batch rows."""
        return np.repeat(np.asarray(values, dtype=np.int64), self.starts[1:] - self.starts[:-1])

    def per_entry(self, group: IndexGroup, values: Sequence[int]) -> np.ndarray:
        """One value per object spread to each index of ``group`` (this batch's polygons'
        ``v``, ``n`` or ``t`` group). A batch of one object gets a read-only broadcast of
        its value: a big object costs no array the size of its indices."""
        if len(self.objects) == 1:
            return np.broadcast_to(np.int64(values[0]), group.index.shape)
        return self.per_row(values)[group.rows_of_entries()]

    def first_per_object(self, mask: np.ndarray) -> Iterator[tuple[ObjectSection, int, int, int]]:
        """For each object with a True row in ``mask`` (one bool per batch row): the object,
        its first such row, that row in the batch, and how many other rows of it are True."""
        rows = mask.nonzero()[0]
        if not rows.size:
            return
        owners = np.searchsorted(self.starts, rows, side="right") - 1
        first = np.flatnonzero(np.concatenate(([True], owners[1:] != owners[:-1])))
        counts = np.diff(np.append(first, rows.size))
        for k, count in zip(first.tolist(), counts.tolist(), strict=True):
            owner, at = int(owners[k]), int(rows[k])
            yield self.objects[owner], at - int(self.starts[owner]), at, count - 1


def _table(obj: ObjectSection, attribute: str) -> RowTable | PolygonList | None:
    if attribute == "polygon":
        return obj.polygon.rows if obj.polygon is not None else None
    listed = getattr(obj, attribute)
    return listed.rows if listed is not None else None


def row_batches(doc: Document, attribute: str) -> Sequence[Batch[RowTable]]:
    """Batches of the ``vertex``, ``color``, ``normal`` or ``texcoord`` rows of the objects
    that have a non-empty such list."""
    return _batches(doc, attribute)  # type: ignore[return-value]


def polygon_batches(doc: Document) -> Sequence[Batch[PolygonList]]:
    """Batches of the POLYGON rows of the objects that have a non-empty POLYGON list."""
    return _batches(doc, "polygon")  # type: ignore[return-value]


def _batches(doc: Document, attribute: str) -> Sequence[Batch[RowTable] | Batch[PolygonList]]:
    key = f"batches:{attribute}"
    found = doc.derived.get(key)
    if found is None:
        found = doc.derived[key] = tuple(_make(doc, attribute))
    return found  # type: ignore[return-value]


def _make(doc: Document, attribute: str) -> Iterator[Batch[RowTable] | Batch[PolygonList]]:
    # Small lists the builder decoded together are batches as they are (parse.small_lists).
    joined: Sequence[tuple[RowTable | PolygonList, tuple[ObjectSection, ...], np.ndarray]] = (
        doc.derived.get(f"joined:{attribute}", ()))  # type: ignore[assignment]
    taken: set[int] = set()
    for table, objects, starts in joined:
        taken.update(obj.index for obj in objects)
        yield Batch(table, objects, starts)  # type: ignore[arg-type]
    run: list[tuple[ObjectSection, RowTable | PolygonList]] = []
    run_rows = 0
    for obj in doc.objects:
        if obj.index in taken:
            continue
        table = _table(obj, attribute)
        if table is None or not len(table):
            continue
        size = len(table)
        if size >= ALONE_ROWS:
            if run:
                yield _joined(run)
                run, run_rows = [], 0
            yield Batch(table, (obj,), np.array([0, size], dtype=np.int64))
            continue
        if run_rows + size > BATCH_ROWS:
            yield _joined(run)
            run, run_rows = [], 0
        run.append((obj, table))
        run_rows += size
    if run:
        yield _joined(run)


def _joined(run: list[tuple[ObjectSection, RowTable | PolygonList]]) -> Batch[RowTable] | Batch[PolygonList]:
    if len(run) == 1:  # one object (every small file): its own table, no arrays to join
        obj, table = run[0]
        return Batch(table, (obj,), np.array([0, len(table)], dtype=np.int64))  # type: ignore[arg-type]
    objects = tuple(obj for obj, _ in run)
    sizes = np.fromiter((len(table) for _, table in run), dtype=np.int64, count=len(run))
    starts = np.zeros(len(run) + 1, dtype=np.int64)
    np.cumsum(sizes, out=starts[1:])
    tables = [table for _, table in run]
    if isinstance(tables[0], PolygonList):
        return Batch(join_polygons(tables), objects, starts)  # type: ignore[arg-type]
    return Batch(join_rows(tables), objects, starts)  # type: ignore[arg-type]


def join_rows(tables: Sequence[RowTable]) -> RowTable:
    """The rows of ``tables``, one after the other."""
    def cat(name: str) -> np.ndarray:
        return np.concatenate([getattr(t, name) for t in tables])

    return RowTable(values=cat("values"), widths=cat("widths"), has_counter=cat("has_counter"),
                    counters=cat("counters"), lines=cat("lines"), valid=cat("valid"))


def join_polygons(parts: Sequence[PolygonList]) -> PolygonList:
    """The polygons of ``parts``, one after the other (index groups rebased)."""
    def group(letter: str) -> IndexGroup:
        groups = [p.group(letter) for p in parts]
        offsets = np.zeros(len(groups) + 1, dtype=np.int64)  # where each part's indices go
        np.cumsum([g.index.shape[0] for g in groups], out=offsets[1:])
        polygons = [g.present.shape[0] for g in groups]
        start = np.empty(sum(polygons) + 1, dtype=np.int64)
        start[:-1] = np.concatenate([g.start[:-1] for g in groups]) + np.repeat(offsets[:-1], polygons)
        start[-1] = offsets[-1]
        return IndexGroup(index=np.concatenate([g.index for g in groups]), start=start,
                          present=np.concatenate([g.present for g in groups]))

    def cat(name: str) -> np.ndarray:
        return np.concatenate([getattr(p, name) for p in parts])

    return PolygonList(
        lines=cat("lines"), valid=cat("valid"), has_counter=cat("has_counter"), counters=cat("counters"),
        num_verts=cat("num_verts"), lead=cat("lead"), v=group("v"), n=group("n"), t=group("t"),
        has_normal=cat("has_normal"), normal=cat("normal"), has_texture=cat("has_texture"),
        texture=cat("texture"), color_tag=cat("color_tag"), color=cat("color"), tail_order=cat("tail_order"),
    )
