"""The Held-Karp 1-tree bound without an n x n table (routesearch.search.solve.exact.sparsebound).

References: the dense 1-tree (Prim on the complete graph, onetree.one_tree) for the same
penalties; brute-force Kruskal over every pair (scipy on the dense matrix) below a threshold;
Held-Karp dynamic programming for optima.
"""

from __future__ import annotations

import math
import tracemalloc

import numpy as np
import pytest
from helpers import distances
from helpers import held_karp as held_karp_dp
from scipy.sparse.csgraph import connected_components, minimum_spanning_tree

from bench.families import clusters
from routesearch.core.grids import random_orientations
from routesearch.core.neighbours import OrientationTree
from routesearch.search.solve.exact.costs import tour_costs
from routesearch.search.solve.exact.onetree import bound_margin, one_tree
from routesearch.search.solve.exact.sparsebound import sparse_bound


def _case(q, closed, seed):
    c = tour_costs(n=len(q), closed=closed, start=None, end=None, q=q)
    rng = np.random.default_rng(seed)
    pi = rng.normal(0.0, 0.02, c.size - 1)
    return c, pi


@pytest.mark.parametrize("closed", [False, True])
@pytest.mark.parametrize("shape", ["random", "clusters"])
def test_sparse_bound_equals_dense_bound(shape, closed):
    q = random_orientations(300, seed=3) if shape == "random" else clusters(10, 30, 2.0, seed=3)
    c, pi = _case(q, closed, 4)
    b = sparse_bound(c, pi, OrientationTree(q))
    dense = one_tree(c, pi)
    assert b.exact
    assert b.value == pytest.approx(dense.value, abs=1e-9)
    assert b.bound <= dense.value - bound_margin(c, pi, dense.value) + 1e-9


def test_lowered_threshold_stays_below_the_minimum_spanning_tree():
    q = clusters(6, 20, 1.0, seed=5)
    c, pi = _case(q, True, 6)
    m = c.size - 1
    w = c.dense + pi[:, None] + pi[None, :]
    for tau in (0.02, 0.05, 0.2):
        b = sparse_bound(c, pi, OrientationTree(q), tau=tau)
        # brute force: Kruskal over every pair below tau, + (components - 1) tau
        low = np.where(np.triu(w < tau, 1), w - w.min() + 1.0, 0.0)
        t = minimum_spanning_tree(low).tocoo()
        k, _ = connected_components(t, directed=False)
        forest = math.fsum((w[t.row, t.col]).tolist())
        special = np.sort(c.special + pi)[:2].sum()
        expect = forest + (k - 1) * tau + special - 2 * pi.sum()
        assert b.components == k
        assert b.value == pytest.approx(expect, abs=1e-9)
        assert b.value <= one_tree(c, pi).value + 1e-9
    assert m == len(pi)


@pytest.mark.parametrize("closed", [False, True])
def test_sparse_bound_below_the_optimum(closed):
    q = clusters(3, 4, 3.0, seed=7)
    c, pi = _case(q, closed, 8)
    b = sparse_bound(c, pi, OrientationTree(q))
    assert b.bound <= held_karp_dp(distances(q, "quotient"), closed=closed) + 1e-12


def test_sparse_bound_holds_no_n_by_n_array():
    n = 6000  # an n x n float table would take 288 MB
    q = random_orientations(n, seed=9)
    c = tour_costs(n=n, closed=False, start=None, end=None, q=q)
    assert c.dense is None
    tree = OrientationTree(q)
    tracemalloc.start()
    sparse_bound(c, np.zeros(n), tree)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    assert peak < 40e6
