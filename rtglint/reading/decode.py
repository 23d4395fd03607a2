"""Bytes to text: what every RTG reader assumes about a file before it parses a line.

RTG is line-oriented ASCII. The text is decoded as latin-1 so that every byte stays one
character (columns stay byte columns, and nothing is lost); what is not ASCII is reported.

A big file (``tuning.ELIDE_FILES_FROM``, 3 MiB, or more), when it is plain ASCII with one
kind of line end, is decoded *elided* (:func:`elided_text`): one pass over its bytes, 1 MiB
at a time, checks them and finds its row lists, and the text the parser gets leaves out the
rows of every list that is not small (:mod:`rtglint.reading.elided`). A very big file is
read through a memory map
(:func:`rtglint.reading.file_bytes.load`): then neither a ``bytes`` copy of the file nor a
``str`` of it is made (unless no list is big enough to leave out: then the ``str`` is the
text), and the pages the pass has read are dropped again.
"""

from __future__ import annotations

import mmap
import re
from dataclasses import field
from typing import TYPE_CHECKING

from rtglint.reading.file_bytes import Buffer, drop_pages, read_range
from rtglint.reading.findings import Edit, Finding, Fix, Issue
from rtglint.reading.source import SourceText, Span
from rtglint.support import tuning
from rtglint.support.records import record

if TYPE_CHECKING:
    import numpy as np

# Control bytes that no RTG file contains. TAB, LF, CR and a DOS end-of-file mark (0x1A,
# at the very end only) are text.
_BINARY = re.compile(rb"[\x00-\x08\x0b\x0c\x0e-\x1f\x7f]")
_NON_ASCII = re.compile(rb"[\x80-\xff]")
_LINE_END = re.compile(rb"\r\n|\r|\n")
# Printable ASCII, TAB, LF and CR: a file of only these (nearly every file) needs no search.
_PLAIN = bytes([9, 10, 13, *range(0x20, 0x7F)])
_CAPITALS = bytes(range(0x41, 0x5B))
_CR_AND_CAPITALS = b"\r" + _CAPITALS
_PLAIN_BUT_CR_AND_CAPITALS = bytes(b for b in _PLAIN if b not in _CR_AND_CAPITALS)
UTF8_BOM = b"\xef\xbb\xbf"
UTF16_BOMS = (b"\xff\xfe", b"\xfe\xff")


@record(frozen=False)
class DecodedText:
    """The decoded source (None when the bytes are not text) and what reading found."""

    source: SourceText | None
    issues: list[Issue] = field(default_factory=list)


def _position(data: bytes, offset: int) -> tuple[int, int]:
    """1-based (line, column) of byte ``offset``; LF, CRLF and bare CR each end a line."""
    line = data.count(b"\n", 0, offset) + data.count(b"\r", 0, offset) - data.count(b"\r\n", 0, offset) + 1
    start = max(data.rfind(b"\n", 0, offset), data.rfind(b"\r", 0, offset)) + 1
    return line, offset - start + 1


def _escaped(raw: bytes) -> str:
    return "".join(f"\\x{b:02x}" for b in raw)


_NOT_BLANK = re.compile(rb"[^ \t]")


