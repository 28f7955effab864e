"""The motion a solve result asks for: under a symmetry its ``quaternions`` are the
orientations as given, and a motion through them takes long, non-shortest steps; the
result's ``motion_quaternions`` are the equivalents the motion passes, each step the
misorientation. Checked against the cube's rotation group from scipy (every product q g
tried) and against ``NonstopMotion.from_route``, which also takes the result itself."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from routesearch import RouteProblem, random_orientations, shortest_route
from routesearch.motion.nonstop import NonstopMotion

LIMITS = {"omega_max": 1.0, "alpha_max": 2.0}


def _cube_group() -> np.ndarray:
    """The 24 rotations of the cube as scalar-first quaternions (scipy, not routesearch)."""
    return np.roll(Rotation.create_group("O").as_quat(), 1, axis=1)


def _product(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Hamilton products p q of scalar-first quaternions (broadcast)."""
    w1, x1, y1, z1 = np.moveaxis(p, -1, 0)
    w2, x2, y2, z2 = np.moveaxis(q, -1, 0)
    return np.stack(
        [
            w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
            w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
            w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
            w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
        ],
        axis=-1,
    )


def _arc(a, b) -> np.ndarray:
    return np.arccos(np.clip(np.abs(np.sum(a * b, axis=-1)), 0.0, 1.0))


def _duration(motion: NonstopMotion) -> float:
    return float(motion.report()["duration_s"])


@pytest.mark.parametrize("closed", [False, True])
def test_a_symmetric_result_gives_the_equivalents_its_motion_passes(closed):
    n = 10
    r = shortest_route(
        RouteProblem(random_orientations(n, seed=8), symmetry="432", closed=closed), time_limit=30
    )
    m = r.motion_quaternions
    assert m.shape == (n + closed, 4)
    g = _cube_group()
    order = np.r_[np.arange(n), np.zeros(int(closed), dtype=int)]
    given = r.quaternions[order]
    # each node is an equivalent of its orientation (q g for some rotation g of the cube)
    eq = _product(given[:, None, :], g[None, :, :])
    chord = np.minimum(
        np.linalg.norm(m[:, None, :] - eq, axis=-1), np.linalg.norm(m[:, None, :] + eq, axis=-1)
    )
    assert np.all(chord.min(axis=1) <= 1e-9)
    # each step is the misorientation: the shortest over every equivalent of the next node
    mis = _arc(given[:-1, None, :], _product(given[1:, None, :], g[None, :, :])).min(axis=1)
    assert np.allclose(_arc(m[:-1], m[1:]), mis, atol=1e-9)
    assert np.allclose(mis, r.step_angles, atol=1e-9)
    # the motion through them is the one from_route builds, from the result or its route
    here = _duration(NonstopMotion(m, shortest=True, **LIMITS))
    assert here == _duration(NonstopMotion.from_route(r.to_route(), **LIMITS))
    assert here == _duration(NonstopMotion.from_route(r, **LIMITS))
    turned = NonstopMotion(m, shortest=True, **LIMITS).report()["total_rotation_rad"]
    assert math.isclose(turned, r.total_rotation, rel_tol=1e-9)
    # the orientations as given: a longer way round
    slow = NonstopMotion(r.quaternions, shortest=True, closed=closed, **LIMITS)
    assert slow.report()["total_rotation_rad"] > turned + 1e-6


@pytest.mark.parametrize("closed", [False, True])
def test_without_symmetry_the_motion_uses_the_quaternions_themselves(closed):
    r = shortest_route(RouteProblem(random_orientations(9, seed=2), closed=closed), time_limit=30)
    assert np.array_equal(r.motion_quaternions, r.quaternions)
    plain = _duration(NonstopMotion(r.quaternions, shortest=True, closed=closed, **LIMITS))
    assert plain == _duration(NonstopMotion.from_route(r, **LIMITS))
