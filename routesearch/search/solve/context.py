"""What every answer of one level-method call shares, and the trivial routes.

:class:`LevelContext` holds the set, its distances and the constraints, and turns a route (an
order of 0-based indices) into a :class:`~routesearch.search.solve.result.SolveResult`;
:func:`trivial_route` answers sets of one or two orientations. Used by
:mod:`routesearch.search.solve.levels`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from routesearch.errors import InfeasibleRouteError, RouteSearchError
from routesearch.search.problem import RouteProblem
from routesearch.search.solve.bounds import route_length
from routesearch.search.solve.options import MAX_STEP_TOL, step_text
from routesearch.search.solve.result import SolveResult

__all__ = ["LevelContext", "trivial_route"]


@dataclass
class LevelContext:
    """One level-method call: the problem it works on, when it started, what it logged.

    The problem's tables are read through it (``a``, ``level``, ``values``), never copied.
    """

    problem: RouteProblem
    t0: float
    log: list[str] = field(default_factory=list)

    @property
    def a(self) -> np.ndarray:
        return self.problem.angles

    @property
    def level(self) -> np.ndarray:
        return self.problem.levels

    @property
    def values(self) -> np.ndarray:
        return self.problem.level_values

    @property
    def s(self) -> int | None:
        return self.problem.start

    @property
    def e(self) -> int | None:
        return self.problem.end

    @property
    def closed(self) -> bool:
        return self.problem.closed

    @property
    def n(self) -> int:
        return self.problem.n

    @property
    def k(self) -> int:
        """Steps of every route: ``n - 1`` open, ``n`` closed."""
        return self.problem.steps

    @property
    def kind(self) -> str:
        return self.problem.kind

    def result(self, order, status, lb, proof, levels_used) -> SolveResult:
        n = self.n
        # every answer visits each orientation exactly once (an internal invariant, checked
        # without assert so that it also holds under python -O and never shows a traceback)
        if sorted(order) != list(range(n)):
            raise RouteSearchError(
                f"internal error: the route found does not visit each of the {n} orientations "
                "once; please report this input"
            )

        def settle(steps: np.ndarray) -> tuple[float, float, str, str, float]:
            length = float(steps.sum()) if len(order) > 1 else 0.0  # route_length's sum
            bound = float(lb)
            if status == "OPTIMAL":
                bound = min(bound, length)
                if length - bound < 1e-12:
                    bound = length  # equal up to float summation order; report no noise as a gap
            gap = 0.0 if status == "OPTIMAL" else max(length - bound, 0.0)  # 0 when optimal
            return length, bound, status, proof, gap

        return SolveResult.from_order(
            self.problem, order, levels_used=levels_used, settle=settle, t0=self.t0, log=self.log
        )


def trivial_route(ctx: LevelContext, step_cap: float | None) -> SolveResult:
    """One or two orientations: the only route (closed tours need >= 3, refused earlier)."""
    n, a, s, e = ctx.n, ctx.a, ctx.s, ctx.e
    order = list(range(n))
    if (s is not None and s != 0) or (e is not None and e == 0 and n == 2):
        order = order[::-1]
    if n == 2 and step_cap is not None and a[0, 1] > step_cap + MAX_STEP_TOL:
        raise InfeasibleRouteError(
            f"the only step is {step_text(a[0, 1])}, longer than {step_text(step_cap)}; no route",
            param="max_step",
        )
    return ctx.result(
        order,
        "OPTIMAL",
        route_length(order, a, ctx.closed) if n == 2 else 0.0,
        f"trivial: {n} orientation(s), the only possible route",
        len(ctx.values),
    )