def decode(data: Buffer, path: str, *, elide_lists_from: int | None = None) -> DecodedText:
    """Decode ``data`` for parsing, reporting RTG002, RTG003 and RTG005 as issues. A memory
    map, ``data`` of ``tuning.ELIDE_FILES_FROM`` bytes or more, or ``elide_lists_from`` (in
    tests) asks for an elided text where the file allows one."""
    if isinstance(data, mmap.mmap) or len(data) >= tuning.ELIDE_FILES_FROM or elide_lists_from is not None:
        decoded = elided_text(data, path, elide_lists_from)
        if decoded is not None:
            return decoded
        data = data[:]  # anything unusual goes the ordinary way
    assert isinstance(data, bytes)
    issues: list[Issue] = []
    if data.startswith(UTF16_BOMS):
        finding = Finding(Span.point(1, 1, 2), {"what": "a UTF-16 byte-order mark (RTG files are ASCII)"})
        return DecodedText(None, [Issue("RTG002", finding)])
    if data.startswith(UTF8_BOM):
        issues.append(Issue("RTG003", Finding(Span.point(1, 1, 1), {
            "what": "a UTF-8 byte-order mark", "bytes": _escaped(UTF8_BOM)})))
        data = data[len(UTF8_BOM):]
    body = data[:-1] if data.endswith(b"\x1a") else data
    plain = not body.translate(None, _PLAIN)  # one pass; empty unless something is off
    binary = None if plain else _BINARY.search(body)
    if binary:
        offset = binary.start()
        line, column = _position(data, offset)
        byte = data[offset:offset + 1]
        what = "a NUL byte" if byte == b"\x00" else f"the control byte {_escaped(byte)}"
        return DecodedText(None, issues + [Issue("RTG002", Finding(Span.point(line, column), {"what": what}))])
    non_ascii = None if plain else _NON_ASCII.search(body)
    if non_ascii:
        offset = non_ascii.start()
        line, column = _position(data, offset)
        end = offset
        while end < len(body) and body[end] >= 0x80:
            end += 1
        issues.append(Issue("RTG003", Finding(Span(line, column, line, column + end - offset), {
            "what": "bytes outside ASCII", "bytes": _escaped(body[offset:end])})))
    carriage_returns, bare_crs, newlines = _line_ends(body)
    newline_issue = _newline_issue(body, carriage_returns, bare_crs, newlines)
    if newline_issue:
        issues.append(newline_issue)
    text = body.decode("latin-1")
    if bare_crs:
        # Bare CR ends a line too (old Mac files). Same length, so offsets stay valid.
        text = re.sub(r"\r(?!\n)", "\n", text)
    if not text.endswith("\n"):
        text += "\n"  # the grammar ends every line with a newline
    return DecodedText(SourceText(text, path), issues)


def _line_ends(data: bytes) -> tuple[int, int, int]:
    """The CRs of ``data``, the CRs not followed by LF, and the LFs (0 when there is no CR:
    not needed then)."""
    if len(data) < tuning.COUNT_WITH_NUMPY_AT:
        carriage_returns = data.count(b"\r")
        if not carriage_returns:
            return 0, 0, 0
        return carriage_returns, carriage_returns - data.count(b"\r\n"), data.count(b"\n")
    import numpy as np

    array = np.frombuffer(data, dtype=np.uint8)
    crs = np.flatnonzero(array == 13)
    if not crs.size:
        return 0, 0, 0
    followed = crs[crs < array.size - 1]
    crlf = int(np.count_nonzero(array[followed + 1] == 10))
    return int(crs.size), int(crs.size) - crlf, int(np.count_nonzero(array == 10))


_LINE_END_NAMES = {b"\n": "LF", b"\r\n": "CRLF", b"\r": "CR"}


def _newline_issue(data: bytes, carriage_returns: int, bare_crs: int, newlines: int) -> Issue | None:
    """RTG005 from the counts of CR, of CRs not followed by LF, and of LF, with the fix that
    ends every line as most lines end."""
    if not carriage_returns:
        return None  # LF only (or one line)
    if not bare_crs and newlines == carriage_returns:
        return None  # CRLF only
    first = _LINE_END.search(data)
    if first is None:
        return None
    crlf = carriage_returns - bare_crs
    fix = _line_end_fix(data, b"\r\n" if crlf > newlines - crlf else b"\n")
    kind = first.group()
    line = 1
    for match in _LINE_END.finditer(data):
        if match.group() != kind:
            # With bare CRs, a CR ends a line as well, so count every line end.
            description = (f"line {line} ends with {_LINE_END_NAMES[match.group()]} but the "
                           f"file's first line ends with {_LINE_END_NAMES[kind]}")
            finding = Finding(Span.point(line, 1, 1), {"description": description, "line": line}, fix=fix)
            return Issue("RTG005", finding)
        line += 1
    if kind == b"\r":
        description = "the file ends its lines with bare CR (old Mac OS); RTG readers split lines on LF"
        return Issue("RTG005", Finding(Span.point(1, 1, 1), {"description": description, "line": 1}, fix=fix))
    return None


