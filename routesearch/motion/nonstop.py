"""Non-stop motion through a route: great arcs joined by blends, timed under ω, α (and jerk) limits.

The path follows each step's great arc and turns at each interior node along a blend
(:mod:`routesearch.motion.blends`): through the node (the default) or, with a ``tolerance``,
past it within that angle (fly-by, as industrial controllers' zones do). On the arcs the motion
is one-dimensional (the angular velocity keeps its axis), timed by the exact time-optimal
profiles of :mod:`routesearch.motion.profiles`; through a blend the parameter speed is constant,
at most what the limits allow there. Which blend, of which radius, at which speed, or a stop,
is chosen at every node by dynamic programming over the whole route
(:mod:`routesearch.motion.plan`), so:

* the motion is never slower than stopping at every node with the time-optimal rest-to-rest
  law (that is one of the plans); where stopping is faster at a node it stops there, and says so
  (:attr:`NonstopMotion.stops`);
* with ``jerk_max`` the acceleration is continuous (zero where arcs and blends join, the
  profiles jerk-limited, the blends' jerk J'' v³ bounded) and |jerk| <= J;
* what it gives up against the true time optimum along a path through the nodes: the path is
  chosen from a finite family (radii a ladder of halvings of the largest that fits, speeds five
  fractions of the fastest the blend and the route's reachable speeds allow) and the speed is
  held constant through each blend, where a time-optimal timing would brake towards the apex
  and accelerate out of it. At sharp corners and low acceleration limits this costs most: the
  motion then often stops at the corner, which is the faster of the plans it has.

Without a jerk limit, on routes of up to :data:`SPLINE_MAX_NODES` nodes, the C² spline
through the nodes retimed time-optimally (:mod:`routesearch.motion.spline_timing`) is a second
candidate, whose speed varies through every turn; the faster of the two is the motion
(:attr:`NonstopMotion.method` says which). Both are never slower than stopping.

Start and end are at rest (a closed tour starts and ends at rest at its first orientation).
The limits hold exactly on the arcs and, on the blends, at their peaks found on
:data:`~routesearch.motion.blends.PEAK_POINTS` points per blend piece refined parabolically,
with a relative margin :data:`MARGIN`; the tests check them on independent dense samples to
1e-6.

Everything is linear in the number of nodes, and sampling is vectorised. With only a
``duration`` the motion for unit limits is stretched to it; with limits and a duration, the
duration must be at least the minimum time.
"""

from __future__ import annotations

import math

import numpy as np

from routesearch.errors import InvalidInputError, mention
from routesearch.motion.blends import evaluate_pieces
from routesearch.motion.checks import check_duration, check_nodes
from routesearch.motion.laws import check_total_time, motion_report
from routesearch.motion.limits import check_limit
from routesearch.motion.nonstop_planning import (
    BLOCK,
    Plan,
    check_resolution,
    nonstop_plan,
    repeated_nodes,
    route_geometry,
    spline_timing_of,
    unscale,
)
from routesearch.motion.profiles import Limits, Profiles
from routesearch.motion.rest import slerp_state
from routesearch.motion.sampling import MotionSamples, sample_grid
from routesearch.motion.spline_timing import (
    RESOLUTION,
)

