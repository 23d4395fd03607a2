"""Code actions: each finding's fix as a quick fix (``isPreferred`` when it is safe; an
unsafe one says so in its title), and ``source.fixAll.rtglint``: every safe fix, applied
as ``rtglint check --fix`` applies them (:func:`rtglint.fixes.passes.fix_bytes`: passes with
a lint between them, refused when it would add an error), as edits of the lines it
changed. The fixes are the findings' own :class:`~rtglint.reading.findings.Fix` edits; nothing
here decides what a fix is.

"Fix all" costs a lint per pass, so it is made once per version, and only when asked for:
a client that can resolve code actions gets it without its edit, and the edit when it
resolves it.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from lsprotocol import types

from rtglint.fixes.passes import Fixed, fix_bytes
from rtglint.reading.companions import FolderResources
from rtglint.reading.findings import Applicability
from rtglint.reading.source import Span
from rtglint.server.analysis import Analysis
from rtglint.server.diagnostics import lsp_diagnostics, lsp_range
from rtglint.server.positions import END_OF_LINE, LineMap

FIX_ALL = "source.fixAll.rtglint"
KINDS = [types.CodeActionKind.QuickFix, types.CodeActionKind.SourceFixAll, FIX_ALL]


def wanted(kind: str, only: Sequence[str] | None) -> bool:
    """Whether a client that asked for ``only`` kinds wants an action of ``kind``
    (``source.fixAll`` asks for ``source.fixAll.rtglint`` too)."""
    return not only or any(kind == asked or kind.startswith(f"{asked}.") for asked in only)


def _touches(a: types.Range, b: types.Range) -> bool:
    return ((a.start.line, a.start.character) <= (b.end.line, b.end.character)
            and (b.start.line, b.start.character) <= (a.end.line, a.end.character))


def quick_fixes(analysis: Analysis, where: types.Range) -> list[types.CodeAction]:
    """A quick fix for each fix of a finding at ``where``."""
    out = []
    uri = analysis.buffer.uri
    for diagnostic, lsp in lsp_diagnostics(analysis):
        fix = diagnostic.fix
        if fix is None or not _touches(lsp.range, where):
            continue
        unsafe = fix.applicability is Applicability.UNSAFE
        edits = [types.TextEdit(lsp_range(r), edit.content)
                 for edit, r in zip(fix.edits, analysis.lines.ranges([e.span for e in fix.edits]), strict=True)]
        out.append(types.CodeAction(
            title=f"{fix.message} ({diagnostic.code}{', unsafe fix' if unsafe else ''})",
            kind=types.CodeActionKind.QuickFix,
            diagnostics=[lsp],
            edit=types.WorkspaceEdit(changes={uri: edits}),
            is_preferred=not unsafe,
        ))
    return out


def has_safe_fix(analysis: Analysis) -> bool:
    return any(d.fix is not None and d.fix.applicability is Applicability.SAFE
               for d, _ in lsp_diagnostics(analysis))


def fixed(analysis: Analysis) -> Fixed:
    """Every safe fix of the version applied (made once per version)."""
    kept = analysis.kept
    made = kept.fixed
    if made is None:
        path = analysis.buffer.path
        resources = FolderResources(Path(path).parent) if path else None
        made = kept.fixed = fix_bytes(analysis.buffer.data, analysis.path, analysis.options,
                                      resources=resources, first=analysis.linted)
    return made


def _decoded(data: bytes) -> str:
    return data.decode("utf-8", "surrogatepass")


def fix_all_edits(analysis: Analysis, done: Fixed) -> list[types.TextEdit]:
    """The edits that turn the version's text into ``done``'s: the lines the fixes wrote
    to, each run of them replaced whole (the whole text where lines were added or removed)."""
    before = analysis.lines
    after_data = bytes(done.data)
    if done.lines is None:
        return [types.TextEdit(types.Range(types.Position(0, 0), types.Position(*before.end())),
                               _decoded(after_data))]
    runs: list[list[int]] = []
    for line in done.lines:
        if runs and line == runs[-1][1] + 1:
            runs[-1][1] = line
        else:
            runs.append([line, line])
    after = LineMap(after_data, before.encoding)
    old = before.ranges([Span(a, 1, b, END_OF_LINE) for a, b in runs])
    after.prepare(line for a, b in runs for line in (a, b))
    edits = []
    for (a, b), bounds in zip(runs, old, strict=True):
        start, end = after.byte_offset(a, 1), after.byte_offset(b, END_OF_LINE)
        edits.append(types.TextEdit(lsp_range(bounds), _decoded(after_data[start:end])))
    return edits


def fix_all_action(analysis: Analysis) -> types.CodeAction | None:
    """The ``source.fixAll.rtglint`` action of the version, without its edit (None: no safe
    fix to apply): :func:`resolve_fix_all` adds it."""
    if not has_safe_fix(analysis):
        return None
    return types.CodeAction(title="Fix all safe rtglint findings", kind=FIX_ALL,
                            data={"uri": analysis.buffer.uri, "version": analysis.version})


def resolve_fix_all(analysis: Analysis, action: types.CodeAction) -> types.CodeAction:
    """``action`` with its edit (or, when the fixes would add errors, disabled: why). It
    lints the text once per pass: the server runs it in its worker."""
    done = fixed(analysis)
    if done.refused:
        first = done.added[0]
        action.disabled = types.CodeActionDisabled(
            f"the fixes would add {len(done.added)} error(s), first {first.code} at line {first.line}")
        return action
    if not done.changed:
        action.disabled = types.CodeActionDisabled("no fix changes the text")
        return action
    action.edit = types.WorkspaceEdit(changes={analysis.buffer.uri: fix_all_edits(analysis, done)})
    return action
