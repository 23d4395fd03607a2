"""The pipeline for one file and for a run: read, sniff, parse, check, stamp, select, sort.

Rules return bare :class:`Finding` records; the engine stamps each with the code, name,
severity and message of the rule that produced it (from the registry), so no rule can set
its own severity or code. A bug in a rule becomes RTG900 for that file and the other rules
and files still run.

A run (:func:`lint_paths`) takes each file's result from the result cache
(:mod:`rtglint.cache`), from worker processes (:mod:`rtglint.batch`) or from this process,
then applies the run-wide steps to all of them alike: the stream-set check, the baseline,
the limits, the order by path. How a result was obtained never shows in the report.
"""

from __future__ import annotations

import os
import stat
from collections.abc import Callable, Iterable, Iterator, Sequence
from contextlib import closing
from dataclasses import field, replace
from pathlib import Path
from typing import TYPE_CHECKING

from rtglint import __version__, forking
from rtglint.collector import collector_paused
from rtglint.diagnostics import Diagnostic, FileResult, Report
from rtglint.dialect import Dialect, Profile, sniff_dialect, sniff_profile
from rtglint.model.finding import Finding, Issue
from rtglint.reading import decode, load
from rtglint.records import record
from rtglint.registry import Resources, Rule, RuleContext, Severity, checks_for, get
from rtglint.resources import FolderResources
from rtglint.selection import Selection
from rtglint.source import Buffer, SourceText, Span

if TYPE_CHECKING:
    from rtglint.baseline import Baseline
    from rtglint.cache import ResultCache
    from rtglint.companions import Consulted
    from rtglint.model.document import Document

DEFAULT_MAX_FILE_SIZE = 2 << 30  # 2 GiB
STDIN_PATH = "-"


@record
class LintOptions:
    dialect: Dialect | None = None
    profile: Profile | None = None
    selection: Selection = field(default_factory=Selection)
    severity: dict[str, Severity] = field(default_factory=dict)  # per-code overrides
    max_file_size: int = DEFAULT_MAX_FILE_SIZE
    debug: bool = False
    baseline: Baseline | None = None  # findings it holds are dropped; stale entries: RTG901
    max_per_rule: int | None = None  # findings of one code listed per file; the rest counted


def _stamp(rule: Rule, finding: Finding, options: LintOptions) -> Diagnostic:
    return Diagnostic(
        code=rule.code,
        name=rule.name,
        severity=options.severity.get(rule.code, rule.severity),
        message=rule.render(dict(finding.args)),
        span=finding.span,
        pointer=finding.pointer,
        related=finding.related,
    )


def _engine_diagnostic(code: str, span: Span, options: LintOptions, **args: object) -> Diagnostic:
    rule = get(code)
    assert rule is not None, code
    return _stamp(rule, Finding(span, args), options)


def _internal_error(where: str, error: BaseException, options: LintOptions) -> Diagnostic:
    import traceback

    detail = "".join(traceback.format_exception_only(type(error), error)).strip()
    if options.debug:
        detail = "".join(traceback.format_exception(type(error), error, error.__traceback__))
    return _engine_diagnostic("RTG900", Span.point(1, 1), options, where=where, error=detail)


def _result(
    path: str,
    dialect: Dialect | None,
    profile: Profile | None,
    diagnostics: Iterable[Diagnostic],
    options: LintOptions,
    source_lines: dict[int, str] | None = None,
) -> FileResult:
    kept = [d for d in diagnostics if options.selection.enabled_code(d.code)]
    kept.sort(key=Diagnostic.sort_key)
    return FileResult(
        path=path,
        dialect=dialect.value if dialect else None,
        profile=profile.value if profile else None,
        diagnostics=tuple(kept),
        source_lines=source_lines or {},
    )


def lint_bytes(
    data: Buffer,
    path: str,
    options: LintOptions | None = None,
    resources: Resources | None = None,
) -> FileResult:
    """Lint one file's bytes (or its memory map: :func:`rtglint.reading.load`). Never
    raises for any input."""
    with collector_paused():
        return _lint_bytes(data, path, options, resources)


