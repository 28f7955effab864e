"""Orbital branching on sets that rotations map onto themselves (routesearch.search.solve.exact).

Ground truth: the misorientation table itself (a permutation that keeps the set must keep every
entry) and Held-Karp dynamic programming (tests/helpers.py) for the shortest route.
"""

import time

import numpy as np
import pytest
from helpers import held_karp
from hypothesis import given, settings
from hypothesis import strategies as st

from routesearch.core.grids import random_orientations
from routesearch.core.point_groups import misorientation_matrix, point_group
from routesearch.core.quaternions import quaternion_multiply
from routesearch.search.problem import RouteProblem
from routesearch.search.solve import shortest_route
from routesearch.search.solve.exact import LENGTH_TOL
from routesearch.search.solve.exact.branchcut import branch_and_cut
from routesearch.search.solve.exact.costs import tour_costs
from routesearch.search.solve.exact.symmetries import edge_symmetry, node_permutations


def orbit(group: str, bases: int, seed: int) -> np.ndarray:
    """``g b`` for every element ``g`` of the group and ``bases`` random ``b``: a set that
    each element maps onto itself by left multiplication (``h g b`` is ``(h g) b``)."""
    g = point_group(group).quaternions
    b = random_orientations(bases, seed=seed)
    return np.vstack([quaternion_multiply(g, bi) for bi in b])


@settings(max_examples=15, deadline=None)
@given(
    group=st.sampled_from(["222", "3", "422", "23", "432"]),
    bases=st.integers(1, 3),
    seed=st.integers(0, 2**16),
)
def test_the_rotations_of_an_orbit_permute_it_and_keep_every_misorientation(group, bases, seed):
    q = orbit(group, bases, seed)
    g = point_group(group)
    perms = node_permutations(q, g.quaternions)
    assert perms.shape == (len(g.quaternions) - 1, len(q))  # every element but the identity
    table = misorientation_matrix(q, group)
    for perm in perms:
        assert sorted(perm.tolist()) == list(range(len(q)))
        assert np.max(np.abs(table[np.ix_(perm, perm)] - table)) < 1e-12


def test_a_random_set_has_no_twins():
    q = random_orientations(60, seed=4)
    assert node_permutations(q, point_group("432").quaternions).shape == (0, 60)


def _complete_branch_and_cut(table, closed, perms):
    costs = tour_costs(n=len(table), closed=closed, start=None, end=None, angles=table)
    costs.automorphisms = perms
    size = costs.size
    ei, ej = np.triu_indices(size, 1)
    cost = costs.edge_cost(ei, ej)
    finite = np.isfinite(cost)
    ei, ej, cost = ei[finite], ej[finite], cost[finite]
    symmetry = edge_symmetry(costs, ei, ej, cost)
    upper = costs.tour_length(list(range(size))) + 1.0  # a route the search must improve on
    out = branch_and_cut(
        size,
        ei,
        ej,
        cost,
        fixed_one=np.zeros(len(ei), dtype=bool),
        upper=upper,
        prune_tol=LENGTH_TOL / 2,
        deadline=time.perf_counter() + 60,
        symmetry=symmetry,
    )
    return out, symmetry


# sets whose LPs branch on an orbit (found by running them): open and closed, several groups
@pytest.mark.parametrize(
    ("group", "bases", "seed", "closed"),
    [("222", 3, 4, True), ("222", 3, 2, False), ("3", 4, 3, False), ("32", 2, 2, True),
     ("23", 1, 1, True), ("23", 1, 4, False)],
)  # fmt: skip
def test_orbital_branching_keeps_the_shortest_route(group, bases, seed, closed):
    q = orbit(group, bases, seed)
    table = misorientation_matrix(q, group)
    perms = node_permutations(q, point_group(group).quaternions)
    out, symmetry = _complete_branch_and_cut(table, closed, perms)
    assert symmetry is not None and out.orbital >= 1
    best = held_karp(table, closed=closed)
    assert out.status == "OPTIMAL"
    assert abs(out.tour_length - best) <= LENGTH_TOL
    assert out.bound <= best + 1e-12


@settings(max_examples=8, deadline=None)
@given(seed=st.integers(0, 2**16), closed=st.booleans(), jitter=st.floats(1e-9, 1e-5))
def test_twins_that_differ_by_rounding_lower_the_bound_by_the_margin(seed, closed, jitter):
    # Permutations of the exact orbit used on a jittered copy: twins now differ by up to
    # about the jitter, and the bound must still hold for the jittered costs.
    q = orbit("23", 1, seed)
    perms = node_permutations(q, point_group("23").quaternions)
    rng = np.random.default_rng(seed)
    noisy = q + rng.normal(scale=jitter, size=q.shape)
    noisy /= np.linalg.norm(noisy, axis=1, keepdims=True)
    table = misorientation_matrix(noisy, "23")
    out, symmetry = _complete_branch_and_cut(table, closed, perms)
    best = held_karp(table, closed=closed)
    assert symmetry is not None and symmetry.eps > 0
    assert out.bound <= best + 1e-12
    assert out.tour_length >= best - 1e-12
    assert out.twin_margin > 0 or out.orbital == 0


def test_an_orbit_set_is_solved_through_the_problem_as_the_dynamic_programme_solves_it():
    # the whole path: the problem's symmetry gives the solver its twins
    q = orbit("222", 3, 4)
    out = shortest_route(RouteProblem(q, symmetry="222", closed=True), time_limit=60)
    assert out.status == "OPTIMAL"
    assert abs(out.length - held_karp(misorientation_matrix(q, "222"), closed=True)) <= LENGTH_TOL
