"""``shortest_route``: one entry point, the solver chosen by what the problem allows.

* the built-in polytopes and any ``max_step`` go to the level method
  (:mod:`routesearch.search.solve.levels`): its certificate proves their optima at once;
* every other set goes to the exact solver (:mod:`routesearch.search.solve.exact`): LKH-3 or
  2-opt first, the Held-Karp bound, alpha-nearness elimination and branch-and-cut, with bounds
  proved in real arithmetic.

Both return a :class:`~routesearch.search.solve.result.SolveResult`; ``OPTIMAL`` only with a
proof, otherwise ``FEASIBLE`` with the proved lower bound and the gap.
"""

from __future__ import annotations

import math
import time
from importlib import import_module

import numpy as np

from routesearch.core.metrics import LENGTH_TOL
from routesearch.core.misorientation_kernels import largest_dots
from routesearch.core.orientations import Label
from routesearch.core.quaternions import quaternion_conjugate
from routesearch.core.seeds import check_seed
from routesearch.errors import (
    InfeasibleRouteError,
    InvalidInputError,
    SolveInterrupted,
    mention,
    shown,
)
from routesearch.search.problem import MAX_DENSE, ProblemInput, RouteProblem, as_problem
from routesearch.search.solve.bounds import admits_route
from routesearch.search.solve.exact import ExactInterrupted, solve_exact
from routesearch.search.solve.exact.costs import DENSE_LIMIT
from routesearch.search.solve.exact.primal import lkh_available
from routesearch.search.solve.exact.solver import BRANCH_CUT_MAX
from routesearch.search.solve.exact.symmetries import node_permutations
from routesearch.search.solve.levels import level_route
from routesearch.search.solve.memory import check_memory
from routesearch.search.solve.options import (
    MAX_STEP_TOL,
    check_first_route,
    check_max_step,
    check_solve_options,
    step_text,
)
from routesearch.search.solve.result import DENSE_LEVELS_MAX, SolveResult

__all__ = ["METHODS", "refuse_max_step", "shortest_route"]

#: ``method=`` values: choose by the problem, or force one solver.
METHODS = ("auto", "levels", "exact")


def _load_solver_libraries() -> None:
    """Load what the solvers would otherwise load inside the first call, where it would spend
    that call's time limit: the graph and LP libraries the exact solver imports where it first
    uses them (scipy's csgraph alone took 0.24 s of a first call), LKH-3 (optional), and
    numba's compiler runtime, which the first compiled call of a process sets up (0.32 s
    measured; the symmetric distance table is such a call), here by one call of that kernel
    with the argument types it always gets."""
    import_module("scipy.sparse.csgraph")
    import_module("highspy")
    lkh_available()
    q = np.array([[1.0, 0.0, 0.0, 0.0]])
    largest_dots(q, q[:, None, :].copy())


_load_solver_libraries()


def _check_gap(gap) -> float:
    try:
        g = float(gap)
    except (TypeError, ValueError):
        raise InvalidInputError(
            f"{shown(gap)} is not a number (a relative gap, e.g. 0.01)", param="gap"
        ) from None
    if not (math.isfinite(g) and 0.0 <= g < 1.0):
        raise InvalidInputError(f"must be a relative gap in [0, 1), got {shown(gap)}", param="gap")
    return g


