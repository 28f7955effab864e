"""The priced root LP of the exact solver (routesearch.search.solve.exact.root).

Independent references written here: reduced costs by brute force over every pair from the
rows' definitions; the subtour LP of the complete graph solved with every edge as a column
(HiGHS, separation by networkx's Stoer-Wagner); optimal tours by a plain DFJ formulation in
HiGHS's MIP solver with subtour constraints added until the solution is one cycle; and Held-Karp
dynamic programming on small sets.
"""

from __future__ import annotations

import math
import time

import highspy
import networkx as nx
import numpy as np
import pytest
from helpers import distances
from helpers import held_karp as held_karp_dp

from bench.families import clusters, curve, mixture, near_ties
from routesearch.core.grids import random_orientations
from routesearch.search.solve.exact import solve_exact
from routesearch.search.solve.exact.costs import candidate_edges, tour_costs
from routesearch.search.solve.exact.root import full_costs, outside_reduced_costs, root_lp


def _costs(q, closed, start=None, end=None):
    return tour_costs(n=len(q), closed=closed, start=start, end=end, q=q)


def _root(q, closed, *, k=4, start=None, end=None):
    c = _costs(q, closed, start, end)
    i, j, _ = candidate_edges(c, k)
    return c, root_lp(c, (i, j), upper=100.0, deadline=time.perf_counter() + 60)


def _brute_reduced_costs(c, lp, y):
    """r_ij = c_ij - sum over rows of y_row * coefficient, coefficients from the definitions."""
    n = lp.n
    r = np.array(c, dtype=float)
    for row, (kind, arg) in enumerate(lp.defs):
        for i in range(n):
            for j in range(i + 1, n):
                if kind == "deg":
                    a = float(i == arg or j == arg)
                elif kind == "S":
                    a = float(arg[i] != arg[j])
                else:
                    a = float(arg[i] and arg[j])
                r[i, j] -= y[row] * a
    return r


def _with_ties_and_antipodes(seed):
    q = clusters(3, 6, 2.0, seed=seed)
    # a duplicate, an antipode (the same orientation under the quotient metric) and a tie
    return np.vstack([q, q[:2], -q[2:4]])


@pytest.mark.parametrize("closed", [False, True])
@pytest.mark.parametrize("seed", [1, 2])
def test_pricing_matches_brute_force(closed, seed):
    q = _with_ties_and_antipodes(seed)
    c, root = _root(q, closed)
    full = full_costs(c)
    r_lo = outside_reduced_costs(c, root.lp, root.y)
    brute = _brute_reduced_costs(full, root.lp, root.y)
    out = np.isfinite(r_lo)
    iu = np.triu(np.ones_like(out), 1) & np.isfinite(full)
    in_lp = np.zeros_like(out)
    in_lp[np.minimum(root.lp.ei, root.lp.ej), np.maximum(root.lp.ei, root.lp.ej)] = True
    assert np.array_equal(out, iu & ~in_lp)  # every outside edge is priced, no other
    assert np.all(r_lo[out] <= brute[out] + 1e-15)
    assert np.all(brute[out] - r_lo[out] < 1e-9)
    # after pricing, no edge outside the LP has a negative reduced cost
    assert root.complete and np.all(brute[out] >= -1e-8)


def _degree_model(full, *, integer):
    """HiGHS with a column per edge of the complete graph and the degree equations."""
    n = len(full)
    pairs = [(i, j) for i in range(n) for j in range(i + 1, n) if np.isfinite(full[i, j])]
    k = len(pairs)
    h = highspy.Highs()
    h.setOptionValue("output_flag", False)
    h.addCols(k, [full[p] for p in pairs], [0.0] * k, [1.0] * k, 0, [], [], [])
    if integer:
        h.setOptionValue("mip_rel_gap", 0.0)
        h.changeColsIntegrality(k, list(range(k)), [highspy.HighsVarType.kInteger] * k)
    for v in range(n):
        cols = [e for e, (i, j) in enumerate(pairs) if v in (i, j)]
        h.addRow(2.0, 2.0, len(cols), cols, [1.0] * len(cols))
    return h, pairs


