"""The cut pool of the exact solver's LP (routesearch.search.solve.exact.lp.SubtourLP.purge).

Independent references written here: HiGHS's own row activities (the rows it holds must be the
rows the pool's bookkeeping says), the LP's optimum before the purge (slack rows taken out do
not change it), each pooled row's inequality evaluated from its definition, and Held-Karp
dynamic programming (tests/helpers.py) for the optimum that branch-and-cut must reach when it
purges at every node.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from helpers import distances
from helpers import held_karp as held_karp_dp

import routesearch.search.solve.exact.branchcut as branchcut
from routesearch.core.grids import random_orientations
from routesearch.search.solve.exact import LENGTH_TOL
from routesearch.search.solve.exact.branchcut import branch_and_cut, slack_cost
from routesearch.search.solve.exact.costs import tour_costs
from routesearch.search.solve.exact.cutloop import node_lp
from routesearch.search.solve.exact.lp import SubtourLP


def _problem(n, seed, closed=True, start=None, end=None):
    a = distances(random_orientations(n, seed=seed), "quotient")
    c = tour_costs(n=n, closed=closed, start=start, end=end, angles=a)
    iu, ju = np.triu_indices(c.size, 1)
    cost = c.edge_cost(iu, ju)
    keep = np.isfinite(cost)
    iu, ju, cost = iu[keep].astype(np.int64), ju[keep].astype(np.int64), cost[keep]
    fixed = (ju == c.size - 1) & np.isin(iu, c.forced)
    return a, c, iu, ju, cost, fixed


def _root(n, seed):
    _, c, iu, ju, cost, fixed = _problem(n, seed)
    lp = SubtourLP(c.size, iu, ju, cost, fixed.astype(float), np.ones(len(iu)), slack_cost(1e3))
    lower, upper = fixed.astype(float), np.ones(len(iu))
    x, bound, _, _ = node_lp(lp, lower, upper, math.inf)
    return lp, x, bound, lower, upper


def _row_value(what, cols, ei, ej, x):
    """A pooled row's left-hand side, from its definition (not from its column list)."""
    kind, arg = what
    if kind == "S":
        return float(x[arg[ei] != arg[ej]].sum())
    if kind == "C":  # a comb: x(E(H)) + sum_i x(E(T_i))
        handle, teeth = arg
        return float(x[handle[ei] & handle[ej]].sum()) + sum(
            float(x[t[ei] & t[ej]].sum()) for t in teeth
        )
    inside = arg[ei] & arg[ej]
    teeth = np.setdiff1d(cols, np.nonzero(inside)[0])
    return float(x[inside].sum() + x[teeth].sum())


@pytest.mark.parametrize("seed", [0, 1, 3])
def test_purge_keeps_the_optimum_and_highs_holds_the_rows_it_says(seed):
    lp, _, _, lower, upper = _root(14, seed)
    before = lp.objective()
    cuts = lp.cut_count
    lp.purge()
    assert lp.cut_count == cuts and not (lp.cut_sets & set(lp.pool))
    x, _ = lp.solve()
    assert lp.optimal and lp.objective() == pytest.approx(before, abs=1e-9)
    # HiGHS's row activities are the rows' sums over the edge columns (slacks are at 0)
    sol = lp.h.getSolution()
    col_value = np.asarray(sol.col_value)
    edge_cols = set(lp.col.tolist())
    slack_value = [col_value[c] for c in range(lp.n_cols) if c not in edge_cols]
    assert np.allclose(slack_value, 0.0, atol=1e-9)
    a, _, _, _ = lp.matrix()
    assert np.allclose(a.T @ x, np.asarray(sol.row_value), atol=1e-9)
    # the real bound still holds and is the LP's value
    bound, _ = lp.safe_bound(np.asarray(sol.row_dual), lower, upper)
    assert bound <= lp.objective() + 1e-12 and bound == pytest.approx(before, abs=1e-8)


@pytest.mark.parametrize("seed", [1, 3, 7])
def test_violated_pool_rows_come_back_and_others_stay(seed):
    lp, x, _, _, _ = _root(14, seed)
    assert lp.purge() > 0  # these seeds leave slack rows at the root
    pooled = dict(lp.pool)
    assert not lp.restore_violated(x)  # the optimum the rows were slack at violates none
    assert set(lp.pool) == set(pooled)
    # x = 0 violates every subtour row (x(delta(S)) >= 2) and no blossom row (<=)
    zero = np.zeros(lp.m)
    assert lp.restore_violated(zero)
    for key, (what, cols, lo, hi, _) in pooled.items():
        value = _row_value(what, cols, lp.ei, lp.ej, zero)
        violated = value < lo - 1e-6 or value > hi + 1e-6
        assert (key in lp.cut_sets) == violated and (key in lp.pool) == (not violated)
    x2, _ = lp.solve()  # the LP with the rows back is whole again
    assert lp.optimal


@pytest.mark.parametrize("seed", [1, 3])
def test_pooled_rows_come_back_exactly_when_violated_through_cycles_of_purging(seed):
    """Rows are pooled, put back (by a violation, or found again by a separation) and pooled
    again: each time exactly the rows that ``x`` violates, by their definitions, come back,
    each once."""
    lp, x, _, _, _ = _root(30, seed)
    rng = np.random.default_rng(seed)
    assert lp.purge() > 0
    for cycle in range(6):
        for _ in range(2 if cycle == 1 else 0):
            # separation finds pooled subtour sets again (they leave the pool), the purge
            # pools them again, twice before the next look at the pool
            for what, *_ in [e for e in lp.pool.values() if e[0][0] == "S"]:
                lp.add_cut(what[1])
            x, _ = lp.solve()
            lp.purge()
        pooled = dict(lp.pool)
        y = [x, np.zeros(lp.m), rng.uniform(0.0, 0.2, lp.m)][cycle % 3]
        rows_before = len(lp.rows)
        lp.restore_violated(y)
        violated = {
            key
            for key, (what, cols, lo, hi, _) in pooled.items()
            if not lo - 1e-6 <= _row_value(what, cols, lp.ei, lp.ej, y) <= hi + 1e-6
        }
        assert {k for k in pooled if k in lp.cut_sets} == violated
        assert set(lp.pool) == set(pooled) - violated
        assert len(lp.rows) == rows_before + len(violated)  # each row once
        x, _ = lp.solve()
        assert lp.optimal
        lp.purge()


ROUTES = [
    (10, 0, True, None, None),
    (11, 2, False, None, None),
    (11, 4, False, 1, None),
    (10, 6, False, 0, 4),
]


@pytest.mark.parametrize(("n", "seed", "closed", "start", "end"), ROUTES)
def test_branch_and_cut_purging_at_every_node_matches_dynamic_programming(
    n, seed, closed, start, end, monkeypatch
):
    monkeypatch.setattr(branchcut, "PURGE_EVERY", 1)
    a, c, iu, ju, cost, fixed = _problem(n, seed, closed, start, end)
    out = branch_and_cut(
        c.size, iu, ju, cost, fixed_one=fixed, upper=1e3, prune_tol=0.0, deadline=math.inf
    )
    opt = held_karp_dp(a, closed=closed, start=start, end=end)
    assert out.status == "OPTIMAL"
    assert abs(out.tour_length - opt) <= LENGTH_TOL and out.bound <= opt + LENGTH_TOL
