"""The first route keeps its budget: a short one is spent on one local-search run, which looks
at the clock between kicks, not on merged runs whose merge overran it."""

from __future__ import annotations

import time

import pytest

from routesearch.core.grids import random_orientations
from routesearch.core.metrics import angle_matrix
from routesearch.search.solve.exact import primal
from routesearch.search.solve.exact.costs import tour_costs
from routesearch.search.solve.exact.ils import ils_tour, neighbour_lists


def _costs(n: int, seed: int = 3, **ends):
    q = random_orientations(n, seed)
    kw = {"start": None, "end": None, **ends}
    return tour_costs(n=n, closed=False, q=q, angles=angle_matrix(q, "quotient"), **kw)


def _no_merge(*args, **kwargs):
    raise AssertionError("merged runs on a budget below MERGED_RUNS_MIN_SECONDS")


@pytest.mark.parametrize("ends", [{}, {"start": 2}, {"start": 2, "end": 9}])
def test_a_short_budget_gets_one_run_and_a_whole_route(ends, monkeypatch):
    costs = _costs(60, **ends)
    nbr = neighbour_lists(costs)
    ils_tour(costs, list(range(costs.size)), kicks=1, deadline=time.perf_counter() + 60)  # loaded
    monkeypatch.setattr(primal, "ils_runs", _no_merge)
    budget = 0.5 * primal.MERGED_RUNS_MIN_SECONDS
    tour, source = primal.first_tour(costs, budget=budget, nbr=nbr, use_lkh=False)
    assert source.startswith("iterated 2-opt/3-opt/Or-opt from nearest neighbour")
    assert sorted(tour) == list(range(costs.size))
    sp = costs.size - 1
    i = tour.index(sp)
    assert set(ends.values()) <= {tour[i - 1], tour[(i + 1) % len(tour)]}  # fixed ends stay
    nearest = primal.two_opt_tour(costs, deadline=0.0)  # nearest neighbour, no move made
    assert costs.tour_length(tour) <= costs.tour_length(nearest) + 1e-12


def test_a_long_budget_still_gets_the_merged_runs(monkeypatch):
    costs = _costs(30)
    ils_tour(costs, list(range(costs.size)), kicks=1, deadline=time.perf_counter() + 60)
    monkeypatch.setattr(primal, "ils_runs", _no_merge)
    with pytest.raises(AssertionError, match="merged runs"):
        primal.first_tour(costs, budget=2 * primal.MERGED_RUNS_MIN_SECONDS, use_lkh=False)
