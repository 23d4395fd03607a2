"""Go-to-definition: from an index to the row, material or texture entry it names
(:mod:`rtglint.server.targets`)."""

from __future__ import annotations

from lsprotocol import types

from rtglint.server.analysis import Analysis
from rtglint.server.diagnostics import lsp_range
from rtglint.server.targets import target_at


def definition(analysis: Analysis, position: types.Position) -> list[types.Location]:
    document = analysis.document
    if document is None:
        return []
    line, column = analysis.lines.rtg((position.line, position.character))
    target = target_at(document, line, column, analysis.kept)
    if target is None or target.location is None:
        return []
    return [types.Location(analysis.buffer.uri, lsp_range(analysis.lines.range(target.location)))]
