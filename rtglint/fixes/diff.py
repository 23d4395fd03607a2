"""``--diff``: what a fix changes, as a unified diff (``--- path`` / ``+++ path``, three lines of
context, as ``diff -u`` and ruff write it).

Fixes keep the number of lines, and the passes note the lines their edits wrote to
(:attr:`~rtglint.fixes.passes.Fixed.lines`), so only those lines and their context are read
from the two texts (:func:`~rtglint.fixes.edits.line_starts`): the diff of a counter fixed in a
250 MB file costs no list of its lines. Where lines were added or removed, both texts are
split into lines and compared with :mod:`difflib`. Line ends are kept as they are (a line
end a fix changed shows as a changed line); a last line without one is followed by
``\\ No newline at end of file``.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence

from rtglint.fixes.edits import line_starts
from rtglint.reading.file_bytes import Buffer, read_range

CONTEXT = 3
NO_NEWLINE = "\\ No newline at end of file\n"


def unified_diff(path: str, before: Buffer, after: Buffer, lines: Sequence[int] | None = None) -> str:
    """The diff from ``before`` to ``after`` of the file ``path``; ``lines`` (when the two
    have the same number of lines) are the only lines that may differ."""
    if lines is None:
        body = _difflib(before, after)
    else:
        body = "".join(_hunks(before, after, lines))
    if not body:
        return ""
    return f"--- {path}\n+++ {path}\n{body}"


def _text(raw: bytes) -> str:
    text = raw.decode("latin-1")
    return text if text.endswith(("\n", "\r")) else text + "\n" + NO_NEWLINE


def _difflib(before: Buffer, after: Buffer) -> str:
    import difflib

    a = [line.decode("latin-1") for line in bytes(before).splitlines(keepends=True)]
    b = [line.decode("latin-1") for line in bytes(after).splitlines(keepends=True)]
    out = []
    for line in difflib.unified_diff(a, b, n=CONTEXT):
        if line.startswith(("---", "+++")):
            continue
        out.append(line if line.endswith(("\n", "\r")) else line + "\n" + NO_NEWLINE)
    return "".join(out)


def _lines(data: Buffer, numbers: Sequence[int]) -> dict[int, bytes]:
    """The bytes of each of ``numbers`` (with its line end), for those the data has."""
    wanted = sorted(set(numbers))
    starts = line_starts(data, [*wanted, *(n + 1 for n in wanted)])
    out = {}
    for number in wanted:
        start = starts.get(number)
        if start is None or start >= len(data):
            continue
        out[number] = read_range(data, start, starts.get(number + 1, len(data)))
    return out


def _hunks(before: Buffer, after: Buffer, touched: Sequence[int]) -> Iterator[str]:
    """The hunks of two texts of the same number of lines that differ only on ``touched``."""
    old, new = _lines(before, touched), _lines(after, touched)
    changed = [n for n in sorted(set(touched)) if old.get(n) != new.get(n)]
    if not changed:
        return
    groups: list[list[int]] = [[changed[0]]]
    for number in changed[1:]:
        if number - groups[-1][-1] <= 2 * CONTEXT:
            groups[-1].append(number)
        else:
            groups.append([number])
    around = [n for group in groups for n in range(group[0] - CONTEXT, group[-1] + CONTEXT + 1) if n >= 1]
    old_all, new_all = _lines(before, around), _lines(after, around)
    for group in groups:
        first = max(1, group[0] - CONTEXT)
        last = group[-1] + CONTEXT
        span = [n for n in range(first, last + 1) if n in old_all]
        lines: list[str] = []
        for number in span:
            a, b = old_all[number], new_all.get(number, b"")
            if a == b:
                lines.append(" " + _text(a))
            else:
                lines.append("-" + _text(a))
                lines.append("+" + _text(b))
        count = len(span)
        start = span[0] if span else first
        yield f"@@ -{_range(start, count)} +{_range(start, count)} @@\n"
        yield from _merged(lines)


def _range(start: int, count: int) -> str:
    return f"{start},{count}" if count != 1 else f"{start}"


def _merged(lines: list[str]) -> Iterator[str]:
    """Runs of changed lines as unified diff writes them: all the removed lines of a run,
    then all the added ones."""
    run_removed: list[str] = []
    run_added: list[str] = []
    for line in lines:
        if line.startswith("-"):
            run_removed.append(line)
        elif line.startswith("+"):
            run_added.append(line)
        else:
            yield from run_removed
            yield from run_added
            run_removed, run_added = [], []
            yield line
    yield from run_removed
    yield from run_added