def _line_end_fix(data: bytes, wanted: bytes) -> Fix:
    """The edits that end every line of ``data`` with ``wanted`` (LF or CRLF): one per line
    end that differs, found with a few array operations (a Python step per edit only)."""
    import numpy as np

    array = np.frombuffer(data, dtype=np.uint8)
    crs = np.flatnonzero(array == 13)
    lfs = np.flatnonzero(array == 10)
    pairs = crs[(crs + 1 < array.size) & (array[np.minimum(crs + 1, array.size - 1)] == 10)]
    bare = np.setdiff1d(crs, pairs, assume_unique=True)
    alone = np.setdiff1d(lfs, pairs + 1, assume_unique=True)
    # every line end: where it starts, how long it is, and whether it is already `wanted`
    starts = np.concatenate((pairs, bare, alone))
    lengths = np.concatenate((np.full(pairs.size, 2), np.ones(bare.size + alone.size, np.int64)))
    kept = np.zeros(starts.size, dtype=bool)
    kept[: pairs.size] = wanted == b"\r\n"
    kept[pairs.size + bare.size :] = wanted == b"\n"
    order = np.argsort(starts, kind="stable")
    starts, lengths, kept = starts[order], lengths[order], kept[order]
    line_starts = np.concatenate(([0], starts[:-1] + lengths[:-1]))
    changed = np.flatnonzero(~kept)
    text = wanted.decode("latin-1")
    edits = [Edit(Span(k + 1, column, k + 2, 1), text)
             for k, column in zip(changed.tolist(), (starts[changed] - line_starts[changed] + 1).tolist(),
                                  strict=True)]
    return Fix.safe(f"end every line with {_LINE_END_NAMES[wanted]}", edits)


def elided_text(data: Buffer, path: str, elide_lists_from: int | None = None) -> DecodedText | None:
    """The elided text of ``data`` (its whole text where no list of ``elide_lists_from``
    bytes, else ``tuning.ELIDE_LISTS_FROM``, is worth leaving out), or None when the file is
    not plain ASCII ending in a newline with LF or CRLF line ends only: such a file is
    decoded the ordinary way, which reports what is unusual about it."""
    elide_lists_from = elide_lists_from or tuning.ELIDE_LISTS_FROM
    size = len(data)
    if size == 0 or data[size - 1:size] != b"\n" or data[:3] == UTF8_BOM or data[:2] in UTF16_BOMS:
        return None
    import numpy as np  # big files only: a small run never imports it here

    from rtglint.reading.elided import ElidedLists, rows_to_elide

    passes = _passes(data, size)
    if passes is None:
        return None  # control bytes or bytes outside ASCII: reported the ordinary way
    line = 1 + sum(part.lines for part in passes)
    carriage_returns = sum(part.carriage_returns for part in passes)
    crlf = sum(part.crlf for part in passes)
    if carriage_returns and (carriage_returns != crlf or crlf != line - 1):
        return None  # bare CR or mixed line ends: RTG005 the ordinary way
    # Lines that start with an upper-case letter (tags) and are followed by elide_lists_from
    # bytes or more before the next such line: (offset, line number, next offset, its line).
    tags = np.concatenate([part.tags for part in passes])
    big = np.flatnonzero(tags[1:, 0] - tags[:-1, 0] >= elide_lists_from)
    gaps = [np.concatenate((tags[big], tags[big + 1]), axis=1)]
    if tags.shape[0] and size - int(tags[-1, 0]) >= elide_lists_from:  # the last tag's list runs to the end
        gaps.append(np.array([[tags[-1, 0], tags[-1, 1], size, line]], dtype=np.int64))
    rows = rows_to_elide(data, np.concatenate(gaps), elide_lists_from)
    if not rows:
        # No list worth leaving out (a file of many small objects): the whole text, which
        # the pass has found plain, with one kind of line end and a last newline: what the
        # ordinary way would decode, without its second look at every byte.
        text = str(data, "latin-1")
        drop_pages(data, 0, size)
        return DecodedText(SourceText(text, path), [])
    text, elided = ElidedLists.elide(data, rows, [(part.first_line, part.checkpoints) for part in passes])
    return DecodedText(SourceText(text, path, elided=elided), [])


