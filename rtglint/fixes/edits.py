"""One pass of fixes over a file's bytes: find where each edit's span is, keep the fixes whose
edits overlap no fix kept before them, and write the kept edits into the bytes in one go.

Positions are those of every :class:`~rtglint.reading.source.Span`: 1-based lines and byte
columns of the text after a UTF-8 byte-order mark, where LF, CRLF and a bare CR each end a
line. Only the lines the edits name are located, by one pass over the bytes 4 MiB at a time
(a 250 MB file with a few counter fixes costs a few counts of line ends, no index of its
lines). Every byte outside the edited spans is copied as it was.

Fixes are taken in the order of their first edit (then in the order given); one whose edits
are the same as a kept fix's counts as applied with it (two findings, one repair); one that
overlaps a kept fix waits for the next pass, when the file has been linted again (as ruff
does). Two insertions at one place overlap; an insertion at the end of a replaced span does
not.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import field

from rtglint.reading.decode import UTF8_BOM
from rtglint.reading.file_bytes import Buffer, drop_pages, read_range
from rtglint.reading.findings import Fix
from rtglint.support.records import record

CHUNK = 1 << 22  # the bytes looked at at a time when lines are located


@record
class Applied:
    """What one pass did: the new bytes, and by index into the fixes given, those applied
    (``applied``, duplicates of an applied fix included), those left for the next pass
    because they overlap one applied (``deferred``), those whose spans are not in the file
    or overlap themselves (``invalid``), and those that would change nothing (``unneeded``)."""

    data: bytes
    applied: tuple[int, ...] = ()
    deferred: tuple[int, ...] = ()
    invalid: tuple[int, ...] = ()
    unneeded: tuple[int, ...] = ()
    edits: int = 0  # the edits written
    lines: tuple[int, ...] | None = ()  # the lines the edits wrote to (None: lines were added or removed)

    @property
    def changed(self) -> bool:
        return bool(self.edits)


@record(frozen=False)
class _Placed:
    """An edit located in the bytes: ``[start, end)`` to be replaced by ``content``."""

    start: int
    end: int
    content: bytes
    fix: int
    line: int  # the lines of the span
    end_line: int
    conflicts: set[int] = field(default_factory=set)


def line_starts(data: Buffer, lines: Sequence[int]) -> dict[int, int]:
    """The offset where each of ``lines`` (1-based) starts in ``data``; a line the data does
    not have is left out. The line after a last line end starts at the end of the data."""
    import numpy as np

    wanted = sorted(set(line for line in lines if line >= 1))
    found: dict[int, int] = {}
    if not wanted:
        return found
    if wanted[0] == 1:
        found[1] = len(UTF8_BOM) if data[: len(UTF8_BOM)] == UTF8_BOM else 0
    at = 0 if wanted[0] != 1 else 1  # the next wanted line not found yet
    line = 1  # the line that starts at `position`
    position = 0
    size = len(data)
    while at < len(wanted) and position < size:
        stop = data.find(b"\n", min(position + CHUNK, size) - 1) + 1 or size
        chunk = read_range(data, position, stop)
        # the lines of this chunk start after each of its line ends (a chunk ends with LF or at
        # the end of the data, so it never splits a CRLF)
        ends = chunk.count(b"\n") + chunk.count(b"\r") - chunk.count(b"\r\n")
        if wanted[at] <= line + ends:
            array = np.frombuffer(chunk, dtype=np.uint8)
            crs = np.flatnonzero(array == 13)
            bare = crs[(crs + 1 >= array.size) | (array[np.minimum(crs + 1, array.size - 1)] != 10)]
            nexts = np.union1d(np.flatnonzero(array == 10), bare) + 1  # where the next lines start
            while at < len(wanted) and wanted[at] <= line + ends:
                found[wanted[at]] = position + int(nexts[wanted[at] - line - 1])
                at += 1
        line += ends
        position = stop
    return found


def _place(data: Buffer, fixes: Sequence[Fix]) -> tuple[list[_Placed], set[int]]:
    """Every edit of ``fixes`` located, and the fixes with an edit that is not in the file."""
    lines = [line for fix in fixes for edit in fix.edits
             for line in (edit.span.line, edit.span.line + 1, edit.span.end_line, edit.span.end_line + 1)]
    starts = line_starts(data, lines)
    size = len(data)
    encoded: dict[str, bytes | None] = {}
    placed: list[_Placed] = []
    invalid: set[int] = set()

    def offset(line: int, column: int) -> int | None:
        start = starts.get(line)
        if start is None or column < 1:
            return None
        limit = starts.get(line + 1, size)  # at most the start of the next line
        return start + column - 1 if start + column - 1 <= limit else None

    for number, fix in enumerate(fixes):
        for edit in fix.edits:
            span = edit.span
            start, end = offset(span.line, span.column), offset(span.end_line, span.end_column)
            if edit.content not in encoded:  # (the edits of a fix often write the same text)
                encoded[edit.content] = _latin1(edit.content)
            content = encoded[edit.content]
            if start is None or end is None or end < start or content is None:
                invalid.add(number)
                continue
            placed.append(_Placed(start, end, content, number, span.line, span.end_line))
    return placed, invalid


def _latin1(text: str) -> bytes | None:
    try:
        return text.encode("latin-1")
    except UnicodeEncodeError:  # not a character an RTG file can hold
        return None


def _overlap(a: _Placed, b: _Placed) -> bool:
    if a.start == a.end == b.start == b.end:
        return True  # two insertions at one place: their order is unknown
    return a.start < b.end and b.start < a.end


def apply_fixes(data: Buffer, fixes: Sequence[Fix]) -> Applied:
    """One pass: the fixes that fit applied to ``data`` (see the module's docstring)."""
    if not fixes:
        return Applied(bytes(data))
    # one fix stands for those with the same edits
    first_of: dict[tuple[object, ...], int] = {}
    same_as: dict[int, int] = {}
    distinct: list[int] = []
    for number, fix in enumerate(fixes):
        key = tuple(fix.edits)
        if key in first_of:
            same_as[number] = first_of[key]
        else:
            first_of[key] = number
            distinct.append(number)
    placed, invalid = _place(data, [fixes[n] for n in distinct])
    invalid = {distinct[k] for k in invalid}
    for edit in placed:
        edit.fix = distinct[edit.fix]
    placed = [edit for edit in placed if edit.fix not in invalid]
    placed.sort(key=lambda edit: (edit.start, edit.end, edit.fix))
    # the overlaps, by a sweep over the edits in order (the active ones may still overlap)
    active: list[_Placed] = []
    for edit in placed:
        active = [a for a in active if a.end > edit.start or a.start == a.end == edit.start]
        for other in active:
            if _overlap(other, edit):
                if other.fix == edit.fix:
                    invalid.add(edit.fix)  # a fix whose own edits overlap
                else:
                    other.conflicts.add(edit.fix)
                    edit.conflicts.add(other.fix)
        active.append(edit)
    conflicts: dict[int, set[int]] = {}
    first_start: dict[int, int] = {}
    for edit in placed:
        conflicts.setdefault(edit.fix, set()).update(edit.conflicts)
        first_start.setdefault(edit.fix, edit.start)
    order = sorted((n for n in distinct if n not in invalid and n in first_start),
                   key=lambda n: (first_start[n], n))
    kept: set[int] = set()
    deferred: set[int] = set()
    for number in order:
        if conflicts[number] & kept:
            deferred.add(number)
        else:
            kept.add(number)
    written = [edit for edit in placed if edit.fix in kept]
    needed = {edit.fix for edit in written if data[edit.start:edit.end] != edit.content}
    view = memoryview(data)
    pieces: list[bytes | memoryview] = []
    position = count = 0
    lines: set[int] | None = set()
    for edit in written:
        if edit.fix in needed:
            pieces += (view[position:edit.start], edit.content)
            position = edit.end
            count += 1
            if lines is not None and _line_ends(edit.content) == edit.end_line - edit.line:
                lines.update(range(edit.line, edit.end_line + 1))
            else:
                lines = None
    pieces.append(view[position:])
    out = b"".join(pieces)
    del pieces, view  # (a memory map cannot close while a view of it is alive)
    drop_pages(data, 0, len(data))  # a memory map's pages, all read, no longer count as ours

    def with_same(numbers: set[int]) -> tuple[int, ...]:
        """``numbers`` and the fixes that have the same edits as one of them."""
        return tuple(sorted(numbers | {n for n, original in same_as.items() if original in numbers}))

    return Applied(
        data=out,
        applied=with_same(needed),
        deferred=with_same(deferred),
        invalid=with_same(invalid),
        unneeded=with_same(kept - needed),
        edits=count,
        lines=tuple(sorted(lines)) if lines is not None else None,
    )


def _line_ends(content: bytes) -> int:
    return content.count(b"\n") + content.count(b"\r") - content.count(b"\r\n")
