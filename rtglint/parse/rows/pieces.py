"""A list's rows as the decoders take them, what they must look like, and where a problem
is reported.

The builder hands each list over as :class:`RowPiece` objects: ranges of the parser's text
(or, for the rows an elided text left out, of the file's bytes: :func:`from_file`), which
are cut at line ends into chunks of about ``tuning.CHUNK`` bytes (:func:`chunks`). A
:class:`RowForm` says what the list's rows look like, a :class:`RowCheck` what each row must
match and where a bad one is reported; a :class:`RowBlock` is one chunk under bulk decoding.
A list not yet decoded waits as a :class:`Waiting`.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Iterator, Sequence
from functools import cache

import numpy as np

from rtglint.model.document import RowCut
from rtglint.model.rows import PolygonList, RowTable
from rtglint.parse import messages
from rtglint.reading.dialect import Dialect
from rtglint.reading.file_bytes import Buffer, count_byte, read_range
from rtglint.reading.findings import Finding, Issue
from rtglint.reading.source import SourceText, Span
from rtglint.support import tuning
from rtglint.support.records import record

Table = RowTable | PolygonList


@record
class RowPiece:
    """Rows from ``line`` on: ``text[start:end]`` (``end`` -1: to the end of ``text``), or a
    skipped row (``bad``). ``text`` may be the whole file: nothing is copied until a chunk is
    decoded. With ``data`` (a file's bytes, or one chunk of them) the rows are
    ``data[start:end]`` instead, and ``text`` is unused."""

    text: str
    line: int
    bad: bool = False
    start: int = 0
    end: int = -1
    data: Buffer | None = None

    @property
    def stop(self) -> int:
        if self.end >= 0:
            return self.end
        return len(self.text) if self.data is None else len(self.data)

    @property
    def body(self) -> str:
        if self.data is not None:
            return self.raw().decode("latin-1")
        if self.start == 0 and self.end < 0:
            return self.text
        return self.text[self.start : self.stop]

    def raw(self) -> bytes:
        """The rows as bytes (latin-1: one byte per character)."""
        if self.data is None:
            return self.body.encode("latin-1")
        if self.start == 0 and self.end < 0 and isinstance(self.data, bytes):
            return self.data
        return bytes(self.data[self.start : self.stop])


def from_file(pieces: Sequence[RowPiece], source: SourceText) -> list[RowPiece]:
    """The pieces, with those that stand for rows left out of an elided text
    (:mod:`rtglint.reading.elided`) turned into ranges of the file's bytes (claimed)."""
    elided = source.elided
    if elided is None:
        return list(pieces)
    out = []
    for piece in pieces:
        found = None if piece.bad or piece.data is not None or piece.text is not source.text \
            else elided.claim(piece.start, piece.stop)
        if found is None:
            out.append(piece)
        else:
            out.append(RowPiece("", piece.line, False, found[0], found[1], elided.data))
    return out


def size_in_file(pieces: Sequence[RowPiece], source: SourceText) -> int:
    """The bytes of a list's rows in the file (an elided text holds a stand-in for them)."""
    return sum(piece.stop - piece.start for piece in from_file(pieces, source))


def chunks(pieces: Sequence[RowPiece], size: int | None = None) -> Iterator[RowPiece]:
    """The pieces, with big ones cut at line ends into chunks of about ``size`` characters.
    A chunk of a file's bytes is copied out (and its pages dropped) as it is reached."""
    size = size or tuning.CHUNK
    for piece in pieces:
        if piece.data is not None and piece.end >= 0:  # a range of a file's bytes
            data = piece.data
            start, line, stop = piece.start, piece.line, piece.stop
            while start < stop:
                cut = data.find(b"\n", min(start + size, stop - 1), stop)
                end = stop if cut < 0 else cut + 1
                raw = read_range(data, start, end)
                yield RowPiece("", line, False, 0, -1, raw)
                line += count_byte(raw, 10)
                start = end
            continue
        if piece.bad or piece.stop - piece.start <= size:
            yield piece
            continue
        start, line, stop = piece.start, piece.line, piece.stop
        while start < stop:
            cut = piece.text.find("\n", min(start + size, stop - 1), stop)
            end = stop if cut < 0 else cut + 1
            yield RowPiece(piece.text, line, False, start, end)
            line += piece.text.count("\n", start, end)
            start = end


class RowBlock:
    """A block of rows decoded in bulk (a chunk of a list, or small lists joined): its piece,
    its bytes, and whether they hold only the bytes of a set (each set looked for once: the
    bulk decoders of a kind ask for the same sets in turn)."""

    __slots__ = ("piece", "raw", "_only")

    def __init__(self, piece: RowPiece) -> None:
        self.piece = piece
        self.raw = piece.raw()
        self._only: dict[bytes, bool] = {}

    def only(self, allowed: bytes) -> bool:
        """Whether every byte of the block is one of ``allowed``."""
        found = self._only.get(allowed)
        if found is None:
            found = self._only[allowed] = not self.raw.translate(None, allowed)
        return found


@record
class RowForm:
    """What the rows of a list look like: ``width`` values (up to ``max_width``: COLOR's
    RGBA; 0 for POLYGON rows), an index counter first where ``counters_on`` says (where a row
    does not say it itself), values kept as ``dtype``, written in ``dialect``."""

    width: int
    max_width: int
    counters_on: bool
    dtype: type[np.floating]
    dialect: Dialect


IssueSink = Callable[[Issue], None]


@record
class RowCheck:
    """What a row of one list must look like, and where to report one that does not."""

    list_tag: str  # VERTEX, NORMAL, TEXCOORD, COLOR, POLYGON
    pattern: re.Pattern[str]
    dialect: Dialect
    source: SourceText
    report: IssueSink
    exact: bool = False  # every value float64 (the Python API), not the linter's float32

    @property
    def value_dtype(self) -> type[np.floating]:
        """The dtype of the values of a bulk-decoded list of this kind."""
        return np.float64 if self.exact else _VALUE_DTYPE.get(self.list_tag, np.float64)

    def all_match(self, text: str) -> bool:
        """Whether every row of ``text`` (rows up to a line end, blank lines among them)
        matches the pattern: the row pattern repeated, matched once."""
        return _repeated(self.pattern).fullmatch(text) is not None

    def rows(self, piece: RowPiece) -> Iterator[tuple[int, list[str] | None]]:
        """(line, tokens) of each non-blank row of a block; tokens None when the row does not
        match the pattern (the problem is reported)."""
        for offset, raw in enumerate(piece.body.split("\n")):
            tokens = raw.split()
            if not tokens:
                continue
            line = piece.line + offset
            if self.pattern.fullmatch(raw.rstrip("\r") + "\n"):
                yield line, tokens
                continue
            code, index, message = messages.diagnose_row(self.list_tag, tokens, self.dialect)
            if index >= len(tokens):
                end = len(raw.rstrip(" \t\r")) + 1
                span = Span(line, end, line, end + 1)
            else:
                span = self.source.token_span(line, index)
            self.report(Issue(code, Finding(span, {"message": message, "what": message})))
            yield line, None


def invalid_number(source: SourceText, line: int, token: int, what: str) -> Issue:
    """RTG106 at token ``token`` (0-based) of ``line``."""
    return Issue("RTG106", Finding(source.token_span(line, token), {"what": what}))


# VERTEX and TEXCOORD values are kept as float32, what the format's readers store (no rule
# computes with them; a value float32 cannot hold keeps its chunk float64). NORMAL and COLOR
# rows stay float64: RTG603 and RTG607 compute with and print them.
_VALUE_DTYPE: dict[str, type[np.floating]] = {"VERTEX": np.float32, "TEXCOORD": np.float32}


@record(frozen=False)
class Waiting:
    """A row list waiting for its table: its ``tag`` (VERTEX … POLYGON), its rows, their
    form and check, the index of its object, its rows' bytes in the file (0: not counted)
    and, once decoded, its table (a :class:`~rtglint.model.document.RowCut` of a table
    decoded with other lists)."""

    tag: str
    pieces: Sequence[RowPiece]
    form: RowForm
    check: RowCheck
    owner: int
    size: int = 0
    table: Table | RowCut | None = None


@cache
def _repeated(row: re.Pattern[str]) -> re.Pattern[str]:
    """Rows of ``row`` one after the other (each ends at its line end, blank lines after it),
    and the indentation of the next tag's line."""
    return re.compile(rf"(?:{row.pattern})+[ \t]*")
