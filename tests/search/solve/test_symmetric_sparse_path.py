"""The exact solver under a symmetry without the misorientation table: arcs from the
quaternions on demand, neighbour lists and the bound's pricing from a k-d tree over every
equivalent (the path taken above the table's limit, forced here on small sets).

References: the Held-Karp subset dynamic programme (tests/helpers.py) on the dense
misorientation table (:func:`~routesearch.core.point_groups.misorientation_matrix`, every
equivalent compared); the dense path's proved optimum on the same set; the dense 1-tree (Prim on
the complete misorientation graph) for the same penalties.
"""

from __future__ import annotations

import numpy as np
import pytest
from helpers import held_karp as held_karp_dp
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import routesearch.search.solve.dispatch as dispatch
import routesearch.search.solve.result as result_mod
from bench.families import clusters
from routesearch.core.grids import random_orientations
from routesearch.core.point_groups import misorientation_matrix, point_group
from routesearch.search.problem import RouteProblem
from routesearch.search.solve import shortest_route
from routesearch.search.solve.exact import LENGTH_TOL, solve_exact
from routesearch.search.solve.exact.costs import tour_costs
from routesearch.search.solve.exact.onetree import bound_margin, one_tree
from routesearch.search.solve.exact.sparsebound import sparse_bound

ENDS = [(False, None, None), (True, None, None), (False, 3, None), (False, 2, 5)]
GROUPS = ["432", "622", "222", "532"]


def _sparse(q, name, ends, time_limit=30):
    closed, start, end = ends
    g = point_group(name).quaternions
    return solve_exact(
        q, group=g, closed=closed, start=start, end=end, time_limit=time_limit, seed=1
    )


def _dense(table, ends, time_limit=60):
    closed, start, end = ends
    return solve_exact(
        None, angles=table, closed=closed, start=start, end=end, time_limit=time_limit, seed=1
    )


def _check_route(out, table, ends):
    """A permutation with the fixed ends whose length is the sum of its misorientations."""
    closed, start, end = ends
    order = list(out.order)
    assert sorted(order) == list(range(len(table)))
    assert start is None or order[0] == start
    assert end is None or order[-1] == end
    steps = order + order[:1] if closed else order
    assert out.length == pytest.approx(float(table[steps[:-1], steps[1:]].sum()), abs=1e-9)


@settings(max_examples=16, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    n=st.integers(8, 12),
    ends=st.sampled_from(ENDS),
    seed=st.integers(0, 10_000),
    name=st.sampled_from(GROUPS),
)
def test_sparse_path_meets_the_dynamic_programme(n, ends, seed, name):
    q = random_orientations(n, seed=seed)
    table = misorientation_matrix(q, name)
    out = _sparse(q, name, ends)
    _check_route(out, table, ends)
    closed, start, end = ends
    opt = held_karp_dp(table, closed=closed, start=start, end=end)
    assert out.lower_bound <= opt + LENGTH_TOL
    assert abs(out.length - opt) <= LENGTH_TOL  # a dozen orientations: the local search's


@pytest.mark.parametrize("name", ["432", "622"])
@pytest.mark.parametrize("ends", ENDS, ids=["open", "closed", "from 4", "from 3 to 6"])
def test_sparse_path_brackets_the_dense_optimum(name, ends):
    q = random_orientations(80, seed=2)
    table = misorientation_matrix(q, name)
    dense, sparse = _dense(table, ends), _sparse(q, name, ends)
    _check_route(sparse, table, ends)
    assert dense.status == "OPTIMAL"
    assert sparse.length >= dense.length - LENGTH_TOL
    assert sparse.lower_bound <= dense.length + LENGTH_TOL
    if sparse.status == "OPTIMAL":
        assert abs(sparse.length - dense.length) <= LENGTH_TOL


@pytest.mark.parametrize("closed", [False, True])
@pytest.mark.parametrize("name", GROUPS)
def test_priced_one_tree_is_the_dense_one_tree(name, closed):
    # the bound's pricing: every edge of the complete misorientation graph cheaper than the
    # threshold is found by radius queries over the equivalents, so the forest is the dense
    # minimum spanning tree's and the values agree
    q = clusters(8, 25, 2.0, seed=3)
    g = point_group(name).quaternions
    sparse_costs = tour_costs(n=len(q), closed=closed, start=None, end=None, q=q, group=g)
    table = misorientation_matrix(q, name)
    dense_costs = tour_costs(n=len(q), closed=closed, start=None, end=None, angles=table)
    pi = np.random.default_rng(4).normal(0.0, 0.02, sparse_costs.size - 1)
    b = sparse_bound(sparse_costs, pi, sparse_costs.tree())
    dense = one_tree(dense_costs, pi)
    assert b.exact
    assert b.value == pytest.approx(dense.value, abs=1e-9)
    assert b.bound <= dense.value - bound_margin(dense_costs, pi, dense.value) + 1e-9


@pytest.mark.parametrize("side", ["body", "world"])
def test_shortest_route_takes_the_sparse_path_above_the_table_limit(side, monkeypatch):
    for module, name in [
        (dispatch, "DENSE_LIMIT"),
        (dispatch, "SYMMETRIC_TABLE_MAX"),
        (dispatch, "DENSE_LEVELS_MAX"),
        (result_mod, "DENSE_LEVELS_MAX"),
    ]:
        monkeypatch.setattr(module, name, 0)  # as if the set were above every table's limit
    q = random_orientations(11, seed=5)
    p = RouteProblem(q, symmetry="432", symmetry_side=side)
    r = shortest_route(p, time_limit=30)
    assert "angles" not in p.__dict__  # no table built
    table = misorientation_matrix(q, "432", side)
    opt = held_karp_dp(table)
    assert r.length == pytest.approx(opt, abs=LENGTH_TOL)
    assert r.lower_bound <= opt + LENGTH_TOL
    o = np.asarray(r.labels) - 1
    assert np.allclose(r.step_angles, table[o[:-1], o[1:]], atol=1e-12)
