"""The small lists of a document, decoded together.

A list of a few hundred rows costs more in numpy's set-up (about 0.1 ms a list) than in
its rows, and the row-by-row path costs a Python loop per row; a file of 10^5 one-polygon
objects has 2·10^5 such lists. So every list of one rows token below
``tuning.GATHER_BELOW`` bytes is gathered (:class:`GatheredLists`), and the lists of one kind
(same tag, same :class:`~rtglint.parse.rows.pieces.RowForm`) are decoded by the kind's bulk
decoders in one call over their rows joined end to end (each list's text ends at a line
end, so no row runs into the next), then cut back into one table per list (when a rule
first asks for it: ``RowCut``), each row keeping its own line. The joined tables are kept
too (``Document.derived``): the per-row rules check them as they are
(:mod:`rtglint.model.joined`). When the bulk decoders decline (some row needs a closer
look), the lists are split in halves and each half tried again; a single list they decline
is decoded on its own (the route of a list that is not small), where every bad row is
reported at its token. The result is the table each list would have got alone
(``tests/test_small_lists.py`` compares the documents).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import replace

import numpy as np

from rtglint.model.document import RowCut
from rtglint.model.rows import RowTable
from rtglint.parse.rows.pieces import RowForm, RowPiece, Table, Waiting
from rtglint.reading.source import SourceText
from rtglint.support import tuning

# (tag, joined rows, form) -> the kind's bulk decoding of them, None where they decline
DecodeJoined = Callable[[str, RowPiece, RowForm], "Table | None"]
DecodeAlone = Callable[[Waiting], Table]


def gatherable(pieces: Sequence[RowPiece], source: SourceText) -> bool:
    """A list of one rows token, small enough that decoding it alone costs mostly set-up
    (and not the stand-in of a big list left out of an elided text)."""
    if len(pieces) != 1:
        return False
    piece = pieces[0]
    return (not piece.bad and piece.stop - piece.start < tuning.GATHER_BELOW
            and (source.elided is None or not source.elided.stands_in(piece.text, piece.start, piece.stop)))


def _groups(lists: list[Waiting]) -> list[list[Waiting]]:
    """The lists in runs of at most ``tuning.JOINED`` characters each (one list at least):
    a joined block's temporaries stay a few times that size, however many lists a file has."""
    groups: list[list[Waiting]] = []
    joined = size = tuning.JOINED
    for waiting in lists:
        piece = waiting.pieces[0]
        length = piece.stop - piece.start
        if size + length > joined:
            groups.append([])
            size = 0
        groups[-1].append(waiting)
        size += length
    return groups


class GatheredLists:
    """Collects the small lists while the document is built; :meth:`decode` fills their
    tables."""

    def __init__(self) -> None:
        self.kinds: dict[object, list[Waiting]] = {}  # the lists of one tag and form, by a key of them
        # per list kind (vertex … polygon): each table decoded in one go, its lists, and the
        # first row of each
        self.joined: dict[str, list[tuple[Table, list[Waiting], np.ndarray]]] = {}

    def add(self, key: object, waiting: Waiting) -> None:
        """``waiting``, among the lists of ``key`` (one key for each tag and form)."""
        self.kinds.setdefault(key, []).append(waiting)

    def decode(self, decode_joined: DecodeJoined, decode_alone: DecodeAlone) -> None:
        for lists in self.kinds.values():
            tag, form = lists[0].tag, lists[0].form
            for group in _groups(lists):
                self._decode(tag, form, group, decode_joined, decode_alone)

    def _decode(self, tag: str, form: RowForm, lists: list[Waiting], decode_joined: DecodeJoined,
                decode_alone: DecodeAlone) -> None:
        if len(lists) == 1:
            lists[0].table = decode_alone(lists[0])
            return
        texts = [w.pieces[0].body for w in lists]
        whole = decode_joined(tag, RowPiece("".join(texts), 0), form)
        if isinstance(whole, RowTable) and whole.values.dtype != form.dtype:
            whole = None  # a value float32 cannot hold: that list alone keeps float64
        if whole is None or len(whole) == 0:
            if len(lists) <= tuning.DECLINED_ALONE:
                for waiting in lists:
                    waiting.table = decode_alone(waiting)
                return
            half = len(lists) // 2
            self._decode(tag, form, lists[:half], decode_joined, decode_alone)
            self._decode(tag, form, lists[half:], decode_joined, decode_alone)
            return
        newlines = np.fromiter((t.count("\n") for t in texts), dtype=np.int64, count=len(texts))
        first_line = np.zeros(len(texts), dtype=np.int64)  # each list's first line in the join
        np.cumsum(newlines[:-1], out=first_line[1:])
        joined_lines = whole.lines
        owner = np.searchsorted(first_line, joined_lines, side="right") - 1
        written = np.fromiter((w.pieces[0].line for w in lists), dtype=np.int64, count=len(lists))
        lines = joined_lines + (written - first_line)[owner]
        starts = np.searchsorted(owner, np.arange(len(lists) + 1))
        whole = replace(whole, lines=lines)
        self.joined.setdefault(tag.lower(), []).append((whole, lists, starts))
        bounds = starts.tolist()
        for k, waiting in enumerate(lists):
            waiting.table = RowCut(whole, bounds[k], bounds[k + 1])
