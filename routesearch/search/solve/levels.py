"""The level method: shortest routes on the distance levels with CP-SAT, proved optimal.

The solver :func:`routesearch.search.solve.shortest_route` takes for the polytopes (whose
optimal routes take the smallest distance at every step, settled by a certificate) and for
``max_step``; general sets go to :mod:`routesearch.search.solve.exact`.

The problem: visit every orientation of a set exactly once along great-circle steps, minimising
the total angle under a metric of :mod:`routesearch.core.metrics` (open path, optionally with a
fixed start and end, or a closed tour). Quaternions are scalar-first ``(w, x, y, z)``.

Method (:func:`level_route`)
    "Optimal" means that no route is shorter by more than
    :data:`routesearch.core.metrics.LENGTH_TOL` (1e-9 rad), the tolerance the enumeration uses too.
    Distances are grouped into *distance levels* (:func:`routesearch.core.metrics.distance_levels`):
    each level is at most 1e-9 wide and its value is its smallest distance, so ``v0 = values[0]`` is
    the true minimum distance between any two orientations. Every bound below is computed from the
    real distances ``a_ij``, never from a level's value standing in for them. CP-SAT's
    ``AddCircuit`` (a depot node closes an open path) first solves on the subgraph of the lowest
    levels only and widens only when needed:

    * a route whose length is within ``LENGTH_TOL`` of ``k · v0`` is optimal by a certificate
      that needs no solver: every route has ``k`` steps (``k = n - 1`` open, ``n`` closed) of at
      least ``v0``;
    * if the subgraph of levels ``0..J`` has no Hamiltonian route (CP-SAT INFEASIBLE, a proof, or
      a failed degree/connectivity condition), every route takes a step outside it;
    * every step ``u - v`` has a proved lower bound on any route through it: the larger of
      ``(k - 1) v0 + a_uv`` and a degree bound (each orientation inside a route has two steps,
      an end one; with ``u - v`` forced). Once the subgraph has a best route of length ``L``,
      one more solve on the steps whose bound is below ``L - LENGTH_TOL`` settles the question,
      and the smallest bound outside the subgraph is the proved bound for the routes leaving it.

    A subgraph is solved without costs (any route is as good as any other) only when its steps
    differ by so little that ``k`` times the spread is below ``LENGTH_TOL``. Otherwise CP-SAT
    gets integer costs ``round(S · a_ij)`` per pair, and the rounding error is measured against
    ``a_ij``. Rounding could reorder routes, so an integer optimum is called optimal only after a
    check in real arithmetic: over every combination of level counts (each level bounded by its
    real minimum distance and its largest integer cost), else by enumerating every route inside
    the rounding window, else by solving again with integer costs fine enough that rounding
    moves a route by less than ``LENGTH_TOL``. The shortest route seen is always kept. When a
    time limit (or a check that cannot finish) stops the search first, the answer is
    ``FEASIBLE`` with its proved lower bound, its gap and the reason. The ``proof`` string of a
    result says which argument holds, or why none does.

The parts: :mod:`.cpsat` (the circuit model on a subgraph), :mod:`.bounds` (degree bounds,
necessary conditions), :mod:`.rounding` (the real-arithmetic check of an integer optimum);
this module runs the phases and writes the proof.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from routesearch.core.metrics import LENGTH_TOL
from routesearch.errors import InfeasibleRouteError, SolveInterrupted, mention
from routesearch.search.problem import RouteProblem
from routesearch.search.solve.bounds import (
    DEGREE_WHY,
    admits_route,
    degree_bound,
    degree_edge_bounds,
    format_value,
    greedy_route,
    route_length,
)
from routesearch.search.solve.context import LevelContext, trivial_route
from routesearch.search.solve.cpsat import (
    SCALE,
    interrupt_cause,
    solve_subgraph,
    stops_on_signal,
)
from routesearch.search.solve.options import (
    MAX_STEP_TOL,
    check_max_step,
    check_solve_options,
    step_text,
)
from routesearch.search.solve.result import SolveResult
from routesearch.search.solve.rounding import InsideBound, inside_bound

__all__ = ["level_route"]


@stops_on_signal
def level_route(
    problem: RouteProblem,
    *,
    max_step: float | None = None,
    time_limit: float = 60.0,
    seed: int = 0,
    workers: int = 1,
) -> SolveResult:
    """The shortest route of ``problem`` by the level method, with a proof of optimality.

    Called by :func:`routesearch.search.solve.shortest_route` for the polytopes and for
    ``max_step``; the options are checked there.

    Parameters
    ----------
    problem : RouteProblem
        The set, its metric and the route's ends.
    max_step : float, optional
        Forbid steps longer than this angle (radians; distances at most ``MAX_STEP_TOL`` =
        1e-9 above it count as float noise and are allowed); the route may then not exist.
    time_limit : float
        Wall-clock seconds for the whole search. When it stops the solver before a proof, the
        result is ``FEASIBLE`` with its lower bound and gap.
    seed : int
        CP-SAT random seed.
    workers : int
        CP-SAT search workers. With 1 (default) the search is deterministic.

    Returns
    -------
    SolveResult

    Raises
    ------
    InfeasibleRouteError
        No route meets the constraints: ``max_step`` too small (proved by a failed
        degree/connectivity condition or by CP-SAT INFEASIBLE).

    Examples
    --------
    >>> r = level_route(RouteProblem("24-cell", metric="paper", start=1))
    >>> r.status, len(r.labels), r.labels[0], set(r.step_symbols)
    ('OPTIMAL', 12, 1, {'π/3'})
    >>> r.proof.startswith("certificate")
    True
    >>> round(float(level_route(RouteProblem([[1, 0, 0, 0], [0, 1, 0, 0]])).length / np.pi), 6)
    0.5
    """
    from ortools.sat.python import cp_model  # noqa: F401  (import time is not solve time)

    t0 = time.perf_counter()
    tl, workers = check_solve_options(time_limit, workers)
    step_cap = check_max_step(max_step)
    problem.check_dense("the level method")
    ctx = LevelContext(problem, t0)
    if ctx.n <= 2:
        return trivial_route(ctx, step_cap)
    search = _Search.begin(ctx, step_cap)
    j = search.first_levels()
    stop_reason, levels_used = search.run(j, tl, t0 + tl, seed, workers)
    res = search.answer(tl, stop_reason, levels_used)
    cause = interrupt_cause()
    if cause is not None:
        raise SolveInterrupted(res, cause)
    return res


@dataclass
class _Search:
    """One level-method search: the admissible steps, the bounds and the best route so far."""

    ctx: LevelContext
    admissible: np.ndarray  # the steps a route may take
    edge_lb: np.ndarray  # [i, j]: proved lower bound on every route that takes the step i -> j
    top: int  # highest level a step may use
    v0: float
    cost: np.ndarray
    lb: float
    lb_why: list[str]
    best: list[int] | None = None
    best_len: float = math.inf

    @classmethod
    def begin(cls, ctx: LevelContext, step_cap: float | None) -> _Search:
        n, a, level, values, k = ctx.n, ctx.a, ctx.level, ctx.values, ctx.k
        s, e, closed = ctx.s, ctx.e, ctx.closed
        off = ~np.eye(n, dtype=bool)
        admissible = off.copy()
        if step_cap is not None:
            admissible &= a <= step_cap + MAX_STEP_TOL
            if not admissible.any():
                raise InfeasibleRouteError(
                    f"{step_text(step_cap)} is below the shortest distance "
                    f"{step_text(values[0])} between orientations; no route",
                    param="max_step",
                )
        # values[0] is the smallest distance of level 0, i.e. the true minimum pairwise distance
        # (each level's value is its minimum, a valid lower bound for every pair in it).
        v0 = float(values[0])
        # Integer costs from each pair's real distance (not from its level): the rounding error
        # of every step is then measured against the step itself.
        cost = np.round(a * SCALE).astype(np.int64)
        edge_lb = np.maximum(degree_edge_bounds(a, s, e, closed), (k - 1) * v0 + a)
        edge_lb[~off] = np.inf
        search = cls(
            ctx,
            admissible,
            edge_lb,
            int(level[admissible].max()),
            v0,
            cost,
            k * v0,
            [f"every route has {k} steps of at least the minimum distance {format_value(v0)}"],
        )
        deg_lb = degree_bound(a, s, e, closed)
        search.raise_bound(deg_lb, [DEGREE_WHY + f": length >= {deg_lb:.9f}"])
        if step_cap is None:
            search.best = greedy_route(a, s, e, closed)
            search.best_len = route_length(search.best, a, closed)
        return search

    def raise_bound(self, value: float, why: list[str]) -> None:
        if value > self.lb:
            self.lb, self.lb_why = value, why

    def arcs_upto(self, j: int) -> np.ndarray:
        return self.admissible & (self.ctx.level <= j)

    def outside(self, mask: np.ndarray) -> tuple[float, str]:
        """Lower bound on every route that takes an admissible step outside ``mask``."""
        rest = self.admissible & ~mask
        if not rest.any():
            return math.inf, ""
        m = float(self.edge_lb[rest].min())
        return m, (
            f"every route with a step outside that subgraph has length >= {m:.9f} "
            "(bound per step: the step plus each orientation's shortest other steps, "
            "or (k-1)·v0 + the step)"
        )

    def keep(self, order) -> None:
        """Keep ``order`` if it is strictly shorter than the incumbent (never a longer one)."""
        length = route_length(order, self.ctx.a, self.ctx.closed)
        if self.best is None or length < self.best_len:
            self.best, self.best_len = order, length

    def useful(self) -> np.ndarray:
        """The admissible steps that can lie on a route shorter than the incumbent."""
        return self.admissible & (self.edge_lb < self.best_len - LENGTH_TOL)

    def first_levels(self) -> int:
        """Phase 1: the lowest distance levels ``0..j`` that can hold a route at all.

        admits_route is monotone in the levels admitted (more steps only help degrees and
        connectivity), so a binary search finds the same j (a linear scan took
        15 s at n = 1000, past the time limit).
        """
        ctx = self.ctx
        j, hi_j = 0, self.top + 1
        while j < hi_j:
            mid = (j + hi_j) // 2
            if admits_route(self.arcs_upto(mid), ctx.s, ctx.e, ctx.closed):
                hi_j = mid
            else:
                j = mid + 1
        if j > self.top:
            # even every admissible step together fails a necessary condition (an orientation
            # with too few steps, too many forced ends, or a disconnected graph): no route
            raise InfeasibleRouteError(
                f"no {ctx.kind} through all {ctx.n} orientations meets the constraints with "
                f"steps of at most {format_value(float(ctx.a[self.admissible].max()))}: some "
                "orientation has too few such steps or they do not connect all orientations"
            )
        if j > 0:
            ctx.log.append(f"levels 0..{j - 1} fail the degree/connectivity conditions")
            m, _ = self.outside(self.arcs_upto(j - 1))
            self.raise_bound(
                m,
                [
                    f"the steps of levels 0..{j - 1} (<= {format_value(float(ctx.values[j - 1]))}) "
                    "cannot form a route (degree/connectivity), so every route takes a longer "
                    f"step: length >= {m:.9f}"
                ],
            )
        return j

    def widen(self, mask: np.ndarray, j: int) -> int:
        """The next level after an infeasible subgraph of levels ``0..j``.

        At least one level, and at least half as many steps again, but never past the steps
        that can still improve on the incumbent.
        """
        target = 1.5 * mask.sum()
        new_j = j + 1
        while new_j < self.top and np.count_nonzero(self.arcs_upto(new_j)) < target:
            new_j += 1
        if self.best is not None:
            useful = self.useful()
            if useful.any():
                new_j = max(min(new_j, int(self.ctx.level[useful].max())), j + 1)
        return min(new_j, self.top)

    def run(self, j: int, tl: float, deadline: float, seed: int, workers: int):
        """Phases 1 and 2 until proved, stopped or out of time: ``(stop_reason, levels_used)``."""
        ctx = self.ctx
        a, level, values, k = ctx.a, ctx.level, ctx.values, ctx.k
        phase = 1
        levels_used = j + 1
        while True:
            if self.best is not None and self.best_len <= self.lb + LENGTH_TOL:
                return None, levels_used
            remaining = deadline - time.perf_counter()
            if interrupt_cause() is not None:
                return None, levels_used
            if remaining <= 0:
                ctx.log.append("time limit reached")
                return f"the time limit of {tl:g} s was reached", levels_used
            if phase == 1:
                mask = self.arcs_upto(j)
                where = f"steps of levels 0..{j} (<= {format_value(float(values[j]))})"
            else:
                # Phase 2: only steps that can lie on a route shorter than the incumbent.
                mask = self.useful()
                where = (
                    f"{int(mask.sum())} steps that can lie on a route shorter than "
                    f"{self.best_len:.9f} (all others have a per-step lower bound >= it)"
                )
            lv = np.unique(level[mask])
            levels_used = int(lv.max()) + 1 if lv.size else 0
            # Without costs CP-SAT only finds some route of the subgraph; that is its optimum
            # only when all its steps are equal to within LENGTH_TOL in total (one narrow level).
            width = float(np.ptp(a[mask])) if mask.any() else 0.0
            use_cost = lv.size > 1 or k * width >= LENGTH_TOL
            sub = solve_subgraph(
                mask,
                self.cost if use_cost else None,
                ctx.s,
                ctx.e,
                ctx.closed,
                hint=self.best,
                time_limit=remaining,
                seed=seed,
                workers=workers,
            )
            ctx.log.append(f"phase {phase}, {where}: CP-SAT {sub.status}")
            if sub.status == "INFEASIBLE":
                m, _ = self.outside(mask)
                if m == math.inf:
                    raise InfeasibleRouteError(
                        f"no {ctx.kind} through all {ctx.n} orientations meets the constraints "
                        f"with steps of at most {format_value(float(a[self.admissible].max()))} "
                        "(CP-SAT proved it infeasible)"
                    )
                self.raise_bound(
                    m,
                    [
                        f"CP-SAT proved that the {where} admit no route (INFEASIBLE), so every "
                        f"route takes a step outside them and has length >= {m:.9f}"
                    ],
                )
                if phase == 2:
                    return None, levels_used
                j = self.widen(mask, j)
                continue
            if sub.status == "UNKNOWN":
                ctx.log.append("time limit reached before CP-SAT found a route on the subgraph")
                return (
                    f"the time limit of {tl:g} s was reached before CP-SAT found a route on the "
                    f"{where}"
                ), levels_used
            self.keep(sub.order)
            if not use_cost:
                inside = InsideBound(k * float(a[mask].min()), True)
                inside_why = (
                    f"every route on the {where} has {k} steps that differ by at most "
                    f"{width:.1e} rad, so none is shorter than the route found by {LENGTH_TOL:g} "
                    "rad or more"
                )
            else:
                inside, inside_why = inside_bound(
                    sub, mask, self.cost, level, lv, k, ctx.s, ctx.e, ctx.closed, a, seed,
                    workers, deadline, where, scale=SCALE,
                )  # fmt: skip
                if inside.order is not None:
                    self.keep(inside.order)
            out, out_why = self.outside(mask)
            self.raise_bound(
                min(inside.value, out), [inside_why] + ([out_why] if out < math.inf else [])
            )
            if sub.status != "OPTIMAL":
                return (
                    f"the time limit of {tl:g} s stopped CP-SAT before it proved the optimum on "
                    f"the {where}"
                ), levels_used
            if not inside.exact:
                return inside_why, levels_used
            if phase == 2:
                return None, levels_used
            phase = 2

    def answer(self, tl: float, stop_reason: str | None, levels_used: int) -> SolveResult:
        """The best route with its status and the proof (or why none holds)."""
        ctx = self.ctx
        k, kind = ctx.k, ctx.kind
        cause = interrupt_cause()
        if self.best is None and cause is not None:
            raise cause
        if self.best is None:
            raise InfeasibleRouteError(
                f"no route found within {tl:g} s ({mention('max_step', None)} leaves no "
                "heuristic start); give more time",
                param="time_limit",
            )
        if self.best_len <= self.lb + LENGTH_TOL:
            status = "OPTIMAL"
            if self.best_len - k * self.v0 <= LENGTH_TOL:
                proof = (
                    f"certificate: the {k} steps add up to within {LENGTH_TOL:g} rad of {k} × "
                    f"the minimum distance {format_value(self.v0)} between any two "
                    f"orientations, and every {kind} has {k} steps of at least that distance, "
                    f"so no {kind} is shorter"
                )
            else:
                proof = "; ".join(self.lb_why)
        else:
            status = "FEASIBLE"
            reason = stop_reason or "the search ended with a gap"
            if cause is not None:
                what = "SIGINT" if isinstance(cause, KeyboardInterrupt) else "SIGTERM"
                reason = f"interrupted by {what} after {time.perf_counter() - ctx.t0:.1f} s"
            proof = (
                f"not proved optimal ({reason}); proved lower bound {self.lb:.9f}: "
                + "; ".join(self.lb_why)
            )
        order = self.best
        if ctx.closed and ctx.s is not None:
            i = order.index(ctx.s)
            order = order[i:] + order[:i]
        return ctx.result(order, status, self.lb, proof, levels_used)
