"""Orientations closer than arccos can resolve: their distances, routes and counts.

Two distinct orientations (the set accepts any pair at least 1e-6 rad apart) have a distance
that is the S^3 arc between them. Near an arc of 0 the dot product rounds away most of it
(``1 - cos(4e-5) = 8e-10``), so the reference here is the chord formula
``2 asin(|p - s q| / 2)`` with ``s`` the sign of ``p . q``, accurate to a few units in the last
place at any arc below pi/2, computed from the quaternions alone; the optimal routes come from
every permutation of those reference distances.
"""

import itertools
import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from routesearch import RouteProblem, count_optimal_routes, iter_optimal_routes, shortest_route
from routesearch.core.metrics import LENGTH_TOL


def chord_arcs(q: np.ndarray) -> np.ndarray:
    """Pairwise quotient arcs by the chord formula (well conditioned near 0)."""
    s = np.sign(q @ q.T)
    diff = np.linalg.norm(q[:, None, :] - s[:, :, None] * q[None, :, :], axis=2)
    return 2.0 * np.arcsin(np.minimum(diff / 2.0, 1.0))


def triangle(sides, base=None) -> np.ndarray:
    """Three orientations whose pairwise arcs are ``sides`` = (|12|, |13|, |23|), rotations about
    axes in one plane through ``base`` (a small triangle is flat to 1e-14 relative)."""
    c, b, a = sides
    x = (b * b + c * c - a * a) / (2 * c)
    y = math.sqrt(b * b - x * x)
    rotvec = 2.0 * np.array([[0.0, 0.0, 0.0], [c, 0.0, 0.0], [x, y, 0.0]])
    r = Rotation.from_rotvec(rotvec)
    if base is not None:
        r = Rotation.from_quat(np.r_[base[1:], base[0]]) * r
    xyzw = r.as_quat()
    return xyzw[:, [3, 0, 1, 2]]


def brute_optima(a: np.ndarray, closed: bool = False):
    """All optimal routes (1-based) and the optimum over every permutation of ``a``."""
    n = len(a)
    lengths = {}
    for perm in itertools.permutations(range(n)):
        if closed and perm[0] != 0:
            continue
        steps = list(zip(perm[:-1], perm[1:], strict=True)) + ([(perm[-1], 0)] if closed else [])
        lengths[tuple(k + 1 for k in perm)] = math.fsum(a[i, j] for i, j in steps)
    best = min(lengths.values())
    return {r for r, x in lengths.items() if x <= best + LENGTH_TOL}, best


@pytest.mark.parametrize("arc", [2e-6, 1e-5, 4e-5, 1e-4, 1e-3])
def test_distance_of_two_close_orientations_is_their_arc(arc):
    rng = np.random.default_rng(int(arc * 1e7))
    base = rng.standard_normal(4)
    q = triangle((arc, 1.3 * arc, 1.5 * arc), base / np.linalg.norm(base))
    p = RouteProblem(q)
    ref = chord_arcs(p.quaternions)
    assert np.allclose(p.angles, ref, rtol=1e-6, atol=0)
    i, j = np.triu_indices(3, 1)
    assert np.allclose(p.distance(i, j), ref[i, j], rtol=1e-6, atol=0)


@pytest.mark.parametrize("symmetry", [None, "432"])
def test_shortest_route_through_a_tiny_triangle_is_the_two_short_sides(symmetry):
    # sides 4.4e-5, 4.2e-5, 4.0e-5 rad: the shortest route leaves out the longest side
    q = triangle((4.4e-5, 4.2e-5, 4.0e-5))
    p = RouteProblem(q, symmetry=symmetry)
    routes, best = brute_optima(chord_arcs(p.quaternions))
    assert routes == {(1, 3, 2), (2, 3, 1)}
    r = shortest_route(p, time_limit=10)
    assert r.status == "OPTIMAL"
    assert tuple(r.labels) in routes
    assert r.length == pytest.approx(best, rel=1e-6)
    assert r.lower_bound <= best + LENGTH_TOL


def test_counts_in_a_cluster_of_close_orientations():
    # six orientations within 1e-4 rad of each other, each pair at least 1e-5 apart
    rng = np.random.default_rng(7)
    pts = [np.zeros(3)]
    while len(pts) < 6:
        v = rng.uniform(-1e-4, 1e-4, 3)
        if min(np.linalg.norm(v - u) for u in pts) > 2e-5:
            pts.append(v)
    q = Rotation.from_rotvec(np.array(pts)).as_quat()[:, [3, 0, 1, 2]]
    for closed in (False, True):
        p = RouteProblem(q, closed=closed)
        routes, best = brute_optima(chord_arcs(p.quaternions), closed=closed)
        c = count_optimal_routes(p)
        assert c.count == len(routes)
        assert c.optimal_length == pytest.approx(best, rel=1e-6)
        assert set(iter_optimal_routes(p)) == routes


@pytest.mark.parametrize("metric", ["quotient", "paper"])
def test_the_route_file_records_the_lengths_the_solver_proved(metric):
    q = triangle((4.4e-5, 4.2e-5, 4.0e-5))
    r = shortest_route(RouteProblem(q, metric=metric), time_limit=10)
    d = r.to_dict()
    ref = chord_arcs(r.quaternions)
    want = [ref[0, 1], ref[1, 2]]
    assert [s["angle"] for s in d["steps"]] == pytest.approx(want, rel=1e-9, abs=0)
    assert [s["rotation_angle"] for s in d["steps"]] == pytest.approx(
        [2 * x for x in want], rel=1e-9, abs=0
    )
    assert d["length"] == pytest.approx(r.length, rel=1e-9, abs=0)
    assert d["lower_bound"] <= d["length"] + LENGTH_TOL
