"""The public API: every name of ``routesearch.__all__`` is its module's public object."""

import importlib
import subprocess
import sys

import pytest

import routesearch


@pytest.mark.parametrize("name", routesearch.__all__)
def test_every_public_name_is_a_public_name_of_its_module(name):
    obj = getattr(routesearch, name)
    module = importlib.import_module(f"routesearch.{routesearch._EXPORTS[name]}")
    # the very object the module defines or re-exports, listed in that module's __all__
    assert obj is getattr(module, name)
    assert name in module.__all__, f"{module.__name__}.__all__ lacks {name}"
    if hasattr(obj, "__module__") and callable(obj):
        defining = importlib.import_module(obj.__module__)
        assert getattr(defining, obj.__name__) is obj and obj.__name__ == name


def test_star_import_gives_exactly_all_and_dir_lists_it():
    ns: dict = {}
    exec("from routesearch import *", ns)
    assert sorted(k for k in ns if k != "__builtins__") == routesearch.__all__
    assert set(routesearch.__all__) <= set(dir(routesearch))


def test_import_is_lazy_about_the_solvers():
    # the module docstring's promise: `import routesearch` loads no OR-Tools until a solver runs
    code = "import sys, routesearch; print('ortools' in sys.modules, 'matplotlib' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["False", "False"]


def test_unknown_attribute():
    with pytest.raises(AttributeError, match="no attribute 'no_such_thing'"):
        routesearch.no_such_thing  # noqa: B018
