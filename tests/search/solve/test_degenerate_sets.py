"""Shortest routes on degenerate sets: the smallest sizes, equal distances, points on one
geodesic, two far clusters, near-ties at and around LENGTH_TOL; with and without a symmetry.

References, all independent of the solver: every permutation (n <= 8), the Held-Karp subset
programme of tests/helpers.py (n <= 12), closed forms (equal distances; points on one great
circle of the quotient, whose circumference is pi: the closed tour is pi and the open route pi
minus the widest gap between neighbouring points).
"""

import math

import numpy as np
import pytest
from helpers import check_solve_result, held_karp, random_quaternions
from scipy.spatial.transform import Rotation

from routesearch import InvalidInputError, RouteProblem, count_optimal_routes, shortest_route
from routesearch.core.point_groups import point_group

ENDS = [{}, {"start": 2}, {"end": 1}, {"start": 1, "end": 3}, {"closed": True}]


def turned(q: np.ndarray, seed: int) -> np.ndarray:
    """The same orientations turned by one random rotation (all distances kept): no longer the
    built-in set, so the exact solver takes them."""
    r = Rotation.random(random_state=seed) * Rotation.from_quat(q[:, [1, 2, 3, 0]])
    return r.as_quat()[:, [3, 0, 1, 2]]


def solve_and_check(q, *, symmetry=None, time_limit=20.0, **ends):
    p = RouteProblem(q, symmetry=symmetry, **ends)
    optimum = held_karp(p.angles, start=p.start, end=p.end, closed=p.closed)
    r = shortest_route(p, time_limit=time_limit)
    check_solve_result(p, r, optimum)
    return p, r, optimum


def test_sets_below_two_orientations_and_two_point_tours_are_refused():
    with pytest.raises(InvalidInputError) as err:
        RouteProblem([[1.0, 0, 0, 0]])
    assert err.value.param == "orientations"
    with pytest.raises(InvalidInputError):
        RouteProblem(random_quaternions(2, 1), closed=True)


@pytest.mark.parametrize(
    ("rows", "symmetry", "param"),
    [
        ([[1.0, 0, 0, 0], [1.0, 0, 0, 0], [0, 1.0, 0, 0]], None, "orientations"),  # duplicate
        ([[1.0, 0, 0, 0], [-1.0, 0, 0, 0], [0, 1.0, 0, 0]], None, "orientations"),  # antipode
        ([[1.0, 0, 0, 0], [0, 0, 0, 1.0], [0.6, 0.8, 0, 0]], "222", "symmetry"),  # q g, g in D2
        ([[1.0, 0, 0, 0], [0.5, 0.5, 0.5, 0.5], [0.6, 0.8, 0, 0]], "432", "symmetry"),
    ],
)
def test_one_orientation_given_twice_is_refused(rows, symmetry, param):
    with pytest.raises(InvalidInputError) as err:
        RouteProblem(rows, symmetry=symmetry)
    assert err.value.param == param


@pytest.mark.parametrize("symmetry", [None, "222", "622"])
def test_two_and_three_orientations(symmetry):
    q = random_quaternions(3, 11)
    p, r, optimum = solve_and_check(q[:2], symmetry=symmetry)
    assert r.status == "OPTIMAL" and r.length == pytest.approx(p.angles[0, 1], abs=1e-15)
    p, r, optimum = solve_and_check(q, symmetry=symmetry, closed=True)
    assert r.status == "OPTIMAL"
    assert r.length == pytest.approx(p.angles[0, 1] + p.angles[1, 2] + p.angles[0, 2], abs=1e-12)


@pytest.mark.parametrize("ends", ENDS, ids=str)
def test_equal_distances_every_route_is_optimal(ends):
    # the 16-cell's 4 orientations (1, i, j, k) are pi/2 from each other, turned away from
    # the built-in set; the tesseract's 8 hold two such frames
    q = turned(np.eye(4), 3)
    p, r, _ = solve_and_check(q, **ends)
    steps = 4 if p.closed else 3
    assert r.status == "OPTIMAL"
    assert r.length == pytest.approx(steps * math.pi / 2, abs=1e-12)
    c = count_optimal_routes(p)
    # free ends: 4! orders; a fixed start (or end): 3!; both: 2!; closed from 1: 3! directed
    fixed = len([k for k in ("start", "end") if k in ends])
    assert c.count == (math.factorial(3) if p.closed else math.factorial(4 - fixed))


@pytest.mark.parametrize("closed", [False, True])
@pytest.mark.parametrize("n", [9, 12])
def test_points_on_one_geodesic_have_the_closed_form(n, closed):
    # rotations about one axis: the quotient distance is the arc on a circle of length pi
    rng = np.random.default_rng(n)
    t = np.sort(rng.uniform(0.0, math.pi, n))
    q = np.stack([np.cos(t), np.sin(t), 0 * t, 0 * t], axis=1) @ turned(np.eye(4), n).T
    p, r, _ = solve_and_check(q, closed=closed)
    gaps = np.diff(np.r_[t, t[0] + math.pi])
    want = math.pi if closed else math.pi - gaps.max()
    assert r.status == "OPTIMAL"
    assert r.length == pytest.approx(want, abs=1e-9)


def test_equally_spaced_points_on_a_geodesic():
    # 10 rotations 18 degrees apart about one axis: every gap equal, the open route skips one
    t = np.arange(10) * math.pi / 10
    q = np.stack([np.cos(t), np.sin(t), 0 * t, 0 * t], axis=1)
    for closed in (False, True):
        _, r, _ = solve_and_check(q, closed=closed)
        assert r.status == "OPTIMAL"
        assert r.length == pytest.approx(math.pi * (1.0 if closed else 0.9), abs=1e-9)


@pytest.mark.parametrize("ends", ENDS, ids=str)
@pytest.mark.parametrize("symmetry", [None, "432"])
def test_two_tight_clusters_far_apart(ends, symmetry):
    rng = np.random.default_rng(5)
    centres = Rotation.from_quat([[0, 0, 0, 1.0], [0.3, 0.5, 0.1, 0.8]])
    pts = [c * Rotation.from_rotvec(rng.normal(size=3) * 1e-3) for c in centres for _ in range(5)]
    q = Rotation.concatenate(pts).as_quat()[:, [3, 0, 1, 2]]
    _, r, _ = solve_and_check(q, symmetry=symmetry, **ends)
    assert r.status == "OPTIMAL"


@pytest.mark.parametrize("jitter", [0.0, 1e-13, 1e-10, 1e-9, 3e-9, 1e-7])
@pytest.mark.parametrize("ends", [{}, {"closed": True}, {"start": 1, "end": 2}], ids=str)
def test_near_ties_around_a_rotation_group(jitter, ends):
    # 11 rotations of the cube's group: distances in a few levels, many routes equal or
    # within the jitter of each other; the answer must be the subset programme's optimum
    rng = np.random.default_rng(int(jitter * 1e13) + len(ends))
    g = point_group("432").quaternions[rng.choice(24, 11, replace=False)]
    kick = Rotation.from_rotvec(rng.normal(size=(11, 3)) * jitter)
    q = (kick * Rotation.from_quat(g[:, [1, 2, 3, 0]])).as_quat()[:, [3, 0, 1, 2]]
    _, r, _ = solve_and_check(q, **ends)
    assert r.status == "OPTIMAL"
