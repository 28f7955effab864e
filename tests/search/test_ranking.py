"""Ranking equal-length optima by turning and by the non-stop motion, against brute force."""

import itertools

import numpy as np
import pytest
from helpers import random_quaternions
from hypothesis import given, settings
from hypothesis import strategies as st

from routesearch import orientation_set
from routesearch.core.metrics import LENGTH_TOL, angle_matrix
from routesearch.core.quaternions import quaternion_conjugate, quaternion_multiply
from routesearch.errors import InvalidInputError
from routesearch.motion.criteria import motion_criterion
from routesearch.motion.nonstop import NonstopMotion
from routesearch.motion.nonstop_planning import nonstop_times
from routesearch.motion.signs import motion_quaternions
from routesearch.search.listing import optimal_route_array
from routesearch.search.problem import RouteProblem
from routesearch.search.ranking import (
    rank_routes,
    route_turning,
    turning_angles,
    turning_table,
)
from routesearch.study.paper import paper_vertices

PAPER_ROUTE = [1, 12, 11, 3, 8, 10, 2, 7, 9, 6, 5, 4]


def _axis_angle(axis, angle):
    axis = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    return np.concatenate([[np.cos(angle)], np.sin(angle) * axis])


def log_turning(a, b, c):
    """Independent formula: π minus the angle between log(b* a) and log(b* c) in R^3.

    Left translation by b* is an isometry of S^3 taking b to 1, where the tangent directions
    towards a and c are the vector parts of b* a and b* c.
    """
    va = quaternion_multiply(quaternion_conjugate(b), a)[1:]
    vc = quaternion_multiply(quaternion_conjugate(b), c)[1:]
    cos = va @ vc / (np.linalg.norm(va) * np.linalg.norm(vc))
    return np.pi - np.arccos(np.clip(cos, -1.0, 1.0))


unit3 = st.tuples(*[st.floats(-1, 1)] * 3).filter(lambda v: np.linalg.norm(v) > 0.1)
arcs = st.floats(0.05, 1.5)


@settings(max_examples=40, deadline=None)
@given(axis=unit3, start=st.floats(-3, 3), steps=st.lists(arcs, min_size=2, max_size=5))
def test_great_circle_has_zero_turning(axis, start, steps):
    # points of one great circle through 1 and exp(axis): a one-axis rotation
    phis = start + np.concatenate([[0.0], np.cumsum(steps)])
    q = np.array([_axis_angle(axis, p) for p in phis])
    t = turning_angles(q[:-2], q[1:-1], q[2:])
    assert np.abs(t).max() < 1e-7
    table = turning_table(q, shortest=False)
    assert abs(route_turning([np.arange(len(q))], table)[0]) < 1e-6


@pytest.mark.parametrize("eps", [1e-3, 0.3, 1.2])
def test_right_angle_corner_is_half_pi(eps):
    a, b, c = _axis_angle([1, 0, 0], -eps), np.array([1.0, 0, 0, 0]), _axis_angle([0, 1, 0], eps)
    assert turning_angles(a, b, c) == pytest.approx(np.pi / 2, abs=1e-12)
    # straight back is π
    assert turning_angles(a, b, a) == pytest.approx(np.pi, abs=1e-7)


quat = st.tuples(*[st.floats(-1, 1)] * 4).filter(lambda v: np.linalg.norm(v) > 0.2)


@settings(max_examples=60, deadline=None)
@given(a=quat, b=quat, c=quat)
def test_turning_matches_log_map_formula(a, b, c):
    a, b, c = (np.asarray(x) / np.linalg.norm(x) for x in (a, b, c))
    if max(abs(a @ b), abs(b @ c)) > 1 - 1e-3:  # nearly equal points: direction ill-conditioned
        return
    assert turning_angles(a, b, c) == pytest.approx(log_turning(a, b, c), abs=1e-6)


def test_shortest_table_ignores_signs_and_given_table_does_not():
    q = orientation_set("24-cell").quaternions
    flip = np.where(np.arange(len(q)) % 3 == 0, -1.0, 1.0)[:, None]
    t1, t2 = turning_table(q, shortest=True), turning_table(q * flip, shortest=True)
    # a step between orientations a half-turn apart (dot 0) has no shorter sign: skip those
    d = np.abs(q @ q.T) > 1e-9
    sure = d[:, :, None] & d[None, :, :]
    assert np.allclose(t1[sure], t2[sure], equal_nan=True)
    assert np.isfinite(t1[sure]).sum() > 600
    g1, g2 = turning_table(q, shortest=False), turning_table(q * flip, shortest=False)
    assert not np.allclose(g1, g2, equal_nan=True)


