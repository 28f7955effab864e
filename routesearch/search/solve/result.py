"""What a solve returns: :class:`SolveResult`, a route and why it is optimal.

Both solvers of :mod:`routesearch.search.solve` (the level method and the exact solver for
general sets) answer with a :class:`SolveResult`; :meth:`SolveResult.to_route` turns it into
the route-file data model (:class:`routesearch.search.route.Route`).

Examples
--------
>>> from routesearch.search.solve import shortest_route
>>> r = shortest_route("16-cell")
>>> r.status, r.to_dict()["schema"]
('OPTIMAL', 'routesearch.route/1')
"""

from __future__ import annotations

import math
import time
from collections import Counter
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from routesearch.core.angles import format_angle, significant, symbolic_angle
from routesearch.core.metrics import level_starts
from routesearch.core.quaternions import TOL
from routesearch.errors import InvalidInputError
from routesearch.results import Result
from routesearch.search.route import Route

if TYPE_CHECKING:  # pragma: no cover
    from routesearch.search.problem import RouteProblem

__all__ = ["DENSE_LEVELS_MAX", "MAX_STEP_GROUPS", "Settle", "SolveResult", "rotation_text"]

#: Steps are listed by distance level when they take at most this many levels (the polytopes
#: take one or two); beyond it, as shortest / median / longest.
MAX_STEP_GROUPS = 12

#: What a solver decides once the steps of its route are known (:meth:`SolveResult.from_order`):
#: from the step distances, ``(length, lower_bound, status, proof, gap)``.
Settle = Callable[[np.ndarray], tuple[float, float, str, str, float]]


def rotation_text(radians: float) -> str:
    """A rotation angle for people: degrees first, then radians (one and two decimals, or
    three significant figures where those would show fewer).

    Examples
    --------
    >>> rotation_text(3.9514), rotation_text(1.8e-4)
    ('226.4° (3.95 rad)', '0.0103° (0.000180 rad)')
    """
    return f"{significant(math.degrees(radians), 1)}° ({significant(radians, 2)} rad)"


#: Above this many orientations a result's levels are read from its steps (see from_order).
DENSE_LEVELS_MAX = 2500


def _levels(problem: RouteProblem, order: np.ndarray, steps: np.ndarray):
    """``(step_levels, level_values)`` of a route's steps (see :meth:`SolveResult.from_order`)."""
    if problem.n <= DENSE_LEVELS_MAX or problem.levels_built:
        if len(order) > 1:
            cur, nxt = (order, np.roll(order, -1)) if problem.closed else (order[:-1], order[1:])
            lev = np.asarray(problem.levels[cur, nxt], dtype=np.int64)
        else:
            lev = np.empty(0, dtype=np.int64)
        return lev, problem.level_values
    smallest = float(problem.neighbours(1)[1].min())
    values = level_starts(np.unique(np.concatenate([[smallest], steps])), TOL)
    return (np.searchsorted(values, steps, side="right") - 1).astype(np.int64), values


