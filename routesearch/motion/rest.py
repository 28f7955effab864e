"""Rest-to-rest motion along a route (the paper's section 2): slerp per step, quintic time law.

Quaternions are scalar-first ``(w, x, y, z)`` everywhere, as in the paper; scipy's
``Rotation.from_quat`` expects scalar-last ``(x, y, z, w)`` unless ``scalar_first=True``: convert
with :func:`xyzw_from_wxyz` / :func:`wxyz_from_xyzw`.

The motion
----------
Between consecutive nodes q_k (at time t_k) and q_{k+1} (at t_{k+1}) the body follows the great
arc of S^3 (slerp, Shoemake 1985) with the paper's quintic time law::

    s = (t - t_k) / (t_{k+1} - t_k),     f(s) = 6 s^5 - 15 s^4 + 10 s^3,
    q(t) = cos(f(s) θ_k) q_k + sin(f(s) θ_k) u_k,

where θ_k is the arc angle between q_k and q_{k+1} on S^3 and u_k the unit tangent of the arc at
q_k. This is the textbook slerp ``q_k sin((1-f)θ)/sin θ + q_{k+1} sin(fθ)/sin θ`` written so that it
needs no division by sin θ: any step angle works, including θ -> 0 (a repeated orientation) and
steps close to π. f'(0) = f'(1) = f''(0) = f''(1) = 0, so angular velocity and angular acceleration
vanish at every node and are continuous there.

**Signs (the double cover).** q and -q are one rotation. ``shortest=False`` interpolates between
the quaternions exactly as given, as the paper does (its route's representatives have
λ_k · λ_{k+1} = +1/2, so there it is also the short way); ``shortest=True`` flips signs along the
route so that every step has q_k · q_{k+1} >= 0, i.e. each step is the smaller of the two rotations
between the orientations. The two choices give *different motions* whenever a given step has
q_k · q_{k+1} < 0. ``shortest`` has no default: the caller must choose.

Units and frames
----------------
Times in seconds, angles in radians, angular velocity in rad/s, angular acceleration in rad/s^2.
R(t) is the paper's rotation matrix (active: a body point at r0 is at r = R(t) r0 in the space
frame; scipy's ``Rotation.as_matrix`` gives the same matrix). The space-frame angular velocity is
ω = 2 q̇ q* (vector part), the body-frame one 2 q* q̇; the angular accelerations are 2 q̈ q* and
2 q* q̈ (the q̇ q̇* terms are real and drop out). Q(t) = R(t)ᵀ is the paper's direction-cosine
matrix; its rows are the body axes in space coordinates. Samples:
:mod:`routesearch.motion.sampling`.
"""

from __future__ import annotations

import math

import numpy as np

from routesearch.core.quaternions import (
    BLOCK,
    UNIT_TOL,
    angular_velocity_from_quaternion,
    direction_cosines_from_quaternion,
    matrix_from_quaternion,
)
from routesearch.errors import InvalidInputError
from routesearch.motion.sampling import MotionSamples, check_samples
from routesearch.motion.timelaw import time_law

__all__ = [
    "ANTIPODAL_TOL",
    "MAX_DURATION",
    "MIN_STEP",
    "RouteMotion",
    "check_duration",
    "check_node_times",
    "check_nodes",
    "check_sample_times",
]

#: Nodes with chord |q_k + q_{k+1}| below this are antipodal: the same rotation reached the long
#: way, through a full turn about an axis the data does not determine.
ANTIPODAL_TOL = 1e-9
#: Longest accepted time span t_n - t_0 in seconds (about 32 years): longer is a units mistake.
MAX_DURATION = 1e9
#: Shortest accepted time between two nodes in seconds; below this the angular rates (~θ/Δt) and
#: accelerations (~θ/Δt²) are physically absurd and approach overflow.
MIN_STEP = 1e-9


