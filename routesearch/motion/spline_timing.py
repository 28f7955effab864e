"""The spline alternative of the non-stop motion: a C² spline through the nodes, retimed.

The path is :class:`~routesearch.motion.path.QuaternionSpline` (the projected cubic spline
through the nodes); its timing s(t) is time-optimal on a fine grid under |ω| <= ω_max and
|α| <= α_max (:mod:`routesearch.motion.retiming`, the better of the path's two directions),
then checked at :data:`CHECK_FRACTIONS` inside every grid interval (peaks between them refined
parabolically); where a limit is exceeded it is tightened locally and the timing solved again,
and any excess left is removed by slowing down uniformly, so the limits hold on the check points
by construction.

This path turns smoothly over whole steps, with the speed varying through every turn: at sharp
corners under low acceleration limits it is faster than the blended great arcs of
:mod:`routesearch.motion.nonstop`, which takes the faster of the two when there is no jerk
limit (the spline's acceleration jumps where the active limit changes) and the route is small
enough (:data:`SPLINE_MAX_NODES`; the grid holds ``resolution`` points per step).
"""

from __future__ import annotations

import numpy as np

from routesearch.core.quaternions import angular_velocity_from_quaternion
from routesearch.motion.path import QuaternionSpline
from routesearch.motion.retiming import interval_times, limit_ratios, reachable_speeds

__all__ = ["CHECK_FRACTIONS", "SPLINE_MAX_NODES", "SplineTiming", "spline_times"]

#: Where inside each grid interval the limits are re-checked (fractions of the interval).
CHECK_FRACTIONS = np.linspace(0.0, 1.0, 17)
#: Rounds of tightening the limits where the interval check finds them exceeded.
TIGHTEN_ROUNDS = 6
#: Largest route (nodes) timed along the spline too; the grid's memory grows with it.
SPLINE_MAX_NODES = 2000
#: Grid intervals per route step of the retiming.
RESOLUTION = 64


def _grid(spline: QuaternionSpline, m: int):
    """Parameter grid (batch, n·m + 1), steps (batch, n·m) and the knot interval of each step."""
    h = np.diff(spline.knots, axis=1)  # (batch, n)
    f = np.arange(m) / m
    s = (spline.knots[:, :-1, None] + h[..., None] * f).reshape(len(h), -1)
    s = np.concatenate([s, spline.knots[:, -1:]], axis=1)
    seg = np.repeat(np.arange(h.shape[1]), m)
    return s, np.diff(s, axis=1), seg


def _velocity(q, dq, ddq):
    """J = vec(2 q' q*) and J' = vec(2 q'' q*) (space frame)."""
    return (
        angular_velocity_from_quaternion(q, dq, frame="space"),
        angular_velocity_from_quaternion(q, ddq, frame="space"),
    )


def _grid_terms(spline: QuaternionSpline, m: int, *, inner: bool = True):
    """J, J' at the grid points (batch, n·m + 1, 3) and (``inner``) at CHECK_FRACTIONS inside
    each grid interval (batch, n·m, F, 3), evaluated step by step as matrix products."""
    nb, n = spline.knots.shape[0], spline.knots.shape[1] - 1
    j, dj = _velocity(*spline.evaluate_fractions(np.arange(m + 1) / m))  # (batch, n, m + 1, 3)
    grid = [
        np.concatenate([a[:, :, :m].reshape(nb, n * m, 3), a[:, -1:, m]], axis=1) for a in (j, dj)
    ]
    if not inner:
        return grid[0], grid[1], None, None
    points = (np.arange(m)[:, None] + CHECK_FRACTIONS) / m  # (m, F)
    ji, dji = _velocity(*spline.evaluate_fractions(points.ravel()))
    shape = (nb, n * m, len(CHECK_FRACTIONS), 3)
    return grid[0], grid[1], ji.reshape(shape), dji.reshape(shape)


