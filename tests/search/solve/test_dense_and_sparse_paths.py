"""The exact solver's two paths agree: n x n tables (dense) or neighbour lists with arcs computed
on demand (sparse, above ``DENSE_LIMIT``).

The sparse path is forced on small sets by lowering ``DENSE_LIMIT`` (the one threshold both
:mod:`.costs` and :mod:`.solver` read). References: the Held-Karp subset dynamic programme
(tests/helpers.py) on up to 12 orientations, and on larger sets the dense path's proved optimum
(branch-and-cut), against which the sparse path's route and bound must bracket correctly.

The sparse path has no branch-and-cut (its answer is the best route and the Held-Karp bound),
so it proves only where that bound meets the route: the sets of
``test_both_paths_prove_the_same_optimum`` are such sets (orientations along a curve, rotation
groups).
"""

from __future__ import annotations

import contextlib

import numpy as np
import pytest
from helpers import distances
from helpers import held_karp as held_karp_dp
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import routesearch.search.solve.exact.costs as costs_mod
import routesearch.search.solve.exact.solver as solver_mod
from bench.families import curve
from routesearch.core.grids import group_orientations, random_orientations
from routesearch.search.solve.exact import LENGTH_TOL, solve_exact

ENDS = [(False, None, None), (True, None, None), (False, 3, None), (False, 2, 5)]


@contextlib.contextmanager
def _path(path: str):
    """Run the solver on ``path`` ("dense" or "sparse") and check it took that path."""
    seen = []
    real = solver_mod.tour_costs
    with pytest.MonkeyPatch.context() as mp:
        if path == "sparse":
            mp.setattr(costs_mod, "DENSE_LIMIT", 0)
            mp.setattr(solver_mod, "DENSE_LIMIT", 0)
        mp.setattr(solver_mod, "tour_costs", lambda **kw: seen.append(real(**kw)) or seen[-1])
        yield
    assert seen and (seen[0].dense is None) == (path == "sparse")


def solve(q, path, *, closed, start, end, time_limit=60):
    with _path(path):
        return solve_exact(q, closed=closed, start=start, end=end, time_limit=time_limit, seed=1)


def check_route(out, q, *, closed, start, end):
    """A permutation with the fixed ends, whose length is the sum of its arcs (computed here)."""
    a = distances(q, "quotient")
    order = list(out.order)
    assert sorted(order) == list(range(len(q)))
    if start is not None:
        assert order[0] == start
    if end is not None:
        assert order[-1] == end
    steps = order + order[:1] if closed else order
    assert out.length == pytest.approx(float(a[steps[:-1], steps[1:]].sum()), abs=1e-9)
    assert out.lower_bound <= out.length + LENGTH_TOL


def _both(q, closed, start, end):
    outs = {p: solve(q, p, closed=closed, start=start, end=end) for p in ("dense", "sparse")}
    for out in outs.values():
        check_route(out, q, closed=closed, start=start, end=end)
    return outs["dense"], outs["sparse"]


@pytest.mark.parametrize(
    ("q", "ends"),
    [
        pytest.param(curve(200, 0.0, seed=1), ENDS[0], id="curve 200, open"),
        pytest.param(curve(200, 0.0, seed=1), ENDS[1], id="curve 200, closed"),
        pytest.param(curve(300, 0.1, seed=3), ENDS[0], id="curve 300 with noise, open"),
        pytest.param(group_orientations("I"), ENDS[0], id="group I, open"),
        pytest.param(group_orientations("I"), ENDS[1], id="group I, closed"),
        pytest.param(group_orientations("O"), ENDS[1], id="group O, closed"),
    ],
)
def test_both_paths_prove_the_same_optimum(q, ends):
    dense, sparse = _both(q, *ends)
    assert dense.status == sparse.status == "OPTIMAL"
    assert abs(dense.length - sparse.length) <= LENGTH_TOL
    assert abs(dense.lower_bound - sparse.lower_bound) <= LENGTH_TOL


@pytest.mark.parametrize(("n", "seed"), [(60, 1), (120, 2)])
@pytest.mark.parametrize("ends", ENDS, ids=["open", "closed", "from 4", "from 3 to 6"])
def test_the_sparse_path_brackets_the_dense_optimum(n, seed, ends):
    # random sets: the Held-Karp bound leaves a gap, which only the dense path's branch-and-cut
    # closes; the sparse route can be no shorter, its bound no higher
    dense, sparse = _both(random_orientations(n, seed=seed), *ends)
    assert dense.status == "OPTIMAL"
    assert sparse.length >= dense.length - LENGTH_TOL
    assert sparse.lower_bound <= dense.length + LENGTH_TOL
    if sparse.status == "OPTIMAL":
        assert abs(sparse.length - dense.length) <= LENGTH_TOL


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    n=st.integers(8, 12),
    ends=st.sampled_from(ENDS),
    seed=st.integers(0, 10_000),
    path=st.sampled_from(["dense", "sparse"]),
)
def test_each_path_meets_the_dynamic_programme(n, ends, seed, path):
    closed, start, end = ends
    q = random_orientations(n, seed=seed)
    out = solve(q, path, closed=closed, start=start, end=end, time_limit=30)
    check_route(out, q, closed=closed, start=start, end=end)
    opt = held_karp_dp(distances(q, "quotient"), closed=closed, start=start, end=end)
    assert out.lower_bound <= opt + LENGTH_TOL
    # on a dozen orientations the first route (LKH-3 or the iterated local search) is optimal
    assert abs(out.length - opt) <= LENGTH_TOL
    if path == "dense":
        assert out.status == "OPTIMAL"
    assert np.isfinite(out.lower_bound)