def _lint_bytes(
    data: Buffer,
    path: str,
    options: LintOptions | None,
    resources: Resources | None,
) -> FileResult:
    options = options or LintOptions()
    if len(data) > options.max_file_size:
        diagnostic = _engine_diagnostic(
            "RTG006", Span.point(1, 1), options, size=len(data), limit=options.max_file_size
        )
        return _result(path, None, None, [diagnostic], options)
    diagnostics: list[Diagnostic] = []
    dialect: Dialect | None = options.dialect
    profile: Profile | None = options.profile
    try:
        decoded = decode(data, path)
        diagnostics.extend(_stamp_issue(issue, options) for issue in decoded.issues)
        source = decoded.source
        if source is None:  # binary content: nothing to parse
            return _result(path, dialect, profile, diagnostics, options)
        if dialect is None:
            dialect = sniff_dialect(source.text)
        if dialect is None:
            diagnostics.append(_engine_diagnostic("RTG004", Span.point(1, 1, max(1, len(source.line_text(1)))), options))
            return _result(path, None, None, diagnostics, options, _excerpts(source, diagnostics))
        if profile is None:
            profile = sniff_profile(source.text, dialect)
        elif dialect is not Dialect.RTG20:
            profile = None
        from rtglint.parse.document import parse_document  # the parser is loaded on first use

        document = parse_document(source, dialect, profile)
        diagnostics.extend(_stamp_issue(issue, options) for issue in document.issues)
        context = RuleContext(dialect=dialect, profile=profile, resources=resources)
        rules = [rule for rule in checks_for(dialect) if options.selection.enabled(rule)]
        for rule, found in _checked(rules, document, context, shared=len(data) >= SHARE_RULES_AT):
            try:
                for finding in found if found is not None else _check(rule, document, context):
                    diagnostics.append(_stamp(rule, finding, options))
            except Exception as error:  # a bug in one rule must not hide the others
                diagnostics.append(_internal_error(f"rule {rule.code} ({rule.name})", error, options))
        result = _result(path, dialect, profile, diagnostics, options, _excerpts(source, diagnostics))
        if dialect is Dialect.ANIMRTG:
            from rtglint.rules.animation import summarize_stream

            result = replace(result, stream=summarize_stream(document))
        return result
    except Exception as error:  # a bug anywhere else: RTG900, and the run goes on
        diagnostics.append(_internal_error("the parser", error, options))
        return _result(path, dialect, profile, diagnostics, options)


SHARE_RULES_AT = 1 << 22  # the rules over a file of 4 MiB or more run in two processes


def _check(rule: Rule, document: Document, context: RuleContext) -> Iterator[Finding]:
    assert rule.check is not None
    return rule.check(document, context)


def _checked(rules: Sequence[Rule], document: Document, context: RuleContext, *, shared: bool
             ) -> Iterator[tuple[Rule, list[Finding] | None]]:
    """Each rule with its findings (None: run it here, as the iteration reaches it). For a
    big file the rules are shared out with a forked child (:func:`rtglint.forking.share`):
    it runs rules from the end of the list and sends their findings back; a rule that fails
    there (or every rule, where no child can be had) is run here, where its error is
    reported."""
    if not shared or len(rules) < 2:
        for rule in rules:
            yield rule, None
        return
    order = _balanced(rules)
    with closing(forking.share(len(order), lambda k: list(_check(order[k], document, context)))) as found:
        for k, findings in found:
            yield order[k], findings


# The rules that cost the most on a big file, costliest first (measured on the 1M-polygon
# Maya file: RTG601 sorts every polygon's indices, RTG603 measures every normal, ...).
_COSTLY = ("RTG601", "RTG603", "RTG605", "RTG604", "RTG208", "RTG301", "RTG405", "RTG302", "RTG303")


def _balanced(rules: Sequence[Rule]) -> list[Rule]:
    """The rules in the order two processes share them best, one from each end: the costly
    ones at the two ends, taken first, alternately, and the cheap ones in the middle, where
    the two meet (the report is sorted afterwards: the order changes nothing in it)."""
    rank = {code: k for k, code in enumerate(_COSTLY)}
    costly = sorted((rule for rule in rules if rule.code in rank), key=lambda rule: rank[rule.code])
    cheap = [rule for rule in rules if rule.code not in rank]
    return costly[0::2] + cheap + costly[1::2][::-1]


def _stamp_issue(issue: Issue, options: LintOptions) -> Diagnostic:
    rule = get(issue.code)
    assert rule is not None, issue.code
    return _stamp(rule, issue.finding, options)


def _excerpts(source: SourceText, diagnostics: Sequence[Diagnostic]) -> dict[int, str]:
    lines: dict[int, str] = {}
    for diagnostic in diagnostics:
        for line in (diagnostic.span.line, *(r.span.line for r in diagnostic.related)):
            if line not in lines:
                lines[line] = source.line_text(line)
    return lines


def _unreadable(path: str, reason: str, options: LintOptions) -> FileResult:
    diagnostic = _engine_diagnostic("RTG001", Span.point(1, 1), options, path=path, reason=reason)
    return FileResult(path=path, dialect=None, profile=None, diagnostics=(diagnostic,))


@record
class TooLarge:
    """What :func:`read_limited` returns for a file over the size limit (it is not read)."""

    size: int


