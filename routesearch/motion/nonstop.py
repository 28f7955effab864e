"""Non-stop motion through a route: a C² path, timed as fast as speed and acceleration limits allow.

The body follows :class:`~routesearch.motion.path.QuaternionSpline` through the node orientations
(with the signs the metric means, :mod:`routesearch.motion.signs`), starts from rest, passes every
node without stopping and comes to rest at the last node (for a closed tour: back at the first,
on a periodic path). The timing s(t) is time-optimal on a fine grid under |ω| <= ω_max and
|α| <= α_max (:mod:`routesearch.motion.retiming`, the better of the path's two directions), then
checked at :data:`CHECK_FRACTIONS` inside every grid interval (peaks between them refined
parabolically); where a limit is exceeded it is tightened locally and the timing solved again,
and any excess left is removed by slowing down uniformly, so the limits hold on the check points
by construction (the tests check them on independent dense samples to 1e-6).

The timed motion has continuous ω; α is bounded but, as in every time-optimal (bang-bang)
timing, jumps where the active limit changes. The path itself is C² in its parameter.

With only a ``duration`` the time-optimal profile for unit limits is stretched to that duration;
with limits and a duration, the duration must be at least the minimum time.
"""

from __future__ import annotations

import numpy as np

from routesearch.core.quaternions import angular_velocity_from_quaternion
from routesearch.errors import InvalidInputError
from routesearch.motion.laws import motion_report
from routesearch.motion.limits import check_limit
from routesearch.motion.path import QuaternionSpline
from routesearch.motion.profiles import Limits
from routesearch.motion.retiming import interval_times, limit_ratios, reachable_speeds
from routesearch.motion.sampling import MotionSamples, sample_grid
from routesearch.motion.signs import motion_quaternions

__all__ = [
    "CHECK_FRACTIONS",
    "NonstopMotion",
    "check_resolution",
    "nonstop_peak_acceleration",
    "nonstop_times",
]

#: Grid intervals per route step of the retiming (the default ``resolution``).
RESOLUTION = 64
#: Largest accepted ``resolution``.
MAX_RESOLUTION = 100_000
#: Samples per block when evaluating the motion (temporaries stay in cache).
BLOCK = 8192
#: Where inside each grid interval the limits are re-checked (fractions of the interval).
CHECK_FRACTIONS = np.linspace(0.0, 1.0, 17)
#: Rounds of tightening the limits where the interval check finds them exceeded.
TIGHTEN_ROUNDS = 6


def check_resolution(resolution) -> int:
    """Grid intervals per step as an int in 2..:data:`MAX_RESOLUTION`, or InvalidInputError."""
    if (
        isinstance(resolution, bool)
        or not isinstance(resolution, (int, np.integer))
        or not (2 <= resolution <= MAX_RESOLUTION)
    ):
        raise InvalidInputError(
            f"resolution must be an integer in 2..{MAX_RESOLUTION}, got {resolution!r}"
        )
    return int(resolution)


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


def _batch_nodes(quaternions, shortest, closed):
    q = np.asarray(quaternions, dtype=np.float64)
    if q.ndim == 2:
        q = q[None]
    return np.stack([motion_quaternions(r, shortest=shortest, closed=closed) for r in q])


def nonstop_times(
    quaternions,
    *,
    shortest: bool,
    closed: bool = False,
    omega_max: float,
    alpha_max: float,
    resolution: int = 16,
) -> np.ndarray:
    """Minimum traversal time (s) of the non-stop motion of each route, shape (batch,).

    ``quaternions`` has shape (batch, n, 4): the routes' orientations in route order. Computed
    on ``resolution`` grid intervals per step (a coarse grid gives a slightly longer, still
    admissible, time).

    Examples
    --------
    >>> q = [[1, 0, 0, 0], [np.cos(0.25), np.sin(0.25), 0, 0], [np.cos(0.5), np.sin(0.5), 0, 0]]
    >>> t = nonstop_times([q], shortest=True, omega_max=1.0, alpha_max=1.0, resolution=200)
    >>> round(float(t[0]), 3)  # one axis, 1 rad: bang-bang 2·sqrt(1/1) = 2 s
    2.0
    """
    w, a = check_limit(omega_max, "omega_max"), check_limit(alpha_max, "alpha_max")
    resolution = check_resolution(resolution)
    spline = QuaternionSpline(_batch_nodes(quaternions, shortest, closed), closed=closed)
    s, ds, seg, x = _timed(spline, resolution, w, a)
    return interval_times(x, ds).sum(axis=1)


