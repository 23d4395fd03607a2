"""Which codes a run reports: ``--select`` and ``--ignore`` by code, prefix or name."""

from __future__ import annotations

import re
from collections.abc import Iterable, Sequence

from rtglint.rules.registry import Rule, all_rules, get
from rtglint.support.records import record


class SelectorError(ValueError):
    """A selector that names no code, prefix or rule name."""


_CODE_PREFIX = re.compile(r"RTG[0-9]{1,3}")


def _matches(selector: str, rule: Rule) -> bool:
    """``ALL``, a code or code prefix (``RTG3``, ``RTG30``, ``RTG301``), or a rule name."""
    text = selector.strip()
    if text.upper() == "ALL":
        return True
    if text.lower() == rule.name:
        return True
    upper = text.upper()
    return bool(_CODE_PREFIX.fullmatch(upper)) and rule.code.startswith(upper)


def validate(selectors: Iterable[str]) -> None:
    rules = all_rules()
    for selector in selectors:
        if not any(_matches(selector, r) for r in rules):
            raise SelectorError(
                f"'{selector}' is not a code, code prefix (RTG3) or rule name (see `rtglint rules`)"
            )


@record
class Selection:
    select: tuple[str, ...] = ()
    ignore: tuple[str, ...] = ()

    def enabled(self, rule: Rule) -> bool:
        if not self.select and not self.ignore:
            return True
        if self.select and not any(_matches(s, rule) for s in self.select):
            return False
        return not any(_matches(s, rule) for s in self.ignore)

    def enabled_rules(self, rules: Sequence[Rule]) -> Sequence[Rule]:
        """The rules of ``rules`` this selection enables, in their order (``rules`` itself
        when it selects everything: asked once per file)."""
        if not self.select and not self.ignore:
            return rules
        return [rule for rule in rules if self.enabled(rule)]

    def enabled_code(self, code: str) -> bool:
        if not self.select and not self.ignore:
            return True  # (asked for every finding of every file)
        rule = get(code)
        return True if rule is None else self.enabled(rule)


def closest_rule(word: str) -> str | None:
    """The code or rule name that ``word`` nearly spells (``RTG01`` -> ``RTG001``), or None:
    the hint of a usage or configuration error."""
    import difflib  # only for a hint

    rules = all_rules()
    close = difflib.get_close_matches(word.strip().upper(), [r.code for r in rules], n=1)
    close = close or difflib.get_close_matches(word.strip().lower(), [r.name for r in rules], n=1)
    return close[0] if close else None