def _optimal_x(j, dj, ji, dji, ds, omega_max, alpha_max):
    """Time-optimal x on the grid that passes the interval check, and its duration (batch,).

    The limits are tightened at the ends of every interval where the check finds an excess and
    the timing is solved again (a few rounds); what excess remains is removed by slowing down
    uniformly.
    """
    w = np.full(j.shape[:2], omega_max)
    a = np.full(j.shape[:2], alpha_max)
    for _ in range(TIGHTEN_ROUNDS):
        x = reachable_speeds(j, dj, ds, w, a)
        rw, ra = limit_ratios(
            ji, dji, x[:, :-1], x[:, 1:], ds, CHECK_FRACTIONS, omega_max, alpha_max
        )
        if rw.max() <= 1.0 and ra.max() <= 1.0:
            break
        for lim, ratio in ((w, rw), (a, ra)):
            over = np.where(ratio > 1.0, ratio * (1.0 + 1e-9), 1.0)
            lim[:, :-1] /= over
            lim[:, 1:] /= over
    c = np.maximum(1.0, np.maximum(rw.max(axis=1), np.sqrt(ra.max(axis=1))))
    x = x / (c * c)[:, None]
    return x, interval_times(x, ds).sum(axis=1)


def _timed(spline, m, omega_max, alpha_max):
    """(s grid, ds, seg, x) of the time-optimal timing, the better of the two directions.

    The discrete method treats the two ends of an interval differently, so timing the path
    backwards (J(s) -> -J(L - s), J' unchanged; the time-reversed motion has the same |ω| and
    |α|) can be slightly faster; taking the better one makes a route and its reverse take the
    same time.
    """
    s, ds, seg = _grid(spline, m)
    j, dj, ji, dji = _grid_terms(spline, m)
    x, t = _optimal_x(j, dj, ji, dji, ds, omega_max, alpha_max)
    rev = (slice(None), slice(None, None, -1))
    xr, tr = _optimal_x(
        -j[rev], dj[rev], -ji[rev][:, :, ::-1], dji[rev][:, :, ::-1], ds[rev], omega_max, alpha_max
    )
    better = tr < t
    x[better] = xr[rev][better]
    return s, ds, seg, x


def spline_times(nodes, *, closed: bool, omega_max: float, alpha_max: float, resolution: int):
    """Minimum traversal time (s) along the spline of each route of ``nodes`` (batch, n, 4)."""
    spline = QuaternionSpline(nodes, closed=closed)
    s, ds, seg, x = _timed(spline, resolution, omega_max, alpha_max)
    return interval_times(x, ds).sum(axis=1)


class SplineTiming:
    """The spline path through ``nodes`` (n, 4) timed under the limits: q, q̇, q̈ at times.

    ``end`` is the motion's duration (s) and ``node_times`` when it passes each node.
    """

    def __init__(
        self, nodes, *, closed: bool, omega_max: float, alpha_max: float, resolution=RESOLUTION
    ):
        self._spline = QuaternionSpline(nodes, closed=closed)
        s, ds, seg, x = _timed(self._spline, int(resolution), omega_max, alpha_max)
        self._s, self._ds, self._seg = s[0], ds[0], seg
        self._v = np.sqrt(x[0])
        self._u = np.diff(x[0]) / (2.0 * self._ds)
        dt = interval_times(x, ds)[0]
        self._t = np.concatenate([[0.0], np.cumsum(dt)])
        self.end = float(self._t[-1])
        self.node_times = self._t[:: int(resolution)].copy()

    def state_block(self, t: np.ndarray, out: list[np.ndarray]) -> None:
        """Fill ``out`` (q, q̇, q̈ rows for the times ``t``, at most three arrays)."""
        i = np.clip(np.searchsorted(self._t, t, side="right") - 1, 0, len(self._ds) - 1)
        tau = t - self._t[i]
        v, u = self._v[i], self._u[i]
        s = np.clip(self._s[i] + tau * (v + 0.5 * u * tau), self._s[i], self._s[i + 1])
        sd = np.maximum(v + u * tau, 0.0)[:, None]
        q, dq, ddq = self._spline.evaluate(s, route=0, segment=self._seg[i])
        out[0][:] = q
        if len(out) > 1:
            np.multiply(dq, sd, out=out[1])
        if len(out) > 2:
            np.multiply(ddq, sd * sd, out=out[2])
            out[2] += dq * u[:, None]
