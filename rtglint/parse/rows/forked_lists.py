"""The mid-size lists of a document, decoded by two processes.

A file of many objects has many lists, each too small to be split on its own (a list of
:data:`rtglint.parse.rows.forked_chunks.SPLIT_AT` bytes or more is, chunk by chunk), yet together they
are most of the file. The builder hands every list that is not small
(:mod:`rtglint.parse.rows.small_lists`) and not big to :class:`SharedLists`. When they add up to
:data:`SHARE_AT` bytes or more they are shared out list by list with a forked child
(:func:`rtglint.support.forking.share`). The child decodes a list with the same decoder, its
problems collected instead of reported, and sends back the table and the problems; this
process reports them through the list's check as if it had decoded the list itself. A
list the child fails is decoded here. The tables are those each list gets alone.
"""

from __future__ import annotations

from collections.abc import Sequence
from contextlib import closing
from dataclasses import replace

from rtglint.model.rows import PolygonList, RowTable
from rtglint.parse.rows import forked_chunks as split
from rtglint.parse.rows.numeric import RowCheck, RowPiece, decode_rows, from_file
from rtglint.parse.rows.polygons import decode_polygons
from rtglint.reading.findings import Issue
from rtglint.support import forking
from rtglint.support.records import record

Table = RowTable | PolygonList
SHARE_AT = 1 << 22  # lists adding up to 4 MiB or more are shared with a second process


@record(frozen=False)
class Deferred:
    """One list waiting for its table (``width`` 0: a POLYGON list)."""

    pieces: Sequence[RowPiece]
    check: RowCheck
    width: int
    max_width: int
    counters_on: bool
    size: int
    table: Table | None = None

    def decode(self, check: RowCheck | None = None) -> Table:
        check = check or self.check
        if self.width:
            return decode_rows(self.pieces, self.width, counters_on=self.counters_on, check=check,
                               max_width=self.max_width)
        return decode_polygons(self.pieces, counters_on=self.counters_on, check=check)


def size_of(pieces: Sequence[RowPiece], check: RowCheck) -> int:
    """The bytes of a list's rows in the file (an elided text holds a stand-in for them)."""
    return sum(piece.stop - piece.start for piece in from_file(pieces, check.source))


def _there(deferred: Deferred) -> tuple[object, list[Issue]]:
    """A list decoded in the child: its table, packed, and the problems it would report."""
    issues: list[Issue] = []
    table = deferred.decode(replace(deferred.check, report=issues.append))
    return split.pack(table), issues


class SharedLists:
    """Collects the mid-size lists while the document is built; :meth:`decode` fills their
    tables."""

    def __init__(self) -> None:
        self.lists: list[Deferred] = []

    def add(self, deferred: Deferred) -> None:
        self.lists.append(deferred)

    def decode(self) -> None:
        lists = self.lists
        if len(lists) < 2 or sum(d.size for d in lists) < SHARE_AT:
            for deferred in lists:
                deferred.table = deferred.decode()
            return
        room = split.ARENA_PER_BYTE * sum(d.size for d in lists)
        with closing(forking.share(len(lists), lambda k: _there(lists[k]), room)) as shared:
            for k, value in shared:
                deferred = lists[k]
                if value is None:
                    deferred.table = deferred.decode()
                    continue
                packed, issues = value
                deferred.table = split.unpack(packed)
                for issue in issues:
                    deferred.check.report(issue)
