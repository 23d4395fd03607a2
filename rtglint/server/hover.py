"""Hovers: on a finding, its rule's documentation (the rule's section of docs/rules.md, as
``rtglint explain`` tells it: why it matters, a bad and a good example, how to silence it);
on an index, what it names (:mod:`rtglint.server.targets`). Both when both apply.
"""

from __future__ import annotations

from lsprotocol import types

from rtglint.rules.catalog import rule_section, rule_url
from rtglint.rules.registry import get
from rtglint.server.analysis import Analysis
from rtglint.server.diagnostics import lsp_diagnostics, lsp_range
from rtglint.server.targets import target_at


def _inside(position: types.Position, where: types.Range) -> bool:
    point = (position.line, position.character)
    return (where.start.line, where.start.character) <= point <= (where.end.line, where.end.character)


def hover(analysis: Analysis, position: types.Position) -> types.Hover | None:
    parts: list[str] = []
    spans: list[types.Range] = []
    seen: set[str] = set()
    for diagnostic, lsp in lsp_diagnostics(analysis):
        rule = get(diagnostic.code)
        if rule is None or rule.code in seen or not _inside(position, lsp.range):
            continue
        seen.add(rule.code)
        parts.append(f"**{diagnostic.code}** {diagnostic.message}\n\n" + "\n".join(rule_section(rule))
                     + f"\n\n[{rule.code} in docs/rules.md]({rule_url(rule)})")
        spans.append(lsp.range)
    document = analysis.document
    if document is not None:
        line, column = analysis.lines.rtg((position.line, position.character))
        target = target_at(document, line, column, analysis.kept)
        if target is not None:
            parts.append(target.text)
            spans.append(lsp_range(analysis.lines.range(target.span)))
    if not parts:
        return None
    return types.Hover(contents=types.MarkupContent(types.MarkupKind.Markdown, "\n\n---\n\n".join(parts)),
                       range=spans[0] if len(spans) == 1 else None)
