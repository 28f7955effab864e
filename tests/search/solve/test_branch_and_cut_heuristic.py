"""The route heuristic inside branch-and-cut (routesearch.search.solve.exact.branchcut): calls
that find nothing take at most a share of the search's time, calls that find a shorter route
are not held back, and neither changes what is proved.

Independent reference written here: Held-Karp dynamic programming (tests/helpers.py) for the
optimum. The heuristic's cost is simulated by moving branch-and-cut's clock on by a second per
call (no sleeping), so nothing here depends on how fast the machine is.
"""

from __future__ import annotations

import time

import numpy as np
import pytest
from helpers import distances
from helpers import held_karp as held_karp_dp

import routesearch.search.solve.exact.branchcut as branchcut
from routesearch.core.grids import random_orientations
from routesearch.search.solve.exact.branchcut import branch_and_cut
from routesearch.search.solve.exact.costs import tour_costs


class _Clock:
    """``time`` for branchcut, whose clock a heuristic moves on."""

    def __init__(self):
        self.ahead = 0.0

    def perf_counter(self) -> float:
        return time.perf_counter() + self.ahead


def _run(monkeypatch, seed, finds_shorter):
    n = 14
    a = distances(random_orientations(n, seed=seed), "quotient")
    c = tour_costs(n=n, closed=True, start=None, end=None, angles=a)
    iu, ju = np.triu_indices(c.size, 1)
    cost = c.edge_cost(iu, ju)
    optimum = held_karp_dp(a, closed=True)
    clock = _Clock()
    monkeypatch.setattr(branchcut, "time", clock)
    monkeypatch.setattr(branchcut, "HEURISTIC_EVERY", 1)
    upper = optimum + 1.0  # a poor start: the tree cannot close by pruning at once
    calls = []

    def one_second(x):
        calls.append(clock.perf_counter())
        clock.ahead += 1.0
        # a "route" shorter each time yet never below the optimum: pruning stays sound
        return upper - 1e-3 * len(calls) if finds_shorter else None

    out = branch_and_cut(
        c.size,
        iu.astype(np.int64),
        ju.astype(np.int64),
        cost,
        fixed_one=np.zeros(len(iu), dtype=bool),
        upper=upper,
        prune_tol=1e-9,
        deadline=time.perf_counter() + 1e6,
        heuristic=one_second,
    )
    return out, calls, optimum


@pytest.mark.parametrize("seed", [16, 24])  # fractional root LPs, trees of several nodes
def test_fruitless_calls_keep_to_their_share_of_the_time(monkeypatch, seed):
    out, calls, optimum = _run(monkeypatch, seed, finds_shorter=False)
    assert out.status == "OPTIMAL" and abs(out.bound - optimum) < 1e-6
    assert out.nodes > branchcut.HEURISTIC_EVERY + 1  # later calls were due
    # each call costs 1 s, the tree itself milliseconds: after the root's call, the calls
    # so far always exceed their share of the time, so none follows
    assert len(calls) == 1


@pytest.mark.parametrize("seed", [16, 24])
def test_calls_that_find_shorter_routes_go_on(monkeypatch, seed):
    out, calls, optimum = _run(monkeypatch, seed, finds_shorter=True)
    assert len(calls) > 1
    assert out.bound <= optimum + 1e-9
