"""Every name the benchmarks import from routesearch or from each other exists.

The cases import inside their functions (so that ``--only`` loads what it runs); a renamed or
moved name then surfaces only when the case runs, possibly as a row that "could not run". This
reads every import statement of ``bench/`` and resolves it.
"""

from __future__ import annotations

import ast
import importlib
import importlib.util
from pathlib import Path

import pytest

BENCH = Path(__file__).resolve().parents[2] / "bench"


def _imports() -> list[tuple[str, str, str | None]]:
    """(file, module, name) of each import of routesearch or bench; name None for ``import m``."""
    found = []
    for path in sorted(BENCH.glob("*.py")):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
                if node.module.split(".")[0] in ("routesearch", "bench"):
                    found += [(path.name, node.module, a.name) for a in node.names]
            elif isinstance(node, ast.Import):
                found += [
                    (path.name, a.name, None)
                    for a in node.names
                    if a.name.split(".")[0] in ("routesearch", "bench")
                ]
    return found


def test_the_benchmarks_import_something():
    assert len(_imports()) > 20


@pytest.mark.parametrize("where, module, name", _imports())
def test_imported_name_exists(where, module, name):
    mod = importlib.import_module(module)
    if name is not None and name != "*":
        assert hasattr(mod, name) or importlib.util.find_spec(f"{module}.{name}"), (
            f"{where}: from {module} import {name}: no such name"
        )
