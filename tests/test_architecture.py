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


# -- Lark's internals are reached from one module: rtglint/parse/lark_hooks.py -----------------
LARK_HOOKS = PACKAGE / "parse" / "lark_hooks.py"
# Lark's public face: the classes rtglint builds, reads or subclasses and the exceptions;
# the interactive parser an error carries is public through its documented methods.
LARK_PUBLIC = ("Lark", "Token", "Tree", "Transformer", "Visitor", "v_args", "Discard", "exceptions")


def _names_of(obj: object) -> set[str]:
    """Every attribute name ``obj`` has: its class's, its own, its slots."""
    names = set(dir(type(obj))) | set(getattr(obj, "__dict__", {}))
    for klass in type(obj).__mro__:
        slots = getattr(klass, "__slots__", ())
        names |= {slots} if isinstance(slots, str) else set(slots)
    return names


def _own_vocabulary() -> set[str]:
    """The attribute names rtglint defines itself (outside the hooks): its classes',
    functions' and module-level or class-level names, and every attribute it assigns."""
    own: set[str] = set()

    def visit(node: ast.AST, scope: str) -> None:
        for child in ast.iter_child_nodes(node):
            if isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
                own.add(child.name)
                visit(child, "class" if isinstance(child, ast.ClassDef) else "function")
                continue
            if scope != "function" and isinstance(child, (ast.Assign, ast.AnnAssign)):
                targets = child.targets if isinstance(child, ast.Assign) else [child.target]
                own.update(n.id for t in targets for n in ast.walk(t) if isinstance(n, ast.Name))
            if isinstance(child, ast.Attribute) and isinstance(child.ctx, ast.Store):
                own.add(child.attr)
            visit(child, scope)

    for path in PACKAGE.rglob("*.py"):
        if path != LARK_HOOKS:
            visit(ast.parse(path.read_text(encoding="utf-8")), "module")
    return own


def lark_internal_names() -> tuple[set[str], set[str]]:
    """The names of Lark's internals, taken from a real parser, its lexers (each made whole:
    some build their parts on first use) and an interactive parser's state, less Lark's
    public names and those of the builtin, re, numpy, mmap, click and typer types (which
    rtglint's code works with too): (the names no
    ``getattr`` may reach, the names no attribute may reach, which leaves out rtglint's own
    vocabulary too)."""
    import mmap
    import re

    import click
    import numpy as np
    import typer
    from lark import Lark, Token, Transformer, Tree, exceptions

    from rtglint.parse.grammars import parser
    from rtglint.reading.dialect import Dialect

    lark = parser(Dialect.RTG20)
    interactive = lark.parse_interactive("HEADER_TITLE x\n", start="start")
    state = interactive.parser_state
    thread = interactive.lexer_thread
    terminal = lark.get_terminal("ROWS")
    for basic in (*lark.parser.lexer.lexers.values(), lark.parser.lexer.root_lexer):
        assert basic.scanner is not None
    internal = [lark, lark.parser, lark.parser.lexer, lark.lexer_conf, lark.parser.parser, interactive, state,
                state.parse_conf, thread, thread.state, thread.state.line_ctr, terminal, terminal.pattern,
                *lark.parser.lexer.lexers.values()]
    public: set[str] = set()
    for klass in (Lark, Token, Tree, Transformer, type(interactive)):
        public |= set(dir(klass))
    errors = (exceptions.UnexpectedToken(Token("A", "a"), {"B"}), exceptions.UnexpectedCharacters("a", 0, 1, 1),
              exceptions.UnexpectedEOF({"B"}))
    for error in errors:
        public |= _names_of(error)
    common: set[str] = set()
    for kind in (str, bytes, list, dict, set, tuple, int, float, object, re.Pattern, re.Match, np.ndarray,
                 mmap.mmap, Path, click.Command, click.Context, click.Parameter, typer.Typer):
        common |= set(dir(kind))
    names = {n for obj in internal for n in _names_of(obj) if not (n.startswith("__") and n.endswith("__"))}
    reached = names - public - common
    return reached, reached - _own_vocabulary()


