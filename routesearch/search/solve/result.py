"""What a solve returns: :class:`SolveResult` (a route and why it is optimal) and, for the
benchmarks, :class:`BaselineResult`.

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

from dataclasses import dataclass, field

import numpy as np

from routesearch.core.angles import symbolic_angle
from routesearch.search.route import Route

__all__ = ["BaselineResult", "SolveResult"]


@dataclass
class SolveResult:
    """A shortest route (or the best found within the time limit) and why it is optimal.

    Attributes
    ----------
    labels : list of int
        1-based labels in route order (a closed tour lists each label once; the closing step
        returns to ``labels[0]``).
    quaternions : ndarray, shape (n, 4)
        The representatives ``(w, x, y, z)`` in route order.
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

    @property
    def optimal(self) -> bool:
        return self.status == "OPTIMAL"

    @property
    def step_symbols(self) -> list[str | None]:
        """Each step's angle as a symbol such as ``"π/3"`` (None if not a simple multiple of π)."""
        return [symbolic_angle(x) for x in self.step_angles]

    def to_route(self):
        """The :class:`~routesearch.search.route.Route` of this result (routesearch.route/1)."""
        return Route(
            labels=list(self.labels),
            quaternions=self.quaternions.copy(),
            metric=self.metric,
            closed=self.closed,
            polytope=self.polytope,
            lower_bound=float(self.lower_bound),
            gap=float(self.gap),
            status=self.status,
            proof=self.proof,
            solve_time_s=float(self.solve_time_s),
            constraints={"start": self.start, "end": self.end},
        )

    def to_dict(self) -> dict:
        """The route-file dict (:meth:`to_route`) plus ``levels_used`` and the level values."""
        d = self.to_route().to_dict()
        d["levels_used"] = int(self.levels_used)
        d["level_values"] = [float(v) for v in self.level_values]
        return d


@dataclass
class BaselineResult:
    """Outcome of a baseline solver (for benchmarks).

    ``proved`` is true only when the solver itself proved optimality of its (integer-scaled)
    objective; a heuristic never proves anything.
    """

    method: str
    labels: list[int]
    length: float
    lower_bound: float
    status: str
    proved: bool
    solve_time_s: float
