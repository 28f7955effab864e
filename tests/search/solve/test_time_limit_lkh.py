"""LKH-3 cannot outlive its budget: the whole of its work (its problem text, O(N^2), and the
run) happens in a child process that is killed when the budget ends, and LKH's own time limit
is never more than the time left. Made slow here by replacing the pieces with ones that
sleep: a loaded machine makes them slow the same way."""

from __future__ import annotations

import os
import re
import time

import pytest

from routesearch import RouteProblem, random_orientations, shortest_route
from routesearch.search.solve.exact import primal
from routesearch.search.solve.exact.costs import tour_costs

elkai = pytest.importorskip("elkai")

#: Generous: the budgets below are 1-3 s; what is checked is that nothing runs to its sleep.
MARGIN = 5.0
SLEEP = 60.0


def _costs(n=30, seed=2):
    return tour_costs(n=n, closed=False, start=None, end=None, q=random_orientations(n, seed))


def _children() -> list[int]:
    pid = os.getpid()
    try:
        with open(f"/proc/{pid}/task/{pid}/children") as f:
            return [int(x) for x in f.read().split()]
    except OSError:
        return []


def _sleeping_solver(params, problem):
    time.sleep(SLEEP)
    return []


def _sleeping_matrix(costs):
    time.sleep(SLEEP)
    return ""


@pytest.mark.parametrize(
    "slow", [("elkai", _sleeping_solver), ("matrix", _sleeping_matrix)], ids=["run", "problem"]
)
def test_lkh_returns_at_its_budget_however_slow_it_is(slow, monkeypatch):
    if slow[0] == "elkai":
        monkeypatch.setattr(elkai._elkai, "solve_problem", slow[1])
    else:
        monkeypatch.setattr(primal, "_lkh_matrix", slow[1])
    before = set(_children())
    t = time.perf_counter()
    tour = primal.lkh_tour(_costs(), budget=1.0)
    assert time.perf_counter() - t < 1.0 + MARGIN
    assert tour is None  # no route in time: the caller falls back to its own search
    assert set(_children()) <= before, "an LKH process outlived its budget"


def test_lkh_is_given_no_more_time_than_is_left(tmp_path, monkeypatch):
    seen = tmp_path / "params"

    def record(params, problem):  # runs in LKH's process: what it was told, to a file
        seen.write_text(params)
        n = int(re.search(r"DIMENSION : (\d+)", problem).group(1))
        return list(range(1, n + 1))

    monkeypatch.setattr(elkai._elkai, "solve_problem", record)
    budget = 2.0
    primal.lkh_tour(_costs(), budget=budget)
    limit = float(re.search(r"TIME_LIMIT = ([\d.]+)", seen.read_text()).group(1))
    assert 0 < limit <= budget


@pytest.mark.parametrize("symmetry", [None, "432"])
def test_a_solve_keeps_its_limit_when_lkh_would_run_past_it(symmetry, monkeypatch):
    monkeypatch.setattr(elkai._elkai, "solve_problem", _sleeping_solver)
    p = RouteProblem(random_orientations(40, seed=6), symmetry=symmetry)
    limit = 3.0
    t = time.perf_counter()
    r = shortest_route(p, time_limit=limit, first_route="lkh")
    assert time.perf_counter() - t < limit + MARGIN
    assert sorted(r.labels) == list(range(1, 41))
    assert "LKH-3 gave no route within its share of the time" in r.proof
