"""The non-stop plan: never slower than stopping, jerk limits, fly-by tolerance, segment times."""

import warnings

import numpy as np
import pytest
from helpers import random_walk_route
from hypothesis import given, settings
from hypothesis import strategies as st

from routesearch.errors import InvalidInputError
from routesearch.motion.nonstop import NonstopMotion
from routesearch.motion.plan import segment_time
from routesearch.motion.profiles import Limits, Profiles, rest_time
from routesearch.motion.rest import RouteMotion
from routesearch.study.paper import paper_vertices

PAPER_ROUTE = [1, 12, 11, 3, 8, 10, 2, 7, 9, 6, 5, 4]
LIMIT_TOL = 1e-6


def paper_route():
    return paper_vertices()[[k - 1 for k in PAPER_ROUTE]]


def angle_to(q, node):
    """SO(3) rotation angle between unit quaternions (rows of q) and one node."""
    return 2.0 * np.arccos(np.clip(np.abs(q @ node), 0.0, 1.0))


@settings(max_examples=15, deadline=None)
@given(
    seed=st.integers(0, 2**32 - 1),
    n=st.integers(2, 9),
    step=st.floats(0.05, 1.4),
    w=st.floats(0.1, 10.0),
    a=st.floats(0.1, 50.0),
    jerk=st.one_of(st.none(), st.floats(0.5, 500.0)),
    closed=st.booleans(),
)
def test_never_slower_than_stopping_and_limits_hold(seed, n, step, w, a, jerk, closed):
    q = random_walk_route(seed, max(n, 3) if closed else n, step, flip_signs=True)
    m = NonstopMotion(q, shortest=True, closed=closed, omega_max=w, alpha_max=a, jerk_max=jerk)
    rest = RouteMotion(m.nodes, shortest=False, omega_max=w, alpha_max=a, jerk_max=jerk)
    assert m.duration <= rest.duration * (1 + 1e-12)
    assert m.duration >= m.report()["lower_bound_s"] * (1 - 1e-12)
    s = m.sample(20_001, at_nodes=True)
    om = np.linalg.norm(s.angular_velocity, axis=1)
    al = np.linalg.norm(s.angular_acceleration, axis=1)
    assert om.max() <= w * (1 + LIMIT_TOL) and al.max() <= a * (1 + LIMIT_TOL)
    at = s.at_node.astype(bool)
    assert at.sum() == len(m.nodes)
    assert np.abs(s.quaternions[at] - m.nodes).max() < 1e-9  # every node passed, on the samples
    assert np.array_equal(s.node[at], np.arange(len(m.nodes)))
    # ω is continuous: jumps between neighbouring samples are bounded by α_max Δt
    dw = np.linalg.norm(np.diff(s.angular_velocity, axis=0), axis=1)
    assert np.all(dw <= a * np.diff(s.t) * (1 + 1e-6) + 1e-12)
    assert np.all(np.einsum("ij,ij->i", m.nodes[:-1], m.nodes[1:]) >= 0)  # the short way
    if jerk is not None:
        assert np.linalg.norm(s.jerk, axis=1).max() <= jerk * (1 + LIMIT_TOL)
        dt = np.diff(s.t)
        jumps = np.linalg.norm(np.diff(s.angular_acceleration, axis=0), axis=1)
        assert np.all(jumps <= jerk * dt * (1 + 1e-6) + 1e-12)  # α continuous


@pytest.mark.parametrize("alpha", [10.0, 1.0, 0.3])
@pytest.mark.parametrize("jerk", [None, 100.0])
def test_paper_route_is_no_slower_than_time_optimal_stops(alpha, jerk):
    m = NonstopMotion(paper_route(), shortest=False, omega_max=1.0, alpha_max=alpha, jerk_max=jerk)
    rest = float(rest_time(np.full(11, 2 * np.pi / 3), Limits(1.0, alpha, jerk)).sum())
    assert m.duration <= rest
    if alpha == 10.0 and jerk is None:  # the bound Σθ/ω + ω/α knows no jerk limit
        assert m.duration <= 1.05 * m.report()["lower_bound_s"]
    # the stops it reports are where it is at rest
    assert np.abs(m.angular_velocity(m.times[m.stops])).max(initial=0.0) < 1e-12