def read_limited(path: str, limit: int) -> bytes | str | TooLarge:
    """The bytes of a regular file, a reason why it cannot be read, or :class:`TooLarge`."""
    try:
        info = os.stat(path)
    except FileNotFoundError:
        return "no such file"
    except OSError as error:
        return error.strerror or str(error)
    if stat.S_ISDIR(info.st_mode):
        return "it is a directory"
    if not stat.S_ISREG(info.st_mode):
        return "it is not a regular file"
    if info.st_size > limit:
        return TooLarge(info.st_size)
    try:
        with open(path, "rb") as handle:
            return load(handle, info.st_size)
    except FileNotFoundError:
        return "it vanished before it could be read"
    except OSError as error:
        return error.strerror or str(error)


def _against_baseline(result: FileResult, options: LintOptions) -> FileResult:
    """Drop the findings the baseline holds; its unmatched entries become RTG901. A file that
    could not be read or parsed has no stale entries: it was not compared."""
    baseline = options.baseline
    if baseline is None or result.unreadable:
        return result
    kept, matched, stale = baseline.split(result, options.selection.enabled_code)
    if result.dialect is None:
        stale = []
    stale_rule = get("RTG901")
    assert stale_rule is not None
    for entry in stale:
        args = {"code": entry.code, "line": entry.line}
        kept.append(_stamp(stale_rule, Finding(Span.point(1, 1), args), options))
    kept = [d for d in kept if options.selection.enabled_code(d.code)]
    kept.sort(key=Diagnostic.sort_key)
    return replace(result, diagnostics=tuple(kept), baselined=result.baselined + matched)


def _finished(result: FileResult, options: LintOptions) -> FileResult:
    """The baseline, then ``max_per_rule``: the last steps of a file's findings."""
    result = _against_baseline(result, options)
    if options.max_per_rule is not None:
        from rtglint.limits import fold_per_rule

        result = fold_per_rule(result, options.max_per_rule)
    return result


def lint_path(path: str, options: LintOptions | None = None) -> FileResult:
    """Lint one file on disk (``-`` is standard input), then apply the baseline and
    ``max_per_rule`` of ``options``."""
    options = options or LintOptions()
    return _finished(lint_file(path, options).result, options)


@record
class Linted:
    """One file's result before the run-wide steps. With ``keep``, :func:`lint_file` also
    says what the result cache needs to keep it: the digest of the bytes that were linted
    and the companion-file questions the rules asked (:mod:`rtglint.companions`). Both are
    None when the result must not be kept: standard input, a file that could not be read
    or is too large to read, and an internal error (RTG900), which may not happen again."""

    result: FileResult
    digest: bytes | None = None
    consulted: Consulted | None = None

    @property
    def keepable(self) -> bool:
        return self.digest is not None and self.consulted is not None


def lint_file(path: str, options: LintOptions, *, keep: bool = False) -> Linted:
    """Lint one file on disk (``-`` is standard input), before the baseline and limits;
    with ``keep``, say what the cache needs to keep the result."""
    if path == STDIN_PATH:
        import sys

        data = sys.stdin.buffer.read()
        return Linted(lint_bytes(data, path, options))
    content = read_limited(path, options.max_file_size)
    if isinstance(content, str):
        return Linted(_unreadable(path, content, options))
    if isinstance(content, TooLarge):
        diagnostic = _engine_diagnostic("RTG006", Span.point(1, 1), options, size=content.size,
                                        limit=options.max_file_size)
        return Linted(_result(path, None, None, [diagnostic], options))
    if not keep:
        return Linted(lint_bytes(content, path, options, FolderResources(Path(path).parent)))
    from rtglint.cache import content_digest
    from rtglint.companions import ConsultedResources

    resources = ConsultedResources(Path(path).parent)
    result = lint_bytes(content, path, options, resources)
    if any(d.code == "RTG900" for d in result.diagnostics):
        return Linted(result)
    return Linted(result, content_digest(content), resources.consulted)


def internal_error(path: str, where: str, reason: str, options: LintOptions) -> FileResult:
    """RTG900 for a file whose linting failed outside the file's own pipeline (a worker
    process that died while linting it)."""
    diagnostic = _engine_diagnostic("RTG900", Span.point(1, 1), options, where=where, error=reason)
    return _result(path, None, None, [diagnostic], options)


