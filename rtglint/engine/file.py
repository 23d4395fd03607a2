"""One file linted: read, sniff, parse, check, stamp, select, sort.

Rules return bare :class:`Finding` records; the engine stamps each with the code, name,
severity and message of the rule that produced it (from the registry), so no rule can set
its own severity or code. A bug in a rule becomes RTG900 for that file and the other rules
and files still run. A run of many files is :mod:`rtglint.engine.run`.
"""

from __future__ import annotations

import hashlib
import os
import stat
from collections.abc import Iterable, Iterator, Sequence
from dataclasses import replace
from typing import TYPE_CHECKING

from rtglint.config.options import STDIN_PATH, LintOptions
from rtglint.reading.companions import FolderResources
from rtglint.reading.decode import decode
from rtglint.reading.dialect import Dialect, Profile, sniff_dialect, sniff_profile
from rtglint.reading.file_bytes import Buffer, load, read_range
from rtglint.reading.findings import Finding, Issue
from rtglint.reading.source import SourceText, Span
from rtglint.results.diagnostics import Diagnostic, FileResult
from rtglint.rules.registry import Resources, Rule, RuleContext, checks_for, get
from rtglint.support.gc_pause import collector_paused
from rtglint.support.records import record

if TYPE_CHECKING:
    from rtglint.model.document import Document
    from rtglint.reading.companions import Consulted


def stamp(rule: Rule, finding: Finding, options: LintOptions) -> Diagnostic:
    return Diagnostic(
        code=rule.code,
        name=rule.name,
        severity=options.severity.get(rule.code, rule.severity),
        message=rule.render(finding.args),
        span=finding.span,
        pointer=finding.pointer,
        related=finding.related,
        fix=finding.fix,
    )


def _engine_diagnostic(code: str, span: Span, options: LintOptions, **args: object) -> Diagnostic:
    rule = get(code)
    assert rule is not None, code
    return stamp(rule, Finding(span, args), options)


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
    """Lint one file's bytes (or its memory map: :func:`rtglint.reading.file_bytes.load`). Never
    raises for any input."""
    with collector_paused():
        return _lint_bytes(data, path, options, resources, exact=False)[0]


def lint_document(
    data: Buffer,
    path: str,
    options: LintOptions | None = None,
    resources: Resources | None = None,
    *,
    exact: bool = True,
) -> tuple[FileResult, Document | None]:
    """:func:`lint_bytes`, and the :class:`~rtglint.model.document.Document` the rules read
    (None when nothing was parsed: unreadable, binary, no dialect, too large, an internal
    error). With ``exact`` (the Python API's reading) every row value is float64
    (:func:`rtglint.parse.builder.parse_document`); the linter's own path does not pay for
    it. Never raises for any input."""
    with collector_paused():
        return _lint_bytes(data, path, options, resources, exact=exact)


def _lint_bytes(
    data: Buffer,
    path: str,
    options: LintOptions | None,
    resources: Resources | None,
    *,
    exact: bool,
) -> tuple[FileResult, Document | None]:
    options = options or LintOptions()
    if len(data) > options.max_file_size:
        diagnostic = _engine_diagnostic(
            "RTG006", Span.point(1, 1), options, size=len(data), limit=options.max_file_size
        )
        return _result(path, None, None, [diagnostic], options), None
    diagnostics: list[Diagnostic] = []
    dialect: Dialect | None = options.dialect
    profile: Profile | None = options.profile
    try:
        decoded = decode(data, path)
        diagnostics.extend(_stamp_issue(issue, options) for issue in decoded.issues)
        source = decoded.source
        if source is None:  # binary content: nothing to parse
            return _result(path, dialect, profile, diagnostics, options), None
        if dialect is None:
            dialect = sniff_dialect(source.text)
        if dialect is None:
            diagnostics.append(_engine_diagnostic("RTG004", Span.point(1, 1, max(1, len(source.line_text(1)))), options))
            return _result(path, None, None, diagnostics, options, _excerpts(source, diagnostics)), None
        if profile is None:
            profile = sniff_profile(source.text, dialect)
        elif dialect is not Dialect.RTG20:
            profile = None
        from rtglint.parse.builder import parse_document  # the parser is loaded on first use

        # the linter's own call is unchanged; only the Python API asks for exact values
        document = (parse_document(source, dialect, profile, exact=True) if exact
                    else parse_document(source, dialect, profile))
        diagnostics.extend(_stamp_issue(issue, options) for issue in document.issues)
        context = RuleContext(dialect=dialect, profile=profile, resources=resources)
        rules = options.selection.enabled_rules(checks_for(dialect))
        for rule in rules:
            try:
                for finding in _check(rule, document, context):
                    diagnostics.append(stamp(rule, finding, options))
            except Exception as error:  # a bug in one rule must not hide the others
                diagnostics.append(_internal_error(f"rule {rule.code} ({rule.name})", error, options))
        result = _result(path, dialect, profile, diagnostics, options, _excerpts(source, diagnostics))
        if dialect is Dialect.ANIMRTG:
            from rtglint.rules.animation import summarize_stream

            result = replace(result, stream=summarize_stream(document))
        return result, document
    except Exception as error:  # a bug anywhere else: RTG900, and the run goes on
        diagnostics.append(_internal_error("the parser", error, options))
        return _result(path, dialect, profile, diagnostics, options), None