def nonstop_peak_acceleration(
    quaternions, *, shortest: bool, closed: bool = False, speed: float, resolution: int = 16
) -> np.ndarray:
    """Peak |α| (rad/s²) along each route's path traversed at constant angular speed ``speed``.

    At constant |ω| = v the acceleration is v² κ with κ = |J × J'| / |J|³ the path's curvature
    per radian of rotation; this returns v² max κ over the grid (the start and the stop, where a
    real motion must change speed, excluded). Shape (batch,).
    """
    v = check_limit(speed, "speed")
    resolution = check_resolution(resolution)
    spline = QuaternionSpline(_batch_nodes(quaternions, shortest, closed), closed=closed)
    j, dj, _, _ = _grid_terms(spline, resolution, inner=False)
    jn = np.linalg.norm(j, axis=-1)
    kappa = np.linalg.norm(np.cross(j, dj), axis=-1) / jn**3
    return v * v * kappa.max(axis=1)


class NonstopMotion:
    """Motion through a route's orientations without stopping, under speed and acceleration limits.

    Parameters
    ----------
    quaternions : array_like, shape (n, 4)
        The route's orientations ``(w, x, y, z)`` in route order, n >= 2.
    shortest : bool
        True: sign-aligned nodes, every step the short rotation (the quotient metric);
        False: the quaternions as given (the paper metric).
    closed : bool
        Return to the first orientation, on a periodic path.
    omega_max, alpha_max : float, optional
        Limits on |ω| (rad/s) and |α| (rad/s²); give both, or neither and a ``duration``.
    duration : float, optional
        Total time (s). Without limits: the unit-limit optimal profile stretched to it.
    resolution : int
        Grid intervals per step of the retiming.

    Attributes
    ----------
    nodes : ndarray, shape (n (+1), 4)
        The quaternions the motion passes, at ``times``.
    times : ndarray
        When each node is passed (s); ``times[0] = 0``, ``times[-1] = duration``.

    Examples
    --------
    >>> from routesearch.study.paper import paper_vertices
    >>> q = paper_vertices()[[k - 1 for k in [1, 12, 11, 3, 8, 10, 2, 7, 9, 6, 5, 4]]]
    >>> m = NonstopMotion(q, shortest=False, omega_max=1.0, alpha_max=10.0)
    >>> bool(m.duration < 43.2 / 1.5)  # the quintic rest-to-rest law needs 43.2 s
    True
    >>> bool(np.abs(m.quaternions(m.times) - m.nodes).max() < 1e-9)
    True
    """

    def __init__(
        self,
        quaternions,
        *,
        shortest: bool,
        closed: bool = False,
        omega_max=None,
        alpha_max=None,
        duration=None,
        resolution: int = RESOLUTION,
    ):
        if (omega_max is None) != (alpha_max is None):
            raise InvalidInputError("give both omega_max and alpha_max, or neither")
        if omega_max is None and duration is None:
            raise InvalidInputError("give omega_max and alpha_max, or a duration")
        resolution = check_resolution(resolution)
        limited = omega_max is not None
        w = check_limit(omega_max, "omega_max") if limited else 1.0
        a = check_limit(alpha_max, "alpha_max") if limited else 1.0
        self.nodes = motion_quaternions(quaternions, shortest=shortest, closed=closed)
        self.shortest, self.closed = bool(shortest), bool(closed)
        self.omega_max: float | None = w if limited else None
        self.alpha_max: float | None = a if limited else None
        self._spline = QuaternionSpline(self.nodes, closed=closed)
        s, ds, seg, x = _timed(self._spline, int(resolution), w, a)
        self.minimum_duration = float(interval_times(x, ds).sum()) if limited else None
        if duration is not None:
            d = check_limit(duration, "duration")
            t_opt = float(interval_times(x, ds).sum())
            if limited and d < t_opt * (1 - 1e-12):
                raise InvalidInputError(
                    f"duration {d:g} s is shorter than the {t_opt:.6g} s the limits allow"
                )
            x = x * (t_opt / d) ** 2
        self._s, self._ds, self._seg = s[0], ds[0], seg
        self._v = np.sqrt(x[0])
        self._u = np.diff(x[0]) / (2.0 * self._ds)
        dt = interval_times(x, ds)[0]
        self._t = np.concatenate([[0.0], np.cumsum(dt)])
        self.times = self._t[:: int(resolution)].copy()

    @property
    def duration(self) -> float:
        return float(self._t[-1])

    def __repr__(self) -> str:
        return (
            f"NonstopMotion({len(self.nodes)} nodes, {self.duration:.6g} s, "
            f"omega_max={self.omega_max}, alpha_max={self.alpha_max}, shortest={self.shortest})"
        )

    def _state(self, t):
        """(q, q̇, q̈) at times t (any shape), each t.shape + (4,)."""
        t = np.asarray(t, dtype=np.float64)
        if t.size and not (np.all(np.isfinite(t)) and t.min() >= 0 and t.max() <= self._t[-1]):
            raise InvalidInputError(
                f"sample times must be finite and lie in [0, {self._t[-1]!r}] s"
            )
        flat = t.ravel()
        out = [np.empty((flat.size, 4)) for _ in range(3)]
        for lo in range(0, flat.size, BLOCK):  # cache-sized blocks: about 2x faster
            self._state_block(flat[lo : lo + BLOCK], [x[lo : lo + BLOCK] for x in out])
        q, qd, qdd = out
        shape = t.shape + (4,)
        return q.reshape(shape), qd.reshape(shape), qdd.reshape(shape)

    def _state_block(self, t: np.ndarray, out: list[np.ndarray]) -> None:
        i = np.clip(np.searchsorted(self._t, t, side="right") - 1, 0, len(self._ds) - 1)
        tau = t - self._t[i]
        v, u = self._v[i], self._u[i]
        s = np.clip(self._s[i] + tau * (v + 0.5 * u * tau), self._s[i], self._s[i + 1])
        sd = np.maximum(v + u * tau, 0.0)[:, None]
        q, dq, ddq = self._spline.evaluate(s, route=0, segment=self._seg[i])
        out[0][:] = q
        np.multiply(dq, sd, out=out[1])
        np.multiply(ddq, sd * sd, out=out[2])
        out[2] += dq * u[:, None]

    def quaternion_derivatives(self, t) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(q, q̇, q̈) at times ``t``, each of shape ``t.shape + (4,)``; q̇ in 1/s, q̈ in 1/s²."""
        return self._state(t)

    def quaternions(self, t) -> np.ndarray:
        """Unit quaternions ``(w, x, y, z)`` at times ``t``, shape ``t.shape + (4,)``."""
        return self._state(t)[0]

    def angular_velocity(self, t, *, frame: str = "space") -> np.ndarray:
        """ω (rad/s) at times ``t``: vec(2 q̇ q*) (space) or vec(2 q* q̇) (body)."""
        q, qd, _ = self._state(t)
        return angular_velocity_from_quaternion(q, qd, frame=frame)

    def angular_acceleration(self, t, *, frame: str = "space") -> np.ndarray:
        """α (rad/s²) at times ``t``: vec(2 q̈ q*) (space) or vec(2 q* q̈) (body)."""
        q, _, qdd = self._state(t)
        return angular_velocity_from_quaternion(q, qdd, frame=frame)

    mode = "nonstop"

    def report(self) -> dict:
        """Duration, limits and the lower bound of a motion through the nodes, plain values."""
        w, a = self.omega_max, self.alpha_max
        limits = None if w is None or a is None else Limits(w, a)
        angles = 4.0 * np.arctan2(
            np.linalg.norm(self.nodes[1:] - self.nodes[:-1], axis=1),
            np.linalg.norm(self.nodes[1:] + self.nodes[:-1], axis=1),
        )
        return motion_report("nonstop", limits, self.duration, angles)

    def sample(
        self, samples: int | None = None, *, fmt: str = "array", at_nodes: bool = False
    ) -> MotionSamples:
        """q, R, ω (space and body frame), α and the node columns at equally spaced times.

        ``fmt`` (``"array"``, ``".npz"``, ``".csv"``, ``".json"``) sizes the memory check;
        ``at_nodes`` adds the node times.
        """
        t = sample_grid(self.times, samples, fmt, at_nodes=at_nodes)
        return MotionSamples.from_state(t, *self._state(t), node_times=self.times)
