"""Non-stop motion: C² path, limits on dense samples, nodes, closed forms; the quintic law."""

import numpy as np
import pytest
from helpers import random_walk_route
from hypothesis import given, settings
from hypothesis import strategies as st

from routesearch.core.quaternions import angular_velocity_from_quaternion
from routesearch.errors import InvalidInputError
from routesearch.motion.interpolate import RouteMotion, time_law
from routesearch.motion.limits import (
    QUINTIC_PEAK_ACCELERATION,
    QUINTIC_PEAK_RATE,
    check_limit,
    quintic_step_times,
)
from routesearch.motion.nonstop import NonstopMotion
from routesearch.motion.nonstop_planning import nonstop_times
from routesearch.motion.path import QuaternionSpline
from routesearch.motion.signs import motion_quaternions, sign_alignment
from routesearch.study.paper import paper_vertices

PAPER_ROUTE = [1, 12, 11, 3, 8, 10, 2, 7, 9, 6, 5, 4]
LIMIT_TOL = 1e-6  # relative, the target


def paper_route():
    return paper_vertices()[[k - 1 for k in PAPER_ROUTE]]


def dense_check(m, samples=40_001):
    t = np.linspace(0.0, m.duration, samples)
    w = np.linalg.norm(m.angular_velocity(t), axis=-1)
    a = np.linalg.norm(m.angular_acceleration(t), axis=-1)
    return t, w, a


# ------------------------------------------------------------------------- the quintic law
def test_quintic_peaks_are_derived_values():
    s = np.linspace(0.0, 1.0, 2_000_001)
    assert time_law(s, 1).max() == pytest.approx(QUINTIC_PEAK_RATE, rel=1e-12)
    assert np.abs(time_law(s, 2)).max() == pytest.approx(QUINTIC_PEAK_ACCELERATION, rel=1e-10)


def test_quintic_step_times_meet_the_limits_exactly():
    q = paper_route()
    theta = RouteMotion(q, shortest=False).rotation_angles
    for w, a in [(1.0, 10.0), (5.0, 0.5), (2.0, 2.0)]:
        steps = quintic_step_times(theta, w, a)
        times = np.concatenate([[0.0], np.cumsum(steps)])
        m = RouteMotion(q, shortest=False, times=times)
        t = np.linspace(0.0, times[-1], 200_001)
        pw = np.linalg.norm(m.angular_velocity(t), axis=-1).max()
        pa = np.linalg.norm(m.angular_acceleration(t), axis=-1).max()
        assert max(pw / w, pa / a) == pytest.approx(1.0, abs=1e-6)
        assert pw <= w * (1 + 1e-9) and pa <= a * (1 + 1e-9)


# ------------------------------------------------------------------------- the target
def test_paper_route_target():
    q = paper_route()
    m = NonstopMotion(q, shortest=False, omega_max=1.0, alpha_max=10.0)
    rest = RouteMotion(q, shortest=False, omega_max=1.0, alpha_max=10.0)  # time-optimal stops
    assert rest.law == "trapezoid" and m.duration <= rest.duration
    bound = m.report()["lower_bound_s"]
    assert bound == pytest.approx(22 * np.pi / 3 + 0.1) and m.duration <= 1.05 * bound
    t, w, a = dense_check(m, 200_001)
    assert w.max() <= 1.0 * (1 + LIMIT_TOL)
    assert a.max() <= 10.0 * (1 + LIMIT_TOL)
    assert w.max() > 0.999  # time-optimal: the speed limit is reached
    assert np.abs(m.quaternions(m.times) - m.nodes).max() < 1e-9
    assert w[0] == 0.0 and w[-1] < 1e-9
    # at rest only at the ends and at the nodes where the plan stops
    rest_at = m.times[np.concatenate([[0], m.stops, [len(m.nodes) - 1]])]
    assert np.abs(m.angular_velocity(rest_at)).max() < 1e-12
    moving = np.all(np.abs(t[:, None] - rest_at) > 1e-3, axis=1)
    assert np.all(w[moving] > 0)


