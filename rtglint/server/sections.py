"""The outline's entries (:class:`Section`): what :mod:`rtglint.server.symbols` reads from a
document for the outline and the folds, and what each analysed version keeps of it
(:class:`rtglint.server.analysis.Kept`)."""

from __future__ import annotations

from lsprotocol import types

from rtglint.reading.source import Span
from rtglint.support.records import record


@record(frozen=False)
class Section:
    """One entry of the outline: its name, what it holds (``detail``), its lines
    (``first``..``last``), the span of its name, and the sections inside it."""

    name: str
    kind: types.SymbolKind
    first: int
    last: int
    selection: Span
    detail: str = ""
    children: list[Section] | None = None
