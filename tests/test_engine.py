"""The engine: stamping, selection, RTG900 for bugs, sorting, never raising."""

from __future__ import annotations

from collections.abc import Iterator

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rtglint.config.options import LintOptions
from rtglint.engine.file import lint_bytes
from rtglint.reading.dialect import Dialect
from rtglint.reading.findings import Finding
from rtglint.reading.source import SourceText, Span
from rtglint.rules import registry
from rtglint.rules.registry import Rule, Severity
from rtglint.rules.selection import Selection, SelectorError, validate

STREAM = b"0001.0: X_Rotate 1.58\n0002.0: X_Rotate 1.6\n"


def _broken(doc: object, ctx: object) -> Iterator[Finding]:
    raise ZeroDivisionError("boom")
    yield Finding(Span.point(1))  # pragma: no cover


def _flagging(doc: object, ctx: object) -> Iterator[Finding]:
    yield Finding(Span.point(2, 3), {"x": 1})
    yield Finding(Span.point(1, 5), {"x": 2})


def _install(monkeypatch: pytest.MonkeyPatch, code: str, check: object) -> None:
    fake = Rule(code=code, name=f"test-{code.lower()}", severity=Severity.WARNING,
                message="finding {x}", summary="", dialects=frozenset(Dialect), why="", bad="",
                good="", check=check, module=__name__)  # type: ignore[arg-type]
    rules = registry.all_rules() + [fake]
    monkeypatch.setattr(registry, "all_rules", lambda: rules)
    monkeypatch.setattr("rtglint.engine.file.checks_for",
                        lambda dialect: tuple(r for r in rules if r.check is not None and r.applies_to(dialect)))


def test_a_bug_in_a_rule_is_rtg900_and_other_rules_still_run(monkeypatch: pytest.MonkeyPatch) -> None:
    _install(monkeypatch, "RTG998", _broken)
    result = lint_bytes(STREAM, "s", LintOptions())
    codes = [d.code for d in result.diagnostics]
    assert "RTG900" in codes
    internal = next(d for d in result.diagnostics if d.code == "RTG900")
    assert "RTG998" in internal.message and "ZeroDivisionError" in internal.message
    assert (internal.line, internal.column) == (1, 1)


def test_debug_puts_the_traceback_into_rtg900(monkeypatch: pytest.MonkeyPatch) -> None:
    _install(monkeypatch, "RTG998", _broken)
    result = lint_bytes(STREAM, "s", LintOptions(debug=True))
    internal = next(d for d in result.diagnostics if d.code == "RTG900")
    assert "Traceback" in internal.message


def test_findings_are_stamped_and_sorted(monkeypatch: pytest.MonkeyPatch) -> None:
    _install(monkeypatch, "RTG997", _flagging)
    result = lint_bytes(STREAM, "s", LintOptions())
    mine = [d for d in result.diagnostics if d.code == "RTG997"]
    assert [(d.line, d.column) for d in mine] == [(1, 5), (2, 3)]
    assert mine[0].severity is Severity.WARNING and mine[0].message == "finding 2"
    assert mine[0].name == "test-rtg997"


def test_severity_override_and_selection(monkeypatch: pytest.MonkeyPatch) -> None:
    _install(monkeypatch, "RTG997", _flagging)
    result = lint_bytes(STREAM, "s", LintOptions(severity={"RTG997": Severity.ERROR}))
    assert {d.severity for d in result.diagnostics if d.code == "RTG997"} == {Severity.ERROR}
    ignored = lint_bytes(STREAM, "s", LintOptions(selection=Selection(ignore=("RTG99",))))
    assert not [d for d in ignored.diagnostics if d.code == "RTG997"]


@pytest.mark.parametrize("selector", ["RTG1", "RTG102", "unknown-tag", "all"])
def test_valid_selectors(selector: str) -> None:
    validate([selector])


@pytest.mark.parametrize("selector", ["R", "rtg", "RTG9999", "no-such-rule", "X1"])
def test_invalid_selectors(selector: str) -> None:
    with pytest.raises(SelectorError):
        validate([selector])


@pytest.mark.parametrize("data", [b"", b"\x00" * 10, b"\xff" * 100, b"OBJECT_START\n", b"\r\r\r",
                                  b"HEADER_TITLE x\nHEADER_VERSION 4.04\n" + b"OBJECT_START a v1\n" * 3])
def test_never_raises(data: bytes) -> None:
    for dialect in (None, *Dialect):
        result = lint_bytes(data, "x.rtg", LintOptions(dialect=dialect))
        assert all(d.code != "RTG900" for d in result.diagnostics), result.diagnostics


@pytest.mark.parametrize("seed", range(20))
def test_line_ends_are_counted(seed: int, monkeypatch: pytest.MonkeyPatch) -> None:
    """``reading._line_ends``: CRs, CRs not before an LF, and LFs, bare CRs at the very end
    included, and (0, 0, 0) for a text without CRs; counted with bytes.count and with numpy
    (from ``tuning.COUNT_WITH_NUMPY_AT`` on) alike."""
    import random

    from rtglint.reading import decode as reading

    rng = random.Random(seed)
    pieces = [rng.choice([b"ab ", b"\r\n", b"\n", b"\r", b"1.0 "]) for _ in range(rng.randint(0, 400))]
    data = b"".join(pieces) + rng.choice([b"", b"\r", b"\n", b"\r\n"])
    crs = [k for k, byte in enumerate(data) if byte == 13]  # counted byte by byte
    bare = sum(1 for k in crs if data[k + 1:k + 2] != b"\n")
    expected = (len(crs), bare, sum(1 for byte in data if byte == 10)) if crs else (0, 0, 0)
    from rtglint.support import tuning

    for numpy_from in (1 << 60, 0):
        monkeypatch.setattr(tuning, "COUNT_WITH_NUMPY_AT", numpy_from)
        assert reading._line_ends(data) == expected


@settings(max_examples=400, deadline=None, derandomize=True)
@given(line=st.from_regex(r"[ \t]{0,3}([-0-9.a-zN]{1,6}[ \t]{1,3}){0,6}[-0-9.]{0,4}[ \t\r]{0,2}", fullmatch=True),
       first=st.integers(0, 7), last=st.integers(0, 7))
def test_a_span_of_tokens_runs_from_the_one_token_to_the_other(line: str, first: int, last: int) -> None:
    """``tokens_span`` (one match of the line) is the span from ``token_span`` of the one to
    ``token_span`` of the other, each the whole line where the line has fewer tokens."""
    source = SourceText(f"HEADER_TITLE x\n{line}\n", "x.rtg")
    a, b = source.token_span(2, first), source.token_span(2, last)
    assert source.tokens_span(2, first, last) == Span(2, min(a.column, b.column), 2, max(a.end_column, b.end_column))