@dataclass
class SolveResult(Result):
    """A shortest route (or the best found within the time limit) and why it is optimal.

    Attributes
    ----------
    labels : list of int
        1-based labels in route order (a closed tour lists each label once; the closing step
        returns to ``labels[0]``).
    quaternions : ndarray, shape (n, 4)
        The orientations ``(w, x, y, z)`` in route order, as given. Under a symmetry a motion
        along the route passes other equivalents of them: :attr:`motion_quaternions`.
    step_angles : ndarray, shape (k,)
        Angle of each step under ``metric`` (radians); ``k = n - 1`` open, ``n`` closed.
    step_levels : ndarray of int, shape (k,)
        Distance level of each step (0 = the shortest distance in the set).
    length : float
        Sum of ``step_angles`` (radians).
    lower_bound : float
        Proved lower bound on the length of every route meeting the constraints.
    status : {"OPTIMAL", "FEASIBLE"}
        ``OPTIMAL`` only with a proof (``proof`` says which); otherwise ``FEASIBLE``.
    proof : str
        Which argument proves optimality, or why none holds.
    gap : float
        ``length - lower_bound`` (radians, >= 0; 0 when optimal).
    solve_time_s : float
        Wall time of the whole call.
    levels_used : int
        Number of distance levels (0..levels_used-1) admitted in the last subgraph solved.
    level_values : ndarray
        All distinct distances of the set (radians), ascending.
    """

    labels: list[int]
    quaternions: np.ndarray
    step_angles: np.ndarray
    step_levels: np.ndarray
    length: float
    lower_bound: float
    status: str
    proof: str
    gap: float
    solve_time_s: float
    levels_used: int
    level_values: np.ndarray
    metric: str = "quotient"
    closed: bool = False
    start: int | None = None
    end: int | None = None
    polytope: str | None = None
    log: list[str] = field(default_factory=list)
    grid: str | None = None
    symmetry: str | None = None
    symmetry_side: str = "body"

    @classmethod
    def from_order(
        cls,
        problem: RouteProblem,
        order: Sequence[int],
        *,
        levels_used: int | None,
        settle: Settle,
        t0: float,
        log: list[str],
    ) -> SolveResult:
        """The result of the route ``order`` (0-based indices of the problem's set, in order).

        ``levels_used`` None: every level (a solver that admits every step). Levels: those of
        every pair (:attr:`RouteProblem.levels`) up to
        :data:`DENSE_LEVELS_MAX` orientations or when already built; above, the levels of the
        set's smallest distance and of the route's steps alone (no n x n table), so level 0 is
        still the smallest distance of the set.

        The steps are read off the problem's distances (the closing step too when it is a
        closed tour; none with one orientation). ``settle`` takes the step distances and
        returns ``(length, lower_bound, status, proof, gap)``: how the length is summed and
        which bound, status and proof go with it are the calling solver's. ``t0`` is the
        ``time.perf_counter()`` at the start of the call; ``log`` is kept as given (not copied).

        Examples
        --------
        >>> from routesearch.search.problem import RouteProblem
        >>> p = RouteProblem("16-cell", start=3)
        >>> def settle(steps):
        ...     return float(steps.sum()), 0.0, "FEASIBLE", "by hand", float(steps.sum())
        >>> r = SolveResult.from_order(
        ...     p, [2, 1, 0, 3], levels_used=1, settle=settle, t0=time.perf_counter(), log=[])
        >>> r.labels, round(r.length / math.pi, 6), r.start
        ([3, 2, 1, 4], 1.5, 3)
        """
        o = np.asarray(order, dtype=np.int64)
        if len(o) > 1:
            cur, nxt = (o, np.roll(o, -1)) if problem.closed else (o[:-1], o[1:])
            steps = np.asarray(problem.distance(cur, nxt), dtype=np.float64)
        else:
            steps = np.empty(0)
        step_levels, values = _levels(problem, o, steps)
        length, lower_bound, status, proof, gap = settle(steps)
        q = problem.quaternions
        if q is None:
            raise InvalidInputError(
                "a route needs the orientations, not distances alone", param="problem"
            )
        return cls(
            labels=[int(i) + 1 for i in order],
            quaternions=q[o].copy(),
            step_angles=steps,
            step_levels=step_levels,
            length=length,
            lower_bound=lower_bound,
            status=status,
            proof=proof,
            gap=gap,
            solve_time_s=time.perf_counter() - t0,
            levels_used=len(values) if levels_used is None else int(levels_used),
            level_values=values,
            metric=problem.metric,
            closed=problem.closed,
            start=problem.label(problem.start),
            end=problem.label(problem.end),
            polytope=problem.polytope,
            log=log,
            grid=None if problem.polytope else problem.grid,
            symmetry=None if problem.symmetry is None else problem.symmetry.name,
            symmetry_side=problem.symmetry_side,
        )

    @property
    def rotation_angles(self) -> np.ndarray:
        """The rotation angle the body makes on each step (radians, in [0, π])."""
        x = np.asarray(self.step_angles, dtype=np.float64)
        return 2.0 * np.minimum(x, math.pi - x)

    @property
    def total_rotation(self) -> float:
        """What the body turns through along the route: the steps' rotation angles added
        (radians)."""
        return math.fsum(self.rotation_angles.tolist())

    @property
    def optimal(self) -> bool:
        return self.status == "OPTIMAL"

    @property
    def step_symbols(self) -> list[str | None]:
        """Each step's angle as a symbol such as ``"π/3"`` (None if not a simple multiple of π)."""
        return [symbolic_angle(x) for x in self.step_angles]

    def motion_route(self) -> Route:
        """The route a motion along this result follows
        (:meth:`~routesearch.search.route.Route.motion_route` of :meth:`to_route`): under a
        symmetry an open route through :attr:`motion_quaternions`, without one the route
        itself. ``NonstopMotion.from_route(result)`` and ``RouteMotion.from_route(result)``
        move along it."""
        return self.to_route().motion_route()

    @property
    def motion_quaternions(self) -> np.ndarray:
        """The quaternions ``(w, x, y, z)`` a motion along this result passes, in route order.

        Under a symmetry, each orientation's equivalent chosen in order so that every step is
        the misorientation (the step the result measures, :attr:`step_angles`), shape (n, 4),
        or (n + 1, 4) for a closed tour, whose last node is the start's equivalent nearest the
        one before; a motion through :attr:`quaternions` instead would take longer,
        non-shortest steps. ``NonstopMotion(result.motion_quaternions, shortest=True, ...)``
        is the motion ``NonstopMotion.from_route(result, ...)`` builds. Without a symmetry,
        :attr:`quaternions` (a closed tour's motion then closes back to the first).

        Examples
        --------
        >>> from routesearch.search.problem import RouteProblem
        >>> from routesearch.search.solve import shortest_route
        >>> q = np.array([[1.0, 0, 0, 0], [np.cos(0.7), 0, 0, np.sin(0.7)]])  # 80.2° about z
        >>> r = shortest_route(RouteProblem(q, symmetry="432"))  # 9.8° from a four-fold turn
        >>> m = r.motion_quaternions
        >>> round(math.degrees(2 * math.acos(abs(float(m[0] @ m[1])))), 2), r.rotation_angles
        (9.79, array([0.17...]))
        """
        return np.asarray(self.motion_route().quaternions)

    def to_route(self):
        """The :class:`~routesearch.search.route.Route` of this result (routesearch.route/1)."""
        return Route(
            labels=list(self.labels),
            quaternions=self.quaternions.copy(),
            metric=self.metric,
            closed=self.closed,
            polytope=self.polytope,
            grid=self.grid,
            lower_bound=float(self.lower_bound),
            gap=float(self.gap),
            status=self.status,
            proof=self.proof,
            solve_time_s=float(self.solve_time_s),
            constraints={"start": self.start, "end": self.end},
            symmetry=self.symmetry,
            symmetry_side=self.symmetry_side,
        )

    def summary(self, name: str | None = None) -> str:
        """The text ``routesearch solve`` prints; ``name`` names a set that is no polytope.

        Examples
        --------
        >>> from routesearch.search.solve import shortest_route
        >>> print(shortest_route("16-cell").summary().splitlines()[3])
        steps (3): 3 × π/2 (level 0, 180° rotation)
        """
        ends = ", ".join(
            x
            for x in (
                f"start {self.start}" if self.start is not None else "",
                f"end {self.end}" if self.end is not None else "",
            )
            if x
        )
        kind = "closed tour" if self.closed else "open route"
        if self.symmetry is not None:
            kind += f", symmetry {self.symmetry} ({self.symmetry_side} side)"
        title = self.polytope or name or "custom set"
        arrow = " → ".join(str(x) for x in self.labels)
        if self.closed:
            arrow += f" → {self.labels[0]}"
        return "\n".join(
            [
                f"{title}, metric {self.metric}, {kind}" + (f", {ends}" if ends else ""),
                f"route ({len(self.labels)} orientations): {arrow}",
                f"total rotation: {rotation_text(self.total_rotation)}",
                f"steps ({len(self.step_angles)}): {self.steps_text()}",
                f"length (S³ arc, half the rotation): {format_angle(self.length)}",
                f"lower bound: {format_angle(self.lower_bound)}  (gap {self.gap:.3g} rad)",
                f"status: {self.status}",
                f"proof: {self.proof}",
                f"time: {self.solve_time_s:.3f} s",
            ]
        )

    def steps_text(self) -> str:
        """The steps by distance level, or as shortest / median / longest when they are many.

        The angles are S³ arcs under the result's metric; the compact form also gives the
        rotation angle of each (2·arc for the quotient metric; 2·min(arc, π - arc) in general).
        """
        if len(self.step_angles) == 0:
            return "none"
        groups: Counter = Counter()
        # many levels: the compact form, without a symbol per step (O(n) for large routes)
        if len(np.unique(self.step_levels)) <= MAX_STEP_GROUPS:
            steps = zip(self.step_levels, self.step_symbols, self.step_angles, strict=True)
            groups = Counter((int(lv), sym or significant(x, 6)) for lv, sym, x in steps)
        if groups and len(groups) <= MAX_STEP_GROUPS:
            rot = self.rotation_angles
            turn_of = {int(lv): x for lv, x in zip(self.step_levels, rot, strict=True)}
            return ", ".join(
                f"{c} × {sym} (level {lv}, {math.degrees(turn_of[lv]):.4g}° rotation)"
                for (lv, sym), c in sorted(groups.items())
            )
        arcs = np.sort(np.asarray(self.step_angles, dtype=np.float64))
        picks = {"shortest": arcs[0], "median": float(np.median(arcs)), "longest": arcs[-1]}
        parts = []
        for label, arc in picks.items():
            turn = math.degrees(2.0 * min(arc, math.pi - arc))
            parts.append(f"{label} {significant(arc, 6)} rad ({significant(turn, 2)}° rotation)")
        distinct = len(groups) or len(np.unique(self.step_levels))
        return f"{distinct} distinct lengths (S³ arcs): " + ", ".join(parts)

    def rows(self) -> list[dict]:
        """One row per step (:meth:`to_frame`): from, to, S³ arc, rotation angle, level.

        Examples
        --------
        >>> from routesearch.search.solve import shortest_route
        >>> f = shortest_route("16-cell", closed=True).to_frame()
        >>> f.columns.tolist(), len(f)
        (['step', 'from', 'to', 'arc', 'rotation_angle', 'level'], 4)
        """
        nxt = self.labels[1:] + (self.labels[:1] if self.closed else [])
        return [
            {
                "step": i + 1,
                "from": int(a),
                "to": int(b),
                "arc": float(x),
                "rotation_angle": 2.0 * min(float(x), math.pi - float(x)),
                "level": int(lv),
            }
            for i, (a, b, x, lv) in enumerate(
                zip(self.labels, nxt, self.step_angles, self.step_levels, strict=False)
            )
        ]

    def to_dict(self) -> dict:
        """The route-file dict (:meth:`to_route`) plus ``levels_used`` and ``level_values``, the
        value of each level a step takes (``{"level": value}``; every pair's levels would be
        ``n^2 / 2`` numbers on a set without ties: 40 MB of JSON at 2,000 orientations)."""
        d = self.to_route().to_dict()
        d["total_rotation"] = self.total_rotation
        d["levels_used"] = int(self.levels_used)
        used = np.unique(self.step_levels)
        d["level_values"] = {str(int(k)): float(self.level_values[k]) for k in used}
        return d