def check_nodes(quaternions, name: str = "quaternions") -> np.ndarray:
    try:
        arr = np.array(quaternions, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise InvalidInputError(f"Expected {name} as numbers of shape (n, 4): {exc}") from None
    if arr.ndim != 2 or arr.shape[1] != 4:
        raise InvalidInputError(f"Expected {name} of shape (n, 4), got {arr.shape}")
    if len(arr) < 2:
        raise InvalidInputError(
            f"a motion needs at least two nodes; got {len(arr)} {name[:-1] if len(arr) else name}"
        )
    if not np.all(np.isfinite(arr)):
        bad = int(np.argwhere(~np.isfinite(arr))[0, 0])
        raise InvalidInputError(f"{name}[{bad}] is not finite: {arr[bad].tolist()}")
    with np.errstate(over="ignore"):
        norms = np.linalg.norm(arr, axis=1)
    off = np.abs(norms - 1.0)
    if np.any(~(off <= UNIT_TOL)):
        bad = int(np.argmax(np.where(np.isfinite(off), off, np.inf)))
        raise InvalidInputError(
            f"{name}[{bad}] has norm {norms[bad]:.9g}; unit quaternions (w, x, y, z) are "
            f"required (tolerance {UNIT_TOL:g})"
        )
    return arr / norms[:, None]


def check_duration(duration) -> float:
    try:
        d = float(duration)
    except (TypeError, ValueError):
        raise InvalidInputError(f"duration must be a number of seconds, got {duration!r}") from None
    if not math.isfinite(d) or d <= 0:
        raise InvalidInputError(f"duration must be a positive finite number of seconds, got {d!r}")
    if d > MAX_DURATION:
        raise InvalidInputError(
            f"duration {d:g} s exceeds the accepted maximum {MAX_DURATION:g} s (~32 years)"
        )
    return d


def check_node_times(times, count: int) -> np.ndarray:
    try:
        t = np.array(times, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise InvalidInputError(f"node times must be numbers: {exc}") from None
    if t.ndim != 1 or len(t) != count:
        raise InvalidInputError(f"expected {count} node times (one per node), got shape {t.shape}")
    if not np.all(np.isfinite(t)):
        raise InvalidInputError("node times must be finite numbers of seconds")
    steps = np.diff(t)
    if np.any(steps <= 0):
        k = int(np.argmax(steps <= 0))
        raise InvalidInputError(
            f"node times must be strictly increasing; t[{k}] = {t[k]!r} >= t[{k + 1}] = "
            f"{t[k + 1]!r}"
        )
    if t[-1] - t[0] > MAX_DURATION:
        raise InvalidInputError(
            f"node times span {t[-1] - t[0]:g} s, more than the accepted {MAX_DURATION:g} s"
        )
    if np.any(steps < MIN_STEP):
        k = int(np.argmin(steps))
        raise InvalidInputError(
            f"node times {k} and {k + 1} are {steps[k]:g} s apart; at least {MIN_STEP:g} s required"
        )
    return t


def check_sample_times(t, t0: float, t1: float) -> np.ndarray:
    try:
        arr = np.asarray(t, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise InvalidInputError(f"sample times must be numbers: {exc}") from None
    if arr.size == 0:
        return arr
    lo, hi = float(np.min(arr)), float(np.max(arr))
    if not (math.isfinite(lo) and math.isfinite(hi)):  # NaN propagates through min/max
        raise InvalidInputError("sample times must be finite (got NaN or inf)")
    if lo < t0 or hi > t1:
        raise InvalidInputError(
            f"sample times must lie in [t_0, t_n] = [{t0!r}, {t1!r}]; got [{lo!r}, {hi!r}]"
        )
    return arr


class RouteMotion:
    """Smooth motion through node orientations: slerp per arc with the quintic time law.

    Parameters
    ----------
    quaternions : array_like, shape (n + 1, 4)
        Node orientations as unit quaternions ``(w, x, y, z)`` in route order (n + 1 >= 2).
        Norms within 1e-6 of 1 are accepted and renormalised.
    shortest : bool
        Required. False: interpolate between the quaternions as given (the paper's choice).
        True: flip signs along the route so every step is the shorter rotation.
    times : array_like, shape (n + 1,), optional
        Strictly increasing node times t_0 < ... < t_n in seconds.
    duration : float, optional
        Without ``times``: total time T (s), nodes equally spaced from 0 (default 1.0). With
        ``times`` it must equal t_n - t_0 if given.

    Attributes
    ----------
    nodes : ndarray, shape (n + 1, 4)
        The quaternions actually interpolated (after the sign choice). The motion passes through
        ``nodes[k]`` exactly at ``times[k]``.
    times : ndarray, shape (n + 1,)
    flipped : ndarray of bool, shape (n + 1,)
        Which input quaternions were negated (always all False if ``shortest=False``).
    arc_angles : ndarray, shape (n,)
        θ_k, the S^3 arc angle of each step (radians, in [0, π)).
    rotation_angles : ndarray, shape (n,)
        2 θ_k, the angle the body turns through on each step (radians).

    Raises
    ------
    InvalidInputError
        Fewer than two nodes, non-finite or non-unit quaternions, bad times or duration, or two
        consecutive nodes q and -q with ``shortest=False`` (no unique great arc).

    Examples
    --------
    >>> from routesearch.study.paper import paper_vertices
    >>> route = [1, 12, 11, 3, 8, 10, 2, 7, 9, 6, 5, 4]
    >>> m = RouteMotion(paper_vertices()[[k - 1 for k in route]], shortest=False, duration=11.0)
    >>> m.quaternions([0.0, 1.0]).tolist()
    [[1.0, 0.0, 0.0, 0.0], [0.5, -0.5, -0.5, -0.5]]
    >>> round(float(m.rotation_angles[0] / np.pi), 12)  # a π/3 arc turns the body by 2π/3
    0.666666666667
    >>> float(np.abs(m.angular_velocity([0.0, 3.0, 11.0])).max())
    0.0
    """

    def __init__(self, quaternions, *, shortest: bool, times=None, duration=None):
        if not isinstance(shortest, (bool, np.bool_)):
            raise InvalidInputError(
                f"shortest must be True or False (an explicit choice), got {shortest!r}"
            )
        q = check_nodes(quaternions)
        k = len(q)
        if times is None:
            d = 1.0 if duration is None else check_duration(duration)
            t = np.linspace(0.0, d, k)
            t = check_node_times(t, k)
        else:
            t = check_node_times(times, k)
            if duration is not None:
                d = check_duration(duration)
                span = t[-1] - t[0]
                if abs(span - d) > 1e-9 * max(1.0, d):
                    raise InvalidInputError(
                        f"duration {d:g} s disagrees with the node times, which span {span:g} s"
                    )
        dots = np.einsum("ij,ij->i", q[:-1], q[1:])
        if shortest:
            # Flip sign k whenever the (already flipped) previous node is on the far side; the
            # running product of step signs does this in one pass.
            step_sign = np.where(dots < 0, -1.0, 1.0)
            sign = np.concatenate([[1.0], np.cumprod(step_sign)])
            q = q * sign[:, None]
            flipped = sign < 0
        else:
            flipped = np.zeros(k, dtype=bool)
        a, b = q[:-1], q[1:]
        plus = np.linalg.norm(b + a, axis=1)
        minus = np.linalg.norm(b - a, axis=1)
        if np.any(plus <= ANTIPODAL_TOL):
            j = int(np.argmax(plus <= ANTIPODAL_TOL))
            raise InvalidInputError(
                f"nodes {j} and {j + 1} are antipodal (q and -q, the same orientation): the "
                "great arc between them is not unique; pass shortest=True to hold the "
                "orientation, or insert an intermediate node"
            )
        # atan2 of the two chords is accurate for every angle (arccos of the dot is not near 0).
        theta = 2.0 * np.arctan2(minus, plus)
        # Unit tangent at a towards b, re-orthogonalised once against rounding.
        r = b - np.einsum("ij,ij->i", a, b)[:, None] * a
        r -= np.einsum("ij,ij->i", r, a)[:, None] * a
        rn = np.linalg.norm(r, axis=1)
        ok = rn > 0
        u = np.zeros_like(r)
        u[ok] = r[ok] / rn[ok, None]
        theta[~ok] = 0.0  # b == a exactly: a stationary step
        self._nodes = q
        self._times = t
        self._theta = theta
        self._tangent = u
        self._start = t[:-1].copy()
        self._step = np.diff(t)
        self._shortest = bool(shortest)
        self._flipped = flipped
        for arr in (self._nodes, self._times, self._theta, self._tangent, self._flipped):
            arr.setflags(write=False)

    # -- construction from a route file -------------------------------------------------
    @classmethod
    def from_route(cls, route, *, shortest: bool, duration=None, times=None) -> RouteMotion:
        """Motion along a :class:`~routesearch.search.route.Route` (closed routes end at the start).

        Node times: ``times`` if given, else the route's own ``times``, else ``duration`` spread
        uniformly from 0. A closed route's closing node (its first orientation again) needs a time:
        with ``times`` give one for it, otherwise it is placed at t_0 + ``duration``.
        """
        q = np.asarray(route.quaternions, dtype=np.float64)
        closed = bool(getattr(route, "closed", False))
        if closed:
            q = np.vstack([q, q[:1]])
        if times is None and getattr(route, "times", None) is not None:
            rt = check_node_times(route.times, len(route.quaternions))
            if closed:
                if duration is None:
                    raise InvalidInputError(
                        "closed route with node times: give a duration for the closing step"
                    )
                d = check_duration(duration)
                if rt[0] + d <= rt[-1]:
                    raise InvalidInputError(
                        f"duration {d!r} s ends before the route's last node time {rt[-1]!r} s"
                    )
                rt = np.append(rt, rt[0] + d)
            return cls(q, shortest=shortest, times=rt, duration=None if closed else duration)
        return cls(q, shortest=shortest, times=times, duration=duration)

    # -- attributes ------------------------------------------------------------------------
    @property
    def nodes(self) -> np.ndarray:
        return self._nodes

    @property
    def times(self) -> np.ndarray:
        return self._times

    @property
    def shortest(self) -> bool:
        return self._shortest

    @property
    def flipped(self) -> np.ndarray:
        return self._flipped

    @property
    def arc_angles(self) -> np.ndarray:
        return self._theta

    @property
    def rotation_angles(self) -> np.ndarray:
        return 2.0 * self._theta

    @property
    def duration(self) -> float:
        return float(self._times[-1] - self._times[0])

    def __len__(self) -> int:
        return len(self._nodes)

    def __repr__(self) -> str:
        return (
            f"RouteMotion({len(self)} nodes, t in [{self._times[0]:g}, {self._times[-1]:g}] s, "
            f"shortest={self._shortest})"
        )

    # -- evaluation ---------------------------------------------------------------------
    def segment_index(self, t) -> np.ndarray:
        """Index k of the arc [t_k, t_{k+1}) containing each time (the last arc includes t_n)."""
        t = check_sample_times(t, self._times[0], self._times[-1])
        idx = np.searchsorted(self._times, t, side="right") - 1
        return np.clip(idx, 0, len(self._step) - 1)

    def _evaluate(self, t, order: int) -> list[np.ndarray]:
        t = check_sample_times(t, self._times[0], self._times[-1])
        shape = t.shape
        t = t.ravel()
        out = [np.empty((t.size, 4), dtype=np.float64) for _ in range(order + 1)]
        for lo in range(0, t.size, BLOCK):
            hi = min(lo + BLOCK, t.size)
            self._evaluate_block(t[lo:hi], [x[lo:hi] for x in out])
        # Interior nodes are hit exactly (s = 0: cos 0 = 1, sin 0 = 0); the final node is the end
        # of the last arc, where cos θ a + sin θ u equals q_n only to rounding: pin it.
        last = t == self._times[-1]
        if last.any():
            out[0][last] = self._nodes[-1]
        return [x.reshape(shape + (4,)) for x in out]

    def _evaluate_block(self, t: np.ndarray, out: list[np.ndarray]) -> None:
        idx = np.searchsorted(self._times, t, side="right")
        idx -= 1
        np.clip(idx, 0, len(self._step) - 1, out=idx)
        step = self._step[idx]
        s = t - self._start[idx]
        s /= step
        theta = self._theta[idx]
        phi = time_law(s)
        phi *= theta
        c, sn = np.cos(phi), np.sin(phi)
        a = np.take(self._nodes, idx, axis=0)  # take is ~3x faster than fancy indexing here
        u = np.take(self._tangent, idx, axis=0)
        q = out[0]
        np.multiply(c[:, None], a, out=q)
        q += sn[:, None] * u
        if len(out) > 1:
            v = c[:, None] * u  # unit tangent of the arc at q(t): dq/dφ
            v -= sn[:, None] * a
            dphi = theta * time_law(s, 1) / step
            np.multiply(dphi[:, None], v, out=out[1])
            if len(out) > 2:
                ddphi = theta * time_law(s, 2) / (step * step)
                np.multiply(ddphi[:, None], v, out=out[2])
                out[2] -= (dphi * dphi)[:, None] * q

    def quaternions(self, t) -> np.ndarray:
        """Unit quaternions ``(w, x, y, z)`` at times ``t`` (any shape), shape ``t.shape + (4,)``.

        Raises
        ------
        InvalidInputError
            A time is NaN, infinite or outside [t_0, t_n].
        """
        return self._evaluate(t, 0)[0]

    def quaternion_derivatives(self, t) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(q, q̇, q̈) at times ``t``, each of shape ``t.shape + (4,)``; q̇ in 1/s, q̈ in 1/s²."""
        q, dq, ddq = self._evaluate(t, 2)
        return q, dq, ddq

    def matrices(self, t) -> np.ndarray:
        """Rotation matrices R(t), shape ``t.shape + (3, 3)``."""
        return matrix_from_quaternion(self.quaternions(t))

    def direction_cosines(self, t) -> np.ndarray:
        """Direction-cosine matrices Q(t) = R(t)ᵀ, shape ``t.shape + (3, 3)``."""
        return direction_cosines_from_quaternion(self.quaternions(t))

    def points(self, t, r0) -> np.ndarray:
        """Space positions r(t) = R(t) r0 of body points r0 (shape (3,) or (m, 3)).

        Returns shape ``t.shape + (3,)`` for one point, ``t.shape + (m, 3)`` for m points.
        """
        r0 = np.asarray(r0, dtype=np.float64)
        if r0.shape[-1:] != (3,) or r0.ndim > 2:
            raise InvalidInputError(f"Expected body points of shape (3,) or (m, 3), got {r0.shape}")
        R = self.matrices(t)
        if r0.ndim == 1:
            return np.einsum("...ij,j->...i", R, r0)
        return np.einsum("...ij,mj->...mi", R, r0)

    def angular_velocity(self, t, *, frame: str = "space") -> np.ndarray:
        """Angular velocity (rad/s) at times ``t``, shape ``t.shape + (3,)``.

        ``frame="space"``: 2 q̇ q*; ``frame="body"``: 2 q* q̇ (vector parts).
        """
        q, dq = self._evaluate(t, 1)
        return angular_velocity_from_quaternion(q, dq, frame=frame)

    def angular_acceleration(self, t, *, frame: str = "space") -> np.ndarray:
        """Angular acceleration (rad/s²) at times ``t``: 2 q̈ q* (space) or 2 q* q̈ (body)."""
        q, _, ddq = self._evaluate(t, 2)
        return angular_velocity_from_quaternion(q, ddq, frame=frame)

    def sample_times(self, samples: int, fmt: str = "array") -> np.ndarray:
        """``samples`` equally spaced times from t_0 to t_n inclusive.

        Raises
        ------
        InvalidInputError
            ``samples`` is not an integer >= 2.
        TooLargeError
            The estimated memory (:func:`estimate_sample_bytes`) exceeds half the RAM.
        """
        n = check_samples(samples, fmt)
        t = np.linspace(self._times[0], self._times[-1], n)
        t[-1] = self._times[-1]  # linspace's end is exact already; keep it so by construction
        return t

    def sample(self, samples: int, *, fmt: str = "array") -> MotionSamples:
        """q, R, ω (space and body frame) and α on ``samples`` equally spaced times.

        Examples
        --------
        >>> m = RouteMotion([[1, 0, 0, 0], [0, 1, 0, 0]], shortest=False, duration=2.0)
        >>> s = m.sample(3)
        >>> s.t.tolist(), s.table().shape
        ([0.0, 1.0, 2.0], (3, 23))
        """
        t = self.sample_times(samples, fmt)
        q, dq, ddq = self._evaluate(t, 2)
        return MotionSamples.from_state(t, q, dq, ddq)
