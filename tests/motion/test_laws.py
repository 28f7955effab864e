"""Rest-to-rest laws and one-dimensional profiles against ruckig; limits on dense samples."""

import warnings

import numpy as np
import pytest
from helpers import ruckig_duration
from hypothesis import given, settings
from hypothesis import strategies as st

from routesearch.errors import InvalidInputError
from routesearch.motion.laws import choose_law
from routesearch.motion.profiles import Limits, Profiles, rest_time
from routesearch.motion.rest import RouteMotion
from routesearch.study.paper import paper_vertices

pytest.importorskip("ruckig")

PAPER_ROUTE = [1, 12, 11, 3, 8, 10, 2, 7, 9, 6, 5, 4]
LIMIT_TOL = 1e-6


def paper_route():
    return paper_vertices()[[k - 1 for k in PAPER_ROUTE]]


limits_st = st.tuples(
    st.floats(0.05, 20.0), st.floats(0.05, 50.0), st.one_of(st.none(), st.floats(0.1, 500.0))
)


@settings(max_examples=150, deadline=None)
@given(theta=st.floats(1e-4, 3.1), lim=limits_st)
def test_rest_to_rest_time_equals_ruckig(theta, lim):
    w, a, j = lim
    ours = float(rest_time([theta], Limits(w, a, j))[0])
    assert ours == pytest.approx(ruckig_duration(theta, w, a, j), rel=1e-9)


@settings(max_examples=150, deadline=None)
@given(
    d=st.floats(1e-3, 10.0),
    fa=st.floats(0.0, 1.0),
    fb=st.floats(0.0, 1.0),
    lim=limits_st,
)
def test_profile_between_speeds_equals_ruckig(d, fa, fb, lim):
    w, a, j = lim
    limits = Limits(w, a, j)
    va, vb = fa * w, fb * w
    if d < Profiles.min_distance(va, vb, limits):
        assert Profiles.segment_time(va, vb, d, limits) == np.inf
        return
    ours = float(Profiles.segment_time(va, vb, d, limits))
    assert ours == pytest.approx(ruckig_duration(d, w, a, j, va, vb), rel=1e-8)
    # the table integrates to the distance and the end speed
    prof = Profiles.build(va, vb, d, limits)
    pos, vel, acc, _ = prof.evaluate(np.array([0]), prof.duration)
    assert pos[0] == pytest.approx(d, rel=1e-9, abs=1e-12)
    assert vel[0] == pytest.approx(vb, rel=1e-9, abs=1e-9 * w)
    if j is not None:  # a trapezoid's acceleration jumps to zero only after the end
        assert abs(acc[0]) <= 1e-9 * a


def test_paper_route_targets():
    q = paper_route()
    for law, j, want in (("trapezoid", None, 24.14), ("scurve", 100.0, 25.24)):
        m = RouteMotion(q, shortest=False, law=law, omega_max=1.0, alpha_max=10.0, jerk_max=j)
        ref = 11 * ruckig_duration(2 * np.pi / 3, 1.0, 10.0, j)
        assert m.duration == pytest.approx(ref, rel=1e-3)
        assert m.duration == pytest.approx(want, abs=0.005)
        assert m.report()["lower_bound_s"] == pytest.approx(22 * np.pi / 3 + 0.1)


@settings(max_examples=10, deadline=None)
@given(
    law=st.sampled_from(["trapezoid", "scurve", "quintic"]),
    w=st.floats(0.2, 5.0),
    a=st.floats(0.2, 20.0),
    j=st.floats(1.0, 200.0),
)
def test_limits_hold_on_dense_samples_and_alpha_is_continuous(law, w, a, j):
    jerk = j if law == "scurve" else None
    m = RouteMotion(
        paper_route()[:5], shortest=False, law=law, omega_max=w, alpha_max=a, jerk_max=jerk
    )
    s = m.sample(40_001)
    om = np.linalg.norm(s.angular_velocity, axis=1)
    al = np.linalg.norm(s.angular_acceleration, axis=1)
    assert om.max() <= w * (1 + LIMIT_TOL) and al.max() <= a * (1 + LIMIT_TOL)
    assert np.abs(m.quaternions(m.times) - m.nodes).max() < 1e-12
    if law != "quintic":  # time-optimal: a limit is reached
        assert max(om.max() / w, al.max() / a) > 0.999
    if jerk is not None:
        assert np.linalg.norm(s.jerk, axis=1).max() <= j * (1 + LIMIT_TOL)
        dt = s.t[1] - s.t[0]
        steps = np.linalg.norm(np.diff(s.angular_acceleration, axis=0), axis=1)
        assert steps.max() <= j * dt * (1 + 1e-6)  # α continuous: it moves at most J Δt


