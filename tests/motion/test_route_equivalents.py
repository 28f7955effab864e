"""A motion built from a route moves through the equivalents the route's symmetry allows.

``RouteMotion.from_route`` on a route under a point group: every node is an equivalent of the
route's orientation (scipy's rotation group, body side q g), every step turns by the
misorientation (the smallest rotation over the group, by scipy), and under limits the time is
ruckig's time-optimal rest-to-rest time of those steps.
"""

from __future__ import annotations

import numpy as np
import pytest
from helpers import ruckig_duration
from scipy.spatial.transform import Rotation

from routesearch.motion.nonstop import NonstopMotion
from routesearch.motion.rest import RouteMotion
from routesearch.search.route import Route

pytest.importorskip("ruckig")


@pytest.mark.parametrize("group, scipy_group", [("432", "O"), ("622", "D6")])
@pytest.mark.parametrize("closed", [False, True])
def test_from_route_moves_through_the_equivalents(group, scipy_group, closed):
    q = Rotation.random(7, random_state=9).as_quat(scalar_first=True)
    route = Route(list(range(1, 8)), q, metric="quotient", closed=closed, symmetry=group)
    m = RouteMotion.from_route(route, shortest=True, omega_max=1.0, alpha_max=2.0)
    order = list(range(7)) + ([0] if closed else [])
    given = Rotation.from_quat(q[order], scalar_first=True)
    moved = Rotation.from_quat(m.nodes, scalar_first=True)
    elements = Rotation.create_group(scipy_group)
    for i in range(len(order)):
        assert min((given[i].inv() * moved[i] * g).magnitude() for g in elements) < 1e-9
    mis = [
        min((given[i].inv() * given[i + 1] * g).magnitude() for g in elements)
        for i in range(len(order) - 1)
    ]
    assert np.allclose(m.rotation_angles, mis, atol=1e-9)
    assert m.duration == pytest.approx(sum(ruckig_duration(t, 1.0, 2.0) for t in mis), rel=1e-9)


@pytest.mark.parametrize("closed", [False, True])
def test_nonstop_from_route_moves_through_the_equivalents(closed):
    q = Rotation.random(7, random_state=10).as_quat(scalar_first=True)
    route = Route(list(range(1, 8)), q, metric="quotient", closed=closed, symmetry="432")
    m = NonstopMotion.from_route(route, omega_max=1.0, alpha_max=2.0)
    order = list(range(7)) + ([0] if closed else [])
    given = Rotation.from_quat(q[order], scalar_first=True)
    moved = Rotation.from_quat(m.nodes, scalar_first=True)
    elements = Rotation.create_group("O")
    for i in range(len(order)):
        assert min((given[i].inv() * moved[i] * g).magnitude() for g in elements) < 1e-9
    mis = [
        min((given[i].inv() * given[i + 1] * g).magnitude() for g in elements)
        for i in range(len(order) - 1)
    ]
    assert m.report()["total_rotation_rad"] == pytest.approx(sum(mis), rel=1e-12)
    # never slower than stopping at every equivalent with the time-optimal law
    assert m.duration <= sum(ruckig_duration(t, 1.0, 2.0) for t in mis) * (1 + 1e-9)
