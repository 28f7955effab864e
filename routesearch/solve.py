"""Exact shortest Hamiltonian routes through a set of orientations, proved optimal.

The problem: visit every orientation of a set exactly once along great-circle steps, minimising
the total angle under a metric of :mod:`routesearch.graph` (open path, optionally with a fixed
start and end, or a closed tour). Quaternions are scalar-first ``(w, x, y, z)``.

Method (:func:`shortest_route`)
    Distances are grouped into exact *distance levels* (:func:`routesearch.distance_levels`,
    level 0 = the shortest distance ``v0`` between any two orientations). CP-SAT's ``AddCircuit``
    (a depot node closes an open path) first solves on the subgraph of the lowest levels only and
    widens only when needed:

    * a route whose every step is at level 0 is optimal by a certificate that needs no solver:
      every route has ``k`` steps (``k = n - 1`` open, ``n`` closed) of at least ``v0``;
    * if the subgraph of levels ``0..J`` has no Hamiltonian route (CP-SAT INFEASIBLE, a proof),
      every route uses a step of level ``> J``, so it is at least ``(k - 1) v0 + v_{J+1}`` long;
    * once the subgraph has a best route of length ``L``, a route that uses any step longer than
      ``L - (k - 1) v0`` cannot beat it, so one more solve on the subgraph of the steps up to that
      length settles the question.

    CP-SAT needs integer costs: each level costs ``round(S * v_level)``. Rounding could in
    principle reorder routes, so an integer optimum is called optimal only after an exact check
    in real arithmetic: either over every combination of level counts (few levels) or by
    enumerating every route inside the rounding window (many levels). When a time limit stops the
    solver first, the answer is ``FEASIBLE`` with its proved lower bound and gap.

Baselines for benchmarks: :func:`solve_complete_cpsat` (CP-SAT on the complete graph) and
:func:`solve_routing_heuristic` (the OR-Tools routing solver with guided local search).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from math import comb

import numpy as np

from .errors import InfeasibleRouteError, InvalidInputError
from .graph import angle_matrix, check_metric, distance_levels, symbolic_angle
from .polytopes import POLYTOPES, OrientationSet, check_quaternions, orientation_set

__all__ = [
    "BaselineResult",
    "SolveResult",
    "shortest_route",
    "solve_complete_cpsat",
    "solve_routing_heuristic",
]

#: Two route lengths closer than this (radians) are equal. Distances themselves are compared
#: with :data:`routesearch.polytopes.TOL` (1e-9) per step; a route has at most a few hundred.
LENGTH_TOL = 1e-7
#: Integer cost units per radian for CP-SAT. 300 steps of at most π cost < 1e9: far from int64
#: limits, and a rounding window of k / SCALE radians that rarely holds a second route length.
SCALE = 1_000_000
#: At most this many combinations of level counts are compared in the exactness check.
MAX_COUNT_VECTORS = 100_000
#: At most this many routes are enumerated inside the rounding window in the exactness check.
MAX_WINDOW_ROUTES = 20_000


# ----------------------------------------------------------------------------------- results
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
        """The :class:`routesearch.routefile.Route` of this result (schema routesearch.route/1)."""
        from .routefile import Route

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


# ------------------------------------------------------------------------------ input checks
def _as_orientation_set(points) -> OrientationSet:
    if isinstance(points, OrientationSet):
        return points
    if isinstance(points, str):
        return orientation_set(points)
    q = check_quaternions(points)
    # q and -q are one orientation; a route (and a route file) visits each orientation once.
    d = np.abs(q @ q.T)
    np.fill_diagonal(d, 0.0)
    same = np.argwhere(d > 1.0 - 1e-9)
    if same.size:
        i, j = (int(x) + 1 for x in same[0])
        raise InvalidInputError(
            f"quaternions {i} and {j} (1-based) are the same orientation (q and ±q); give each "
            "orientation once (see routesearch.antipode_quotient)"
        )
    return OrientationSet("custom set", q, "user-supplied quaternions")


def _check_options(time_limit, workers) -> tuple[float, int]:
    try:
        tl = float(time_limit)
    except (TypeError, ValueError):
        raise InvalidInputError(f"time_limit {time_limit!r} is not a number of seconds") from None
    if not math.isfinite(tl) or tl <= 0:
        raise InvalidInputError(f"time_limit must be a positive number of seconds, got {tl!r}")
    if isinstance(workers, bool) or not isinstance(workers, (int, np.integer)) or workers < 1:
        raise InvalidInputError(f"workers must be a positive integer, got {workers!r}")
    return tl, int(workers)


def _check_ends(oset: OrientationSet, start, end, closed: bool) -> tuple[int | None, int | None]:
    s = None if start is None else oset.index(start)
    e = None if end is None else oset.index(end)
    if closed and e is not None:
        raise InvalidInputError(
            "a closed tour returns to its start; give --start only, not --end, with --closed"
        )
    if not closed and s is not None and s == e and len(oset) > 1:
        raise InfeasibleRouteError(
            f"start and end are both label {s + 1}; an open route through {len(oset)} "
            "orientations visits each once, so its ends differ (use closed=True for a tour)"
        )
    return s, e


# ----------------------------------------------------------------------------- CP-SAT model
@dataclass
class _Sub:
    """Outcome of one CP-SAT solve on a subgraph."""

    status: str  # OPTIMAL, FEASIBLE, INFEASIBLE, UNKNOWN
    order: list[int] | None
    objective: int | None
    bound: float | None  # CP-SAT's proved lower bound on the integer objective


def _build_model(allowed, cost, start, end, closed):
    """AddCircuit model on the arcs ``allowed[i, j]`` (plus a depot node ``n`` if open)."""
    from ortools.sat.python import cp_model

    n = allowed.shape[0]
    model = cp_model.CpModel()
    arcs: list[tuple[int, int, object]] = []
    lits: dict[tuple[int, int], object] = {}
    ii, jj = np.nonzero(allowed)
    for i, j in zip(ii.tolist(), jj.tolist(), strict=True):
        x = model.new_bool_var(f"a{i}_{j}")
        arcs.append((i, j, x))
        lits[i, j] = x
    if not closed:
        for i in range(n):
            if start is None or i == start:
                x = model.new_bool_var(f"s{i}")
                arcs.append((n, i, x))
                lits[n, i] = x
            if end is None or i == end:
                x = model.new_bool_var(f"e{i}")
                arcs.append((i, n, x))
                lits[i, n] = x
    model.add_circuit(arcs)
    if cost is not None:
        model.minimize(_weighted(cost, lits, ii, jj))
    return model, lits


def _weighted(cost, lits, ii, jj):
    from ortools.sat.python import cp_model

    pairs = list(zip(ii.tolist(), jj.tolist(), strict=True))
    return cp_model.LinearExpr.weighted_sum([lits[p] for p in pairs], [int(cost[p]) for p in pairs])


def _order_from(lits, values, n, closed, start) -> list[int]:
    succ = {i: j for (i, j), x in lits.items() if values(x)}
    node = (start if start is not None else 0) if closed else succ[n]
    order = []
    for _ in range(n):
        order.append(node)
        node = succ[node]
    return order


def _hint(model, lits, order, closed):
    if order is None:
        return
    used = set(zip(order[:-1], order[1:], strict=True))
    n = len(order)
    if closed:
        used.add((order[-1], order[0]))
    else:
        used |= {(n, order[0]), (order[-1], n)}
    if any(a not in lits for a in used):
        return  # the incumbent leaves this subgraph
    for a, x in lits.items():
        model.add_hint(x, a in used)


def _solver(time_limit, seed, workers):
    from ortools.sat.python import cp_model

    solver = cp_model.CpSolver()
    solver.parameters.max_time_in_seconds = max(float(time_limit), 0.01)
    solver.parameters.random_seed = int(seed)
    solver.parameters.num_workers = int(workers)
    return solver


def _solve_sub(allowed, cost, start, end, closed, *, hint, time_limit, seed, workers) -> _Sub:
    from ortools.sat.python import cp_model

    n = allowed.shape[0]
    model, lits = _build_model(allowed, cost, start, end, closed)
    _hint(model, lits, hint, closed)
    solver = _solver(time_limit, seed, workers)
    st = solver.solve(model)
    name = solver.status_name(st)
    if st in (cp_model.OPTIMAL, cp_model.FEASIBLE):
        order = _order_from(lits, solver.boolean_value, n, closed, start)
        obj = int(round(solver.objective_value)) if cost is not None else None
        bound = float(solver.best_objective_bound) if cost is not None else None
        return _Sub(name, order, obj, bound)
    if st == cp_model.INFEASIBLE:
        return _Sub("INFEASIBLE", None, None, None)
    return _Sub("UNKNOWN", None, None, None)  # time limit before any route (or MODEL_INVALID)


def _window_routes(allowed, cost, start, end, closed, cap, *, time_limit, seed):
    """Every route of the subgraph with integer cost <= cap, or None if too many / too slow."""
    from ortools.sat.python import cp_model

    n = allowed.shape[0]
    model, lits = _build_model(allowed, None, start, end, closed)
    ii, jj = np.nonzero(allowed)
    model.add(_weighted(cost, lits, ii, jj) <= int(cap))

    class _Collect(cp_model.CpSolverSolutionCallback):
        def __init__(self):
            super().__init__()
            self.orders: list[list[int]] = []
            self.overflow = False

        def on_solution_callback(self):
            self.orders.append(_order_from(lits, self.boolean_value, n, closed, start))
            if len(self.orders) > MAX_WINDOW_ROUTES:
                self.overflow = True
                self.stop_search()

    solver = _solver(time_limit, seed, 1)  # enumeration needs a single worker
    solver.parameters.enumerate_all_solutions = True
    cb = _Collect()
    st = solver.solve(model, cb)
    if cb.overflow or st != cp_model.OPTIMAL:
        return None
    return cb.orders


# -------------------------------------------------------------------------------- helpers
def _route_len(order, a, closed) -> float:
    o = np.asarray(order)
    nxt = np.roll(o, -1) if closed else o[1:]
    cur = o if closed else o[:-1]
    return float(a[cur, nxt].sum())


def _greedy(a, start, end, closed) -> list[int]:
    """Nearest-neighbour route (an upper bound and the fallback answer)."""
    n = a.shape[0]
    node = 0 if start is None else start
    free = np.ones(n, dtype=bool)
    free[node] = False
    if end is not None and n > 1:
        free[end] = False
    order = [node]
    for _ in range(int(free.sum())):
        d = np.where(free, a[node], np.inf)
        node = int(np.argmin(d))
        free[node] = False
        order.append(node)
    if end is not None and n > 1:
        order.append(end)
    return order


def _compositions(total: int, parts: int) -> np.ndarray:
    """All vectors of ``parts`` non-negative integers summing to ``total``, shape (m, parts)."""
    cur = np.zeros((1, 0), dtype=np.int64)
    rem = np.array([total], dtype=np.int64)
    for _ in range(parts - 1):
        reps = rem + 1  # the next count takes each value 0..rem
        idx = np.repeat(np.arange(len(cur)), reps)
        offs = np.arange(int(reps.sum())) - np.repeat(np.cumsum(reps) - reps, reps)
        cur = np.hstack([cur[idx], offs[:, None]])
        rem = rem[idx] - offs
    return np.hstack([cur, rem[:, None]])


def _plausible(allowed, start, end, closed) -> bool:
    """Cheap necessary conditions for a Hamiltonian route on the arcs ``allowed``."""
    import networkx as nx

    deg = allowed.sum(axis=1)
    if closed:
        if np.any(deg < 2):
            return False
    else:
        ends = set(np.flatnonzero(deg <= 1).tolist())
        if np.any(deg == 0) or len(ends) > 2:
            return False
        fixed = {x for x in (start, end) if x is not None}
        if len(ends - fixed) > 2 - len(fixed):
            return False
    g = nx.from_numpy_array(allowed.astype(np.int8))
    return nx.is_connected(g)


def _fmt(x: float) -> str:
    s = symbolic_angle(x, max_denominator=60)
    return f"{s} = {x:.9f}" if s else f"{x:.9f}"


# ----------------------------------------------------------------------------- main solver
def shortest_route(
    points,
    metric: str = "quotient",
    *,
    start=None,
    end=None,
    closed: bool = False,
    max_step: float | None = None,
    time_limit: float = 60.0,
    seed: int = 0,
    workers: int = 1,
) -> SolveResult:
    """The shortest route through every orientation of a set, with a proof of optimality.

    Parameters
    ----------
    points : OrientationSet, str or array_like of shape (n, 4)
        An orientation set, a polytope name, or any unit quaternions ``(w, x, y, z)`` (one per
        orientation; labels are then 1..n in row order).
    metric : {"quotient", "paper"}
        ``quotient``: arccos|q_i·q_j| (the distance between orientations); ``paper``:
        arccos(q_i·q_j) on the given representatives, as in the paper's Table 1.
    start, end : int, optional
        1-based labels of the first and last orientation (``end`` only for open routes).
    closed : bool
        Shortest closed tour (returns to its first orientation) instead of an open path.
    max_step : float, optional
        Forbid steps longer than this angle (radians); the route may then not exist.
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
    InvalidInputError
        Malformed quaternions, a repeated orientation, unknown metric, a label out of range,
        ``end`` with ``closed``, a non-positive time limit.
    InfeasibleRouteError
        No route meets the constraints (``start == end`` for an open route, or ``max_step`` too
        small; the latter proved by CP-SAT).

    Examples
    --------
    >>> r = shortest_route("24-cell", "paper", start=1)
    >>> r.status, len(r.labels), r.labels[0], set(r.step_symbols)
    ('OPTIMAL', 12, 1, {'π/3'})
    >>> r.proof.startswith("certificate")
    True
    >>> round(float(shortest_route([[1, 0, 0, 0], [0, 1, 0, 0]]).length / np.pi), 6)
    0.5
    """
    from ortools.sat.python import cp_model  # noqa: F401  (import time is not solve time)

    t0 = time.perf_counter()
    check_metric(metric)
    tl, workers = _check_options(time_limit, workers)
    oset = _as_orientation_set(points)
    s, e = _check_ends(oset, start, end, closed)
    q = oset.quaternions
    n = len(q)
    a = angle_matrix(q, metric)
    values, level = distance_levels(a)
    polytope = oset.name if oset.name in POLYTOPES else None
    k = n if closed else n - 1
    log: list[str] = []

    def result(order, status, lb, proof, levels_used) -> SolveResult:
        length = _route_len(order, a, closed) if len(order) > 1 else 0.0
        o = np.asarray(order)
        nxt = np.roll(o, -1) if closed else o[1:]
        cur = o if closed else o[:-1]
        steps = a[cur, nxt] if n > 1 else np.empty(0)
        lev = level[cur, nxt] if n > 1 else np.empty(0, dtype=np.int64)
        lb = float(lb)
        if status == "OPTIMAL":
            lb = length  # proved equal within LENGTH_TOL; report no float noise as a gap
        return SolveResult(
            labels=[int(i) + 1 for i in order],
            quaternions=q[o].copy(),
            step_angles=np.asarray(steps, dtype=np.float64),
            step_levels=np.asarray(lev, dtype=np.int64),
            length=length,
            lower_bound=lb,
            status=status,
            proof=proof,
            gap=max(length - lb, 0.0),
            solve_time_s=time.perf_counter() - t0,
            levels_used=int(levels_used),
            level_values=values,
            metric=metric,
            closed=closed,
            start=None if s is None else s + 1,
            end=None if e is None else e + 1,
            polytope=polytope,
            log=log,
        )

    if n <= 2:
        order = list(range(n))
        if (s is not None and s != 0) or (e is not None and e == 0 and n == 2):
            order = order[::-1]
        if n == 2 and max_step is not None and a[0, 1] > max_step + 1e-9:
            raise InfeasibleRouteError(
                f"the only step is {a[0, 1]:.6f} rad > max_step {max_step:.6f}; no route"
            )
        return result(
            order,
            "OPTIMAL",
            _route_len(order, a, closed) if n == 2 else 0.0,
            f"trivial: {n} orientation(s), the only possible route",
            len(values),
        )

    top = len(values) - 1  # highest level a step may use
    if max_step is not None:
        top = int(np.searchsorted(values, float(max_step) + 1e-9, side="right")) - 1
        if top < 0:
            raise InfeasibleRouteError(
                f"max_step {float(max_step):.6f} rad is below the shortest distance "
                f"{values[0]:.6f} rad between orientations; no route"
            )
    v0 = float(values[0])
    cost_of_level = np.round(values * SCALE).astype(np.int64)
    cost = np.where(level >= 0, cost_of_level[np.maximum(level, 0)], 0)

    def outside_lb(j: int) -> float:
        """Lower bound on every route that uses a step of level > j."""
        return math.inf if j >= top else (k - 1) * v0 + float(values[j + 1])

    def cap_level(length: float) -> int:
        """Highest level a route shorter than ``length`` can use (a step of level l forces
        the length up to (k - 1) v0 + v_l)."""
        j = int(np.searchsorted(values, length - (k - 1) * v0 - LENGTH_TOL, side="left")) - 1
        return min(max(j, 0), top)

    deadline = t0 + tl
    best: list[int] | None = None
    best_len = math.inf
    if max_step is None:
        best = _greedy(a, s, e, closed)
        best_len = _route_len(best, a, closed)
    lb = k * v0  # every route has k steps of at least v0
    lb_why = [f"every route has {k} steps of at least the minimum distance {_fmt(v0)}"]
    proof = None

    # First level at which the subgraph can hold a route at all.
    def arcs_upto(j: int) -> np.ndarray:
        return (level >= 0) & (level <= j)

    j = 0
    while j < top and not _plausible(arcs_upto(j), s, e, closed):
        j += 1
    if j > 0:
        log.append(f"levels 0..{j - 1} fail the degree/connectivity conditions")
        lb_new = outside_lb(j - 1)
        if lb_new > lb:
            lb = lb_new
            lb_why = [
                f"the steps of levels 0..{j - 1} do not connect every orientation into a route "
                f"(degree/connectivity), so every route has a step of at least "
                f"{_fmt(float(values[j]))}: length >= (k-1)·v0 + v_{j} = {lb:.9f}"
            ]
    levels_used = j + 1
    status = "FEASIBLE"
    stop_reason = "time limit"
    while True:
        if best is not None and best_len <= lb + LENGTH_TOL:
            break
        remaining = deadline - time.perf_counter()
        if remaining <= 0:
            log.append("time limit reached")
            break
        allowed = arcs_upto(j)
        one_level = j == 0
        sub = _solve_sub(
            allowed,
            None if one_level else cost,
            s,
            e,
            closed,
            hint=best,
            time_limit=remaining,
            seed=seed,
            workers=workers,
        )
        levels_used = j + 1
        log.append(f"levels 0..{j}: CP-SAT {sub.status}")
        if sub.status == "INFEASIBLE":
            lb_new = outside_lb(j)
            if lb_new == math.inf:
                raise InfeasibleRouteError(
                    f"no {'closed tour' if closed else 'route'} through all {n} orientations "
                    f"meets the constraints with steps of at most {_fmt(float(values[top]))} "
                    "(CP-SAT proved it infeasible)"
                )
            if lb_new > lb:
                lb = lb_new
                lb_why = [
                    f"CP-SAT proved that steps of levels 0..{j} (<= {_fmt(float(values[j]))}) "
                    "admit no route (INFEASIBLE), so every route has a step of at least "
                    f"{_fmt(float(values[j + 1]))}: length >= (k-1)·v0 + v_{j + 1} = {lb:.9f}"
                ]
            # Widen: at least one level, and at least half as many arcs again.
            target = 1.5 * allowed.sum()
            new_j = j + 1
            while new_j < top and np.count_nonzero(arcs_upto(new_j)) < target:
                new_j += 1
            if best is not None:
                # Steps above cap_level(best_len) cannot occur in a route beating the incumbent.
                new_j = max(min(new_j, cap_level(best_len)), j + 1)
            j = min(new_j, top)
            continue
        if sub.status == "UNKNOWN":
            log.append("time limit reached before CP-SAT found a route on the subgraph")
            break
        sub_len = _route_len(sub.order, a, closed)
        if sub_len < best_len - LENGTH_TOL or best is None:
            best, best_len = sub.order, sub_len
        if one_level:
            # All steps at level 0 in the subgraph: the certificate holds.
            break
        # Lower bound on routes inside the subgraph, in real arithmetic.
        inside, inside_why = _inside_bound(
            sub, allowed, cost, cost_of_level, values, j, k, s, e, closed, a, seed, deadline
        )
        if inside.order is not None:
            ol = _route_len(inside.order, a, closed)
            if ol < best_len - LENGTH_TOL:
                best, best_len = inside.order, ol
        out = outside_lb(j)
        lb_new = min(inside.value, out)
        if lb_new > lb:
            lb = lb_new
            lb_why = [inside_why]
            if out < math.inf:
                lb_why.append(
                    f"every route with a step longer than {_fmt(float(values[j]))} has length "
                    f">= (k-1)·v0 + v_{j + 1} = {out:.9f}"
                )
        if sub.status != "OPTIMAL" or not inside.exact:
            stop_reason = "time limit" if sub.status != "OPTIMAL" else inside_why
            break
        if best_len <= lb + LENGTH_TOL:
            break
        # A shorter route must use a step of level in (j, cap]: solve once more with them.
        new_j = cap_level(best_len)
        if new_j <= j:
            break  # cannot happen with exact bounds; kept so the loop always ends
        j = new_j

    if best is None:
        raise InfeasibleRouteError(
            f"no route found within the time limit of {tl:g} s (max_step leaves no heuristic "
            "start); raise time_limit"
        )
    if best_len <= lb + LENGTH_TOL:
        status = "OPTIMAL"
        if abs(best_len - k * v0) <= LENGTH_TOL:
            proof = (
                f"certificate: all {k} steps have the minimum distance {_fmt(v0)} that occurs "
                f"between any two orientations, so no {'closed tour' if closed else 'route'} "
                "is shorter"
            )
        else:
            proof = "; ".join(lb_why)
    else:
        proof = f"not proved optimal ({stop_reason}); lower bound: " + "; ".join(lb_why)
    order = best
    if closed and s is not None:
        i = order.index(s)
        order = order[i:] + order[:i]
    return result(order, status, lb, proof, levels_used)


@dataclass
class _Inside:
    value: float  # proved lower bound on every route of the subgraph (real radians)
    exact: bool  # value equals the subgraph's real optimum
    order: list[int] | None = None  # a shorter route found by the window enumeration


def _inside_bound(sub, allowed, cost, cost_of_level, values, j, k, s, e, closed, a, seed, deadline):
    """Exact real lower bound on the routes of the subgraph of levels 0..j."""
    c_int = cost_of_level[: j + 1]
    v = values[: j + 1]
    # Every route costs at least the proved integer bound; round up (costs are integers).
    c_lb = int(math.ceil(sub.bound - 1e-6)) if sub.bound is not None else 0
    err = float(np.max(np.abs(c_int - SCALE * v)))  # <= 0.5 per step
    rounding_lb = (c_lb - k * err) / SCALE
    sub_len = _route_len(sub.order, a, closed)
    scaled = (
        f"CP-SAT {sub.status} on steps of levels 0..{j} (<= {_fmt(float(values[j]))}) with "
        f"integer costs round({SCALE}·angle): objective {sub.objective}, bound {c_lb}"
    )
    if sub.status != "OPTIMAL":
        return _Inside(rounding_lb, False), f"{scaled}; real bound (bound - k/2)/S"
    best_lb, why = rounding_lb, f"{scaled}; real bound (bound - k/2)/S = {rounding_lb:.9f}"
    nvec = comb(k + j, j)
    if nvec <= MAX_COUNT_VECTORS:
        # A route's length and integer cost depend only on how many steps it has at each level;
        # every route of the subgraph costs >= c_lb, so it is at least as long as the shortest
        # level-count vector of integer cost >= c_lb.
        counts = _compositions(k, j + 1)
        ok = counts @ c_int >= c_lb
        m = float((counts[ok] @ v).min()) if ok.any() else math.inf
        why = (
            f"{scaled} (== objective); exact in real lengths because none of the {nvec} "
            f"combinations of level counts with integer cost >= {c_lb} is shorter than {m:.9f}"
        )
        if m >= sub_len - LENGTH_TOL:
            return _Inside(m, True), why
        best_lb = max(best_lb, m)
    # Enumerate every route whose integer cost could hide a shorter real length.
    cap = int(math.floor(SCALE * sub_len + k * err + 1e-6))
    remaining = deadline - time.perf_counter()
    orders = None
    if remaining > 0:
        orders = _window_routes(allowed, cost, s, e, closed, cap, time_limit=remaining, seed=seed)
    if orders is None:
        return _Inside(best_lb, False), (
            f"{why}; the rounding window (integer cost <= {cap}) held too many routes to "
            "check in the time left"
        )
    lens = [_route_len(o, a, closed) for o in orders]
    i = int(np.argmin(lens))
    return _Inside(lens[i], True, orders[i]), (
        f"{scaled} (== objective); exact in real lengths because all {len(orders)} routes of "
        f"integer cost <= {cap} (which includes every route shorter than {sub_len:.9f}) were "
        f"enumerated and compared in real arithmetic, the shortest being {lens[i]:.9f}"
    )


# -------------------------------------------------------------------------------- baselines
def _baseline_setup(points, metric, time_limit):
    check_metric(metric)
    tl, _ = _check_options(time_limit, 1)
    oset = _as_orientation_set(points)
    a = angle_matrix(oset.quaternions, metric)
    return oset, a, tl


def solve_complete_cpsat(
    points,
    metric: str = "quotient",
    time_limit: float = 60.0,
    *,
    start=None,
    end=None,
    closed: bool = False,
    seed: int = 0,
    workers: int = 1,
) -> BaselineResult:
    """Baseline: CP-SAT ``AddCircuit`` on the complete graph, per-step costs round(S·angle).

    No distance levels, no certificate: ``proved`` means CP-SAT reported OPTIMAL (objective ==
    bound) for the integer-scaled objective.

    Examples
    --------
    >>> b = solve_complete_cpsat("tesseract", "quotient", 10)
    >>> b.proved, round(float(b.length / np.pi), 6)
    (True, 2.333333)
    """
    t0 = time.perf_counter()
    oset, a, tl = _baseline_setup(points, metric, time_limit)
    s, e = _check_ends(oset, start, end, closed)
    n = len(a)
    k = n if closed else n - 1
    allowed = ~np.eye(n, dtype=bool)
    cost = np.round(a * SCALE).astype(np.int64)
    sub = _solve_sub(
        allowed, cost, s, e, closed, hint=None, time_limit=tl, seed=seed, workers=workers
    )
    if sub.order is None:
        return BaselineResult(
            "cpsat-complete", [], math.nan, math.nan, sub.status, False, time.perf_counter() - t0
        )
    length = _route_len(sub.order, a, closed)
    return BaselineResult(
        "cpsat-complete",
        [i + 1 for i in sub.order],
        length,
        max((sub.bound - k * 0.5) / SCALE, 0.0),
        sub.status,
        sub.status == "OPTIMAL",
        time.perf_counter() - t0,
    )


def solve_routing_heuristic(
    points,
    metric: str = "quotient",
    time_limit: float = 10.0,
    *,
    start=None,
    end=None,
    closed: bool = False,
) -> BaselineResult:
    """Baseline: the OR-Tools routing solver (cheapest arc + guided local search).

    A heuristic: it runs until ``time_limit`` and never proves optimality (``proved`` is
    always false, ``status`` ``FEASIBLE``); ``lower_bound`` is the trivial k·v0.

    Examples
    --------
    >>> b = solve_routing_heuristic("16-cell", "quotient", 1)
    >>> b.proved, len(b.labels), round(float(b.length / np.pi), 6)
    (False, 4, 1.5)
    """
    from ortools.constraint_solver import pywrapcp, routing_enums_pb2

    t0 = time.perf_counter()
    oset, a, tl = _baseline_setup(points, metric, time_limit)
    s, e = _check_ends(oset, start, end, closed)
    n = len(a)
    k = n if closed else n - 1
    # Node n is a zero-cost dummy depot for open routes with a free end.
    dummy = n
    size = n + 1
    cost = np.zeros((size, size), dtype=np.int64)
    cost[:n, :n] = np.round(a * SCALE).astype(np.int64)
    if closed:
        manager = pywrapcp.RoutingIndexManager(n, 1, 0 if s is None else s)
        size = n
    elif s is not None and e is not None:
        manager = pywrapcp.RoutingIndexManager(n, 1, [s], [e])
        size = n
    else:
        if s is not None:
            cost[dummy, :] = 10**12  # the route must leave the depot to the start
            cost[dummy, s] = 0
        if e is not None:
            cost[:, dummy] = 10**12
            cost[e, dummy] = 0
        manager = pywrapcp.RoutingIndexManager(size, 1, dummy)
    routing = pywrapcp.RoutingModel(manager)
    cost_list = cost[:size, :size].tolist()

    def arc_cost(i, j):
        return cost_list[manager.IndexToNode(i)][manager.IndexToNode(j)]

    routing.SetArcCostEvaluatorOfAllVehicles(routing.RegisterTransitCallback(arc_cost))
    params = pywrapcp.DefaultRoutingSearchParameters()
    params.first_solution_strategy = routing_enums_pb2.FirstSolutionStrategy.PATH_CHEAPEST_ARC
    params.local_search_metaheuristic = (
        routing_enums_pb2.LocalSearchMetaheuristic.GUIDED_LOCAL_SEARCH
    )
    params.time_limit.FromMilliseconds(max(int(tl * 1000), 1))
    sol = routing.SolveWithParameters(params)
    if sol is None:
        return BaselineResult(
            "routing-gls", [], math.nan, math.nan, "UNKNOWN", False, time.perf_counter() - t0
        )
    order = []
    idx = routing.Start(0)
    while not routing.IsEnd(idx):
        node = manager.IndexToNode(idx)
        if node != dummy or size == n:
            order.append(node)
        idx = sol.Value(routing.NextVar(idx))
    if size == n and not closed:
        order.append(manager.IndexToNode(idx))  # the fixed end node
    off = ~np.eye(n, dtype=bool)
    v0 = float(a[off].min())
    return BaselineResult(
        "routing-gls",
        [i + 1 for i in order],
        _route_len(order, a, closed),
        k * v0,
        "FEASIBLE",
        False,
        time.perf_counter() - t0,
    )