def _check_stream_sets(
    results: list[FileResult],
    options: LintOptions,
    options_for: Callable[[str], LintOptions] | None,
) -> list[FileResult]:
    """RTG707: the AnimRTG streams of one export (one folder, one file-name prefix) should
    cover the same frames. Checked over the run's streams, after each was linted alone."""
    summaries = {r.path: r.stream for r in results if r.stream is not None}
    if len(summaries) < 2:
        return results
    from rtglint.rules.animation import check_stream_summaries

    found: dict[str, list[Finding]] = {}
    for path, finding in check_stream_summaries(summaries):
        found.setdefault(path, []).append(finding)
    rule = get("RTG707")
    if not found or rule is None:
        return results
    out = []
    for result in results:
        findings = found.get(result.path)
        own = options_for(result.path) if options_for else options
        if findings and own.selection.enabled(rule):
            extra = [_stamp(rule, finding, own) for finding in findings]
            merged = tuple(sorted((*result.diagnostics, *extra), key=Diagnostic.sort_key))
            lines = dict(result.source_lines)
            result = replace(result, diagnostics=merged, source_lines=lines)
        out.append(result)
    return out


# What linting a file costs, in bytes of a typical file: its size plus FILE_WEIGHT (reading,
# sniffing, setting up the parse and the rules: about 2 ms, what 32 KiB take). The workers
# are started only when they would save at least POOL_MIN_SAVING of that (about 0.4 s):
# starting them (the forkserver, its imports) costs about 0.3 s.
FILE_WEIGHT = 32 << 10
POOL_MIN_SAVING = 8 << 20


def lint_paths(
    paths: Sequence[str],
    options: LintOptions | None = None,
    *,
    options_for: Callable[[str], LintOptions] | None = None,
    max_issues: int | None = None,
    jobs: int = 1,
    cache: ResultCache | None = None,
    progress: Callable[[int], None] | None = None,
) -> Report:
    """Lint files (already expanded by discovery); the report is sorted by path.

    ``options_for(path)``, when given, supplies each file's options (its configuration) in
    place of ``options``. ``max_issues`` keeps that many findings over the run, errors first
    (:func:`rtglint.limits.cap_issues`); the report counts the rest as ``truncated``.
    ``jobs`` > 1 lints in up to that many worker processes (:mod:`rtglint.batch`) when the
    run is large enough to gain from it; ``cache`` serves and keeps results
    (:mod:`rtglint.cache`); ``progress(n)`` is called as each ``n`` files are done. None of
    them changes the report: the run-wide checks, the baseline and the limits come after,
    over every file, whatever linted it."""
    options = options or LintOptions()
    resolved: dict[str, LintOptions] = {}

    def own(path: str) -> LintOptions:
        if path not in resolved:
            resolved[path] = options_for(path) if options_for else options
        return resolved[path]

    results = _lint_files([(path, own(path)) for path in paths], jobs, cache, progress)
    results = _check_stream_sets(results, options, own)
    # after the run-wide checks, so that their findings are baselined and folded too
    results = [_finished(result, own(result.path)) for result in results]
    results.sort(key=lambda result: result.path)
    truncated = 0
    if max_issues is not None:
        from rtglint.limits import cap_issues

        results, truncated = cap_issues(results, max_issues)
    return Report(files=tuple(results), tool_version=__version__, truncated=truncated)


def _lint_files(
    tasks: list[tuple[str, LintOptions]],
    jobs: int,
    cache: ResultCache | None,
    progress: Callable[[int], None] | None,
) -> list[FileResult]:
    """Each file's result, in task order: from the cache, in workers or here. A result is
    kept in the cache as soon as it is known (while the workers lint the next files)."""
    found: list[FileResult | None] = [None] * len(tasks)
    if cache is not None:
        found = cache.get_all(tasks, threads=max(1, jobs))
        if progress is not None and cache.hits:
            progress(cache.hits)
    todo = [index for index, result in enumerate(found) if result is None]
    keep = cache is not None

    def linted(position: int, outcome: Linted) -> None:
        index = todo[position]
        found[index] = outcome.result
        if cache is not None and outcome.keepable:
            cache.put(*tasks[index], outcome)
        if progress is not None:
            progress(1)

    if worth_a_pool([file_size(tasks[i][0]) for i in todo] if jobs > 1 else [], jobs):
        from rtglint.batch import lint_in_pool

        lint_in_pool([tasks[i] for i in todo], jobs, linted, keep=keep)
    else:
        for position, index in enumerate(todo):
            linted(position, lint_file(*tasks[index], keep=keep))
    return [result for result in found if result is not None]


def worth_a_pool(sizes: Sequence[int], jobs: int) -> bool:
    """Whether ``jobs`` workers would save more than they cost on files of ``sizes``: the
    work minus what is left when it is shared (at best an equal share, at worst the largest
    file alone)."""
    if jobs < 2 or len(sizes) < 2:
        return False
    weights = [size + FILE_WEIGHT for size in sizes]
    work = sum(weights)
    return work - max(max(weights), work / jobs) >= POOL_MIN_SAVING


def file_size(path: str) -> int:
    """The size of ``path``, 0 when it cannot be stat-ed."""
    try:
        return os.stat(path).st_size
    except OSError:
        return 0
