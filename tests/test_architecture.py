"""The layering of the package, read from the source: imports go one way, no private names cross.

Layers, bottom to top: errors -> core -> search, motion -> io -> study -> cli. A module may import
from its own layer or a lower one, at module level or inside a function alike.
"""

from __future__ import annotations

import ast
from pathlib import Path

import networkx as nx
import pytest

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
