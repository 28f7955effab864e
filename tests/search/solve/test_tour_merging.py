"""Tour merging: the shortest tour through the union of a few tours' edges, checked against
a brute force over every Hamiltonian cycle of that graph."""

from __future__ import annotations

import math
import time

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from routesearch.core.grids import random_orientations
from routesearch.search.solve.exact.costs import tour_costs
from routesearch.search.solve.exact.ils import ils_tour
from routesearch.search.solve.exact.merge import POOL_SIZE, TourPool, ils_runs, merge_tours


def _edges(tour) -> set[tuple[int, int]]:
    return {(min(a, b), max(a, b)) for a, b in zip(tour, tour[1:] + tour[:1], strict=True)}


def _brute_merge(costs, tours) -> float:
    """The shortest cycle through every node on the union of the tours' edges that keeps the
    edges all of them share (what :func:`merge_tours` is defined to find), by depth-first
    search over every Hamiltonian cycle of the union graph."""
    union = set().union(*(_edges(t) for t in tours))
    common = set.intersection(*(_edges(t) for t in tours))
    size = costs.size
    adj: dict[int, list[int]] = {v: [] for v in range(size)}
    for a, b in union:
        adj[a].append(b)
        adj[b].append(a)
    best = math.inf

    def extend(path, seen):
        nonlocal best
        if len(path) == size:
            cycle = list(path)
            if path[0] in adj[path[-1]] and common <= _edges(cycle):
                best = min(best, costs.tour_length(cycle))
            return
        for v in adj[path[-1]]:
            if v not in seen:
                seen.add(v)
                path.append(v)
                extend(path, seen)
                path.pop()
                seen.discard(v)

    extend([size - 1], {size - 1})
    return best


def _random_tours(costs, rng, k):
    size = costs.size
    return [rng.permutation(size).tolist() for _ in range(k)]


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 10_000), k=st.integers(2, 5), closed=st.booleans())
def test_merge_is_the_shortest_cycle_of_the_union(seed, k, closed):
    n = 8
    costs = tour_costs(n=n, closed=closed, start=None, end=None, q=random_orientations(n, seed))
    rng = np.random.default_rng(seed)
    tours = _random_tours(costs, rng, k)
    merged = merge_tours(costs, tours, time.perf_counter() + 60)
    assert sorted(merged) == list(range(costs.size))
    assert _edges(merged) <= set().union(*(_edges(t) for t in tours))
    want = min(_brute_merge(costs, tours), min(map(costs.tour_length, tours)))
    assert abs(costs.tour_length(merged) - want) <= 1e-9


def test_merge_keeps_fixed_ends():
    n = 9
    costs = tour_costs(n=n, closed=False, start=2, end=6, q=random_orientations(n, 3))
    runs = [
        ils_tour(costs, list(range(costs.size)), kicks=5, deadline=time.perf_counter() + 9, seed=s)[
            0
        ]
        for s in range(4)
    ]
    merged = merge_tours(costs, runs, time.perf_counter() + 60)
    sp = costs.size - 1
    i = merged.index(sp)
    assert {merged[i - 1], merged[(i + 1) % len(merged)]} == {2, 6}
    assert costs.tour_length(merged) <= min(map(costs.tour_length, runs)) + 1e-12


def test_pool_keeps_the_shortest_distinct_tours():
    costs = tour_costs(n=12, closed=True, start=None, end=None, q=random_orientations(12, 4))
    rng = np.random.default_rng(0)
    pool = TourPool(costs)
    tours = _random_tours(costs, rng, 3 * POOL_SIZE)
    for t in tours + tours[:5]:  # the repeats are not kept twice
        pool.add(t)
    lengths = [v for v, _ in pool.tours]
    assert lengths == sorted(lengths)
    assert len(pool.tours) == POOL_SIZE
    assert lengths == sorted(map(costs.tour_length, tours))[:POOL_SIZE]


def test_runs_are_reproducible_for_a_seed():
    n = 60
    costs = tour_costs(n=n, closed=True, start=None, end=None, q=random_orientations(n, 8))
    start = list(range(costs.size))

    def once():
        tour, kicks, _ = ils_runs(
            costs, start, kicks=200, deadline=time.perf_counter() + 120, seed=5, keep={}, nbr=None
        )
        return tour, kicks

    assert once() == once()
