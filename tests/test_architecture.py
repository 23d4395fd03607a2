"""The shape of the code: the folders are the layers, imports go downward only, no two
modules import each other, and every rule is documented.

A module's layer is the folder it sits in (``rtglint/<folder>/...``); :data:`LAYERS` lists
the folders, lowest first. A module may import its own folder and the folders below it,
never one above. The package's face (``rtglint/__init__.py``) is the exception both ways:
any module may read ``rtglint.__version__``, and the face imports the public API lazily.
"""

from __future__ import annotations

import ast
from collections.abc import Iterator
from pathlib import Path

from rtglint.rules.catalog import render_markdown
from rtglint.rules.registry import all_rules

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "rtglint"

# The pipeline, lowest layer first (docs/architecture.md says what each folder holds).
LAYERS = ["support", "reading", "model", "parse", "rules", "results", "config", "engine",
          "reporters", "fixes", "asset", "writing", "exporters", "api", "server", "cli"]
FACE = {"__init__.py", "__main__.py", "py.typed"}  # the top of rtglint/: the package's face (typed: PEP 561) and `python -m`


def module_name(path: Path) -> str:
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def layer_of(module: str) -> int | None:
    """The index of ``module``'s folder in LAYERS; None for the face (``rtglint``,
    ``rtglint.__main__``)."""
    parts = module.split(".")
    if len(parts) < 2 or parts[1] == "__main__":
        return None
    return LAYERS.index(parts[1]) if parts[1] in LAYERS else -1


def modules() -> dict[str, Path]:
    return {module_name(path): path for path in sorted(PACKAGE.rglob("*.py"))}


def imported(path: Path, known: dict[str, Path]) -> Iterator[tuple[str, int]]:
    """The rtglint modules ``path`` imports (at any depth: in functions and under
    TYPE_CHECKING too), with the line of each import; ``from a import b`` names ``a.b``
    when that is a module, else ``a``."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name.startswith("rtglint"):
                    yield alias.name, node.lineno
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            if not node.module.startswith("rtglint"):
                continue
            for alias in node.names:
                full = f"{node.module}.{alias.name}"
                yield (full if full in known else node.module), node.lineno


def import_graph() -> dict[str, set[str]]:
    known = modules()
    return {name: {target for target, _ in imported(path, known)} - {name}
            for name, path in known.items()}


def test_the_top_of_the_package_is_the_face_the_command_line_and_the_stage_folders() -> None:
    entries = {p.name for p in PACKAGE.iterdir() if p.name != "__pycache__"}
    stray = entries - FACE - set(LAYERS)
    assert not stray, f"rtglint/ holds {sorted(stray)}: put each module in its stage's folder"
    for folder in LAYERS:
        init = PACKAGE / folder / "__init__.py"
        assert init.is_file(), f"rtglint/{folder}/ has no __init__.py"
        doc = ast.get_docstring(ast.parse(init.read_text(encoding="utf-8")))
        assert doc and len(doc.split()) >= 15, f"rtglint/{folder}/__init__.py: say what it holds"


def test_no_stage_folder_shadows_a_public_name() -> None:
    """Importing ``rtglint.<folder>.x`` binds ``rtglint.<folder>``: a folder named like a
    verb (``lint``, ``export``) would replace ``rtglint.lint`` the verb with a package."""
    import rtglint

    assert not set(LAYERS) & set(rtglint.__all__)


def test_every_module_sits_in_a_layer() -> None:
    lost = [name for name in modules() if layer_of(name) == -1]
    assert not lost, f"in no folder of LAYERS: {lost}"


def test_layers_import_downward_only() -> None:
    known = modules()
    upward: list[str] = []
    for name, path in known.items():
        mine = layer_of(name)
        if mine is None:  # the face may import anything
            continue
        for target, line in imported(path, known):
            theirs = layer_of(target)
            if theirs is not None and theirs > mine:
                upward.append(f"{path.relative_to(ROOT)}:{line}: {name} ({LAYERS[mine]}) "
                              f"imports {target} ({LAYERS[theirs]})")
    assert not upward, "\n".join(upward)


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan's algorithm)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found: list[list[str]] = []

    def visit(node: str) -> None:
        index[node] = low[node] = len(index)
        stack.append(node)
        on_stack.add(node)
        for target in sorted(graph.get(node, ())):
            if target not in index:
                visit(target)
                low[node] = min(low[node], low[target])
            elif target in on_stack:
                low[node] = min(low[node], index[target])
        if low[node] == index[node]:
            component = []
            while True:
                member = stack.pop()
                on_stack.discard(member)
                component.append(member)
                if member == node:
                    break
            if len(component) > 1:
                found.append(sorted(component))

    for node in sorted(graph):
        if node not in index:
            visit(node)
    return found


def test_no_modules_import_each_other() -> None:
    graph = import_graph()
    graph.pop("rtglint", None)  # the face's lazy imports of the API
    for targets in graph.values():
        targets.discard("rtglint")  # rtglint.__version__
    found = cycles(graph)
    assert not found, "modules that import each other:\n" + "\n".join(" <-> ".join(c) for c in found)


def test_the_cycle_finder_finds_a_cycle() -> None:
    assert cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]
    assert cycles({"a": {"b"}, "b": set()}) == []


def test_every_rule_is_documented() -> None:
    for rule in all_rules():
        assert rule.summary and rule.why and rule.bad and rule.good, rule.code
        assert rule.name == rule.name.lower() and " " not in rule.name, rule.code
        assert not rule.name.startswith(("check-", "use-", "avoid-")), rule.code
        assert rule.dialects, rule.code


def test_docs_rules_md_is_fresh() -> None:
    committed = (ROOT / "docs" / "rules.md").read_text(encoding="utf-8")
    assert committed == render_markdown(), (
        "docs/rules.md is stale: run `python -m rtglint.rules.catalog docs/rules.md`"
    )


# Inside rtglint/engine/, lowest first: the per-file lint; the worker pool and the result
# cache, which both use it; the run loop, which uses all three.
ENGINE_TIERS = {"rtglint.engine.file": 0, "rtglint.engine.pool": 1, "rtglint.engine.cache": 1,
                "rtglint.engine.run": 2}


def test_the_run_loop_sits_above_the_worker_pool_and_the_cache_which_both_use_the_per_file_lint() -> None:
    graph = import_graph()
    engine = {name: graph[name] & set(ENGINE_TIERS) for name in ENGINE_TIERS}
    assert "rtglint.engine.file" in engine["rtglint.engine.pool"]
    assert "rtglint.engine.file" in engine["rtglint.engine.cache"]
    assert {"rtglint.engine.pool", "rtglint.engine.cache"} <= engine["rtglint.engine.run"]
    wrong = [f"{name} imports {target}" for name, targets in sorted(engine.items())
             for target in sorted(targets) if ENGINE_TIERS[target] >= ENGINE_TIERS[name]]
    assert not wrong, "the engine's tiers are file < pool, cache < run:\n" + "\n".join(wrong)


def test_docs_architecture_md_names_every_stage_folder_in_the_order_of_the_layers() -> None:
    """docs/architecture.md's table has one row per folder of LAYERS, in that order, and the
    README's Layout table points to the page."""
    import re

    page = (ROOT / "docs" / "architecture.md").read_text(encoding="utf-8")
    rows = re.findall(r"^\| `([a-z_]+)/` \|", page, re.M)
    assert rows == LAYERS, f"docs/architecture.md names {rows}, LAYERS is {LAYERS}"
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    layout = readme[readme.index("## Layout"):]
    assert "(docs/architecture.md)" in layout.split("\n## ")[0]