def brute_turning(q, route, *, shortest, closed=False):
    """Turning of one route by a plain loop over the motion's own quaternions."""
    m = motion_quaternions(q[np.asarray(route)], shortest=shortest, closed=closed)
    if closed:  # the periodic continuation past the closing node
        m = np.vstack([m, m[1] * np.sign(m[-1] @ m[0])])
    return sum(log_turning(m[k - 1], m[k], m[k + 1]) for k in range(1, len(m) - 1))


def brute_optima(q, metric, *, closed=False, start=None):
    """All optimal routes by trying every permutation (0-based)."""
    d = angle_matrix(q, metric)
    n = len(q)
    best, routes = np.inf, []
    for perm in itertools.permutations(range(n)):
        if start is not None and perm[0] != start:
            continue
        if closed and perm[0] != 0:
            continue
        idx = list(perm) + ([perm[0]] if closed else [])
        length = sum(d[idx[k], idx[k + 1]] for k in range(len(idx) - 1))
        if length < best - LENGTH_TOL:
            best, routes = length, [perm]
        elif length <= best + LENGTH_TOL:
            routes.append(perm)
    return np.array(routes)


SMALL_SETS = [
    ("16-cell", "quotient", False),
    ("tesseract", "quotient", False),
    ("tesseract", "paper", False),
    ("tesseract", "quotient", True),
]


@pytest.mark.parametrize(("name", "metric", "closed"), SMALL_SETS)
def test_turning_ranking_counts_match_brute_force(name, metric, closed):
    s = orientation_set(name)
    q = s.quaternions
    shortest = metric == "quotient"
    brute = brute_optima(q, metric, closed=closed)
    values = np.array([brute_turning(q, r, shortest=shortest, closed=closed) for r in brute])
    listed = optimal_route_array(s, metric, closed=closed)
    res = rank_routes(RouteProblem(q, metric=metric, closed=closed), listed, top=5)
    assert res.count == len(brute) == len(listed)
    assert res.best_value == pytest.approx(values.min(), abs=1e-9)
    assert res.best_count == int(np.sum(values <= values.min() + 1e-9))
    # distribution equals the brute-force histogram of rounded values
    want = np.unique(np.round(values, 6), return_counts=True)
    assert np.allclose(np.round(res.levels, 6), want[0])
    assert res.level_counts.tolist() == want[1].tolist()
    assert np.all(np.diff(res.top_values) >= 0)
    for v, r in zip(res.top_values, res.top_routes, strict=True):
        assert brute_turning(q, np.asarray(r) - 1, shortest=shortest, closed=closed) == (
            pytest.approx(v, abs=1e-9)
        )


def test_subset_of_the_24_cell_against_brute_force():
    q = paper_vertices()[[0, 2, 4, 6, 8, 10, 11]]
    brute = brute_optima(q, "paper", start=0)
    values = np.array([brute_turning(q, r, shortest=False) for r in brute])
    res = rank_routes(RouteProblem(q, metric="paper"), brute, base=0, top=3)
    assert res.count == len(brute)
    assert res.best_count == int(np.sum(values <= values.min() + 1e-9))
    assert res.top_values[0] == pytest.approx(values.min(), abs=1e-12)


def test_blocks_and_one_array_agree():
    s = orientation_set("24-cell")
    routes = optimal_route_array(s, "paper", start=1)
    p = RouteProblem(s, metric="paper")
    one = rank_routes(p, routes, top=7)
    blocks = rank_routes(p, [routes[i : i + 1000] for i in range(0, len(routes), 1000)], top=7)
    assert one.to_dict() | {"seconds": 0} == blocks.to_dict() | {"seconds": 0}
    zero = rank_routes(p, routes - 1, top=7, base=0)
    assert zero.best_value == one.best_value and zero.best_count == one.best_count
    assert np.array_equal(zero.top_routes + 1, one.top_routes)


def test_paper_route_ranked_by_turning_in_paper_numbering():
    q = paper_vertices()
    routes = optimal_route_array(q, "paper", start=1)
    res = rank_routes(RouteProblem(q, metric="paper"), routes, top=len(routes))
    assert res.count == 4848 == sum(res.level_counts)
    pos = int(np.flatnonzero((res.top_routes == PAPER_ROUTE).all(axis=1))[0])
    paper = brute_turning(q, np.array(PAPER_ROUTE) - 1, shortest=False)
    assert res.top_values[pos] == pytest.approx(paper, abs=1e-9)