__all__ = ["NonstopMotion"]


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
        Return to the first orientation.
    omega_max, alpha_max : float, optional
        Limits on |ω| (rad/s) and |α| (rad/s²); give both, or neither and a ``duration``.
    jerk_max : float, optional
        Limit on |dα/dt| (rad/s³): the acceleration is then continuous.
    duration : float, optional
        Total time (s). Without limits: the unit-limit motion stretched to it.
    tolerance : float, optional
        Pass within this rotation angle (rad, in (0, π)) of each interior node instead of
        through it, where that is faster.
    resolution : int
        Grid intervals per step of the spline alternative's retiming (default 64).

    Attributes
    ----------
    nodes : ndarray, shape (n (+1), 4)
        The quaternions the motion passes (or passes near, with a tolerance), at ``times``.
    times : ndarray
        When each node is passed (closest approach for fly-by nodes); ``times[-1] = duration``.
        A node repeating the one before it (q or -q, a zero-length step) is passed with it, at
        the same time.
    stops : ndarray of int
        Interior nodes where the motion comes to rest because that is faster there.
    closest_approach : ndarray
        Rotation angle (rad) between the motion and each node at its node time.
    method : str
        ``"blends"`` (great arcs and corner blends) or ``"spline"`` (the retimed spline), the
        faster for this route and these limits.

    Examples
    --------
    >>> from routesearch.study.paper import paper_vertices
    >>> q = paper_vertices()[[k - 1 for k in [1, 12, 11, 3, 8, 10, 2, 7, 9, 6, 5, 4]]]
    >>> m = NonstopMotion(q, shortest=False, omega_max=1.0, alpha_max=10.0)
    >>> bool(m.duration < 24.14)  # stopping at every node (time-optimal) takes 24.14 s
    True
    >>> bool(np.abs(m.quaternions(m.times) - m.nodes).max() < 1e-9)
    True
    """

    mode = "nonstop"
    _end: float

    def __init__(
        self,
        quaternions,
        *,
        shortest: bool,
        closed: bool = False,
        omega_max=None,
        alpha_max=None,
        jerk_max=None,
        duration=None,
        tolerance=None,
        resolution: int = RESOLUTION,
    ):
        if (omega_max is None) != (alpha_max is None):
            missing = "alpha_max" if alpha_max is None else "omega_max"
            raise InvalidInputError(
                f"give both {mention('omega_max', None)} and {mention('alpha_max', None)}, or "
                "neither",
                param=missing,
            )
        if omega_max is None and duration is None:
            raise InvalidInputError(
                f"give {mention('omega_max', None)} and {mention('alpha_max', None)}, or a "
                "duration",
                param="duration",
            )
        if jerk_max is not None and omega_max is None:
            raise InvalidInputError(
                f"a jerk limit needs {mention('omega_max', None)} and {mention('alpha_max', None)}",
                param="jerk_max",
            )
        check_nodes(quaternions)  # at least two finite unit quaternions, as rest motion asks
        grid = check_resolution(resolution)
        limited = omega_max is not None
        limits = Limits(omega_max, alpha_max, jerk_max) if limited else Limits(1.0, 1.0)
        if tolerance is not None:
            tolerance = check_limit(tolerance, "tolerance")
            if tolerance >= math.pi:
                raise InvalidInputError("must be an angle below π rad", param="tolerance")
        repeats = repeated_nodes(quaternions, shortest, closed)
        if repeats is None:
            self.nodes, self._tangents, self._arcs = route_geometry(quaternions, shortest, closed)
        else:  # the distinct nodes (already signed and closed), expanded again at the end
            self.nodes, self._tangents, self._arcs = route_geometry(repeats[1], False, False)
        self._arc_nodes = self.nodes
        self.shortest, self.closed = bool(shortest), bool(closed)
        self.limits = limits if limited else None
        self.omega_max = limits.omega_max if limited else None
        self.alpha_max = limits.alpha_max if limited else None
        self.jerk_max = limits.jerk_max if limited else None
        self.tolerance = tolerance
        # refused before any work when even the lower bound is too long
        check_total_time(limits.floor(math.fsum(self._arcs.tolist())), limits, self._arcs)
        plan = nonstop_plan(self.nodes, self._tangents, self._arcs, limits, tolerance=tolerance)
        self._build(plan, limits)
        self._spline = spline_timing_of(self.nodes, closed, limits, grid)
        if self._spline is not None and self._spline.end < self._end:
            self.method = "spline"
            self._end, self._node_times = self._spline.end, self._spline.node_times
            plan = Plan(
                kind=np.ones(len(self.nodes), int),
                radius=np.zeros(len(self.nodes)),
                speed=np.zeros(len(self.nodes)),
                coef=plan.coef,
                approach=np.zeros(len(self.nodes)),
                total=self._end,
            )
        else:
            self.method, self._spline = "blends", None
        check_total_time(self._end, limits, self._arcs)
        self.minimum_duration = self._end if limited else None
        self._scale = 1.0
        if duration is not None:
            d = check_duration(duration)
            if limited and d < self._end * (1 - 1e-12):
                raise InvalidInputError(
                    f"{d:g} s is shorter than the {self._end:.6g} s the limits allow",
                    param="duration",
                )
            self._scale = d / self._end
        self.times = self._node_times * self._scale
        self.times[-1] = self.duration
        self.stops = np.flatnonzero(plan.kind[1:-1] == 0) + 1
        self.closest_approach = plan.approach
        self.plan = plan
        if repeats is not None:
            self._expand(*repeats[::2])

    def _expand(self, nodes: np.ndarray, group: np.ndarray) -> None:
        """Node attributes for every node, a repeated one with its twin's time and approach."""
        self.nodes = nodes
        self.times = self.times[group]
        self.closest_approach = self.closest_approach[group]
        self.stops = np.flatnonzero(np.isin(group, self.stops))
        self.stops = self.stops[(self.stops > 0) & (self.stops < len(nodes) - 1)]

    @classmethod
    def from_route(cls, route, *, shortest: bool = True, **options) -> NonstopMotion:
        """The non-stop motion along a :class:`~routesearch.search.route.Route` (or a result's
        ``to_route()``): under a symmetry through the equivalents the route chooses (its
        ``motion_route()``, each step the misorientation), a closed route back to its start.

        ``options`` are the constructor's keywords (limits, ``duration``, ``tolerance``).

        Examples
        --------
        >>> from routesearch.search.route import Route
        >>> turn = np.array([np.cos(3 * np.pi / 8), 0, 0, np.sin(3 * np.pi / 8)])  # 135° about z
        >>> r = Route([1, 2], np.array([[1.0, 0, 0, 0], turn]), symmetry="4")
        >>> m = NonstopMotion.from_route(r, omega_max=1.0, alpha_max=1.0)  # 45° under 4
        >>> round(float(m.report()["total_rotation_rad"] / np.pi), 12)
        0.25
        """
        to_motion = getattr(route, "motion_route", None)
        if callable(to_motion):
            route = to_motion()
        closed = bool(getattr(route, "closed", False))
        return cls(route.quaternions, shortest=shortest, closed=closed, **options)

    def _build(self, plan: Plan, limits: Limits) -> None:
        """The piece table: per step the out-half of node k, the arc, the in-half of node k+1."""
        n = len(self._arcs)
        r, v = plan.radius, plan.speed
        dist = self._arcs - r[:-1] - r[1:]
        self._profiles = Profiles.build(v[:-1], v[1:], np.maximum(dist, 0.0), limits)
        arc_time = self._profiles.duration
        with np.errstate(divide="ignore", invalid="ignore"):
            half = np.where(plan.kind > 0, r / np.where(v > 0, v, 1.0), 0.0)
        # pieces in time order: (kind 0 arc / 1 blend, index), durations
        dur = np.column_stack([half[:-1], arc_time, half[1:]]).ravel()
        kind = np.tile([1, 0, 1], n)
        index = np.column_stack([2 * np.arange(n), np.arange(n), 2 * np.arange(1, n + 1) + 1])
        index[:, 0] = 2 * np.arange(n) + 1  # node k's out-piece
        index[:, 2] = 2 * np.arange(1, n + 1)  # node k+1's in-piece
        keep = dur > 0
        starts = np.concatenate([[0.0], np.cumsum(dur)])
        self._end = float(starts[-1])
        node_pos = np.concatenate([[0], 3 * np.arange(1, n + 1)])  # piece index starting node k
        self._node_times = starts[node_pos].copy()
        self._node_times[-1] = self._end
        self._start: np.ndarray = starts[:-1][keep]
        self._kind = kind[keep]
        self._index = index.ravel()[keep]
        self._coef = plan.coef.reshape(-1, 6, 4)  # node k's in-piece 2k, out-piece 2k + 1
        self._piece_speed = np.repeat(v, 2)
        self._arc_offset = r[:-1]

    @property
    def duration(self) -> float:
        return float(self._end * self._scale)

    def __repr__(self) -> str:
        return (
            f"NonstopMotion({len(self.nodes)} nodes, {self.duration:.6g} s, "
            f"omega_max={self.omega_max}, alpha_max={self.alpha_max}, jerk_max={self.jerk_max}, "
            f"shortest={self.shortest})"
        )

    def report(self) -> dict:
        """Duration, limits, the lower bound for a motion through the nodes, stops, approach."""
        out = motion_report("nonstop", self.limits, self.duration, self._arcs)
        out["method"] = self.method
        out["stops"] = [int(k) for k in self.stops]
        if self.tolerance is not None:
            out["tolerance_rad"] = self.tolerance
            out["closest_approach_rad"] = self.closest_approach.tolist()
            out["closest_approach_max_rad"] = float(self.closest_approach.max())
        return out

    def _state(self, t, order: int = 2):
        """(q, q̇, q̈[, q⃛]) at times t (any shape), each t.shape + (4,)."""
        t = np.asarray(t, dtype=np.float64)
        end = self.duration
        if t.size and not (np.all(np.isfinite(t)) and t.min() >= 0 and t.max() <= end):
            raise InvalidInputError(
                f"sample times must be finite and lie in [0, {end:.17g}] s", param="t"
            )
        flat = t.ravel()
        out = [np.empty((flat.size, 4)) for _ in range(order + 1)]
        for lo in range(0, flat.size, BLOCK):  # cache-sized blocks
            self._state_block(flat[lo : lo + BLOCK], [x[lo : lo + BLOCK] for x in out])
        if order:  # at rest at the end: its time's rounding would leave α_max · ulp(t)
            out[1][flat == end] = 0.0
        shape = t.shape + (4,)
        return tuple(x.reshape(shape) for x in out)

    def _state_block(self, t: np.ndarray, out: list[np.ndarray]) -> None:
        c = self._scale
        tl = t / c if c != 1.0 else t
        if self._spline is not None:
            self._spline.state_block(tl, out)
            unscale(out, c)
            return
        i = np.clip(np.searchsorted(self._start, tl, side="right") - 1, 0, len(self._start) - 1)
        tau = tl - self._start[i]
        kind, index = self._kind[i], self._index[i]
        arc = kind == 0
        if arc.any():
            k = index[arc]
            pos, vel, acc, jerk = self._profiles.evaluate(k, tau[arc])
            rates = [0.5 * (self._arc_offset[k] + pos), 0.5 * vel, 0.5 * acc, 0.5 * jerk]
            part = [np.empty((int(arc.sum()), 4)) for _ in out]
            slerp_state(part, self._arc_nodes[k], self._tangents[k], *rates[: len(out)])
            for o, p in zip(out, part, strict=True):
                o[arc] = p
        blend = ~arc
        if blend.any():
            p = index[blend]
            v = self._piece_speed[p][:, None]
            q = evaluate_pieces(self._coef, p, v[:, 0] * tau[blend])
            scale = np.ones_like(v)
            for m, o in enumerate(out):
                o[blend] = q[m] * scale
                scale = scale * v  # v^m by multiplication
        unscale(out, c)

    def quaternion_derivatives(self, t) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(q, q̇, q̈) at times ``t``, each of shape ``t.shape + (4,)``; q̇ in 1/s, q̈ in 1/s²."""
        q, qd, qdd = self._state(t)
        return q, qd, qdd

    def quaternions(self, t) -> np.ndarray:
        """Unit quaternions ``(w, x, y, z)`` at times ``t``, shape ``t.shape + (4,)``."""
        return self._state(t, 0)[0]

    def angular_velocity(self, t, *, frame: str = "space") -> np.ndarray:
        """ω (rad/s) at times ``t``: vec(2 q̇ q*) (space) or vec(2 q* q̇) (body)."""
        from routesearch.core.quaternions import angular_velocity_from_quaternion

        q, qd = self._state(t, 1)
        return angular_velocity_from_quaternion(q, qd, frame=frame)

    def angular_acceleration(self, t, *, frame: str = "space") -> np.ndarray:
        """α (rad/s²) at times ``t``: vec(2 q̈ q*) (space) or vec(2 q* q̈) (body)."""
        from routesearch.core.quaternions import angular_velocity_from_quaternion

        q, _, qdd = self._state(t)
        return angular_velocity_from_quaternion(q, qdd, frame=frame)

    def sample(
        self, samples: int | None = None, *, fmt: str = "array", at_nodes: bool = False
    ) -> MotionSamples:
        """q, R, ω (space and body frame), α (and the jerk, with a jerk limit) and the node
        columns at ``samples`` equally spaced times 0..end, with the node times if ``at_nodes``.

        ``fmt`` (``"array"``, ``".npz"``, ``".csv"``, ``".json"``) sizes the memory check.
        """
        t = sample_grid(self.times, samples, fmt, at_nodes=at_nodes)
        state = self._state(t, 3 if self.jerk_max is not None else 2)
        return MotionSamples.from_state(t, *state, node_times=self.times)
