"""Every motion ends at rest: the angular velocity at its last instant is zero, also where the
end time is a sum of many step times and the limits make the last phase shorter than its
rounding (ω_max 1e-3 rad/s, α_max 1e6 rad/s²: the final deceleration lasts 1e-9 s at the end of
a motion of 2.8e4 s, whose time carries ~4e-12 s of rounding)."""

from __future__ import annotations

import numpy as np
import pytest
from helpers import random_quaternions

from routesearch.motion.nonstop import NonstopMotion
from routesearch.motion.rest import RouteMotion


@pytest.mark.parametrize("make", [RouteMotion, NonstopMotion])
@pytest.mark.parametrize("w, a, j", [(1e-3, 1e6, None), (1e-3, 1e6, 1e12), (1.0, 5.0, None)])
def test_the_motion_is_at_rest_at_its_end(make, w, a, j):
    q = random_quaternions(30, seed=1)  # random order: steps up to 180°, 28 rad in all
    m = make(q, shortest=True, omega_max=w, alpha_max=a, jerk_max=j)
    ends = m.angular_velocity(np.array([0.0, m.duration]))
    assert np.abs(ends).max() == 0.0
    assert np.abs(m.sample(11).angular_velocity[[0, -1]]).max() == 0.0
