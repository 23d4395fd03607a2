"""Fixing one file's bytes: passes of :func:`~rtglint.fixes.edits.apply_fixes`, each on the
bytes the one before wrote and linted again, as ruff does, until no fix is left or a pass
changes nothing (at most :data:`MAX_PASSES`). Nothing here touches a file: the language
server asks :func:`fix_bytes` for a buffer's "fix all" text, and its code actions read the
edits of each diagnostic's :attr:`~rtglint.results.diagnostics.Diagnostic.fix`.

The fixed bytes are checked before they are handed back: linted with every rule (whatever
``--select`` chose), they must hold no error the original did not have, counted by code and
line (fixes never add or remove lines). If they do, the fix is refused: the original bytes
come back with ``added`` naming the new errors, and nothing counts as fixed.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Callable, Sequence
from dataclasses import replace

from rtglint.config.options import LintOptions
from rtglint.engine.file import content_digest, lint_bytes
from rtglint.fixes.edits import apply_fixes
from rtglint.reading.file_bytes import Buffer
from rtglint.reading.findings import Applicability, Fix
from rtglint.results.diagnostics import Diagnostic, FileResult
from rtglint.rules.registry import Resources, Severity
from rtglint.rules.selection import Selection
from rtglint.support.records import record

MAX_PASSES = 10  # ruff allows 100; every fix here is settled in one or two

Lint = Callable[[Buffer], FileResult]


@record
class Fixed:
    """What fixing a file's bytes gave: the bytes (the original buffer itself when nothing
    was fixed or the fix was refused), their findings (``result``, before the baseline and limits,
    with ``fixed`` set), the number of findings fixed, the passes linted, and the errors the
    fixes would have added (non-empty: refused)."""

    data: Buffer
    result: FileResult
    fixed: int
    passes: int
    changed: bool
    added: tuple[Diagnostic, ...] = ()
    lines: tuple[int, ...] | None = ()  # the lines fixes wrote to (None: lines added or removed)

    @property
    def refused(self) -> bool:
        return bool(self.added)


def wanted(fix: Fix | None, unsafe: bool) -> bool:
    """Whether ``fix`` is applied: a safe one always, an unsafe one with ``unsafe``."""
    return fix is not None and (unsafe or fix.applicability is Applicability.SAFE)


def reported(result: FileResult, options: LintOptions) -> Sequence[Diagnostic]:
    """The diagnostics of ``result`` that the report lists: without those the baseline holds
    (they were accepted as they are: not fixed)."""
    if options.baseline is None:
        return result.diagnostics
    kept, _, _ = options.baseline.split(result, options.selection.enabled_code)
    return kept


def fixes_to_apply(result: FileResult, options: LintOptions, *, unsafe: bool = False) -> list[Fix]:
    """The fixes ``--fix`` (with ``unsafe``: ``--unsafe-fixes``) applies to ``result``."""
    return [d.fix for d in reported(result, options) if d.fix is not None and wanted(d.fix, unsafe)]


def fix_bytes(
    data: Buffer | str,
    path: str = "<string>",
    options: LintOptions | None = None,
    *,
    unsafe: bool = False,
    resources: Resources | None = None,
    lint: Lint | None = None,
    first: FileResult | None = None,
) -> Fixed:
    """Fix ``data`` (a file's bytes, or its text: latin-1 characters) as ``--fix`` does under
    ``options`` (``--unsafe-fixes`` with ``unsafe``). ``lint`` lints bytes (default: the
    engine with ``options`` and ``resources``); ``first`` is the lint of ``data`` when the
    caller has it (a run has just linted the file: a big file is then linted once less).
    Never raises for any input."""
    options = options or LintOptions()
    original: Buffer = data.encode("latin-1", "replace") if isinstance(data, str) else data

    def engine(current: Buffer) -> FileResult:
        return lint_bytes(current, path, options, resources)

    lint = lint or engine
    first = result = first if first is not None else lint(original)
    current = original
    fixed = 0
    passes = 1
    lines: set[int] | None = set()
    seen = {content_digest(original)}
    while passes <= MAX_PASSES:
        fixes = fixes_to_apply(result, options, unsafe=unsafe)
        if not fixes:
            break
        applied = apply_fixes(current, fixes)
        digest = content_digest(applied.data)
        if not applied.changed or digest in seen:
            break  # nothing more to do, or fixes that undo each other
        seen.add(digest)
        current = applied.data
        fixed += len(applied.applied)
        lines = None if lines is None or applied.lines is None else lines | set(applied.lines)
        result = lint(current)
        passes += 1
    if current is original:
        return Fixed(original, first, 0, passes, False)
    added = _added_errors(original, current, first, result, options, lint is engine, path, resources)
    if added:
        return Fixed(original, first, 0, passes, False, added)
    return Fixed(current, replace(result, fixed=fixed), fixed, passes, True,
                 lines=tuple(sorted(lines)) if lines is not None else None)


def _errors(result: FileResult) -> Counter[tuple[str, int]]:
    return Counter((d.code, d.line) for d in result.diagnostics if d.severity is Severity.ERROR)


def _added_errors(original: Buffer, fixed: Buffer, before: FileResult, after: FileResult,
                  options: LintOptions, own_lint: bool, path: str, resources: Resources | None,
                  ) -> tuple[Diagnostic, ...]:
    """The errors of ``fixed`` that ``original`` did not have, under every rule."""
    if own_lint and options.selection != Selection():
        every = replace(options, selection=Selection(), baseline=None)
        before = lint_bytes(original, path, every, resources)
        after = lint_bytes(fixed, path, every, resources)
    new = _errors(after) - _errors(before)
    added = []
    for diagnostic in after.diagnostics:
        key = (diagnostic.code, diagnostic.line)
        if diagnostic.severity is Severity.ERROR and new[key] > 0:
            new[key] -= 1
            added.append(diagnostic)
    return tuple(added)
