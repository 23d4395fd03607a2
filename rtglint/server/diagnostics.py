"""Diagnostics: a version's findings as LSP diagnostics, the same codes, severities,
messages and places as ``rtglint check`` reports for the same text.

Each diagnostic has the finding's range (:mod:`rtglint.server.positions`), its severity,
``code`` and ``codeDescription.href`` (the rule's section of docs/rules.md), the message,
``source: "rtglint"``, and the finding's related spans as ``relatedInformation``. A
configuration that cannot be used is the document's one diagnostic (``rtglint check``
stops at it too), and it is reported on the configuration file as well.
"""

from __future__ import annotations

from collections.abc import Sequence

from lsprotocol import types

from rtglint.results.diagnostics import Diagnostic
from rtglint.rules.catalog import rule_url
from rtglint.rules.registry import Severity, get
from rtglint.server.analysis import Analysis
from rtglint.server.positions import Position
from rtglint.server.settings import ConfigProblem

SOURCE = "rtglint"
SEVERITIES = {
    Severity.ERROR: types.DiagnosticSeverity.Error,
    Severity.WARNING: types.DiagnosticSeverity.Warning,
    Severity.INFO: types.DiagnosticSeverity.Information,
    Severity.HINT: types.DiagnosticSeverity.Hint,
}


def lsp_range(bounds: tuple[Position, Position]) -> types.Range:
    (line, column), (end_line, end_column) = bounds
    return types.Range(types.Position(line, column), types.Position(end_line, end_column))


def problem_diagnostic(problem: ConfigProblem, *, at: types.Range | None = None,
                       related: str | None = None) -> types.Diagnostic:
    """The diagnostic of a configuration that cannot be used: at its place in the file
    (``at`` elsewhere, with ``related``: the configuration file's URI)."""
    where = types.Range(types.Position(problem.line - 1, problem.column - 1),
                        types.Position(problem.line - 1, problem.column))
    information = None
    if related is not None:
        information = [types.DiagnosticRelatedInformation(types.Location(related, where),
                                                          "the configuration")]
    return types.Diagnostic(
        range=at or where, message=f"the configuration cannot be used: {problem.message}",
        severity=types.DiagnosticSeverity.Error, source=SOURCE,
        related_information=information)


def lsp_diagnostics(analysis: Analysis) -> list[tuple[Diagnostic, types.Diagnostic]]:
    """Each reported finding of ``analysis`` with its LSP diagnostic, in the report's order
    (made once per version)."""
    kept = analysis.kept
    made = kept.diagnostics
    if made is None:
        made = kept.diagnostics = _made(analysis)
    return made


def _made(analysis: Analysis) -> list[tuple[Diagnostic, types.Diagnostic]]:
    if analysis.excluded or analysis.problem is not None:
        return []
    found: Sequence[Diagnostic] = analysis.result.diagnostics
    uri = analysis.buffer.uri
    spans = [d.span for d in found] + [r.span for d in found for r in d.related]
    ranges = iter(analysis.lines.ranges(spans))
    own = [lsp_range(next(ranges)) for _ in found]
    out = []
    for diagnostic, where in zip(found, own, strict=True):
        rule = get(diagnostic.code)
        related = [types.DiagnosticRelatedInformation(types.Location(uri, lsp_range(next(ranges))),
                                                      r.message) for r in diagnostic.related]
        out.append((diagnostic, types.Diagnostic(
            range=where,
            message=diagnostic.message,
            severity=SEVERITIES[diagnostic.severity],
            code=diagnostic.code,
            code_description=types.CodeDescription(rule_url(rule)) if rule is not None else None,
            source=SOURCE,
            related_information=related or None,
        )))
    return out


def published(analysis: Analysis, config_uri: str | None) -> list[types.Diagnostic]:
    """What the document's diagnostics are: its findings, or the configuration's problem
    (``config_uri``: the configuration file's URI, for the related information)."""
    if analysis.problem is not None:
        start = types.Position(0, 0)
        return [problem_diagnostic(analysis.problem, at=types.Range(start, types.Position(0, 1)),
                                   related=config_uri)]
    return [lsp for _, lsp in lsp_diagnostics(analysis)]
