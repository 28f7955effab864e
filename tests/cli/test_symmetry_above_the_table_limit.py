"""Symmetric sets above the misorientation table's limit on the command line: solved from
misorientations on demand (no n x n table), refused only when the estimate does not fit, and the
route file they give validated and interpolated.

The limits are patched down in this process (a set of 300 stands for one of 10^4-10^5), so that
the table, were it built, would be refused: a command that succeeds built none. References: the
misorientations recomputed here from every equivalent
(:func:`~routesearch.core.point_groups.misorientation_arcs`, not the solver's kernel).
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from cli_harness import run_main

import routesearch.search.problem as problem_mod
import routesearch.search.solve.dispatch as dispatch
import routesearch.search.solve.exact.costs as costs_mod
import routesearch.search.solve.exact.solver as solver_mod
import routesearch.search.solve.memory as memory
import routesearch.search.solve.result as result_mod
from routesearch.core.grids import grid_orientations
from routesearch.core.point_groups import misorientation_arcs

LIMIT = 100
GRID = "random:300:1"


@pytest.fixture
def small_limits(monkeypatch):
    """Every table limit at 100 orientations: ``--grid random:300:1`` is then a big set."""
    for module, name in [
        (problem_mod, "MAX_DENSE"),
        (dispatch, "SYMMETRIC_TABLE_MAX"),
        (dispatch, "DENSE_LIMIT"),
        (dispatch, "DENSE_LEVELS_MAX"),
        (result_mod, "DENSE_LEVELS_MAX"),
        (costs_mod, "DENSE_LIMIT"),
        (solver_mod, "DENSE_LIMIT"),
    ]:
        monkeypatch.setattr(module, name, LIMIT)


@pytest.mark.parametrize("side", ["body", "world"])
def test_a_symmetric_set_above_the_limit_is_solved_validated_and_interpolated(
    tmp_path, small_limits, side
):
    argv = ["solve", "--grid", GRID, "--symmetry", "432", "--symmetry-side", side]
    rc, _, err = run_main(tmp_path, *argv, "--time-limit", "20", "-o", "r.json")
    assert rc == 0, err
    d = json.loads((tmp_path / "r.json").read_text())
    q = grid_orientations(GRID)
    order = np.asarray(d["labels"]) - 1
    assert sorted(order.tolist()) == list(range(300))
    steps = misorientation_arcs(q[order[:-1]], q[order[1:]], "432", side)
    assert np.allclose([s["angle"] for s in d["steps"]], steps, atol=1e-12)
    assert d["length"] == pytest.approx(float(steps.sum()), abs=1e-9)
    assert d["lower_bound"] <= d["length"] + 1e-9
    rc, out, err = run_main(tmp_path, "validate", "r.json", "--grid", GRID)
    assert rc == 0, err + out
    # one sample per node (t = 0, 1, ..., 299): the motion passes the recorded equivalents,
    # each step turning by the misorientation
    argv = ["interpolate", "r.json", "-o", "s.csv", "-n", "300", "--duration", "299"]
    rc, _, err = run_main(tmp_path, *argv)
    assert rc == 0, err
    samples = np.loadtxt(tmp_path / "s.csv", delimiter=",", skiprows=1)[:, 1:5]
    motion = np.asarray(d["motion"]["quaternions"])
    assert np.allclose(np.abs(np.einsum("ij,ij->i", samples, motion)), 1.0, atol=1e-9)
    turn = np.arccos(np.clip(np.abs(np.einsum("ij,ij->i", samples[:-1], samples[1:])), 0, 1))
    assert np.allclose(turn, steps, atol=1e-6)


def test_a_set_that_would_not_fit_is_refused_in_one_line(tmp_path, small_limits, monkeypatch):
    monkeypatch.setattr(memory, "_physical", lambda: 10**6)  # a machine of 1 MB
    rc, out, err = run_main(tmp_path, "solve", "--grid", GRID, "--symmetry", "432")
    lines = err.strip().splitlines()
    assert rc == 2 and out == "" and len(lines) == 1, err
    # the memory estimate's refusal, not the table's
    assert "300 orientations" in lines[0] and "GB of memory" in lines[0], lines[0]
    assert "dense" not in lines[0]
    assert list(tmp_path.iterdir()) == []
