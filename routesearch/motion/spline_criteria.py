"""Peak acceleration of the C² spline through a route flown at constant speed (a ranking criterion).

The path is :class:`~routesearch.motion.path.QuaternionSpline`, the projected cubic spline
through the nodes: at constant |ω| = v its acceleration is v² κ with κ = |J × J'| / |J|³ the
curvature per radian of rotation, J = vec(2 q' q*), J' = vec(2 q'' q*). It ranks routes by how
sharply a smooth path through them must turn, independently of any limits.
"""

from __future__ import annotations

import numpy as np

from routesearch.core.quaternions import angular_velocity_from_quaternion
from routesearch.errors import InvalidInputError
from routesearch.motion.limits import check_limit
from routesearch.motion.path import QuaternionSpline
from routesearch.motion.signs import motion_quaternions

__all__ = ["nonstop_peak_acceleration"]


def _batch_nodes(quaternions, shortest, closed):
    q = np.asarray(quaternions, dtype=np.float64)
    if q.ndim == 2:
        q = q[None]
    return np.stack([motion_quaternions(r, shortest=shortest, closed=closed) for r in q])


def _grid_terms(spline: QuaternionSpline, m: int):
    """J, J' at the grid points (batch, n·m + 1, 3), evaluated step by step."""
    nb, n = spline.knots.shape[0], spline.knots.shape[1] - 1
    q, dq, ddq = spline.evaluate_fractions(np.arange(m + 1) / m)  # (batch, n, m + 1, 4)
    j = angular_velocity_from_quaternion(q, dq, frame="space")
    dj = angular_velocity_from_quaternion(q, ddq, frame="space")
    return [
        np.concatenate([a[:, :, :m].reshape(nb, n * m, 3), a[:, -1:, m]], axis=1) for a in (j, dj)
    ]


def nonstop_peak_acceleration(
    quaternions, *, shortest: bool, closed: bool = False, speed: float, resolution: int = 16
) -> np.ndarray:
    """Peak |α| (rad/s²) along each route's spline path traversed at constant angular speed.

    At constant |ω| = v the acceleration is v² κ with κ = |J × J'| / |J|³ the path's curvature
    per radian of rotation; this returns v² max κ over ``resolution`` points per step (the
    start and the stop, where a real motion must change speed, excluded). Shape (batch,).

    Examples
    --------
    >>> q = [[1, 0, 0, 0], [np.cos(0.25), np.sin(0.25), 0, 0], [np.cos(0.5), np.sin(0.5), 0, 0]]
    >>> float(nonstop_peak_acceleration([q], shortest=True, speed=1.0)[0]) < 1e-9  # no turn
    True
    """
    v = check_limit(speed, "speed")
    if isinstance(resolution, bool) or not isinstance(resolution, (int, np.integer)):
        raise InvalidInputError(f"must be an integer, got {resolution!r}", param="resolution")
    spline = QuaternionSpline(_batch_nodes(quaternions, shortest, closed), closed=closed)
    j, dj = _grid_terms(spline, int(resolution))
    jn = np.linalg.norm(j, axis=-1)
    kappa = np.linalg.norm(np.cross(j, dj), axis=-1) / (jn * jn * jn)
    return v * v * kappa.max(axis=1)