def test_jerk_is_the_derivative_of_alpha():
    m = RouteMotion(paper_route()[:4], shortest=False, omega_max=1, alpha_max=3, jerk_max=20)
    t = np.linspace(0.05, m.duration - 0.05, 41)
    h = 1e-6
    numeric = (m.angular_acceleration(t + h) - m.angular_acceleration(t - h)) / (2 * h)
    s = m.sample(3)
    assert s.jerk is not None
    q, dq, ddq, dddq = m._evaluate(t, 3)
    from routesearch.motion.sampling import jerk_from_quaternion

    assert np.abs(jerk_from_quaternion(q, dq, ddq, dddq) - numeric).max() < 1e-4


def test_stretched_laws_keep_the_limits_and_the_given_times():
    q = paper_route()[:4]
    fast = RouteMotion(q, shortest=False, omega_max=1.0, alpha_max=10.0)
    slow = RouteMotion(q, shortest=False, omega_max=1.0, alpha_max=10.0, duration=20.0)
    assert fast.law == slow.law == "trapezoid" and slow.duration == pytest.approx(20.0)
    times = fast.times * np.array([1.0, 1.0, 1.5, 2.0])
    given_times = RouteMotion(q, shortest=False, omega_max=1.0, alpha_max=10.0, times=times)
    np.testing.assert_array_equal(given_times.times, times)
    for m in (slow, given_times):
        s = m.sample(20_001)
        assert np.linalg.norm(s.angular_velocity, axis=1).max() <= 1.0 * (1 + 1e-9)
        assert np.linalg.norm(s.angular_acceleration, axis=1).max() <= 10.0 * (1 + 1e-9)
        assert np.abs(m.quaternions(m.times) - m.nodes).max() < 1e-12


@pytest.mark.parametrize(
    ("kwargs", "param"),
    [
        ({"law": "scurve", "omega_max": 1, "alpha_max": 1}, "jerk_max"),
        ({"law": "trapezoid", "omega_max": 1, "alpha_max": 1, "jerk_max": 5}, "law"),
        ({"law": "trapezoid"}, "law"),
        ({"law": "linear"}, "law"),
        ({"omega_max": 1}, "alpha_max"),
        ({"omega_max": 1, "alpha_max": 1, "jerk_max": 0}, "jerk_max"),
        ({"omega_max": 1, "alpha_max": 1, "duration": 0.5}, "duration"),
        ({"omega_max": 1e-300, "alpha_max": 1}, "omega_max"),
        ({"omega_max": 1, "alpha_max": 1e-300}, "alpha_max"),
        ({"omega_max": 1, "alpha_max": 1, "jerk_max": 1e-300}, "jerk_max"),
        ({"omega_max": 1e-12, "alpha_max": 1e12}, "omega_max"),
    ],
)
def test_bad_laws_and_limits_are_refused_naming_the_parameter(kwargs, param):
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no RuntimeWarning may escape
        with pytest.raises(InvalidInputError) as err:
            RouteMotion(paper_route(), shortest=False, **kwargs)
    assert err.value.param == param or str(err.value).startswith(param)
    assert "\n" not in str(err.value) and "np.float64" not in str(err.value)


def test_default_law_is_the_time_optimal_one():
    assert choose_law(None, Limits(1, 1, 3)) == "scurve"
    assert RouteMotion(paper_route(), shortest=False).law == "quintic"


def test_messages_show_numbers_not_numpy_reprs():
    m = RouteMotion(paper_route()[:3], shortest=False, omega_max=1, alpha_max=1)
    bad = [
        lambda: m.quaternions([np.float64(100.0)]),
        lambda: RouteMotion(paper_route()[:3], shortest=False, times=np.array([0.0, 2.0, 1.0])),
        lambda: m.sample(np.float64(2.5)),
        lambda: RouteMotion(paper_route(), shortest=False, omega_max=np.float64(-1), alpha_max=1),
    ]
    for call in bad:
        with pytest.raises(InvalidInputError) as err:
            call()
        assert "np.float64" not in str(err.value) and "\n" not in str(err.value)
