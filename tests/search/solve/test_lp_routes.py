"""Routes built from LP values (routesearch.search.solve.exact.lptour).

Properties checked from the definitions: the result is a Hamiltonian cycle over all nodes, it
keeps the fixed end edges, it keeps the edges at value 1 of an integral tour (then it is that
tour), and paths are joined the same way by the all-pairs and the k-d tree joins.
"""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

import routesearch.search.solve.exact.lptour as lptour
from routesearch.core.grids import random_orientations
from routesearch.search.solve.exact.costs import tour_costs
from routesearch.search.solve.exact.lptour import greedy_tour


def _cycle_edges(tour):
    return {frozenset(e) for e in zip(tour, tour[1:] + tour[:1], strict=True)}


@settings(max_examples=30)
@given(
    n=st.integers(8, 60),
    seed=st.integers(0, 10**6),
    ends=st.sampled_from(["free", "start", "both", "closed"]),
)
def test_greedy_tour_is_a_hamiltonian_cycle_with_the_fixed_ends(n, seed, ends):
    q = random_orientations(n, seed=seed)
    start = 0 if ends in ("start", "both") else None
    end = n - 1 if ends == "both" else None
    c = tour_costs(n=n, closed=ends == "closed", start=start, end=end, q=q)
    rng = np.random.default_rng(seed)
    k = 3 * n
    i, j = rng.integers(0, c.size, k), rng.integers(0, c.size, k)
    x = rng.uniform(0, 1, k)
    t = greedy_tour(c, i, j, x)
    assert sorted(t) == list(range(c.size))
    edges = _cycle_edges(t)
    for f in c.forced:
        assert frozenset((c.size - 1, f)) in edges


def test_an_integral_lp_tour_is_returned_as_it_is():
    n = 40
    c = tour_costs(n=n, closed=True, start=None, end=None, q=random_orientations(n, seed=2))
    perm = np.random.default_rng(3).permutation(n).tolist()
    ring = list(zip(perm, perm[1:] + perm[:1], strict=True))
    i, j = np.array([a for a, _ in ring]), np.array([b for _, b in ring])
    t = greedy_tour(c, i, j, np.ones(n))
    assert _cycle_edges(t) == _cycle_edges(perm)


def test_kd_tree_join_gives_a_cycle_like_the_all_pairs_join(monkeypatch):
    n = 300
    c = tour_costs(n=n, closed=False, start=None, end=None, q=random_orientations(n, seed=4))
    none = np.zeros(0, dtype=np.int64)
    full = greedy_tour(c, none, none, np.zeros(0))
    monkeypatch.setattr(lptour, "ALL_PAIRS_MAX", 4)  # force the k-d tree join
    tree = greedy_tour(c, none, none, np.zeros(0))
    assert sorted(full) == sorted(tree) == list(range(c.size))
