"""Zero-length steps: a node repeated (q or -q), as equivalents at distance 0 under a symmetry give.

The body holds the orientation: under limits the repeated node is passed at the same instant
as its twin (a zero-length step takes no time), the rest of the motion is that of the route
without the repeat, and the limits hold. References: ruckig's time-optimal rest-to-rest
durations of the non-zero steps (rotation angles from scipy), and dense samples.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from helpers import ruckig_duration
from scipy.spatial.transform import Rotation

from routesearch.errors import InvalidInputError
from routesearch.motion.nonstop import NonstopMotion
from routesearch.motion.rest import RouteMotion

pytest.importorskip("ruckig")

LIMIT_TOL = 1e-9


def route_with_repeats(seed: int) -> tuple[np.ndarray, list[int]]:
    """Five distinct orientations with node 2 repeated as -q and node 4 repeated exactly."""
    q = Rotation.random(5, random_state=seed).as_quat(scalar_first=True)
    rows = [0, 1, 2, 2, 3, 4, 4]
    out = q[rows].copy()
    out[3] *= -1.0
    return out, rows


def rotation_angles(q: np.ndarray) -> np.ndarray:
    r = Rotation.from_quat(q, scalar_first=True)
    return (r[:-1].inv() * r[1:]).magnitude()


def checked(make, q: np.ndarray, w: float, a: float, j: float | None):
    """``make(w, a, j)`` built and sampled without a warning, then checked: limits on dense
    samples, every node of ``q`` passed at its time, at rest at both ends."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        m = make(w, a, j)
        s = m.sample(4001, at_nodes=True)
    assert np.isfinite(s.table()).all()
    assert np.linalg.norm(s.angular_velocity, axis=1).max() <= w * (1 + LIMIT_TOL)
    assert np.linalg.norm(s.angular_acceleration, axis=1).max() <= a * (1 + LIMIT_TOL)
    if j is not None:
        assert np.linalg.norm(s.jerk, axis=1).max() <= j * (1 + LIMIT_TOL)
    at = m.quaternions(m.times)
    assert np.allclose(np.abs(np.einsum("ij,ij->i", at, q)), 1.0, atol=1e-12)
    ends = m.angular_velocity(np.array([0.0, m.duration]))
    assert np.linalg.norm(ends, axis=1).max() <= 1e-12 * w  # at rest, to rounding
    dots = np.einsum("ij,ij->i", s.quaternions[:-1], s.quaternions[1:])
    assert dots.min() > 0  # no sign flip between consecutive samples
    return m


@pytest.mark.parametrize("law, j", [("trapezoid", None), ("scurve", 40.0), ("quintic", None)])
def test_rest_motion_under_limits_holds_a_repeated_node_for_no_time(law, j):
    q, rows = route_with_repeats(3)
    w, a = 1.5, 4.0

    def make(w, a, j):
        return RouteMotion(q, shortest=True, omega_max=w, alpha_max=a, jerk_max=j, law=law)

    m = checked(make, q, w, a, j)
    steps = np.diff(m.times)
    theta = rotation_angles(q)
    assert np.flatnonzero(steps == 0).tolist() == np.flatnonzero(theta < 1e-12).tolist() == [2, 5]
    if law != "quintic":
        expected = sum(ruckig_duration(t, w, a, j) for t in theta if t > 1e-12)
        assert m.duration == pytest.approx(expected, rel=1e-9)
    s = m.sample(None, at_nodes=True)
    assert np.abs(s.angular_velocity).max() == 0.0  # at rest at every node


@pytest.mark.parametrize("j, closed", [(None, False), (30.0, False), (None, True), (30.0, True)])
def test_nonstop_motion_passes_a_repeated_node_with_its_twin(j, closed):
    q, rows = route_with_repeats(5)
    w, a = 1.0, 3.0

    def make(w, a, j):
        return NonstopMotion(q, shortest=True, closed=closed, omega_max=w, alpha_max=a, jerk_max=j)

    nodes = np.vstack([q, q[:1]]) if closed else q
    m = checked(make, nodes, w, a, j)
    assert len(m.times) == len(nodes) and np.all(np.diff(m.times) >= 0)
    assert m.times[3] == m.times[2] and m.times[6] == m.times[5]
    # the route without the repeats is the same motion
    plain = NonstopMotion(
        q[[0, 1, 2, 4, 5]], shortest=True, closed=closed, omega_max=w, alpha_max=a, jerk_max=j
    )
    assert m.duration == pytest.approx(plain.duration, rel=1e-12)
    # never slower than stopping at every node with the time-optimal law (ruckig's times)
    stopping = sum(ruckig_duration(t, w, a, j) for t in rotation_angles(nodes) if t > 1e-12)
    assert m.duration <= stopping * (1 + 1e-9)


@pytest.mark.parametrize("make", ["rest", "nonstop", "nonstop-closed"])
def test_a_route_that_never_moves_is_refused_under_limits(make):
    q = Rotation.random(random_state=1).as_quat(scalar_first=True)
    nodes = np.array([q, -q, q])
    with pytest.raises(InvalidInputError, match="same orientation") as err:
        if make == "rest":
            RouteMotion(nodes, shortest=True, omega_max=1.0, alpha_max=1.0)
        else:
            closed = make == "nonstop-closed"
            NonstopMotion(nodes, shortest=True, omega_max=1.0, alpha_max=1.0, closed=closed)
    assert err.value.param == "quaternions"
