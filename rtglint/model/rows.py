"""Bulk rows: a numeric list or a POLYGON list decoded into arrays, one array per column.

A row's line is stored per row (blank lines may sit between rows). Rows that did not parse
(RTG101/RTG106 reported) stay in place as invalid rows so that indices keep their meaning.
Token positions inside a row are not stored: rules ask :meth:`PolygonList.token_index` and the
source text for a column only when they report something.
"""

from __future__ import annotations

import numpy as np

from rtglint.support.records import record

NO_NUM_VERTS = int(np.iinfo(np.int64).min)  # PolygonList.num_verts where none was written


@record(eq=False)
class RowTable:
    """Rows of VERTEX, NORMAL, TEXCOORD or COLOR.

    ``values`` is ``(n, width)`` float64 (NaN where a row is invalid or shorter);
    ``widths`` the number of values each row had; ``has_counter`` whether a leading index
    counter was written, ``counters`` its value (0 where absent).
    """

    values: np.ndarray
    widths: np.ndarray
    has_counter: np.ndarray
    counters: np.ndarray
    lines: np.ndarray
    valid: np.ndarray

    def __len__(self) -> int:
        return int(self.lines.shape[0])

    @classmethod
    def empty(cls, width: int) -> RowTable:
        return cls(
            values=np.zeros((0, width)),
            widths=np.zeros(0, np.int8),
            has_counter=np.zeros(0, bool),
            counters=np.zeros(0, np.int64),
            lines=np.zeros(0, np.int64),
            valid=np.zeros(0, bool),
        )

    def value_token(self, row: int, k: int) -> int:
        """Token index (0-based, within the row's line) of value ``k`` of ``row``."""
        return int(self.has_counter[row]) + k

    def part(self, start: int, stop: int) -> RowTable:
        """Rows ``start:stop`` as a table of their own (views, no copy)."""
        return RowTable(values=self.values[start:stop], widths=self.widths[start:stop],
                        has_counter=self.has_counter[start:stop], counters=self.counters[start:stop],
                        lines=self.lines[start:stop], valid=self.valid[start:stop])


def unsigned(index: np.ndarray) -> np.ndarray:
    """``index`` (signed integers) read as unsigned ones of the same size, without a copy:
    a negative index is then above any row count, so ``unsigned(index) < rows`` is the one
    comparison that says ``0 <= index < rows``."""
    return index.view(f"u{index.dtype.itemsize}")


@record(eq=False)
class IndexGroup:
    """One of a polygon's index groups (``v``, ``n`` or ``t``) for every polygon, in CSR form:
    polygon ``i`` has ``index[start[i]:start[i+1]]``; ``present[i]`` says it wrote the group."""

    index: np.ndarray
    start: np.ndarray
    present: np.ndarray

    def lengths(self) -> np.ndarray:
        start = self.start
        return start[1:] - start[:-1]  # np.diff's own arithmetic, without its checks

    def of(self, row: int) -> np.ndarray:
        return self.index[self.start[row] : self.start[row + 1]]

    def rows_of_entries(self) -> np.ndarray:
        """For each flat entry, the polygon it belongs to."""
        return np.repeat(np.arange(len(self.present)), self.lengths())

    def part(self, start: int, stop: int) -> IndexGroup:
        """The group of polygons ``start:stop`` alone (offsets from 0 again)."""
        offsets = self.start[start : stop + 1]
        first = int(offsets[0])
        return IndexGroup(index=self.index[first : int(offsets[-1])], start=offsets - first,
                          present=self.present[start:stop])


@record(eq=False)
class PolygonList:
    """The rows of one POLYGON list.

    Per polygon: ``lines``, ``valid``, ``has_counter``/``counters``, ``num_verts``
    (:data:`NO_NUM_VERTS` where not written; a written value may be negative), ``lead`` (how many integers stood before ``v``), the ``v``/``n``/``t``
    groups, the ``N`` polygon normal, and the rtg18 tails ``T k`` and ``C``/``RGB r g b``
    (``color_tag`` 0 none, 1 ``C``, 2 ``RGB``).
    """

    lines: np.ndarray
    valid: np.ndarray
    has_counter: np.ndarray
    counters: np.ndarray
    num_verts: np.ndarray
    lead: np.ndarray
    v: IndexGroup
    n: IndexGroup
    t: IndexGroup
    has_normal: np.ndarray
    normal: np.ndarray
    has_texture: np.ndarray
    texture: np.ndarray
    color_tag: np.ndarray
    color: np.ndarray
    tail_order: np.ndarray  # 0: as documented; 1: colour written before T

    def __len__(self) -> int:
        return int(self.lines.shape[0])

    def group(self, letter: str) -> IndexGroup:
        return {"v": self.v, "n": self.n, "t": self.t}[letter]

    def part(self, start: int, stop: int) -> PolygonList:
        """Polygons ``start:stop`` as a list of their own (views, index groups rebased)."""
        def rows(array: np.ndarray) -> np.ndarray:
            return array[start:stop]

        return PolygonList(
            lines=rows(self.lines), valid=rows(self.valid), has_counter=rows(self.has_counter),
            counters=rows(self.counters), num_verts=rows(self.num_verts), lead=rows(self.lead),
            v=self.v.part(start, stop), n=self.n.part(start, stop), t=self.t.part(start, stop),
            has_normal=rows(self.has_normal), normal=rows(self.normal), has_texture=rows(self.has_texture),
            texture=rows(self.texture), color_tag=rows(self.color_tag), color=rows(self.color),
            tail_order=rows(self.tail_order),
        )

    def parts(self, row: int) -> list[tuple[str, int, int]]:
        """The parts polygon ``row`` wrote, in the order they stand on its line: for each its
        letter (``v``, ``n``, ``t``, ``N``, ``T`` or ``C``, which stands for ``RGB`` too), the
        token index of its tag within the line and how many values follow the tag."""
        found: list[tuple[str, int, int]] = []
        position = int(self.lead[row])
        for name in ("v", "n", "t"):
            group = self.group(name)
            if group.present[row]:
                count = int(group.start[row + 1] - group.start[row])
                found.append((name, position, count))
                position += 1 + count
        if self.has_normal[row]:
            found.append(("N", position, 3))
            position += 4
        tails = []
        if self.has_texture[row]:
            tails.append(("T", 1))
        if self.color_tag[row]:
            tails.append(("C", 3))
        if self.tail_order[row]:
            tails.reverse()
        for name, count in tails:
            found.append((name, position, count))
            position += 1 + count
        return found

    def token_index(self, row: int, letter: str, k: int = -1) -> int:
        """Token index within the row's line of group ``letter``'s tag (k = -1) or its k-th
        index. ``letter`` is ``v``, ``n``, ``t``, ``N``, ``T`` or ``C``. For a part the row did
        not write: where ``N`` would stand (after the index groups), else the row's end."""
        parts = self.parts(row)
        for name, tag, _ in parts:
            if name == letter:
                return tag + 1 + k
        end = parts[-1][1] + 1 + parts[-1][2] if parts else int(self.lead[row])
        if letter == "N":
            return next((tag for name, tag, _ in parts if name in "TC"), end) + 1 + k
        return end

    def token_at(self, row: int, token: int) -> tuple[str, int] | None:
        """What token ``token`` of polygon ``row``'s line is: the letter of its part and the
        value's place in it (-1: the tag itself); None for the leading counter and vertex
        count, and past the row's end. The inverse of :meth:`token_index`."""
        for name, tag, count in self.parts(row):
            if tag <= token <= tag + count:
                return name, token - tag - 1
        return None
