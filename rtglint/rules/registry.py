"""The one table of every code rtglint can emit.

Each code is registered once, in the module that holds its check, with its kebab-case name,
default severity, message template (named ``{placeholders}``), the dialects it applies to,
its documentation (why it matters, a bad and a good example) and, when its findings carry
a fix, how sure that fix is (``fix="safe"`` or ``"unsafe"``). ``docs/rules.md``,
``rtglint rules``, ``rtglint explain`` and SARIF ``rules[]`` are all generated from here.
"""

from __future__ import annotations

import importlib
import inspect
from collections.abc import Callable, Iterable, Mapping
from enum import StrEnum
from typing import TYPE_CHECKING, Any, Protocol

from rtglint.reading.dialect import Dialect, Profile
from rtglint.reading.findings import Applicability, Finding
from rtglint.support.records import record

if TYPE_CHECKING:
    from rtglint.model.document import Document


class Severity(StrEnum):
    ERROR = "error"
    WARNING = "warning"
    INFO = "info"
    HINT = "hint"

    @property
    def rank(self) -> int:
        """Higher is more severe."""
        return {"error": 3, "warning": 2, "info": 1, "hint": 0}[self.value]


ALL_DIALECTS: frozenset[Dialect] = frozenset(Dialect)


class BinFile(Protocol):
    """What a rule may learn about a companion ``.bin`` file (see ``rtglint.reading.companions``)."""

    status: str  # "ok", "missing", "unsafe", "not-regular", "unreadable"
    reason: str
    size: int
    header: bytes


class Resources(Protocol):
    """Companion files, offered to rules without letting them do I/O themselves."""

    def bin_file(self, name: str, header_bytes: int) -> BinFile: ...

    def texture_exists(self, path: str) -> bool | None: ...


@record
class RuleContext:
    dialect: Dialect
    profile: Profile | None
    resources: Resources | None = None
    options: dict[str, Any] | None = None

    @property
    def maya(self) -> bool:
        return self.profile is Profile.MAYA


Check = Callable[["Document", RuleContext], Iterable[Finding]]


@record
class Rule:
    code: str
    name: str
    severity: Severity
    message: str
    summary: str
    dialects: frozenset[Dialect]
    why: str
    bad: str
    good: str
    check: Check | None  # None: emitted by the engine itself (I/O, dialect, internal)
    module: str
    fix: Applicability | None = None  # the applicability of the fixes its findings carry

    @property
    def family(self) -> str:
        return self.code[:4] + "xx"

    def render(self, args: Mapping[str, object]) -> str:
        try:
            return self.message.format(**args)
        except (KeyError, IndexError, ValueError):
            return self.message

    def applies_to(self, dialect: Dialect) -> bool:
        return dialect in self.dialects


_RULES: dict[str, Rule] = {}
_BY_NAME: dict[str, Rule] = {}

# Every module that registers codes, in catalog order. Importing the registry imports them.
RULE_MODULES: tuple[str, ...] = (
    "rtglint.rules.input",
    "rtglint.rules.syntax",
    "rtglint.rules.counts",
    "rtglint.rules.references",
    "rtglint.rules.flags",
    "rtglint.rules.texture_table",
    "rtglint.rules.geometry",
    "rtglint.rules.animation",
    "rtglint.rules.portability",
    "rtglint.rules.internal",
)


def _register(rule: Rule) -> None:
    _CHECKS.clear()
    if rule.code in _RULES:
        raise ValueError(f"{rule.code} registered twice ({_RULES[rule.code].module}, {rule.module})")
    if rule.name in _BY_NAME:
        raise ValueError(f"rule name {rule.name} registered twice")
    _RULES[rule.code] = rule
    _BY_NAME[rule.name] = rule


def _make(
    code: str,
    name: str,
    severity: Severity,
    message: str,
    summary: str,
    dialects: Iterable[Dialect],
    why: str,
    bad: str,
    good: str,
    check: Check | None,
    module: str,
    fix: str | None,
) -> None:
    _register(Rule(
        code=code, name=name, severity=severity, message=message, summary=summary,
        dialects=frozenset(dialects), why=inspect.cleandoc(why), bad=inspect.cleandoc(bad),
        good=inspect.cleandoc(good), check=check, module=module,
        fix=Applicability(fix) if fix is not None else None,
    ))


def rule(
    code: str,
    name: str,
    severity: Severity,
    message: str,
    *,
    summary: str,
    bad: str,
    good: str,
    dialects: Iterable[Dialect] = ALL_DIALECTS,
    fix: str | None = None,
) -> Callable[[Check], Check]:
    """Register ``check`` as the rule for ``code``; its docstring says why the rule matters.
    ``fix`` ("safe" or "unsafe") declares that its findings carry fixes of that
    applicability (where the repair is certain: not necessarily every finding)."""

    def decorate(check: Check) -> Check:
        _make(code, name, severity, message, summary, dialects, check.__doc__ or "", bad, good,
              check, check.__module__, fix)
        return check

    return decorate


def engine_code(
    code: str,
    name: str,
    severity: Severity,
    message: str,
    *,
    summary: str,
    why: str,
    bad: str,
    good: str,
    module: str,
    dialects: Iterable[Dialect] = ALL_DIALECTS,
    fix: str | None = None,
) -> None:
    """Register a code the engine emits itself (no document to check: I/O, dialect, bugs),
    or the reader or parser finds (``fix`` as for :func:`rule`)."""
    _make(code, name, severity, message, summary, dialects, why, bad, good, None, module, fix)


_loaded = False
_imported: list[str] = []  # the rule modules imported so far, a prefix of RULE_MODULES


def _load() -> None:
    global _loaded
    if not _loaded:
        _loaded = True
        for module in RULE_MODULES[len(_imported):]:
            importlib.import_module(module)
            _imported.append(module)


def all_rules() -> list[Rule]:
    """Every registered rule, sorted by code."""
    _load()
    return [_RULES[code] for code in sorted(_RULES)]


def _lookup(key: str) -> Rule | None:
    return _RULES.get(key.upper()) or _BY_NAME.get(key.lower())


def get(code_or_name: str) -> Rule | None:
    """The rule of a code or a name. The rule modules are imported in catalog order only
    until one has registered it, so a run whose inputs never reach the parser (unreadable,
    binary, no dialect: RTG0xx, registered first) imports no check, nor numpy with them."""
    key = code_or_name.strip()
    found = _lookup(key)
    while found is None and not _loaded:
        if len(_imported) == len(RULE_MODULES):
            _load()
            break
        module = RULE_MODULES[len(_imported)]
        importlib.import_module(module)
        _imported.append(module)
        found = _lookup(key)
    return found


_CHECKS: dict[Dialect, tuple[Rule, ...]] = {}  # per dialect, once every rule is registered


def checks_for(dialect: Dialect) -> tuple[Rule, ...]:
    """The rules with a check that apply to ``dialect``, sorted by code (asked for once per
    file: kept per dialect)."""
    found = _CHECKS.get(dialect)
    if found is None:
        found = _CHECKS[dialect] = tuple(item for item in all_rules()
                                         if item.check is not None and item.applies_to(dialect))
    return found
