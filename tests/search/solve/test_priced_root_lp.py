"""The root LP priced block by block, with or without a stored matrix, its duals refined on the
basis, and the sets too large for branch-and-cut that get it.

References: the dense reduced costs of every outside edge (``outside_reduced_costs``, itself
checked against the rows' definitions in test_root_lp.py), the same LP on a stored matrix, the
dual equations of the basic columns summed exactly here, and the optimum proved by the dense
path's branch-and-cut.
"""

from __future__ import annotations

import math
import time

import numpy as np
import pytest

import routesearch.search.solve.exact.costs as costs_mod
import routesearch.search.solve.exact.solver as solver_mod
from bench.families import clusters, curve
from routesearch.core.grids import hopf_grid, random_orientations
from routesearch.search.solve.exact import solve_exact
from routesearch.search.solve.exact.costs import candidate_edges, tour_costs
from routesearch.search.solve.exact.root import outside_reduced_costs, root_lp, scan_outside

ENDS = [(False, None, None), (True, None, None), (False, 2, 9)]


def _costs(q, closed, start, end, *, sparse=False):
    with pytest.MonkeyPatch.context() as mp:
        if sparse:
            mp.setattr(costs_mod, "DENSE_LIMIT", 0)
        c = tour_costs(n=len(q), closed=closed, start=start, end=end, q=q)
    assert (c.dense is None) == sparse
    return c


def _root(c, k=4):
    i, j, _ = candidate_edges(c, k)
    return root_lp(c, (i, j), upper=100.0, deadline=time.perf_counter() + 60)


@pytest.mark.parametrize(("closed", "start", "end"), ENDS)
@pytest.mark.parametrize("seed", [3, 4])
def test_priced_lp_without_a_stored_matrix_proves_the_same_bound(closed, start, end, seed):
    q = clusters(4, 8, 3.0, seed=seed)
    dense = _root(_costs(q, closed, start, end))
    sparse = _root(_costs(q, closed, start, end, sparse=True))
    assert sparse.complete and dense.complete
    assert sparse.bound == pytest.approx(dense.bound, abs=1e-9)


@pytest.mark.parametrize("closed", [False, True])
def test_scan_lists_thresholds_sums_and_minimum_as_the_dense_reduced_costs(closed):
    c = _costs(random_orientations(30, seed=8), closed, None, None)
    root = _root(c, k=3)
    r = outside_reduced_costs(c, root.lp, root.y)
    finite = r[np.isfinite(r)]
    below = float(np.quantile(finite, 0.3))
    got = scan_outside(c, root.lp, root.y, below)
    assert got is not None
    want = np.argwhere(r < below)
    assert sorted(zip(got.i.tolist(), got.j.tolist(), strict=True)) == sorted(map(tuple, want))
    assert got.r.tolist() == sorted(got.r.tolist())
    assert got.rest_min == float(finite[finite >= below].min())
    assert got.negative_sum == pytest.approx(math.fsum(finite[finite < 0].tolist()), abs=1e-15)
    most = scan_outside(c, root.lp, root.y, below, most=5)
    assert most is not None and most.r.tolist() == np.sort(finite)[:5].tolist()
    assert scan_outside(c, root.lp, root.y, below, limit=len(want) - 1) is None
    assert scan_outside(c, root.lp, root.y, below, limit=len(want)) is not None


def _basic_residuals(lp, y) -> np.ndarray:
    """``c_j - a_j^T y`` of every basic edge column, summed exactly, from the rows' own column
    lists (not from the matrix the refinement uses)."""
    _, basic = lp.h.getBasicVariables()
    edge_of = {int(col): e for e, col in enumerate(lp.col.tolist())}
    rows_of: dict[int, list[tuple[int, float]]] = {}
    for r, (cols, _, _, coef) in enumerate(lp.rows):
        for e, a in zip(cols.tolist(), coef.tolist(), strict=True):
            rows_of.setdefault(e, []).append((r, a))
    out = []
    for v in np.asarray(basic).tolist():
        if v >= 0 and v in edge_of:
            e = edge_of[v]
            terms = [-a * float(y[r]) for r, a in rows_of[e]]
            out.append(math.fsum([float(lp.cost[e]), *terms]))
    return np.array(out)


@pytest.mark.parametrize("closed", [False, True])
def test_refined_duals_solve_the_basis_equations_and_sharpen_a_degenerate_bound(closed):
    # the Hopf grid's many equal distances make the LP degenerate: many columns whose reduced
    # cost is 0 in exact arithmetic
    c = _costs(hopf_grid(0), closed, None, None)
    root = _root(c, k=6)
    lp = root.lp
    lower, upper = lp.bounds
    x, y = lp.solve()
    assert lp.optimal
    refined = lp.refined_duals(y)
    before = np.abs(_basic_residuals(lp, y)).max()
    after = np.abs(_basic_residuals(lp, refined)).max()
    assert after < max(before, 1e-12)  # near rounding, never worse than a tolerance
    plain, _ = lp.safe_bound(y, lower, upper)
    sharp, _ = lp.safe_bound(refined, lower, upper, exact=True)
    assert sharp >= lp.safe_bound(refined, lower, upper)[0]  # exact sums only lift it
    assert sharp >= plain - 1e-12
    assert sharp <= lp.objective() + 1e-12 and sharp >= lp.objective() - 1e-10
    optimum = solve_exact(hopf_grid(0), closed=closed, time_limit=60)
    assert optimum.status == "OPTIMAL" and sharp <= optimum.length + 1e-12


def test_sets_above_branch_and_cut_get_the_priced_lp_and_its_bound_is_valid():
    q = curve(60, seed=2)
    reference = solve_exact(q, time_limit=60, seed=1)
    assert reference.status == "OPTIMAL"
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(solver_mod, "BRANCH_CUT_MAX", 20)
        mp.setattr(solver_mod, "PRICED_LP_MAX", 100)
        out = solve_exact(q, time_limit=30, seed=1)
    assert "pricing rounds over every pair" in out.proof
    assert out.stats["lp_bound"] >= out.stats["held_karp"] - 1e-12
    assert out.lower_bound <= reference.length + 1e-12
    assert out.length >= reference.length - 1e-12
