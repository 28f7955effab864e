"""The level method: shortest routes on the distance levels with CP-SAT, proved optimal.

The fast path of :func:`routesearch.search.solve.shortest_route` for the polytopes (whose
optimal routes take the smallest distance at every step, settled by a certificate) and for
``max_step``; general sets go to :mod:`routesearch.search.solve.exact`.

The problem: visit every orientation of a set exactly once along great-circle steps, minimising
the total angle under a metric of :mod:`routesearch.core.metrics` (open path, optionally with a
fixed start and end, or a closed tour). Quaternions are scalar-first ``(w, x, y, z)``.

Method (:func:`shortest_route`)
    "Optimal" means that no route is shorter by more than
    :data:`routesearch.core.metrics.LENGTH_TOL` (1e-9 rad), the tolerance the enumeration uses too.
    Distances are grouped into *distance
    levels* (:func:`routesearch.distance_levels`): each level is at most 1e-9 wide and its value
    is its smallest distance, so ``v0 = values[0]`` is the true minimum distance between any two
    orientations. Every bound below is computed from the real distances ``a_ij``, never from a
    level's value standing in for them. CP-SAT's ``AddCircuit`` (a depot node closes an open
    path) first solves on the subgraph of the lowest levels only and widens only when needed:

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

Baselines for benchmarks: :func:`solve_complete_cpsat` (CP-SAT on the complete graph) and
:func:`solve_routing_heuristic` (the OR-Tools routing solver with guided local search).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from math import comb

import numpy as np

from routesearch.core.angles import symbolic_angle
from routesearch.core.metrics import LENGTH_TOL, angle_matrix, check_metric, distance_levels
from routesearch.core.orientations import OrientationSet, as_orientation_set, orientation_set
from routesearch.core.polytopes import POLYTOPES
from routesearch.errors import (
    InfeasibleRouteError,
    InvalidInputError,
    RouteSearchError,
    SolveInterrupted,
    Terminated,
)
from routesearch.search.problem import check_route_ends
from routesearch.search.route import Route

__all__ = [
    "BaselineResult",
    "SolveResult",
    "builtin_polytope",
    "check_solve_options",
    "shortest_route",
    "solve_complete_cpsat",
    "solve_routing_heuristic",
]

# LENGTH_TOL (imported from routesearch.core.metrics, 1e-9 rad) is the one package-wide length
# tolerance: "optimal" means no route is shorter by more than it, here and in the enumeration.
#: Distances within this of ``max_step`` count as at most ``max_step`` (float noise).
MAX_STEP_TOL = 1e-9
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


# ------------------------------------------------------------------------------ input checks
def builtin_polytope(oset: OrientationSet) -> str | None:
    """The polytope name if ``oset`` is exactly a built-in set (not a file named like one)."""
    if oset.name not in POLYTOPES:
        return None
    ref = orientation_set(oset.name).quaternions
    same = ref.shape == oset.quaternions.shape and np.allclose(ref, oset.quaternions, atol=1e-12)
    return oset.name if same else None


def check_solve_options(time_limit, workers) -> tuple[float, int]:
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
    return check_route_ends(len(oset), start, end, closed, name=oset.name)


# ----------------------------------------------------------------------------- CP-SAT model
@dataclass
class _Sub:
    """Outcome of one CP-SAT solve on a subgraph."""

    status: str  # OPTIMAL, FEASIBLE, INFEASIBLE, UNKNOWN
    order: list[int] | None
    objective: int | None
    bound: float | None  # CP-SAT's proved lower bound on the integer objective


def _arcs_cover(allowed, start, end, closed) -> bool:
    """Whether every orientation has an arc in and an arc out (the depot counts if open).

    CP-SAT's ``AddCircuit`` leaves out a node that has no arcs at all instead of failing, so a
    model without this check could return a "route" that skips an orientation. A node without
    an arc in (or out) cannot lie on any route: the subgraph is infeasible.
    """
    n = allowed.shape[0]
    has_in = allowed.any(axis=0)
    has_out = allowed.any(axis=1)
    if not closed:
        has_in = has_in | (np.arange(n) == start if start is not None else True)
        has_out = has_out | (np.arange(n) == end if end is not None else True)
    return bool(np.all(has_in) and np.all(has_out))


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
    node = (start if start is not None else 0) if closed else succ.get(n)
    order = []
    for _ in range(n):
        if node is None or node == n:
            break
        order.append(node)
        node = succ.get(node)
    if sorted(order) != list(range(n)):
        # _arcs_cover rules this out; say so plainly rather than return a wrong route
        raise RouteSearchError(
            f"internal error: CP-SAT returned a circuit that is not a route through all {n} "
            "orientations; please report this input"
        )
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


#: Why the current search stopped early (issue 16): the KeyboardInterrupt/SIGTERM caught while
#: CP-SAT ran, reset by each shortest_route call. CP-SAT runs in a worker thread so that the main
#: thread can take the signal and stop the search (CP-SAT's own SIGINT handler swallowed it).
_INTERRUPT: dict = {"cause": None}


def _run(solver, model, callback=None):
    """``solver.solve(model, callback)`` that a signal stops: the best so far is kept."""
    import threading

    out: dict = {}
    if _INTERRUPT["cause"] is not None:  # already interrupted: no new search
        solver.parameters.max_time_in_seconds = 0.001

    done = threading.Event()

    def work():
        try:
            out["status"] = solver.solve(model, callback) if callback else solver.solve(model)
        except BaseException as exc:  # noqa: BLE001 - re-raised in the main thread
            out["error"] = exc
        finally:
            done.set()

    threading.Thread(target=work, name="cp-sat", daemon=True).start()
    # Event.wait, not Thread.join: an interrupted join can mark a live thread as finished
    while not done.is_set():
        try:
            done.wait(0.05)
        except BaseException as exc:  # KeyboardInterrupt, Terminated: stop, keep the best
            _INTERRUPT["cause"] = exc
        if _INTERRUPT["cause"] is not None:
            solver.stop_search()
    if "error" in out:
        raise out["error"]
    return out["status"]


def _stops_on_signal(fn):
    """Run ``fn`` with SIGINT/SIGTERM noted in :data:`_INTERRUPT` instead of raised.

    The search then stops at its next check (CP-SAT within 0.05 s, see :func:`_run`) and
    ``shortest_route`` raises :class:`~routesearch.errors.SolveInterrupted` with its best
    route. Only in the main thread, and an ignored signal stays ignored.
    """
    import functools
    import signal
    import threading

    @functools.wraps(fn)
    def wrapper(*args, **kwargs):
        _INTERRUPT["cause"] = None
        if threading.current_thread() is not threading.main_thread():
            return fn(*args, **kwargs)

        def note(signum, frame):
            _INTERRUPT["cause"] = (
                KeyboardInterrupt() if signum == signal.SIGINT else Terminated(signum)
            )

        old = {}
        for sig in (signal.SIGINT, signal.SIGTERM):
            if signal.getsignal(sig) not in (signal.SIG_IGN, None):
                old[sig] = signal.signal(sig, note)
        try:
            return fn(*args, **kwargs)
        finally:
            for sig, handler in old.items():
                signal.signal(sig, handler)

    return wrapper


def _solver(time_limit, seed, workers):
    from ortools.sat.python import cp_model

    solver = cp_model.CpSolver()
    solver.parameters.catch_sigint_signal = False  # the main thread takes it (see _run)
    solver.parameters.max_time_in_seconds = max(float(time_limit), 0.01)
    solver.parameters.random_seed = int(seed)
    solver.parameters.num_workers = int(workers)
    return solver


def _solve_sub(allowed, cost, start, end, closed, *, hint, time_limit, seed, workers) -> _Sub:
    from ortools.sat.python import cp_model

    n = allowed.shape[0]
    if not _arcs_cover(allowed, start, end, closed):
        return _Sub("INFEASIBLE", None, None, None)
    model, lits = _build_model(allowed, cost, start, end, closed)
    _hint(model, lits, hint, closed)
    solver = _solver(time_limit, seed, workers)
    st = _run(solver, model)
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
    if not _arcs_cover(allowed, start, end, closed):
        return []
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
    st = _run(solver, model, cb)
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
    node = start if start is not None else (1 if end == 0 else 0)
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
    # scipy's C connected components (issue 16: networkx took seconds on dense n = 1000 masks)
    from scipy.sparse import csr_matrix
    from scipy.sparse.csgraph import connected_components

    return connected_components(csr_matrix(allowed), directed=False)[0] == 1


def _fmt(x: float) -> str:
    s = symbolic_angle(x, max_denominator=60)
    return f"{s} = {x:.9f}" if s else f"{x:.9f}"


_DEGREE_WHY = (
    "degree bound: an orientation inside a route has two steps and an end has one, so twice the "
    "length is at least the sum over orientations of their shortest one or two steps"
)


def _two_smallest(a: np.ndarray):
    d = a.astype(np.float64, copy=True)
    np.fill_diagonal(d, np.inf)
    idx = np.argsort(d, axis=1, kind="stable")[:, :2]
    rows = np.arange(len(d))
    return d[rows, idx[:, 0]], d[rows, idx[:, 1]], idx[:, 0]


def _end_slots(s, e, closed) -> tuple[list[int], int]:
    """Orientations that must be ends, and how many more ends the route has."""
    if closed:
        return [], 0
    fixed = [x for x in (s, e) if x is not None]
    return fixed, 2 - len(fixed)


def _degree_bound(a: np.ndarray, s, e, closed) -> float:
    """Lower bound on every route: half the sum of each orientation's one or two shortest steps.

    Examples
    --------
    >>> a = np.array([[0, 1, 2], [1, 0, 1], [2, 1, 0]], dtype=float)
    >>> float(_degree_bound(a, None, None, False)), float(_degree_bound(a, None, None, True))
    (2.0, 4.0)
    """
    m1, m2, _ = _two_smallest(a)
    total = float((m1 + m2).sum())
    fixed, need = _end_slots(s, e, closed)
    if not closed:
        pool = np.ones(len(a), dtype=bool)
        pool[fixed] = False
        # an end keeps only its shortest step: it saves at most its second-shortest
        total -= float(m2[fixed].sum() + np.sort(m2[pool])[::-1][:need].sum())
    return 0.5 * total


def _degree_edge_bounds(a: np.ndarray, s, e, closed) -> np.ndarray:
    """``b[u, v]``: the degree bound for routes that take the step u - v (shape (n, n)).

    The step counts at both of its orientations; each of them has at most one other step, of
    at least its shortest step to any third orientation.
    """
    n = len(a)
    m1, m2, arg1 = _two_smallest(a)
    base = m1 + m2
    idx = np.arange(n)
    other = np.where(arg1[:, None] == idx[None, :], m2[:, None], m1[:, None])  # [u, v]: u's
    other_t = other.T  # [u, v]: v's shortest step to an orientation other than u
    g = base.sum() - base[:, None] - base[None, :] + 2.0 * a + other + other_t
    fixed, need = _end_slots(s, e, closed)
    if closed:
        return 0.5 * g
    u, v = idx[:, None], idx[None, :]
    red = np.zeros((n, n))
    for f in fixed:
        red += np.where(u == f, other, np.where(v == f, other_t, m2[f]))
    if need:
        pool = np.ones(n, dtype=bool)
        pool[fixed] = False
        pidx = np.flatnonzero(pool)
        top = pidx[np.argsort(-m2[pidx], kind="stable")][: need + 2]
        cand = [np.where((u == i) | (v == i), -np.inf, m2[i]) for i in top]
        cand.append(np.where(pool[:, None], other, -np.inf))
        cand.append(np.where(pool[None, :], other_t, -np.inf))
        c = np.sort(np.stack(np.broadcast_arrays(*cand), axis=-1), axis=-1)[..., ::-1]
        red += c[..., :need].sum(axis=-1)
    return 0.5 * (g - red)


# ----------------------------------------------------------------------------- main solver
@_stops_on_signal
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
    InvalidInputError
        Malformed quaternions, a repeated orientation, unknown metric, a label out of range,
        ``start == end`` on an open route, ``end`` with ``closed``, ``closed`` with fewer than
        3 orientations (:func:`routesearch.search.problem.check_route_ends`), a non-positive
        time limit.
    InfeasibleRouteError
        No route meets the constraints: ``max_step`` too small (proved by a failed
        degree/connectivity condition or by CP-SAT INFEASIBLE).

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
    tl, workers = check_solve_options(time_limit, workers)
    oset = as_orientation_set(points)
    s, e = _check_ends(oset, start, end, closed)
    if max_step is not None:
        try:
            max_step = float(max_step)
        except (TypeError, ValueError):
            raise InvalidInputError(f"max_step {max_step!r} is not an angle in radians") from None
        if math.isnan(max_step):
            raise InvalidInputError("max_step is NaN; give an angle in radians")
    q = oset.quaternions
    n = len(q)
    a = angle_matrix(q, metric)
    values, level = distance_levels(a)
    polytope = builtin_polytope(oset)
    k = n if closed else n - 1
    log: list[str] = []

    def result(order, status, lb, proof, levels_used) -> SolveResult:
        # every answer visits each orientation exactly once (an internal invariant, checked
        # without assert so that it also holds under python -O and never shows a traceback)
        if sorted(order) != list(range(n)):
            raise RouteSearchError(
                f"internal error: the route found does not visit each of the {n} orientations "
                "once; please report this input"
            )
        length = _route_len(order, a, closed) if len(order) > 1 else 0.0
        o = np.asarray(order)
        nxt = np.roll(o, -1) if closed else o[1:]
        cur = o if closed else o[:-1]
        steps = a[cur, nxt] if n > 1 else np.empty(0)
        lev = level[cur, nxt] if n > 1 else np.empty(0, dtype=np.int64)
        lb = float(lb)
        if status == "OPTIMAL":
            lb = min(lb, length)
            if length - lb < 1e-12:
                lb = length  # equal up to float summation order; report no noise as a gap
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
        # (closed tours need >= 3 orientations: refused by check_route_ends)
        order = list(range(n))
        if (s is not None and s != 0) or (e is not None and e == 0 and n == 2):
            order = order[::-1]
        if n == 2 and max_step is not None and a[0, 1] > float(max_step) + MAX_STEP_TOL:
            raise InfeasibleRouteError(
                f"the only step is {a[0, 1]:.6f} rad > max_step {float(max_step):.6f}; no route"
            )
        return result(
            order,
            "OPTIMAL",
            _route_len(order, a, closed) if n == 2 else 0.0,
            f"trivial: {n} orientation(s), the only possible route",
            len(values),
        )

    kind = "closed tour" if closed else "route"
    off = ~np.eye(n, dtype=bool)
    admissible = off.copy()  # the steps a route may take
    if max_step is not None:
        admissible &= a <= float(max_step) + MAX_STEP_TOL
        if not admissible.any():
            raise InfeasibleRouteError(
                f"max_step {float(max_step):.6f} rad is below the shortest distance "
                f"{values[0]:.6f} rad between orientations; no route"
            )
    top = int(level[admissible].max())  # highest level a step may use
    # values[0] is the smallest distance of level 0, i.e. the true minimum pairwise distance
    # (each level's value is its minimum, a valid lower bound for every pair in it).
    v0 = float(values[0])
    # Integer costs from each pair's real distance (not from its level): the rounding error of
    # every step is then measured against the step itself.
    cost = np.round(a * SCALE).astype(np.int64)
    # edge_lb[i, j]: proved lower bound on every route that takes the step i -> j.
    edge_lb = np.maximum(_degree_edge_bounds(a, s, e, closed), (k - 1) * v0 + a)
    edge_lb[~off] = np.inf
    lb, lb_why = k * v0, [f"every route has {k} steps of at least the minimum distance {_fmt(v0)}"]
    deg_lb = _degree_bound(a, s, e, closed)
    if deg_lb > lb:
        lb, lb_why = deg_lb, [_DEGREE_WHY + f": length >= {deg_lb:.9f}"]

    def arcs_upto(j: int) -> np.ndarray:
        return admissible & (level <= j)

    def outside(mask: np.ndarray) -> tuple[float, str]:
        """Lower bound on every route that takes an admissible step outside ``mask``."""
        rest = admissible & ~mask
        if not rest.any():
            return math.inf, ""
        m = float(edge_lb[rest].min())
        return m, (
            f"every route with a step outside that subgraph has length >= {m:.9f} "
            "(bound per step: the step plus each orientation's shortest other steps, "
            "or (k-1)·v0 + the step)"
        )

    deadline = t0 + tl
    best: list[int] | None = None
    best_len = math.inf
    if max_step is None:
        best = _greedy(a, s, e, closed)
        best_len = _route_len(best, a, closed)

    def keep(order) -> None:
        """Keep ``order`` if it is strictly shorter than the incumbent (never a longer one)."""
        nonlocal best, best_len
        length = _route_len(order, a, closed)
        if best is None or length < best_len:
            best, best_len = order, length

    # Phase 1: the lowest distance levels that can hold a route at all. _plausible is monotone
    # in the levels admitted (more steps only help degrees and connectivity), so a binary
    # search finds the same j (issue 16: the linear scan took 15 s at n = 1000, past the
    # time limit).
    j, hi_j = 0, top + 1
    while j < hi_j:
        mid = (j + hi_j) // 2
        if _plausible(arcs_upto(mid), s, e, closed):
            hi_j = mid
        else:
            j = mid + 1
    if j > top:
        # even every admissible step together fails a necessary condition (an orientation with
        # too few steps, too many forced ends, or a disconnected graph): no route at all
        raise InfeasibleRouteError(
            f"no {kind} through all {n} orientations meets the constraints with steps of at "
            f"most {_fmt(float(a[admissible].max()))}: some orientation has too few such steps "
            "or they do not connect all orientations"
        )
    if j > 0:
        log.append(f"levels 0..{j - 1} fail the degree/connectivity conditions")
        m, _ = outside(arcs_upto(j - 1))
        if m > lb:
            lb, lb_why = (
                m,
                [
                    f"the steps of levels 0..{j - 1} (<= {_fmt(float(values[j - 1]))}) cannot "
                    "form a route (degree/connectivity), so every route takes a longer step: "
                    f"length >= {m:.9f}"
                ],
            )
    phase = 1
    levels_used = j + 1
    stop_reason: str | None = None
    while True:
        if best is not None and best_len <= lb + LENGTH_TOL:
            break
        remaining = deadline - time.perf_counter()
        if _INTERRUPT["cause"] is not None:
            break
        if remaining <= 0:
            log.append("time limit reached")
            stop_reason = f"the time limit of {tl:g} s was reached"
            break
        if phase == 1:
            mask = arcs_upto(j)
            where = f"steps of levels 0..{j} (<= {_fmt(float(values[j]))})"
        else:
            # Phase 2: only steps that can lie on a route shorter than the incumbent.
            mask = admissible & (edge_lb < best_len - LENGTH_TOL)
            where = (
                f"{int(mask.sum())} steps that can lie on a route shorter than "
                f"{best_len:.9f} (all others have a per-step lower bound >= it)"
            )
        lv = np.unique(level[mask])
        levels_used = int(lv.max()) + 1 if lv.size else 0
        # Without costs CP-SAT only finds some route of the subgraph; that is its optimum only
        # when all its steps are equal to within LENGTH_TOL in total (one narrow level).
        width = float(np.ptp(a[mask])) if mask.any() else 0.0
        use_cost = lv.size > 1 or k * width >= LENGTH_TOL
        sub = _solve_sub(
            mask,
            cost if use_cost else None,
            s,
            e,
            closed,
            hint=best,
            time_limit=remaining,
            seed=seed,
            workers=workers,
        )
        log.append(f"phase {phase}, {where}: CP-SAT {sub.status}")
        if sub.status == "INFEASIBLE":
            m, _ = outside(mask)
            if m == math.inf:
                raise InfeasibleRouteError(
                    f"no {kind} through all {n} orientations meets the constraints with steps "
                    f"of at most {_fmt(float(a[admissible].max()))} (CP-SAT proved it "
                    "infeasible)"
                )
            if m > lb:
                lb, lb_why = (
                    m,
                    [
                        f"CP-SAT proved that the {where} admit no route (INFEASIBLE), so every "
                        f"route takes a step outside them and has length >= {m:.9f}"
                    ],
                )
            if phase == 2:
                break
            # Widen: at least one level, and at least half as many steps again, but never past
            # the steps that can still improve on the incumbent.
            target = 1.5 * mask.sum()
            new_j = j + 1
            while new_j < top and np.count_nonzero(arcs_upto(new_j)) < target:
                new_j += 1
            if best is not None:
                useful = admissible & (edge_lb < best_len - LENGTH_TOL)
                if useful.any():
                    new_j = max(min(new_j, int(level[useful].max())), j + 1)
            j = min(new_j, top)
            continue
        if sub.status == "UNKNOWN":
            log.append("time limit reached before CP-SAT found a route on the subgraph")
            stop_reason = (
                f"the time limit of {tl:g} s was reached before CP-SAT found a route on the {where}"
            )
            break
        keep(sub.order)
        if not use_cost:
            inside = _Inside(k * float(a[mask].min()), True)
            inside_why = (
                f"every route on the {where} has {k} steps that differ by at most {width:.1e} "
                f"rad, so none is shorter than the route found by {LENGTH_TOL:g} rad or more"
            )
        else:
            inside, inside_why = _inside_bound(
                sub, mask, cost, level, lv, k, s, e, closed, a, seed, workers, deadline, where
            )
            if inside.order is not None:
                keep(inside.order)
        out, out_why = outside(mask)
        if min(inside.value, out) > lb:
            lb = min(inside.value, out)
            lb_why = [inside_why] + ([out_why] if out < math.inf else [])
        if sub.status != "OPTIMAL":
            stop_reason = (
                f"the time limit of {tl:g} s stopped CP-SAT before it proved the optimum on the "
                f"{where}"
            )
            break
        if not inside.exact:
            stop_reason = inside_why
            break
        if phase == 2:
            break
        phase = 2

    if best is None and _INTERRUPT["cause"] is not None:
        raise _INTERRUPT["cause"]
    if best is None:
        raise InfeasibleRouteError(
            f"no route found within the time limit of {tl:g} s (max_step leaves no heuristic "
            "start); raise time_limit"
        )
    if best_len <= lb + LENGTH_TOL:
        status = "OPTIMAL"
        if best_len - k * v0 <= LENGTH_TOL:
            proof = (
                f"certificate: the {k} steps add up to within {LENGTH_TOL:g} rad of {k} × the "
                f"minimum distance {_fmt(v0)} between any two orientations, and every "
                f"{kind} has {k} steps of at least that distance, so no {kind} is shorter"
            )
        else:
            proof = "; ".join(lb_why)
    else:
        status = "FEASIBLE"
        reason = stop_reason or "the search ended with a gap"
        cause = _INTERRUPT["cause"]
        if cause is not None:
            what = "SIGINT" if isinstance(cause, KeyboardInterrupt) else "SIGTERM"
            reason = f"interrupted by {what} after {time.perf_counter() - t0:.1f} s"
        proof = f"not proved optimal ({reason}); proved lower bound {lb:.9f}: " + "; ".join(lb_why)
    order = best
    if closed and s is not None:
        i = order.index(s)
        order = order[i:] + order[:i]
    res = result(order, status, lb, proof, levels_used)
    if _INTERRUPT["cause"] is not None:
        raise SolveInterrupted(res, _INTERRUPT["cause"])
    return res


@dataclass
class _Inside:
    value: float  # proved lower bound on every route of the subgraph (real radians)
    exact: bool  # value is within LENGTH_TOL of the subgraph's real optimum (route known)
    order: list[int] | None = None  # a route found by the exactness check (maybe shorter)


def _inside_bound(
    sub, allowed, cost, level, lv, k, s, e, closed, a, seed, workers, deadline, where
):
    """Real lower bound on the routes of the subgraph ``allowed`` and whether it is exact.

    ``cost`` holds each pair's ``round(SCALE * a_ij)``; the rounding error is measured against
    the real distances of the subgraph, never against a level's representative value.
    """
    # Every route costs at least the proved integer bound; round up (costs are integers).
    c_lb = int(math.ceil(sub.bound - 1e-6)) if sub.bound is not None else 0
    err = float(np.max(np.abs(cost[allowed] - SCALE * a[allowed])))  # <= 0.5 per step
    rounding_lb = (c_lb - k * err) / SCALE
    sub_len = _route_len(sub.order, a, closed)
    scaled = (
        f"CP-SAT {sub.status} on the {where}, with integer costs round({SCALE}·angle): "
        f"objective {sub.objective}, bound {c_lb}"
    )
    if sub.status != "OPTIMAL":
        return _Inside(rounding_lb, False), (
            f"{scaled}; stopped before its optimum, so only the rounded bound "
            f"(bound - k·{err:.3f})/S = {rounding_lb:.9f} holds"
        )
    best_lb = rounding_lb
    failed: list[str] = []
    nvec = comb(k + len(lv) - 1, len(lv) - 1)
    if nvec <= MAX_COUNT_VECTORS:
        # A route with c_l steps at level l costs at most sum c_l·(max cost at l) and is at
        # least sum c_l·(min angle at l) long; every route of the subgraph costs >= c_lb.
        vmin = np.array([a[allowed & (level == x)].min() for x in lv])
        cmax = np.array([cost[allowed & (level == x)].max() for x in lv])
        counts = _compositions(k, len(lv))
        ok = counts @ cmax >= c_lb
        m = float((counts[ok] @ vmin).min()) if ok.any() else math.inf
        if m >= sub_len - LENGTH_TOL:
            return _Inside(m, True), (
                f"{scaled} (== objective); exact in real lengths: of the {nvec} combinations "
                f"of level counts, those whose integer cost can reach {c_lb} are all at least "
                f"{m:.9f} long (within {LENGTH_TOL:g} rad of the route found)"
            )
        best_lb = max(best_lb, m)
        failed.append(f"the level counts bound only to {m:.9f}")
    else:
        failed.append(f"{nvec} combinations of level counts are too many to compare")
    # Enumerate every route whose integer cost could hide a shorter real length (exact), with
    # a small share of the time: it is quick when the window holds few routes.
    cap = int(math.floor(SCALE * sub_len + k * err + 1e-6))
    remaining = deadline - time.perf_counter()
    orders = None
    if remaining > 0:
        orders = _window_routes(
            allowed, cost, s, e, closed, cap, time_limit=min(0.25 * remaining, 5.0), seed=seed
        )
    if orders:
        lens = [_route_len(o, a, closed) for o in orders]
        i = int(np.argmin(lens))
        return _Inside(lens[i], True, orders[i]), (
            f"{scaled} (== objective); exact in real lengths: the {len(orders)} route(s) of "
            f"integer cost <= {cap} (which include every route shorter than {sub_len:.9f}) "
            f"were enumerated and compared in real arithmetic, the shortest being {lens[i]:.9f}"
        )
    failed.append(
        f"the rounding window (integer cost <= {cap}) held too many routes to list in time"
    )
    # Solve again with integer costs so fine that rounding moves a route's length by less than
    # the tolerance at which route lengths are compared.
    fine_scale = int(math.ceil(4 * k / LENGTH_TOL))
    # Every route has exactly k steps, so costs may be offset by the subgraph's shortest step:
    # small integers keep CP-SAT's LP relaxation precise (huge ones differing in their last
    # digits do not), and the offset adds back exactly as k · base.
    base = float(a[allowed].min())
    shifted = (a - base) * fine_scale
    fine = np.where(allowed, np.round(shifted), 0).astype(np.int64)
    remaining = deadline - time.perf_counter()
    if remaining > 0:
        sub_f = _solve_sub(
            allowed,
            fine,
            s,
            e,
            closed,
            hint=sub.order,
            time_limit=remaining,
            seed=seed,
            workers=workers,
        )
        if sub_f.bound is not None:
            err_f = float(np.max(np.abs(fine[allowed] - shifted[allowed])))
            lb_f = (math.ceil(sub_f.bound - 1e-6) - k * err_f) / fine_scale + k * base
            len_f = _route_len(sub_f.order, a, closed)
            best_lb = max(best_lb, lb_f)
            if sub_f.status == "OPTIMAL" and len_f <= lb_f + LENGTH_TOL:
                return _Inside(lb_f, True, sub_f.order), (
                    f"re-solved on the {where} with integer costs "
                    f"round({fine_scale}·(angle - {base:.12f})), fine enough for "
                    f"{LENGTH_TOL:g} rad: CP-SAT OPTIMAL (objective {sub_f.objective} == "
                    f"bound), so every route there has length >= (bound - k·{err_f:.2f})/S + "
                    f"k·{base:.12f} = {lb_f:.12f}, within {len_f - lb_f:.1e} rad of the route "
                    "found"
                )
            return _Inside(best_lb, False, sub_f.order), (
                f"{scaled}; " + "; ".join(failed) + "; a re-solve with integer costs "
                f"round({fine_scale}·(angle - {base:.12f})) ended {sub_f.status} with a gap: "
                f"proved bound {best_lb:.12f}"
            )
        failed.append("a re-solve with finer integer costs found no route in the time left")
    else:
        failed.append("no time was left for a re-solve with finer integer costs")
    return _Inside(best_lb, False), (
        f"{scaled}; no exact argument held: " + "; ".join(failed) + f"; proved bound {best_lb:.9f}"
    )


# -------------------------------------------------------------------------------- baselines
def _baseline_setup(points, metric, time_limit):
    check_metric(metric)
    tl, _ = check_solve_options(time_limit, 1)
    oset = as_orientation_set(points)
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
        max(((sub.bound or 0.0) - k * 0.5) / SCALE, 0.0),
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
    >>> b = solve_routing_heuristic("16-cell", "quotient", 0.2)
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
