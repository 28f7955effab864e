"""The layering of the package, read from the source: imports go one way, no private names cross.

Layers, bottom to top: errors -> core -> search, motion -> io -> study -> cli. A module may import
from its own layer or a lower one, at module level or inside a function alike.
"""

from __future__ import annotations

import ast
import importlib
from pathlib import Path

import networkx as nx
import pytest
from helpers import SEARCHES

import routesearch

PACKAGE = Path(routesearch.__file__).parent
RANK = {
    "errors": 0,
    "results": 0,
    "core": 1,
    "search": 2,
    "motion": 2,
    "io": 3,
    "study": 4,
    "cli": 5,
}


def _modules() -> dict[str, Path]:
    out = {}
    for path in PACKAGE.rglob("*.py"):
        rel = path.relative_to(PACKAGE.parent).with_suffix("")
        parts = list(rel.parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = path
    return out


MODULES = _modules()


def _imports(path: Path) -> list[tuple[str, list[str]]]:
    """(module, imported names) for every routesearch import anywhere in the file."""
    found = []
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            if node.module.split(".")[0] == "routesearch":
                found.append((node.module, [a.name for a in node.names]))
        elif isinstance(node, ast.Import):
            found += [(a.name, []) for a in node.names if a.name.split(".")[0] == "routesearch"]
        elif isinstance(node, ast.ImportFrom) and node.level:
            found.append(("." * node.level + (node.module or ""), [a.name for a in node.names]))
    return found


def _layer(module: str) -> str | None:
    parts = module.split(".")
    return parts[1] if len(parts) > 1 and parts[1] in RANK else None


def test_no_relative_imports():
    rel = [(m, i) for m, p in MODULES.items() for i, _ in _imports(p) if i.startswith(".")]
    assert not rel, rel


@pytest.mark.parametrize("module", sorted(MODULES))
def test_imports_go_down_the_layers(module):
    own = _layer(module)
    if own is None:  # routesearch/__init__ and __main__ sit above every layer
        return
    for target, _ in _imports(MODULES[module]):
        layer = _layer(target)
        if layer is not None:
            assert RANK[layer] <= RANK[own], f"{module} ({own}) imports {target} ({layer})"
            if RANK[layer] == RANK[own] and layer != own:
                pytest.fail(f"{module} imports its sibling layer {target}")


def _cycles() -> list[list[str]]:
    g = nx.DiGraph()
    for module, path in MODULES.items():
        for target, names in _imports(path):
            for name in names or [""]:
                full = f"{target}.{name}" if f"{target}.{name}" in MODULES else target
                if full in MODULES and full != module and module != "routesearch":
                    g.add_edge(module, full)
    # A package __init__ that re-exports its modules is not a cycle with them.
    cycles = nx.simple_cycles(g)
    return [c for c in cycles if not any(MODULES[m].name == "__init__.py" for m in c)]


def test_no_import_cycles():
    cycles = _cycles()
    assert not cycles, cycles[:5]


@pytest.mark.parametrize("module", sorted(MODULES))
def test_no_private_name_crosses_a_module(module):
    for target, names in _imports(MODULES[module]):
        private = [n for n in names if n.startswith("_") and not n.startswith("__")]
        assert not private, f"{module} imports private {private} from {target}"


def _module_aliases(tree: ast.AST) -> set[str]:
    """Names bound to routesearch modules (``from routesearch.x import y`` where y is a module,
    ``import routesearch.x as y``)."""
    names = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            for a in node.names:
                if f"{node.module}.{a.name}" in MODULES:
                    names.add(a.asname or a.name)
        elif isinstance(node, ast.Import):
            names |= {a.asname for a in node.names if a.asname and a.name in MODULES}
    return names


@pytest.mark.parametrize("module", sorted(MODULES))
def test_no_private_attribute_of_another_module(module):
    tree = ast.parse(MODULES[module].read_text(encoding="utf-8"))
    aliases = _module_aliases(tree)
    bad = [
        f"{n.value.id}.{n.attr}"
        for n in ast.walk(tree)
        if isinstance(n, ast.Attribute)
        and isinstance(n.value, ast.Name)
        and n.value.id in aliases
        and n.attr.startswith("_")
        and not n.attr.startswith("__")
    ]
    assert not bad, f"{module} uses private names of other modules: {bad}"


# --- the public surface -------------------------------------------------------------------


@pytest.mark.parametrize("name", SEARCHES)
def test_every_public_search_takes_the_problem_first(name):
    import inspect
    import typing

    fn = getattr(routesearch, name)
    first = next(iter(inspect.signature(fn).parameters.values()))
    assert first.name == "problem", f"{name}'s first parameter is {first.name!r}"
    annotation = first.annotation
    assert annotation is not inspect.Parameter.empty, f"{name}(problem) has no type annotation"
    if isinstance(annotation, str):  # postponed evaluation: resolve it in its module
        annotation = eval(annotation, vars(importlib.import_module(fn.__module__)))
    args = typing.get_args(annotation) or (annotation,)
    assert routesearch.RouteProblem in args, f"{name}(problem: {annotation}) is no RouteProblem"


def test_the_top_level_exports_a_narrow_documented_surface():
    assert len(routesearch.__all__) <= 35, len(routesearch.__all__)
    for name in routesearch.__all__:
        assert getattr(routesearch, name).__doc__, f"routesearch.{name} has no docstring"


def _tracked_files() -> list[Path]:
    import subprocess

    root = PACKAGE.parent
    out = subprocess.run(["git", "ls-files"], cwd=root, capture_output=True, text=True)
    if out.returncode != 0:  # not a git checkout (an installed package): nothing to check
        pytest.skip("not a git checkout")
    return [root / line for line in out.stdout.splitlines()]


def test_test_files_are_named_for_what_they_test():
    tests = [p for p in _tracked_files() if p.parts[-1].startswith("test_")]
    bad = [p.name for p in tests if any(w in p.name for w in ("review", "lead", "hostile"))]
    assert not bad, bad


def test_no_path_of_a_machine_in_tracked_files():
    # a temporary or work directory of the machine a file was written on means nothing elsewhere
    import re

    pattern = re.compile(r"(?<![\w.])/(?:tmp|work|root|home/\w+)/")
    hits = []
    for path in _tracked_files():
        if "docs" in path.parts or path.suffix in {".png", ".gif", ".mp4", ".npy", ".npz"}:
            continue  # examples in docs/ may show such paths; binaries are not text
        try:
            text = path.read_text(encoding="utf-8")
        except (UnicodeDecodeError, OSError):
            continue
        if path.name == "test_architecture.py":
            continue  # this check spells the pattern
        hits += [f"{path.name}:{i}" for i, line in enumerate(text.splitlines(), 1)
                 if pattern.search(line)]  # fmt: skip
    assert not hits, hits[:20]


@pytest.mark.parametrize("module", sorted(MODULES))
def test_modules_stay_short_enough_to_read(module):
    lines = MODULES[module].read_text(encoding="utf-8").count("\n")
    assert lines <= 500, f"{module}: {lines} lines; split it by concept"
