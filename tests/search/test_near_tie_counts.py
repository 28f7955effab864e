"""Counting and listing the optimal routes where lengths differ by less than LENGTH_TOL.

An optimal route is one no longer than the optimum plus LENGTH_TOL (1e-9 rad). Where distances
differ by sub-tolerance amounts (a rotation group jittered by 1e-10 rad: measured poses of a
symmetric part), routes whose steps each tie to within the tolerance can add up to more than
it. The reference is every permutation, its length summed exactly (math.fsum), kept when within
LENGTH_TOL of the shortest.
"""

import itertools
import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from routesearch import (
    InvalidInputError,
    RouteProblem,
    count_optimal_routes,
    iter_optimal_routes,
    route_orbits,
)
from routesearch.core.metrics import LENGTH_TOL
from routesearch.core.point_groups import point_group


def brute_optima(p: RouteProblem) -> set[tuple[int, ...]]:
    """Every optimal route (1-based) of the problem's distances, by permutations."""
    a, n = p.angles, p.n
    lengths = {}
    for perm in itertools.permutations(range(n)):
        if p.closed and perm[0] != (p.first or 0):
            continue
        if p.start is not None and perm[0] != p.start:
            continue
        if p.end is not None and perm[-1] != p.end:
            continue
        steps = list(zip(perm[:-1], perm[1:], strict=True))
        if p.closed:
            steps.append((perm[-1], perm[0]))
        lengths[tuple(k + 1 for k in perm)] = math.fsum(a[i, j] for i, j in steps)
    best = min(lengths.values())
    return {r for r, x in lengths.items() if x <= best + LENGTH_TOL}


def jittered_cube_subset(seed: int, n: int, scale: float) -> np.ndarray:
    """``n`` rotations of the cube's group, each turned by a random ``scale``-sized rotation."""
    rng = np.random.default_rng(seed)
    q = point_group("432").quaternions[rng.choice(24, n, replace=False)]
    kick = Rotation.from_rotvec(rng.standard_normal((n, 3)) * scale)
    return (kick * Rotation.from_quat(q[:, [1, 2, 3, 0]])).as_quat()[:, [3, 0, 1, 2]]


def check_against_brute_force(p: RouteProblem) -> None:
    routes = brute_optima(p)
    c = count_optimal_routes(p)
    assert c.count == len(routes)
    listed = list(iter_optimal_routes(p))
    assert listed == sorted(routes)
    assert tuple(c.first_route) == min(routes)
    assert list(iter_optimal_routes(p, limit=3)) == sorted(routes)[:3]
    if p.closed or (p.first is None and p.end is None):
        assert c.count_undirected * 2 == c.count


@pytest.mark.parametrize("closed", [False, True])
def test_a_jittered_cube_subset_counts_what_brute_force_finds(closed):
    # one of the first seeds where the counts were too high: 54 (open) and 51 (closed, an odd
    # number of directed tours) where brute force finds 38 and 40
    q = jittered_cube_subset(5, 7, 3e-10)
    check_against_brute_force(RouteProblem(q, closed=closed))


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    seed=st.integers(0, 2**16),
    n=st.integers(4, 7),
    scale=st.sampled_from([1e-10, 3e-10, 1e-9]),
    ends=st.sampled_from(["free", "start", "both", "closed"]),
)
def test_near_tie_counts_match_brute_force(seed, n, scale, ends):
    q = jittered_cube_subset(seed, n, scale)
    kw = {"free": {}, "start": {"start": 2}, "both": {"start": 1, "end": n}, "closed": {}}[ends]
    check_against_brute_force(RouteProblem(q, closed=ends == "closed", **kw))


def test_symmetry_orbits_are_refused_where_near_ties_break_them():
    # the label symmetries of the distance levels (levels 1e-9 wide) map some of the 38 optimal
    # routes to routes more than LENGTH_TOL longer: orbits of the optimal routes are undefined
    p = RouteProblem(jittered_cube_subset(5, 7, 3e-10))
    with pytest.raises(InvalidInputError) as err:
        route_orbits(p)
    assert err.value.param == "unique"
    assert len(list(iter_optimal_routes(p, unique="reversal"))) == len(brute_optima(p)) // 2