def shortest_route(
    problem: ProblemInput,
    metric: str | None = None,
    *,
    start: Label | None = None,
    end: Label | None = None,
    closed: bool | None = None,
    max_step: float | None = None,
    time_limit: float = 60.0,
    seed: int = 0,
    workers: int = 1,
    gap: float = 0.0,
    progress=None,
    method: str = "auto",
    first_route: str = "auto",
) -> SolveResult:
    """The shortest route through every orientation of a set, with a proof of optimality.

    Parameters
    ----------
    problem : RouteProblem
        The set, its metric and the route's ends. (The old call form, an orientation input with
        ``metric``, ``start``, ``end`` and ``closed`` beside it, builds one through
        :func:`~routesearch.search.problem.as_problem`.)
    max_step : float, optional
        Forbid longer steps (radians); level method only.
    time_limit : float
        Wall-clock seconds for the whole call, counted from it (the solvers' libraries are
        loaded when this module is imported, not in the call); on expiry the result is
        ``FEASIBLE`` with its proved lower bound and gap.
    seed, workers : int
        Heuristic seed; CP-SAT workers of the level method.
    gap : float
        Stop once ``(length - bound) / length <= gap`` (0: prove optimality).
    progress : callable, optional
        ``progress(best, bound, elapsed)`` during long exact searches.
    method : {"auto", "levels", "exact"}
        Force a solver; ``auto`` chooses as the module says.
    first_route : {"auto", "lkh", "local-search"}
        The exact solver's first route: LKH-3 where the optional ``elkai`` is installed and the
        set fits it (``auto``), LKH-3 or a refusal (``lkh``), or the built-in iterated
        2-opt/3-opt/Or-opt alone (``local-search``); the proof names the one that ran. The
        level method makes no first route and does not use it.

    Returns
    -------
    SolveResult

    Examples
    --------
    >>> from routesearch.search.problem import RouteProblem
    >>> r = shortest_route(RouteProblem("24-cell", metric="paper", start=1))
    >>> r.status, r.proof.startswith("certificate")
    ('OPTIMAL', True)
    >>> from routesearch.core.grids import random_orientations
    >>> r = shortest_route(RouteProblem(random_orientations(30, seed=1)), time_limit=30)
    >>> r.status, len(r.labels)
    ('OPTIMAL', 30)
    """
    t0 = time.perf_counter()
    tl, workers = check_solve_options(time_limit, workers)
    seed = check_seed(seed)
    g = _check_gap(gap)
    if method not in METHODS:
        raise InvalidInputError(
            f"{shown(method)} is not known; accepted: {', '.join(METHODS)}", param="method"
        )
    p = as_problem(problem, metric, start=start, end=end, closed=closed)
    levels = method == "levels" or (method == "auto" and (max_step is not None or p.polytope))
    check_first_route(first_route, None if levels else p.n)  # the level method makes none
    if levels:
        p.check_dense("the level method")  # refuse before any n x n table is built
        step = check_max_step(max_step)
        if step is not None:
            refuse_max_step(p, step)
        refuse_short_limit(p, tl, t0)
    else:
        check_memory(p.n, 1 if _keeps_table(p) or p.symmetry is None else p.symmetry.order)
        refuse_short_limit(p, tl, t0, method="exact")
    if levels:
        return level_route(p, max_step=max_step, time_limit=tl, seed=seed, workers=workers)
    if max_step is not None:
        raise InvalidInputError(
            f"is supported by {mention('method', 'levels')} (or 'auto') only", param="max_step"
        )
    return _exact(p, t0, tl, g, seed, progress, first_route)


#: Seconds per pair of orientations that the level method's dense tables take to build (the
#: distances, their levels and the smallest-step graph; measured at 3,000 and 8,000
#: orientations on the shared 2-core machine under load: 0.9-1.5 us).
LEVEL_SECONDS_PER_PAIR = 4e-7


#: Seconds that the exact solver's quickest answer (a first route and an unpenalised bound)
#: takes, per pair of orientations where it keeps a table and per orientation above
#: ``DENSE_LIMIT`` (k-d tree, neighbour lists, greedy route, degree bound, the result), measured
#: on the shared 2-core machine: 0.9 s at 2,000 orientations, and the result's level table
#: 0.46 s more; 1.2 s at random 32,000 and 3.2 s at random 100,000 (3.8e-5 and 3.2e-5 s per
#: orientation), with a margin.
QUICKEST_SECONDS_PER_PAIR = 3e-7
QUICKEST_SECONDS_PER_NODE = 5e-5


def refuse_short_limit(
    p: RouteProblem, time_limit: float, t0: float, *, method: str = "levels"
) -> None:
    """Refuse at once when the least the method must do would take longer than the time left
    (a wall-clock promise counts the set-up): estimated from the set's size. The level method
    builds n x n tables; the exact solver's quickest answer is a first route and a bound."""
    if method == "levels":
        need = LEVEL_SECONDS_PER_PAIR * p.n * p.n
        what = "the level method", "its n x n tables alone take"
    else:
        need = (
            QUICKEST_SECONDS_PER_PAIR * p.n * p.n
            if _keeps_table(p)
            else QUICKEST_SECONDS_PER_NODE * p.n
        )
        what = "the exact solver", "a first route and a bound alone take"
    left = time_limit - (time.perf_counter() - t0)
    if need > left:
        # "by", not "to": the caller's limit may count more than this call (the command
        # line's counts its start-up)
        raise InvalidInputError(
            f"the {max(left, 0.0):.3g} s left of it is too short for {what[0]} "
            f"on {p.n:,} orientations: {what[1]} about {need:.3g} s; raise it "
            f"by at least {2 * need - left:.3g} s",
            param="time_limit",
        )


def refuse_max_step(p: RouteProblem, step: float) -> None:
    """Refuse at once (:class:`InfeasibleRouteError`) when the steps of at most ``step`` fail a
    necessary condition for a route (an orientation with too few, too many forced ends, or
    a graph in pieces): found by k-d tree radius queries, in O(n k), before any table is built.

    The pairs kept are those within ``step`` plus a rounding allowance, so the graph checked
    holds every admissible step: a refusal here is a proof.

    Examples
    --------
    >>> from routesearch.core.grids import random_orientations
    >>> try:
    ...     refuse_max_step(RouteProblem(random_orientations(50, 1)), 0.01)
    ... except InfeasibleRouteError as err:
    ...     print(err.param)
    max_step
    """
    from scipy.sparse import coo_matrix

    if p.quaternions is None or p.n < 2:
        return
    i, j = p.tree.within(np.full(p.n, step + MAX_STEP_TOL))
    keep = p.distance(i, j) <= step + MAX_STEP_TOL
    i, j = i[keep], j[keep]
    if not len(i):
        smallest = float(p.neighbours(1)[1].min())
        raise InfeasibleRouteError(
            f"{step_text(step)} is below the shortest distance {step_text(smallest)} "
            "between orientations; no route",
            param="max_step",
        )
    g = coo_matrix((np.ones(2 * len(i), dtype=bool), (np.r_[i, j], np.r_[j, i])), (p.n, p.n))
    if not admits_route(g.tocsr(), p.start, p.end, p.closed):
        raise InfeasibleRouteError(
            f"no {p.kind} through all {p.n} orientations has every step at most "
            f"{step_text(step)}: some orientation has too few such steps or they do not "
            "connect all orientations (found before the search)",
            param="max_step",
        )


