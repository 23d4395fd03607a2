"""The row tables of many objects taken together, for checks that look at one row at a time.

A check vectorised over one object's rows costs a few numpy calls per object, whatever its
size: over 10^5 objects of one polygon each that is most of the time of the whole lint. The
joined tables made here (:class:`~rtglint.model.document.Joined`) hand such a check the
rows of many objects at once: the objects that have a list of that kind, in order, an
object with many rows alone (its own table, not copied) and runs of small ones joined into
one table of at most :data:`~rtglint.support.tuning.JOINED_ROWS` rows. A check computes its mask over a joined table
and asks :meth:`~rtglint.model.document.Joined.locate` which object, and which row of it,
each flagged joined row is. The tables the builder decoded in one go
(``Document.decoded_together``) are joined tables as they are; the others are made once per
document; all are kept in ``Document.derived`` for every check that asks. Joined tables are
in no particular order of objects; an object's rows of one kind are always in one joined
table.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from typing import Any

import numpy as np

from rtglint.model.document import Document, Joined, ObjectSection
from rtglint.model.rows import IndexGroup, PolygonList, RowTable
from rtglint.support.tuning import ALONE_ROWS, JOINED_ROWS


def _table(obj: ObjectSection, attribute: str) -> RowTable | PolygonList | None:
    if attribute == "polygon":
        return obj.polygon.rows if obj.polygon is not None else None
    listed = getattr(obj, attribute)
    return listed.rows if listed is not None else None


def joined_rows(doc: Document, attribute: str) -> tuple[Joined[RowTable], ...]:
    """Joined tables of the ``vertex``, ``color``, ``normal`` or ``texcoord`` rows of the
    objects that have a non-empty such list."""
    made = doc.derived.joined_rows
    found = made.get(attribute)
    if found is None:
        found = made[attribute] = tuple(_make(doc, attribute))
    return found


def joined_polygons(doc: Document) -> tuple[Joined[PolygonList], ...]:
    """Joined tables of the POLYGON rows of the objects that have a non-empty POLYGON list."""
    derived = doc.derived
    found = derived.joined_polygons
    if found is None:
        found = derived.joined_polygons = tuple(_make(doc, "polygon"))
    return found


def _make(doc: Document, attribute: str) -> Iterator[Joined[Any]]:
    taken: set[int] = set()
    for together in doc.decoded_together.get(attribute, ()):
        taken.update(obj.index for obj in together.objects)
        yield together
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
            yield Joined(table, (obj,), np.array([0, size], dtype=np.int64))
            continue
        if run_rows + size > JOINED_ROWS:
            yield _joined(run)
            run, run_rows = [], 0
        run.append((obj, table))
        run_rows += size
    if run:
        yield _joined(run)


def _joined(run: list[tuple[ObjectSection, RowTable | PolygonList]]) -> Joined[Any]:
    if len(run) == 1:  # one object (every small file): its own table, no arrays to join
        obj, table = run[0]
        return Joined(table, (obj,), np.array([0, len(table)], dtype=np.int64))
    objects = tuple(obj for obj, _ in run)
    sizes = np.fromiter((len(table) for _, table in run), dtype=np.int64, count=len(run))
    starts = np.zeros(len(run) + 1, dtype=np.int64)
    np.cumsum(sizes, out=starts[1:])
    tables = [table for _, table in run]
    if isinstance(tables[0], PolygonList):
        return Joined(join_polygons(tables), objects, starts)  # type: ignore[arg-type]
    return Joined(join_rows(tables), objects, starts)  # type: ignore[arg-type]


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