@record(frozen=False)
class _Pass:
    """What the reading pass found in a range of a file's bytes that starts a line: the tag
    lines (offset and line number of each), the start of every ``CHECKPOINT``-th line
    of the file, the CRs, the CRs followed by LF, and the newlines."""

    tags: np.ndarray
    checkpoints: np.ndarray
    carriage_returns: int
    crlf: int
    lines: int
    first_line: int  # the number of the range's first line (its checkpoints count from it)

    def after(self, lines: int) -> _Pass:
        """The same pass, for a range that starts ``lines`` lines further on."""
        tags = self.tags.copy()
        tags[:, 1] += lines
        return _Pass(tags, self.checkpoints, self.carriage_returns, self.crlf, self.lines,
                     self.first_line + lines)


def _passes(data: Buffer, size: int) -> list[_Pass] | None:
    """The reading pass over the whole file (None: a byte that is not plain text). A big
    file's second half is read by a forked child (:mod:`rtglint.support.forking`) meanwhile, its
    lines numbered from 1 (it cannot know how many lines the first half holds) and moved
    on here; if the child fails, this process reads that half as well."""
    from rtglint.support import forking

    half = data.find(b"\n", size // 2) + 1 if size >= tuning.SPLIT_PASS_AT else 0
    if not 0 < half < size:
        whole = _pass(data, 0, size, 1)
        return None if whole is None else [whole]
    with forking.Forked(lambda: _pass(data, half, size, 1) or False) as child:
        first = _pass(data, 0, half, 1)
        if first is None:
            return None
        second = child.result()
    if second is None:  # the child failed
        second = _pass(data, half, size, 1)
    return [first, second.after(first.lines)] if second else None


def _pass(data: Buffer, start: int, stop: int, line: int) -> _Pass | None:
    """The reading pass over ``data[start:stop]`` (line ``line`` starts at ``start``; the
    range ends with a newline), ``tuning.PASS_CHUNK`` bytes at a time."""
    import numpy as np

    checkpoint, chunk = tuning.CHECKPOINT, tuning.PASS_CHUNK

    tags: list[np.ndarray] = [np.zeros((0, 2), dtype=np.int64)]
    checkpoints: list[np.ndarray] = []
    carriage_returns = crlf = 0
    first_line = line
    position = start
    while position < stop:
        end = data.find(b"\n", min(position + chunk, stop) - 1) + 1
        raw = read_range(data, position, end)
        left = raw.translate(None, _PLAIN_BUT_CR_AND_CAPITALS)  # CRs, capitals, what is not plain
        if left and left.translate(None, _CR_AND_CAPITALS):
            return None
        crs = left.count(b"\r") if left else 0
        array = np.frombuffer(raw, dtype=np.uint8)
        starts = np.flatnonzero(array == 10)
        if crs:
            carriage_returns += crs
            # (a newline at the chunk's start looks at the chunk's last byte, a newline too)
            crlf += int(np.count_nonzero(array[starts - 1] == 13))
        starts[1:] = starts[:-1] + 1  # the chunk ends with a newline: one start per newline
        starts[0] = 0
        checkpoints.append(starts[(1 - line) % checkpoint :: checkpoint] + position)
        if len(left) > crs:  # only lines that hold a capital can start with one
            letters = np.flatnonzero(array > 64)
            capitals = letters[array[letters] <= 90]  # A-Z
            candidates = np.unique(np.searchsorted(starts, capitals, side="right") - 1)
            upper = candidates[_upper_first(raw, array, starts[candidates])]
            tags.append(np.stack((starts[upper] + position, upper + line), axis=1))
        line += starts.size
        position = end
    return _Pass(np.concatenate(tags), np.concatenate(checkpoints) if checkpoints else np.zeros(0, np.int64),
                 carriage_returns, crlf, line - first_line, first_line)


def _upper_first(raw: bytes, array: np.ndarray, starts: np.ndarray) -> np.ndarray:
    """For each line start, whether the line's first byte after blanks is A-Z."""
    import numpy as np

    at = starts.copy()
    first = array[at]
    blank = np.flatnonzero((first == 32) | (first == 9))
    for _ in range(16):  # indentation is a few blanks; a longer run is searched below
        if not blank.size:
            break
        at[blank] += 1
        first[blank] = array[at[blank]]
        blank = blank[(first[blank] == 32) | (first[blank] == 9)]
    for k in blank.tolist():
        found = _NOT_BLANK.search(raw, int(at[k]))
        first[k] = raw[found.start()] if found else 10
    return (first >= 65) & (first <= 90)
