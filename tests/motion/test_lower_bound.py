"""The lower bound a motion reports holds for every motion through the same orientations.

Σθ/ω_max + ω_max/α_max (or 2 sqrt(Σθ/α_max)) with θ the rotation between consecutive
orientations: whichever way a motion turns (quaternions as given may turn the long way, more
than π), a motion through the orientations can turn the short way, so the bound must not
exceed the time-optimal rest-to-rest motion the short way (ruckig's durations, the rotation
angles from scipy) nor the non-stop motion the short way.
"""

from __future__ import annotations

import numpy as np
import pytest
from helpers import ruckig_duration
from scipy.spatial.transform import Rotation

from routesearch.motion.nonstop import NonstopMotion
from routesearch.motion.rest import RouteMotion

pytest.importorskip("ruckig")


@pytest.mark.parametrize("seed", [5, 6])
@pytest.mark.parametrize("make", [RouteMotion, NonstopMotion])
def test_the_bound_holds_for_the_short_way_through_the_same_orientations(seed, make):
    q = Rotation.random(5, random_state=seed).as_quat(scalar_first=True)
    dots = np.einsum("ij,ij->i", q[:-1], q[1:])
    flip = np.concatenate([[1.0], np.cumprod(np.where(dots > 0, -1.0, 1.0))])
    q = q * flip[:, None]  # as given, every step turns the long way
    assert np.all(np.einsum("ij,ij->i", q[:-1], q[1:]) < 0)
    w, a = 1.0, 2.0
    bound = make(q, shortest=False, omega_max=w, alpha_max=a).report()["lower_bound_s"]
    r = Rotation.from_quat(q, scalar_first=True)
    short = (r[:-1].inv() * r[1:]).magnitude()  # scipy: the smaller rotation, <= π
    stopping = sum(ruckig_duration(t, w, a) for t in short)
    flying = NonstopMotion(q, shortest=True, omega_max=w, alpha_max=a).duration
    assert bound <= min(stopping, flying) * (1 + 1e-12)
    # and it is the bound of that short turning: Σθ/ω + ω/α (the speed limit is reached)
    assert bound == pytest.approx(short.sum() / w + w / a, rel=1e-12)
