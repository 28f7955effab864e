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

import numpy as np

from routesearch.core.quaternions import (
    BLOCK,
    angular_velocity_from_quaternion,
    direction_cosines_from_quaternion,
    matrix_from_quaternion,
)
from routesearch.errors import InvalidInputError, mention, shown
from routesearch.motion.checks import (
    ANTIPODAL_TOL,
    MAX_DURATION,
    MIN_STEP,
    check_duration,
    check_node_times,
    check_nodes,
    check_sample_times,
)
from routesearch.motion.laws import choose_law, limits_from, motion_report, rest_timing
from routesearch.motion.sampling import MotionSamples, sample_grid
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
    "great_arcs",
    "slerp_state",
]


class RouteMotion:
    """Smooth motion through node orientations: slerp per arc, at rest at every node.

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
        ``times`` it must equal t_n - t_0 if given. Under limits: every step stretched by the
        same factor to this total (at least the minimum).
    law : {"quintic", "trapezoid", "scurve"}, optional
        The time law of every step (:mod:`routesearch.motion.laws`). Default: the quintic
        without limits, the time-optimal law (trapezoid, or scurve with ``jerk_max``) with them.
    omega_max, alpha_max, jerk_max : float, optional
        Limits (rad/s, rad/s², rad/s³): each step then takes its law's shortest time, or runs
        slower where ``times`` or ``duration`` ask for more.

    Attributes
    ----------
    nodes : ndarray, shape (n + 1, 4)
        The quaternions actually interpolated (after the sign choice). The motion passes through
        ``nodes[k]`` exactly at ``times[k]``.
    times : ndarray, shape (n + 1,)
        Node times. Under limits a zero-length step (an orientation repeated, as q or -q)
        takes no time: its two nodes share one time.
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

    def __init__(
        self,
        quaternions,
        *,
        shortest: bool,
        times=None,
        duration=None,
        law: str | None = None,
        omega_max=None,
        alpha_max=None,
        jerk_max=None,
    ):
        if not isinstance(shortest, (bool, np.bool_)):
            raise InvalidInputError(
                f"must be True or False (an explicit choice), got {shown(shortest)}",
                param="shortest",
            )
        q = check_nodes(quaternions)
        k = len(q)
        limits = limits_from(omega_max, alpha_max, jerk_max)
        self._law = choose_law(law, limits)
        q, flipped, theta, u = great_arcs(q, bool(shortest))
        if times is not None:
            times = check_node_times(times, k)
        timing = rest_timing(
            2.0 * theta,
            self._law,
            limits,
            times=times,
            duration=None if duration is None else check_duration(duration),
        )
        if limits is not None:
            if not np.any(theta > 0):
                raise InvalidInputError(
                    "every node is the same orientation (q or -q): there is no motion to time "
                    "under the limits; give two different orientations at least",
                    param="quaternions",
                )
            # given times were checked above; times from the limits may repeat where a step
            # has zero length (a repeated orientation is passed at the same instant)
            t = np.asarray(timing.times, dtype=np.float64)
        elif times is None:
            d = 1.0 if duration is None else check_duration(duration)
            t = np.linspace(0.0, d, k)
            t = check_node_times(t, k)
        else:
            t = times
            if duration is not None:
                d = check_duration(duration)
                span = t[-1] - t[0]
                if abs(span - d) > 1e-9 * max(1.0, d):
                    raise InvalidInputError(
                        f"{d:g} s disagrees with the node times, which span {span:g} s",
                        param="duration",
                    )
        self._profiles, self._scale = timing.profiles, timing.scale
        self.limits = limits
        self.minimum_duration = timing.minimum_duration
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
    def from_route(cls, route, *, shortest: bool, duration=None, times=None, **law) -> RouteMotion:
        """Motion along a :class:`~routesearch.search.route.Route` (closed routes end at the start).

        ``law`` holds the keywords ``law``, ``omega_max``, ``alpha_max``, ``jerk_max`` of the
        constructor; under limits the route file's own times are not used.

        Node times: ``times`` if given, else the route's own ``times``, else ``duration`` spread
        uniformly from 0. A closed route's closing node (its first orientation again) needs a time:
        with ``times`` give one for it, otherwise it is placed at t_0 + ``duration``.

        Under a symmetry (a route that records a point group) the motion moves through the
        equivalents the route chooses (its ``motion_route()``: each step the misorientation),
        as the command line does.
        """
        to_motion = getattr(route, "motion_route", None)
        if callable(to_motion):  # the route itself without a symmetry
            route = to_motion()
        q = np.asarray(route.quaternions, dtype=np.float64)
        closed = bool(getattr(route, "closed", False))
        if closed:
            q = np.vstack([q, q[:1]])
        limited = any(law.get(k) is not None for k in ("omega_max", "alpha_max", "jerk_max"))
        if times is None and not limited and getattr(route, "times", None) is not None:
            rt = check_node_times(route.times, len(route.quaternions))
            if closed:
                if duration is None:
                    raise InvalidInputError(
                        "a closed route with node times needs one for its closing step",
                        param="duration",
                    )
                d = check_duration(duration)
                if rt[0] + d <= rt[-1]:
                    raise InvalidInputError(
                        f"{shown(d)} s ends before the route's last node time "
                        f"{shown(float(rt[-1]))} s",
                        param="duration",
                    )
                rt = np.append(rt, rt[0] + d)
            return cls(q, shortest=shortest, times=rt, duration=None if closed else duration, **law)
        return cls(q, shortest=shortest, times=times, duration=duration, **law)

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
            if order:  # at rest there: the end time's rounding would leave α_max · ulp(t)
                out[1][last] = 0.0
        return [x.reshape(shape + (4,)) for x in out]

    def _evaluate_block(self, t: np.ndarray, out: list[np.ndarray]) -> None:
        idx = np.searchsorted(self._times, t, side="right")
        idx -= 1
        np.clip(idx, 0, len(self._step) - 1, out=idx)
        a = np.take(self._nodes, idx, axis=0)  # take is ~3x faster than fancy indexing here
        u = np.take(self._tangent, idx, axis=0)
        if self._profiles is not None:
            # body angle φ of the step's profile; the S³ arc moves by φ/2
            rates = self._profiles.evaluate(idx, t - self._start[idx], self._scale)
            slerp_state(out, a, u, *(0.5 * x for x in rates[: len(out)]))
            return
        step = self._step[idx]
        # a zero-length step under limits takes no time (θ = 0 there: the body holds still)
        step = np.where(step > 0, step, 1.0)
        s = t - self._start[idx]
        s /= step
        theta = self._theta[idx]
        phi = time_law(s)
        phi *= theta
        rates = [phi]
        if len(out) > 1:
            rates.append(theta * time_law(s, 1) / step)
        if len(out) > 2:
            rates.append(theta * time_law(s, 2) / (step * step))
        if len(out) > 3:
            rates.append(theta * time_law(s, 3) / (step * step * step))
        slerp_state(out, a, u, *rates)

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
            raise InvalidInputError(
                f"expected body points of shape (3,) or (m, 3), got {r0.shape}", param="r0"
            )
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

    #: What :func:`routesearch.io.samples.write_samples` records as the motion's mode.
    mode = "rest"

    def report(self) -> dict:
        """The law, the limits, the duration and (under limits) its lower bound, as plain values.

        The bound is Σθ/ω_max + ω_max/α_max over the steps' rotation angles θ (body angles,
        twice the S³ arcs; the smaller rotation where a step as given turns the long way), or
        2 sqrt(Σθ/α_max) when the speed limit cannot be reached: no motion through the same
        orientations is faster.
        """
        return motion_report(self._law, self.limits, self.duration, self.rotation_angles)

    @property
    def law(self) -> str:
        """The time law of every step: ``quintic``, ``trapezoid`` or ``scurve``."""
        return self._law

    def sample_times(self, samples: int | None, fmt: str = "array", *, at_nodes: bool = False):
        """``samples`` equally spaced times from t_0 to t_n inclusive (and the node times).

        Raises
        ------
        InvalidInputError
            ``samples`` is not an integer >= 2 (or None with ``at_nodes``).
        TooLargeError
            The estimated memory (:func:`estimate_sample_bytes`) exceeds half the RAM.
        """
        return sample_grid(self._times, samples, fmt, at_nodes=at_nodes)

    def sample(
        self, samples: int | None = None, *, fmt: str = "array", at_nodes: bool = False
    ) -> MotionSamples:
        """q, R, ω (space and body frame), α and the node columns on equally spaced times.

        ``at_nodes`` adds every node time to the samples (alone when ``samples`` is None). With a
        jerk limit the samples carry the jerk dα/dt too.

        Examples
        --------
        >>> m = RouteMotion([[1, 0, 0, 0], [0, 1, 0, 0]], shortest=False, duration=2.0)
        >>> s = m.sample(3)
        >>> s.t.tolist(), s.table().shape, s.node.tolist()
        ([0.0, 1.0, 2.0], (3, 25), [0, 0, 1])
        """
        t = self.sample_times(samples, fmt, at_nodes=at_nodes)
        jerk = self.limits is not None and self.limits.jerk_max is not None
        state = self._evaluate(t, 3 if jerk else 2)
        return MotionSamples.from_state(t, *state, node_times=self._times)


def great_arcs(q: np.ndarray, shortest: bool):
    """(nodes, flipped, S³ arc angles, unit tangents) of the great arcs between the nodes."""
    k = len(q)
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
            f"great arc between them is not unique; pass {mention('shortest')} to hold the "
            "orientation, or insert an intermediate node",
            param="quaternions",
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
    return q, flipped, theta, u


def slerp_state(out: list[np.ndarray], a, u, psi, *rates) -> None:
    """q, q̇, q̈, q⃛ (as many as ``out`` holds) on great arcs cos ψ a + sin ψ u, ψ(t) and its rates.

    With v = dq/dψ: q̇ = ψ̇ v, q̈ = ψ̈ v - ψ̇² q, q⃛ = (ψ⃛ - ψ̇³) v - 3 ψ̇ ψ̈ q.
    """
    c, sn = np.cos(psi), np.sin(psi)
    q = out[0]
    np.multiply(c[:, None], a, out=q)
    q += sn[:, None] * u
    if len(out) == 1:
        return
    v = c[:, None] * u  # unit tangent of the arc at q(t): dq/dψ
    v -= sn[:, None] * a
    dpsi = rates[0]
    np.multiply(dpsi[:, None], v, out=out[1])
    if len(out) > 2:
        ddpsi = rates[1]
        np.multiply(ddpsi[:, None], v, out=out[2])
        out[2] -= (dpsi * dpsi)[:, None] * q
    if len(out) > 3:
        np.multiply((rates[2] - dpsi * dpsi * dpsi)[:, None], v, out=out[3])
        out[3] -= (3.0 * dpsi * rates[1])[:, None] * q