def test_one_axis_motion_matches_the_bang_bang_closed_form():
    # nodes on one great circle: the path stays on it, the motion is about one axis, and the
    # time-optimal rest-to-rest time over total angle Θ is Θ/ω + ω/α (or 2 sqrt(Θ/α)).
    for total, w, a in [(3.0, 1.0, 2.0), (0.2, 1.0, 1.0), (6.0, 2.0, 0.5)]:
        arcs = np.linspace(0.0, total / 2, 5)
        q = np.column_stack([np.cos(arcs), np.zeros(5), np.zeros(5), np.sin(arcs)])
        m = NonstopMotion(q, shortest=True, omega_max=w, alpha_max=a, resolution=256)
        want = total / w + w / a if total >= w * w / a else 2 * np.sqrt(total / a)
        assert m.duration == pytest.approx(want, rel=2e-3)
        t = np.linspace(0, m.duration, 5001)
        axis = m.angular_velocity(t[1:-1])
        assert np.abs(axis[:, :2]).max() < 1e-12  # about z only


def test_duration_option_stretches_the_profile():
    q = paper_route()
    fast = NonstopMotion(q, shortest=False, omega_max=1.0, alpha_max=10.0)
    slow = NonstopMotion(q, shortest=False, omega_max=1.0, alpha_max=10.0, duration=50.0)
    free = NonstopMotion(q, shortest=False, duration=50.0)
    assert slow.duration == pytest.approx(50.0) and free.duration == pytest.approx(50.0)
    _, w, a = dense_check(slow, 20_001)
    assert w.max() <= fast.omega_max and a.max() <= fast.alpha_max
    with pytest.raises(InvalidInputError, match="shorter than"):
        NonstopMotion(q, shortest=False, omega_max=1.0, alpha_max=10.0, duration=10.0)


# ------------------------------------------------------------------------- the path
@settings(max_examples=20, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), n=st.integers(3, 8), closed=st.booleans())
def test_path_is_c2_at_every_node(seed, n, closed):
    nodes = motion_quaternions(
        random_walk_route(seed, n, 0.9, flip_signs=True), shortest=True, closed=closed
    )
    sp = QuaternionSpline(nodes, closed=closed)
    kn = sp.knots[0]
    k = len(kn) - 1
    left = sp.evaluate(kn[1:k], route=0, segment=np.arange(0, k - 1))
    right = sp.evaluate(kn[1:k], route=0, segment=np.arange(1, k))
    for lo, hi in zip(left, right, strict=True):
        assert np.abs(lo - hi).max() < 1e-9
    assert np.abs(left[0] - nodes[1:k]).max() < 1e-12
    assert (
        np.abs(
            np.linalg.norm(sp.evaluate(np.linspace(0, kn[-1], 999), route=0)[0], axis=-1) - 1
        ).max()
        < 1e-12
    )
    if closed:  # periodic up to the sign of the closing node
        sigma = np.sign(nodes[-1] @ nodes[0])
        start = sp.evaluate(np.array([0.0]), route=0)
        end = sp.evaluate(np.array([kn[-1]]), route=0, segment=np.array([k - 1]))
        for a, b in zip(start, end, strict=True):
            assert np.abs(sigma * a - b).max() < 1e-9


def test_path_derivatives_against_finite_differences():
    sp = QuaternionSpline(paper_route())
    s = np.linspace(0.01, sp.length[0] - 0.01, 50)
    h = 1e-5
    q0, d0, dd0 = sp.evaluate(s, route=0)
    qp, dp, _ = sp.evaluate(s + h, route=0)
    qm, dm, _ = sp.evaluate(s - h, route=0)
    assert np.abs((qp - qm) / (2 * h) - d0).max() < 1e-6
    assert np.abs((dp - dm) / (2 * h) - dd0).max() < 1e-5


