"""The mid-size lists of a document, decoded by two processes, list by list.

A file of many objects has many lists, each too small to be split on its own (a list of
``tuning.SPLIT_AT`` bytes or more is, chunk by chunk: :mod:`rtglint.parse.rows.chunks_in_two`),
yet together they are most of the file. Where they add up to enough
(:mod:`rtglint.parse.rows.routes` decides), they are shared out list by list with a forked
child (:func:`rtglint.support.forking.share`). The child decodes a list with the same
decoder, its problems collected instead of reported, and sends back the table and the
problems; this process reports them through the list's check as if it had decoded the list
itself. A list the child fails is decoded here. The tables are those each list gets alone.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from contextlib import closing
from dataclasses import replace

from rtglint.parse.rows.chunks_in_two import pack, unpack
from rtglint.parse.rows.pieces import RowCheck, Table, Waiting
from rtglint.reading.findings import Issue
from rtglint.support import forking, tuning

# a list's table, decoded where its problems go to ``check`` (None: the list's own check)
Decode = Callable[[Waiting, "RowCheck | None"], Table]


def _in_child(waiting: Waiting, decode: Decode) -> tuple[object, list[Issue]]:
    """A list decoded in the child: its table, packed, and the problems it would report."""
    issues: list[Issue] = []
    table = decode(waiting, replace(waiting.check, report=issues.append))
    return pack(table), issues


def decode_lists(lists: Sequence[Waiting], decode: Decode) -> None:
    """Fill the tables of ``lists``, shared out with a forked child."""
    room = tuning.ARENA_PER_BYTE * sum(waiting.size for waiting in lists)
    with closing(forking.share(len(lists), lambda k: _in_child(lists[k], decode), room)) as shared:
        for k, value in shared:
            waiting = lists[k]
            if value is None:
                waiting.table = decode(waiting, None)
                continue
            packed, issues = value
            waiting.table = unpack(packed)
            for issue in issues:
                waiting.check.report(issue)