def lark_reaches(code: str, by_getattr: set[str], by_attribute: set[str]) -> list[str]:
    """Where ``code`` imports a lark submodule or a non-public name of lark, or reaches a name
    of Lark's internals (an attribute, or a string given to getattr, hasattr or setattr)."""
    found: list[str] = []
    for node in ast.walk(ast.parse(code)):
        if isinstance(node, ast.Import):
            found += [f"{node.lineno}: import {a.name}" for a in node.names
                      if a.name.startswith("lark.") and a.name != "lark.exceptions"]
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            if node.module.startswith("lark.") and node.module != "lark.exceptions":
                found.append(f"{node.lineno}: from {node.module} import ...")
            elif node.module == "lark":
                found += [f"{node.lineno}: from lark import {a.name}" for a in node.names
                          if a.name not in LARK_PUBLIC]
        elif isinstance(node, ast.Attribute) and node.attr in by_attribute:
            found.append(f"{node.lineno}: .{node.attr}")
        elif (isinstance(node, ast.Call) and isinstance(node.func, ast.Name)
              and node.func.id in ("getattr", "hasattr", "setattr") and len(node.args) >= 2
              and isinstance(node.args[1], ast.Constant) and node.args[1].value in by_getattr):
            found.append(f"{node.lineno}: {node.func.id}(..., {node.args[1].value!r})")
    return found


def test_only_lark_hooks_reaches_larks_internals() -> None:
    by_getattr, by_attribute = lark_internal_names()
    found = [f"{path.relative_to(ROOT)}:{where}" for path in sorted(PACKAGE.rglob("*.py")) if path != LARK_HOOKS
             for where in lark_reaches(path.read_text(encoding="utf-8"), by_getattr, by_attribute)]
    assert not found, "Lark's internals reached outside rtglint/parse/lark_hooks.py:\n" + "\n".join(found)


def test_the_lark_check_finds_what_the_hooks_do() -> None:
    by_getattr, by_attribute = lark_internal_names()
    assert {"lexer_conf", "root_lexer", "next_token", "line_ctr", "lexer_thread", "parser_state",
            "value_stack", "parse_conf", "to_regexp", "terminals"} <= by_attribute
    assert "position" in by_getattr  # (an attribute of rtglint's own too: only getattr is caught)
    assert len(lark_reaches(LARK_HOOKS.read_text(encoding="utf-8"), by_getattr, by_attribute)) >= 10
    bad = ("from lark.lexer import TextSlice\nimport lark.parsers\nfrom lark import Token, TextSlice\n"
           "ip.lexer_thread.state.line_ctr.char_pos = 0\nn = getattr(error.state, 'position', None)\n")
    assert {int(where.split(":")[0]) for where in lark_reaches(bad, by_getattr, by_attribute)} == {1, 2, 3, 4, 5}
    good = ("from lark import Lark, Token, Tree\nfrom lark.exceptions import UnexpectedInput\n"
            "ip.feed_token(Token('A', 'a'))\nip.accepts()\nerror.interactive_parser\ntoken.end_pos\n")
    assert lark_reaches(good, by_getattr, by_attribute) == []


# -- what modules share is public: no underscored name is imported from another module --------
def underscored_imports(code: str, own: str, known: dict[str, Path]) -> Iterator[str]:
    """Where ``code`` (module ``own``) uses a ``_name`` of another rtglint module (``from m
    import _x``, or ``m._x`` of a module it imports), dunders such as ``rtglint.__version__``
    aside."""
    tree = ast.parse(code)
    imported_modules: dict[str, str] = {}  # local name -> rtglint module
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.module and node.level == 0 and node.module.startswith("rtglint"):
            for alias in node.names:
                full = f"{node.module}.{alias.name}"
                if full in known:
                    imported_modules[alias.asname or alias.name] = full
                elif alias.name.startswith("_") and not alias.name.startswith("__"):
                    yield f"{node.lineno}: from {node.module} import {alias.name}"
        elif isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name.startswith("rtglint") and alias.asname:
                    imported_modules[alias.asname] = alias.name
    for node in ast.walk(tree):
        if (isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name)
                and imported_modules.get(node.value.id, own) != own
                and node.attr.startswith("_") and not node.attr.startswith("__")):
            yield f"{node.lineno}: {imported_modules[node.value.id]}.{node.attr}"


def test_no_module_imports_an_underscored_name_from_another() -> None:
    known = modules()
    found = [f"{path.relative_to(ROOT)}:{where}" for name, path in known.items()
             for where in underscored_imports(path.read_text(encoding="utf-8"), name, known)]
    assert not found, "underscored names used from another module (make them public):\n" + "\n".join(found)


def test_the_underscore_check_finds_them() -> None:
    code = ("from rtglint.parse.rows.vectors import _fixed_rows\nfrom rtglint.parse.rows import vectors\n"
            "vectors._full_rows\nfrom rtglint import __version__\nvectors.token_rows\n")
    assert list(underscored_imports(code, "rtglint.parse.rows.routes", modules())) == [
        "1: from rtglint.parse.rows.vectors import _fixed_rows", "3: rtglint.parse.rows.vectors._full_rows"]
    assert list(underscored_imports(code, "rtglint.parse.rows.vectors", modules())) == [
        "1: from rtglint.parse.rows.vectors import _fixed_rows"]