def test_time_criterion_equals_the_motion_duration():
    q = paper_vertices()
    routes = optimal_route_array(q, "paper", start=1, limit=40)
    crit = motion_criterion("time", omega_max=1.0, alpha_max=10.0)
    res = rank_routes(RouteProblem(q, metric="paper"), routes, criterion=crit, top=2)
    best = np.asarray(res.top_routes[0]) - 1
    m = NonstopMotion(q[best], shortest=False, omega_max=1.0, alpha_max=10.0, resolution=16)
    assert m.duration == pytest.approx(res.best_value, rel=1e-12)
    times = nonstop_times(q[routes - 1], shortest=False, omega_max=1.0, alpha_max=10.0)
    assert res.best_count == int(np.sum(times <= times.min() * (1 + crit.tolerance)))
    assert res.to_dict()["parameters"]["alpha_max"] == 10.0


def test_peak_acceleration_scales_with_speed_squared():
    q = paper_vertices()
    routes = optimal_route_array(q, "paper", start=1, limit=20)
    p = RouteProblem(q, metric="paper")
    r1 = rank_routes(p, routes, criterion=motion_criterion("peak-acceleration", speed=1.0))
    r3 = rank_routes(p, routes, criterion=motion_criterion("peak-acceleration", speed=3.0))
    assert r3.best_value == pytest.approx(9 * r1.best_value, rel=1e-12)
    assert np.array_equal(r1.top_routes, r3.top_routes)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"criterion": "length"}, "only 'turning' is built in"),
        ({"criterion": 3}, "criterion: must be 'turning' or a criterion object"),
        ({"top": -1}, "top: must be"),
        ({"base": 2}, "base: must be 0 or 1"),
    ],
)
def test_bad_options(kwargs, match):
    with pytest.raises(InvalidInputError, match=match):
        rank_routes(RouteProblem("16-cell"), [[1, 2, 3, 4]], **kwargs)


@pytest.mark.parametrize(
    ("args", "kwargs", "match"),
    [
        (("length",), {}, "criterion 'length' is not one of turning, peak-acceleration, time"),
        (("time",), {"omega_max": 1.0}, "needs omega_max and alpha_max"),
        (("peak-acceleration",), {}, "needs a speed"),
        (("time",), {"omega_max": 0.0, "alpha_max": 1.0}, "omega_max: must be"),
        (("time",), {"omega_max": 1.0, "alpha_max": float("nan")}, "alpha_max: must be"),
        (("time",), {"omega_max": 1.0, "alpha_max": -2}, "alpha_max: must be"),
        (("time",), {"omega_max": 1, "alpha_max": 1, "resolution": 0}, "resolution: must be"),
    ],
)
def test_bad_motion_criteria(args, kwargs, match):
    with pytest.raises(InvalidInputError, match=match):
        motion_criterion(*args, **kwargs)


def test_bad_routes():
    p = RouteProblem("16-cell")
    with pytest.raises(InvalidInputError, match="route labels must lie in 1..4"):
        rank_routes(p, [[1, 2, 3, 5]])
    with pytest.raises(InvalidInputError, match="repeats an orientation"):
        rank_routes(p, [[1, 2, 2, 4]])


def test_summary_dict_and_frame():
    s = orientation_set("16-cell")
    res = rank_routes(RouteProblem(s), optimal_route_array(s), top=3)
    d = res.to_dict()
    assert list(d)[:3] == ["count", "best_value", "best_count"]
    assert d["tolerance"] == 1e-9 and d["tolerance_kind"] == "absolute"
    assert "ranked 24 routes by turning" in res.summary()
    assert res.to_frame().shape == (3, 3)


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 10_000), n=st.integers(3, 9), shortest=st.booleans())
def test_turning_triples_agree_with_the_full_table(seed, n, shortest):
    """The sparse turns the least-turning search uses equal the n^3 table's entries."""
    from routesearch.search.ranking import turning_table, turning_triples

    q = random_quaternions(n, seed)
    table = turning_table(q, shortest=shortest)
    ijk = np.array([(i, j, k) for i in range(n) for j in range(n) for k in range(n)
                    if len({i, j, k}) == 3])  # fmt: skip
    got = turning_triples(q, ijk, shortest=shortest)
    assert np.allclose(got, table[ijk[:, 0], ijk[:, 1], ijk[:, 2]], atol=1e-12, equal_nan=True)