def _check(rule: Rule, document: Document, context: RuleContext) -> Iterator[Finding]:
    assert rule.check is not None
    return rule.check(document, context)


def _stamp_issue(issue: Issue, options: LintOptions) -> Diagnostic:
    rule = get(issue.code)
    assert rule is not None, issue.code
    return stamp(rule, issue.finding, options)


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
        kept.append(stamp(stale_rule, Finding(Span.point(1, 1), args), options))
    kept = [d for d in kept if options.selection.enabled_code(d.code)]
    kept.sort(key=Diagnostic.sort_key)
    return replace(result, diagnostics=tuple(kept), baselined=result.baselined + matched)


def with_baseline_and_limits(result: FileResult, options: LintOptions) -> FileResult:
    """The baseline, then ``max_per_rule``: the last steps of a file's findings."""
    result = _against_baseline(result, options)
    if options.max_per_rule is not None:
        from rtglint.results.limits import fold_per_rule

        result = fold_per_rule(result, options.max_per_rule)
    return result


def lint_path(path: str, options: LintOptions | None = None) -> FileResult:
    """Lint one file on disk (``-`` is standard input), then apply the baseline and
    ``max_per_rule`` of ``options``."""
    options = options or LintOptions()
    return with_baseline_and_limits(lint_file(path, options).result, options)


@record
class Linted:
    """One file's result before the run-wide steps. With ``keep``, :func:`lint_file` also
    says what the result cache needs to keep it: the digest of the bytes that were linted
    and the companion-file questions the rules asked (:mod:`rtglint.reading.companions`). Both are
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
        return Linted(lint_bytes(read_stdin(), path, options))
    content = read_input(path, options)
    if isinstance(content, FileResult):
        return Linted(content)
    if not keep:
        return Linted(lint_bytes(content, path, options, FolderResources(_folder_of(path))))
    from rtglint.reading.companions import ConsultedResources

    resources = ConsultedResources(_folder_of(path))
    result = lint_bytes(content, path, options, resources)
    if any(d.code == "RTG900" for d in result.diagnostics):
        return Linted(result)
    return Linted(result, content_digest(content), resources.consulted)


_stdin: list[tuple[object, bytes]] = []  # (the stream read, its bytes)


def read_stdin() -> bytes:
    """The bytes of standard input, read once: whoever asks again (``--fix`` on ``-``) gets
    the same bytes (standard input replaced, as a test runner does, is read anew)."""
    import sys

    stream = sys.stdin
    if not _stdin or _stdin[0][0] is not stream:
        _stdin[:] = [(stream, stream.buffer.read())]
    return _stdin[0][1]


def _folder_of(path: str) -> str:
    """The folder of the file at ``path``, whose companion files the rules may ask about (as
    ``Path(path).parent`` names it, without making two paths for every file)."""
    return os.path.dirname(path) or "."


def read_input(path: str, options: LintOptions) -> Buffer | FileResult:
    """The bytes of the file at ``path``, or the result of a file that cannot be read
    (RTG001) or is too large to read (RTG006)."""
    content = read_limited(path, options.max_file_size)
    if isinstance(content, str):
        return _unreadable(path, content, options)
    if isinstance(content, TooLarge):
        diagnostic = _engine_diagnostic("RTG006", Span.point(1, 1), options, size=content.size,
                                        limit=options.max_file_size)
        return _result(path, None, None, [diagnostic], options)
    return content


def lint_file_document(path: str, options: LintOptions) -> tuple[FileResult, Document | None]:
    """:func:`lint_document` of the file at ``path`` (exact values, its companion files read
    from its folder): the Python API's reading of a file, before the baseline and limits."""
    content = read_input(path, options)
    if isinstance(content, FileResult):
        return content, None
    return lint_document(content, path, options, FolderResources(_folder_of(path)))


def internal_error(path: str, where: str, reason: str, options: LintOptions) -> FileResult:
    """RTG900 for a file whose linting failed outside the file's own pipeline (a worker
    process that died while linting it)."""
    diagnostic = _engine_diagnostic("RTG900", Span.point(1, 1), options, where=where, error=reason)
    return _result(path, None, None, [diagnostic], options)




def content_digest(data: Buffer) -> bytes:
    """The digest that says two files' bytes are the same: SHA-256, which CPUs of the last
    years compute in hardware (SHA extensions; OpenSSL uses them): 2.3 times faster than
    BLAKE2b on the project's machine, and the digest of every file is computed on every
    run that uses the cache. A memory-mapped big file is hashed 4 MiB at a time, each
    piece's pages released once hashed."""
    if isinstance(data, bytes):
        return hashlib.sha256(data).digest()
    digest = hashlib.sha256()
    for start in range(0, len(data), 1 << 22):
        digest.update(read_range(data, start, min(len(data), start + (1 << 22))))
    return digest.digest()


def file_size(path: str) -> int:
    """The size of ``path``, 0 when it cannot be stat-ed."""
    try:
        return os.stat(path).st_size
    except OSError:
        return 0