def test_motion_derivatives_against_finite_differences():
    m = NonstopMotion(paper_route(), shortest=False, omega_max=1.0, alpha_max=10.0)
    t = np.linspace(0.5, m.duration - 0.5, 37)
    h = 1e-6
    q = m.quaternions(t)
    dq = (m.quaternions(t + h) - m.quaternions(t - h)) / (2 * h)
    assert np.abs(angular_velocity_from_quaternion(q, dq) - m.angular_velocity(t)).max() < 1e-6
    body = m.angular_velocity(t, frame="body")
    assert np.allclose(np.linalg.norm(body, axis=1), np.linalg.norm(m.angular_velocity(t), axis=1))


def test_nonstop_times_batch_equals_single_motions():
    q = paper_route()
    batch = np.stack([q, q[::-1], q[[0, 2, 1, *range(3, 12)]]])
    times = nonstop_times(batch, shortest=True, omega_max=2.0, alpha_max=3.0, resolution=32)
    for route, t in zip(batch, times, strict=True):
        m = NonstopMotion(route, shortest=True, omega_max=2.0, alpha_max=3.0, resolution=32)
        assert m.duration == pytest.approx(t, rel=1e-12)
    assert times[0] == pytest.approx(times[1], rel=1e-9)  # a route and its reverse


# ------------------------------------------------------------------------- signs and errors
def test_sign_alignment():
    q = paper_route() * np.array([1, -1, 1, -1, -1, 1, 1, 1, -1, 1, -1, 1.0])[:, None]
    signs = sign_alignment(q)
    aligned = q * signs[:, None]
    assert signs[0] == 1 and np.all(np.einsum("ij,ij->i", aligned[:-1], aligned[1:]) >= 0)
    assert np.array_equal(motion_quaternions(q, shortest=False), q)


@pytest.mark.parametrize("bad", [0, -1.0, float("nan"), float("inf"), "fast", None, True])
def test_bad_limits_are_refused(bad):
    with pytest.raises(InvalidInputError, match="omega_max: must be a positive finite number"):
        check_limit(bad, "omega_max")
    q = paper_route()
    if bad is not None:
        with pytest.raises(InvalidInputError, match="alpha_max: must be"):
            NonstopMotion(q, shortest=False, omega_max=1.0, alpha_max=bad)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"omega_max": 1.0}, "give both omega_max and alpha_max"),
        ({}, "give omega_max and alpha_max, or a duration"),
        ({"duration": 5.0, "resolution": 1}, "resolution: must be"),
    ],
)
def test_bad_motion_arguments(kwargs, match):
    with pytest.raises(InvalidInputError, match=match):
        NonstopMotion(paper_route(), shortest=False, **kwargs)


def test_bad_sample_times_and_counts():
    m = NonstopMotion(paper_route(), shortest=False, duration=10.0)
    with pytest.raises(InvalidInputError, match="sample times must be finite and lie in"):
        m.quaternions([11.0])
    with pytest.raises(InvalidInputError, match="sample times"):
        m.quaternions([float("nan")])
    with pytest.raises(InvalidInputError, match="samples: must be an integer >= 2"):
        m.sample(1)
    s = m.sample(101)
    assert s.table().shape == (101, 25)


@pytest.mark.parametrize("make", [NonstopMotion, RouteMotion])
@pytest.mark.parametrize("kwargs", [{"omega_max": 1.0, "alpha_max": 1.0}, {"duration": 2.0}])
def test_one_node_is_not_a_motion(make, kwargs):
    # a single orientation has nothing to move through: refused as the rest motion refuses it
    with pytest.raises(InvalidInputError, match="at least two nodes") as err:
        make([[1.0, 0.0, 0.0, 0.0]], shortest=True, **kwargs)
    assert err.value.param == "quaternions"