def _add_subtour(h, pairs, s):
    cols = [e for e, (i, j) in enumerate(pairs) if (i in s) != (j in s)]
    h.addRow(2.0, highspy.kHighsInf, len(cols), cols, [1.0] * len(cols))


def _support(n, pairs, x, at_least):
    g = nx.Graph()
    g.add_nodes_from(range(n))
    for e, (i, j) in enumerate(pairs):
        if x[e] > at_least:
            g.add_edge(i, j, weight=x[e])
    return g


def _subtour_lp_complete(full):
    """The subtour LP on every edge of the complete graph (exact separation, Stoer-Wagner)."""
    h, pairs = _degree_model(full, integer=False)
    while True:
        h.run()
        g = _support(len(full), pairs, h.getSolution().col_value, 1e-9)
        if nx.is_connected(g):
            cut, (side, _) = nx.stoer_wagner(g)
        else:
            cut, side = 0.0, next(iter(nx.connected_components(g)))
        if cut >= 2 - 1e-7:
            return h.getInfo().objective_function_value
        _add_subtour(h, pairs, set(side))


def _dfj_optimum(full):
    """Shortest tour by a plain DFJ MIP: subtour constraints on the components of each
    integral solution, until it is one cycle."""
    h, pairs = _degree_model(full, integer=True)
    while True:
        h.run()
        x = h.getSolution().col_value
        comps = list(nx.connected_components(_support(len(full), pairs, x, 0.5)))
        if len(comps) == 1:
            return math.fsum(full[p] for e, p in enumerate(pairs) if x[e] > 0.5)
        for s in comps:
            _add_subtour(h, pairs, s)


@pytest.mark.parametrize("closed", [False, True])
def test_root_bound_between_subtour_lp_and_optimum(closed):
    q = clusters(4, 6, 3.0, seed=5)
    c, root = _root(q, closed)
    full = full_costs(c)
    lp_value = _subtour_lp_complete(full)
    opt = _dfj_optimum(full)
    assert root.bound >= lp_value - 1e-7  # at least the subtour bound of the complete graph
    assert root.bound <= opt + 1e-12  # and a lower bound


def test_root_bound_with_fixed_ends_below_dynamic_programming():
    q = curve(11, seed=3)
    a = distances(q, "quotient")
    c, root = _root(q, False, start=2, end=7)
    assert root.bound <= held_karp_dp(a, start=2, end=7) + 1e-12


FAMILY_SETS = {
    "clusters": lambda: clusters(5, 8, 2.0, seed=11),
    "tight-clusters": lambda: clusters(6, 6, 0.5, seed=12),
    "curve": lambda: curve(40, seed=13),
    "near-ties": lambda: near_ties("T", 3, seed=14),
    "mixture": lambda: mixture(40, seed=15),
    "random": lambda: random_orientations(40, seed=16),
}


@pytest.mark.parametrize("closed", [False, True])
@pytest.mark.parametrize("name", sorted(FAMILY_SETS))
def test_families_proved_optimal_as_a_dfj_mip_finds(name, closed):
    q = FAMILY_SETS[name]()
    out = solve_exact(q, closed=closed, time_limit=60)
    full = full_costs(_costs(q, closed))
    opt = _dfj_optimum(full)
    assert out.status == "OPTIMAL"
    assert out.length == pytest.approx(opt, abs=1e-9)
    assert out.lower_bound <= opt + 1e-12


def test_survivors_beyond_the_limit_enter_nothing():
    from routesearch.search.solve.exact.root import add_survivors

    q = random_orientations(40, seed=6)
    c, root = _root(q, closed=True)
    m = root.lp.m
    # a loose upper bound: every edge outside the LP survives elimination
    outside = int(np.isfinite(outside_reduced_costs(c, root.lp, root.y)).sum())
    assert add_survivors(root, c, upper=1e3, tol=0.0, limit=outside - 1) is None
    assert root.lp.m == m
    excluded = add_survivors(root, c, upper=1e3, tol=0.0, limit=outside)
    assert excluded == math.inf and root.lp.m == m + outside
