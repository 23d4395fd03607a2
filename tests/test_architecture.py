"""The shape of the code: layers import downward only, and every rule is documented.

Layers, lowest first (STYLE.md: grammar → model → rules → diagnostics → reporters; the CLI
only wires). A module may import its own layer and the layers below it, never above.
"""

from __future__ import annotations

import ast
from pathlib import Path

from rtglint.registry import all_rules
from rtglint.rulebook import render_markdown

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "rtglint"

LAYERS: list[tuple[str, tuple[str, ...]]] = [
    ("source", ("rtglint", "rtglint.records", "rtglint.source", "rtglint.model.finding", "rtglint.reading",
                "rtglint.collector", "rtglint.forking")),
    ("grammar", ("rtglint.dialect", "rtglint.parse.grammars")),
    ("model", ("rtglint.model", "rtglint.parse")),
    ("rules", ("rtglint.registry", "rtglint.rules", "rtglint.resources", "rtglint.selection")),
    ("diagnostics", ("rtglint.diagnostics", "rtglint.engine", "rtglint.rulebook", "rtglint.baseline",
                     "rtglint.config", "rtglint.fingerprints", "rtglint.limits",
                     "rtglint.patterns", "rtglint.companions", "rtglint.cache", "rtglint.batch")),
    ("reporters", ("rtglint.reporters",)),
    ("cli", ("rtglint.cli", "rtglint.discovery", "rtglint.settings", "rtglint.progress",
             "rtglint.__main__")),
]


def layer_of(module: str) -> int:
    best, best_len = -1, -1
    for index, (_, prefixes) in enumerate(LAYERS):
        for prefix in prefixes:
            inside = module == prefix or (prefix != "rtglint" and module.startswith(prefix + "."))
            if inside and len(prefix) > best_len:
                best, best_len = index, len(prefix)
    return best


def module_name(path: Path) -> str:
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def imports(path: Path) -> list[str]:
    tree = ast.parse(path.read_text(encoding="utf-8"))
    found: list[str] = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found += [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            found.append(node.module)
            found += [f"{node.module}.{alias.name}" for alias in node.names]
    return [name for name in found if name.startswith("rtglint")]


def test_layers_import_downward_only() -> None:
    upward: list[str] = []
    for path in sorted(PACKAGE.rglob("*.py")):
        here = module_name(path)
        mine = layer_of(here)
        assert mine >= 0, f"{here} belongs to no layer: add it to LAYERS"
        for target in imports(path):
            theirs = layer_of(target)
            if theirs > mine and not target.startswith(here):
                upward.append(f"{here} ({LAYERS[mine][0]}) imports {target} ({LAYERS[theirs][0]})")
    assert not upward, "\n".join(upward)


def test_every_rule_is_documented() -> None:
    for rule in all_rules():
        assert rule.summary and rule.why and rule.bad and rule.good, rule.code
        assert rule.name == rule.name.lower() and " " not in rule.name, rule.code
        assert not rule.name.startswith(("check-", "use-", "avoid-")), rule.code
        assert rule.dialects, rule.code


def test_docs_rules_md_is_fresh() -> None:
    committed = (ROOT / "docs" / "rules.md").read_text(encoding="utf-8")
    assert committed == render_markdown(), (
        "docs/rules.md is stale: run `python -m rtglint.rulebook docs/rules.md`"
    )
