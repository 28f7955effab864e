"""The deadline of branch-and-cut (routesearch.search.solve.exact.branchcut, .branching): no LP
and no strong-branching probe starts after it, and what it leaves open keeps its bound.

Independent reference written here: Held-Karp dynamic programming (tests/helpers.py) for the
optimum that no bound may exceed; the deadline is passed by moving branch-and-cut's clock on
from a heuristic, or given already past, so nothing here depends on how fast the machine is.
"""

from __future__ import annotations

import math
import time

import numpy as np
import pytest
from helpers import distances
from helpers import held_karp as held_karp_dp

import routesearch.search.solve.exact.branchcut as branchcut
from routesearch.core.grids import random_orientations
from routesearch.search.solve.exact.branchcut import branch_and_cut, slack_cost
from routesearch.search.solve.exact.branching import Pseudocosts, choose_edge
from routesearch.search.solve.exact.costs import tour_costs
from routesearch.search.solve.exact.cutloop import node_lp
from routesearch.search.solve.exact.lp import SubtourLP


def _problem(n, seed):
    a = distances(random_orientations(n, seed=seed), "quotient")
    c = tour_costs(n=n, closed=True, start=None, end=None, angles=a)
    iu, ju = np.triu_indices(c.size, 1)
    cost = c.edge_cost(iu, ju)
    keep = np.isfinite(cost)
    return a, c, iu[keep].astype(np.int64), ju[keep].astype(np.int64), cost[keep]


def _search(c, iu, ju, cost, upper, deadline, heuristic=None):
    return branch_and_cut(
        c.size,
        iu,
        ju,
        cost,
        fixed_one=np.zeros(len(iu), dtype=bool),
        upper=upper,
        prune_tol=1e-9,
        deadline=deadline,
        heuristic=heuristic,
    )


def test_no_time_left_gives_no_bound_and_no_tour():
    _, c, iu, ju, cost = _problem(10, 1)
    out = _search(c, iu, ju, cost, 100.0, time.perf_counter() - 1.0)
    assert out.status == "STOPPED" and out.bound == -math.inf and out.tour_edges is None
    assert out.nodes == 0


def test_strong_branching_probes_nothing_after_the_deadline():
    _, c, iu, ju, cost = _problem(14, 16)  # a root LP that is fractional
    lower, upper = np.zeros(len(iu)), np.ones(len(iu))
    lp = SubtourLP(c.size, iu, ju, cost, lower, upper, slack_cost(100.0))
    x, bound, _, _ = node_lp(lp, lower, upper, math.inf)
    assert np.any((x > 1e-6) & (x < 1 - 1e-6))  # a fractional root: there is a choice
    late = Pseudocosts(len(iu))
    e = choose_edge(lp, x, lower, upper, late, bound, time.perf_counter() - 1.0)
    assert late.count.sum() == 0 and 0 <= e < len(iu)
    timely = Pseudocosts(len(iu))
    choose_edge(lp, x, lower, upper, timely, bound, math.inf)
    assert timely.count.sum() > 0
    # the probes' time limit is not left behind for the LPs after them
    lp.set_bounds(lower, upper)
    lp.solve()
    assert lp.optimal


class _Clock:
    """``time`` for branchcut, whose clock a test can move on (no sleeping)."""

    def __init__(self):
        self.ahead = 0.0

    def perf_counter(self) -> float:
        return time.perf_counter() + self.ahead


@pytest.mark.parametrize("seed", [16, 24])  # fractional root LPs, trees of 3+ nodes
def test_a_node_open_when_the_time_ran_out_keeps_its_bound(monkeypatch, seed):
    n = 14
    a, c, iu, ju, cost = _problem(n, seed)
    optimum = held_karp_dp(a, closed=True)
    clock = _Clock()
    monkeypatch.setattr(branchcut, "time", clock)
    monkeypatch.setattr(branchcut, "HEURISTIC_EVERY", 1)  # called at the first node popped
    calls = []

    def uses_up_the_time(x):
        calls.append(len(calls))
        if len(calls) == 2:  # the root's call is the first
            clock.ahead = 3600.0
        return None

    # a poor route to start from: the tree cannot close by pruning at once
    out = _search(c, iu, ju, cost, optimum + 1.0, time.perf_counter() + 600.0, uses_up_the_time)
    assert len(calls) == 2
    assert out.status == "STOPPED"
    assert out.bound <= optimum + 1e-9


def test_no_heuristic_and_no_purge_when_the_root_lp_ends_past_the_deadline(monkeypatch):
    n = 14
    a, c, iu, ju, cost = _problem(n, 16)
    optimum = held_karp_dp(a, closed=True)
    clock = _Clock()
    monkeypatch.setattr(branchcut, "time", clock)
    real_node_lp = branchcut.node_lp

    def late_root(*args, **kwargs):
        out = real_node_lp(*args, **kwargs)
        clock.ahead = 3600.0  # the root's LP took all the time
        return out

    monkeypatch.setattr(branchcut, "node_lp", late_root)
    purged = []
    monkeypatch.setattr(SubtourLP, "purge", lambda self: purged.append(1) or 0)
    calls = []
    out = _search(
        c, iu, ju, cost, optimum + 1.0, time.perf_counter() + 600.0, lambda x: calls.append(x)
    )
    assert not calls and not purged
    assert out.status == "STOPPED" and out.bound <= optimum + 1e-9


def test_no_separation_round_starts_that_the_bounds_after_it_would_not_leave_time_for():
    _, c, iu, ju, cost = _problem(14, 16)  # a root LP whose first solve is not a tour
    lower, upper = np.zeros(len(iu)), np.ones(len(iu))
    lp = SubtourLP(c.size, iu, ju, cost, lower, upper, slack_cost(100.0))
    lp.finish_seconds = 3600.0  # longer than any time left below
    _, bound, _, _ = node_lp(lp, lower, upper, time.perf_counter() + 600.0)
    assert lp.cut_count == 0  # the first LP only
    fresh = SubtourLP(c.size, iu, ju, cost, lower, upper, slack_cost(100.0))
    _, full, _, _ = node_lp(fresh, lower, upper, math.inf)
    assert fresh.cut_count > 0 and bound <= full + 1e-9
    assert 0.0 < fresh.finish_seconds < 600.0  # measured, and kept for the next loop