#: Under a symmetry the exact solver works on the misorientation table up to this many
#: orientations (the problem's dense limit): the table's one compiled pass over the pairs is
#: quicker there than misorientations asked for as the search goes, and the paths below it
#: stay as they were. Above, its arcs come from the quaternions and no table is built.
SYMMETRIC_TABLE_MAX = MAX_DENSE


def _keeps_table(p: RouteProblem) -> bool:
    """Whether the exact solver works on the problem's n x n table: without quaternions, up to
    ``DENSE_LIMIT`` orientations, and under a symmetry up to :data:`SYMMETRIC_TABLE_MAX`;
    otherwise its arcs come from the quaternions, and no table is built."""
    if p.quaternions is None or p.n <= DENSE_LIMIT:
        return True
    return p.symmetry is not None and p.n <= SYMMETRIC_TABLE_MAX


def _body_side(p: RouteProblem) -> tuple[np.ndarray | None, np.ndarray | None]:
    """The quaternions the exact solver's arcs come from, and the group acting on their body
    side (None without a symmetry): a world-side group acts on the body side of the
    conjugates (``|p . g q| = |p* . q* g*|``, and ``g*`` runs over the group)."""
    if p.symmetry is None or p.quaternions is None:
        return p.quaternions, None
    q = p.quaternions
    if p.symmetry_side == "world":
        q = quaternion_conjugate(q)
    return q, p.symmetry.quaternions


def _exact(p: RouteProblem, t0, tl, gap, seed, progress, first_route) -> SolveResult:
    if p.n == 1:
        return _result(p, [0], 0.0, "OPTIMAL", "a single orientation", t0, [])
    if p.n <= DENSE_LEVELS_MAX:
        # the result's step levels come from the set's level table, O(n^2) (0.46 s at 2,000
        # orientations): built first, so that it counts inside the time limit, not after it
        p.levels  # noqa: B018
    # the table too before the clock is read: under a symmetry it is the misorientations,
    # seconds at 2,000 orientations, which were counted after the limit handed over
    # (random:2000:1 --symmetry 432 --time-limit 20 ended after 21.06 s wall)
    angles = p.angles if _keeps_table(p) else None
    q, group = _body_side(p)
    # the rotations that map the set onto itself, for orbital branching (O(n |G| log n), on
    # the problem's tree of the equivalents)
    twins = None
    if q is not None and group is not None and p.n <= BRANCH_CUT_MAX:
        twins = node_permutations(q, group, p.tree)
    if angles is not None and group is not None:
        q, group = None, None  # the misorientation table is the distances
    # the problem's tree of the equivalents is the solver's (the same points), built once: the
    # result reads its smallest step from it after the search, within the time limit
    tree = p.tree if group is not None else None
    left = tl - (time.perf_counter() - t0)
    try:
        out = solve_exact(
            q,
            angles=angles,
            metric=p.metric,
            start=p.start,
            end=p.end,
            closed=p.closed,
            time_limit=max(left, 0.0),  # what is left, however little: the quick answer
            gap=gap,
            seed=seed,
            progress=progress,
            first_route=first_route,
            group=group,
            tree=tree,
            automorphisms=twins,
        )
    except ExactInterrupted as exc:  # a signal: the best route so far, said to be interrupted
        o = exc.outcome
        res = _result(p, o.order, o.lower_bound, None, o.proof, t0, o.log)
        raise SolveInterrupted(res, exc.cause) from None
    return _result(p, out.order, out.lower_bound, None, out.proof, t0, out.log)


def _result(p: RouteProblem, order, lb, status, proof, t0, log) -> SolveResult:
    order = list(order)
    if p.closed and p.start is not None:
        i = order.index(p.start)
        order = order[i:] + order[:i]

    def settle(steps: np.ndarray) -> tuple[float, float, str, str, float]:
        length = math.fsum(steps.tolist())
        bound = min(float(lb), length)
        st = status
        if st is None:
            st = "OPTIMAL" if length <= bound + LENGTH_TOL else "FEASIBLE"
        why = proof
        if st != "OPTIMAL" and not why.startswith("not proved"):
            why = f"not proved optimal; proved lower bound {bound:.9f}: {why}"
        return length, bound, st, why, 0.0 if st == "OPTIMAL" else max(length - bound, 0.0)

    return SolveResult.from_order(p, order, levels_used=None, settle=settle, t0=t0, log=list(log))