@settings(max_examples=8, deadline=None)
@given(
    seed=st.integers(0, 2**32 - 1),
    n=st.integers(3, 7),
    tol=st.floats(0.005, 0.3),
    jerk=st.one_of(st.none(), st.just(100.0)),
)
def test_fly_by_closest_approach_against_brute_force(seed, n, tol, jerk):
    q = random_walk_route(seed, n, 1.0)
    exact = NonstopMotion(q, shortest=True, omega_max=1.0, alpha_max=5.0, jerk_max=jerk)
    fly = NonstopMotion(
        q, shortest=True, omega_max=1.0, alpha_max=5.0, jerk_max=jerk, tolerance=tol
    )
    assert fly.duration <= exact.duration * (1 + 1e-12)
    t = np.linspace(0.0, fly.duration, 400_001)
    path = fly.quaternions(t)
    for k, node in enumerate(fly.nodes):
        brute = angle_to(path, node).min()
        reported = fly.closest_approach[k]
        assert brute <= tol + 1e-9  # within the tolerance, seen on dense samples
        assert reported <= tol
        assert brute == pytest.approx(reported, abs=2e-4)  # sample spacing ~ 1e-4 rad
        assert angle_to(fly.quaternions(fly.times[k : k + 1]), node)[0] == pytest.approx(
            reported, abs=1e-7
        )


def test_fly_by_is_faster_on_the_paper_route():
    exact = NonstopMotion(paper_route(), shortest=False, omega_max=1.0, alpha_max=10.0)
    fly = NonstopMotion(paper_route(), shortest=False, omega_max=1.0, alpha_max=10.0, tolerance=0.1)
    assert exact.method == fly.method == "blends" and fly.duration < exact.duration
    assert fly.report()["closest_approach_max_rad"] <= 0.1


@settings(max_examples=200, deadline=None)
@given(
    d=st.floats(1e-3, 10.0),
    fa=st.floats(0.0, 1.0),
    fb=st.floats(0.0, 1.0),
    w=st.floats(0.05, 20.0),
    a=st.floats(0.05, 50.0),
    j=st.one_of(st.none(), st.floats(0.1, 500.0)),
)
def test_compiled_segment_times_equal_the_profile_tables(d, fa, fb, w, a, j):
    limits = Limits(w, a, j)
    table = float(Profiles.segment_time(fa * w, fb * w, d, limits))
    compiled = segment_time(fa * w, fb * w, d, w, a, 0.0 if j is None else j)
    if np.isinf(table):
        assert np.isinf(compiled)
    else:
        assert compiled == pytest.approx(table, rel=1e-12)


@pytest.mark.parametrize(
    ("kwargs", "param"),
    [
        ({"omega_max": 1e-300, "alpha_max": 1.0}, "omega_max"),
        ({"omega_max": 1.0, "alpha_max": 1e-300}, "alpha_max"),
        ({"omega_max": 1.0, "alpha_max": 1.0, "jerk_max": 1e-300}, "jerk_max"),
        ({"omega_max": 1e300, "alpha_max": 1.0}, "omega_max"),
        ({"omega_max": 1.0, "alpha_max": 1.0, "tolerance": 4.0}, "tolerance"),
        ({"omega_max": 1.0, "alpha_max": 1.0, "tolerance": -1.0}, "tolerance"),
        ({"jerk_max": 3.0, "duration": 5.0}, "jerk_max"),
    ],
)
def test_limits_at_the_edge_of_floating_point_are_refused_in_one_line(kwargs, param):
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no RuntimeWarning may escape
        with pytest.raises(InvalidInputError) as err:
            NonstopMotion(paper_route(), shortest=False, **kwargs)
    assert err.value.param == param
    assert "\n" not in str(err.value) and "np.float64" not in str(err.value)


@settings(max_examples=30, deadline=None)
@given(
    seed=st.integers(0, 2**32 - 1),
    n=st.integers(3, 40),
    block=st.integers(1, 9),
    tol=st.one_of(st.none(), st.floats(0.005, 0.3)),
    closed=st.booleans(),
)
def test_a_plan_built_in_blocks_of_nodes_is_the_plan_built_at_once(seed, n, block, tol, closed):
    # blend candidates depend on a node and its two neighbours only: blocks of any size give
    # the same candidates, so the same plan, bit for bit
    from routesearch.motion import nonstop_planning as planning

    nodes, tangents, arcs = planning.route_geometry(random_walk_route(seed, n, 1.0), True, closed)
    limits = Limits(omega_max=1.0, alpha_max=5.0)
    whole = planning.nonstop_plan(nodes, tangents, arcs, limits, tolerance=tol)
    saved = planning.BLEND_BLOCK
    try:
        planning.BLEND_BLOCK = block
        blocked = planning.nonstop_plan(nodes, tangents, arcs, limits, tolerance=tol)
    finally:
        planning.BLEND_BLOCK = saved
    assert whole.total == blocked.total
    for name in ("kind", "radius", "speed", "coef", "approach", "at_rest"):
        np.testing.assert_array_equal(getattr(whole, name), getattr(blocked, name), err_msg=name)
