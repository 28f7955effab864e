"""routesearch.errors: errors name their parameter, mention others in the reader's spelling, and
show values as Python spells them.

The command line tells a library error with flags from ``err.param`` and from the parameters the
message mentions (:func:`routesearch.errors.mention`), never by reading the message; the checks
here hold every raise site of the package to that, and try a representative set of calls with
numpy scalars, whose repr is ``np.float64(...)``.
"""

from __future__ import annotations

import ast
import re
from pathlib import Path

import numpy as np
import pytest

import routesearch
from routesearch import NonstopMotion, RouteMotion, RouteProblem, rank_routes, shortest_route
from routesearch.cli.parser import cli_spelling, error_line
from routesearch.core.grids import random_orientations
from routesearch.errors import (
    InvalidInputError,
    OutputExistsError,
    RouteSearchError,
    mention,
    shown,
    spelled,
)

PACKAGE = Path(routesearch.__file__).parent
ERRORS = {
    "RouteSearchError",
    "InvalidInputError",
    "RouteFileError",
    "TooLargeError",
    "InfeasibleRouteError",
    "OutputExistsError",
}
#: ``name=`` as Python spells an argument (``force=True``, ``start=``, ``unique='symmetry'``)
ASSIGNMENT = re.compile(r"(?<![\w-])[a-z][a-z0-9_]*=(?!=)")
#: a message that opens with its parameter's name (``duration must be ...``)
LEADING = re.compile(r"^[a-z][a-z0-9_]* must ")


def test_a_mention_is_spelled_by_its_reader():
    err = OutputExistsError(f"'r.json' exists; pass {mention('force')} to replace it", param="path")
    assert str(err) == "path: 'r.json' exists; pass force=True to replace it"
    assert error_line(err) == "--output: 'r.json' exists; pass --force to replace it"
    text = f"use {mention('unique', 'symmetry')} or {mention('limit', None)}"
    assert spelled(text) == "use unique='symmetry' or limit"
    assert spelled(text, cli_spelling) == "use --unique symmetry or --limit"


@pytest.mark.parametrize(
    ("value", "text"),
    [
        (np.float64(0.25), "0.25"),
        (np.float32(0.5), "0.5"),
        (np.int64(-3), "-3"),
        (np.bool_(True), "True"),
        (np.str_("xml"), "'xml'"),
        (np.array(2.5), "2.5"),
        (float("nan"), "nan"),
        ("a" * 300, "'" + "a" * 196 + "..."),
    ],
)
def test_values_are_shown_as_python_spells_them(value, text):
    assert shown(value) == text


def _message_parts(node: ast.expr):
    """The literal text of a message and its formatted values, not the arguments of calls."""
    if isinstance(node, ast.Constant) and isinstance(node.value, str):
        yield "text", node.value
    elif isinstance(node, ast.JoinedStr):
        for part in node.values:
            yield from _message_parts(part)
    elif isinstance(node, ast.FormattedValue):
        yield "value", node
    elif isinstance(node, ast.BinOp):
        yield from _message_parts(node.left)
        yield from _message_parts(node.right)
    elif isinstance(node, ast.IfExp):
        yield from _message_parts(node.body)
        yield from _message_parts(node.orelse)


def _raise_sites(path: Path):
    tree = ast.parse(path.read_text(encoding="utf-8"))
    for node in ast.walk(tree):
        if isinstance(node, ast.Raise) and isinstance(node.exc, ast.Call) and node.exc.args:
            f = node.exc.func
            if (f.attr if isinstance(f, ast.Attribute) else getattr(f, "id", "")) in ERRORS:
                yield node.lineno, node.exc.args[0]


def _problems(path: Path) -> list[str]:
    out = []
    for line, message in _raise_sites(path):
        parts = list(_message_parts(message))
        text = "".join(v for kind, v in parts if kind == "text")
        where = f"{path.relative_to(PACKAGE.parent)}:{line}"
        out += [f"{where}: spells {m.group()!r}" for m in ASSIGNMENT.finditer(text)]
        if LEADING.match(text):
            out.append(f"{where}: opens with its parameter: {text[:40]!r}")
        for kind, v in parts:
            if kind == "value" and v.conversion == ord("r"):
                out.append(f"{where}: formats a value with !r (use errors.shown)")
            if kind == "value" and getattr(getattr(v.value, "func", None), "id", "") == "repr":
                out.append(f"{where}: formats a value with repr() (use errors.shown)")
    return out


def _modules():
    return [
        pytest.param(path, id=path.relative_to(PACKAGE).as_posix())
        for path in sorted(PACKAGE.rglob("*.py"))
    ]


@pytest.mark.parametrize("path", _modules())
def test_messages_name_parameters_through_the_error_and_show_values_plainly(path):
    # the command line names flags from err.param and mention(): a message that spells
    # force=True or opens with 'duration must' reached the terminal in Python's words, and
    # a value formatted with !r showed np.float64(...)
    assert _problems(path) == []


CALLS = {
    "time_limit": lambda: shortest_route("16-cell", time_limit=np.float64(-1.0)),
    "gap": lambda: shortest_route("16-cell", gap=np.float64(2.0)),
    "workers": lambda: shortest_route("16-cell", workers=np.int64(0)),
    "seed": lambda: shortest_route("16-cell", seed=np.float64(1.5)),
    "start": lambda: RouteProblem("24-cell", start=np.int64(13)),
    "end": lambda: RouteProblem("24-cell", end=np.float64(2.5)),
    "metric": lambda: RouteProblem("24-cell", metric=np.str_("euclid")),
    "duration": lambda: RouteMotion(np.eye(4)[:3], shortest=True, duration=np.float64(-2.0)),
    "samples": lambda: RouteMotion(np.eye(4)[:3], shortest=True).sample(np.int64(1)),
    "shortest": lambda: RouteMotion(np.eye(4)[:3], shortest=np.float64(1.0)),
    "omega_max": lambda: NonstopMotion(
        np.eye(4)[:3], shortest=True, omega_max=np.float64(-1.0), alpha_max=1.0
    ),
    "top": lambda: rank_routes(RouteProblem("16-cell"), top=np.int64(-1)),
    "criterion": lambda: rank_routes(RouteProblem("16-cell"), criterion=np.str_("length")),
    "n": lambda: random_orientations(np.int64(0), 1),
}


@pytest.mark.parametrize("param", CALLS)
def test_numpy_scalars_are_refused_in_plain_words(param):
    with pytest.raises(RouteSearchError) as err:
        CALLS[param]()
    assert err.value.param == param
    assert "np." not in str(err.value) and "np." not in error_line(err.value)


def test_sample_times_beyond_the_motion_are_refused_in_plain_words():
    m = NonstopMotion(np.eye(4)[:3], shortest=True, duration=2.0)
    with pytest.raises(InvalidInputError) as err:
        m.quaternions(np.array([np.float64(3.0)]))
    assert err.value.param == "t" and "np." not in str(err.value)
    m = RouteMotion(np.eye(4)[:3], shortest=True, duration=2.0)
    with pytest.raises(InvalidInputError) as err:
        m.quaternions(np.float64(5.0))
    assert err.value.param == "t" and "np." not in str(err.value)
