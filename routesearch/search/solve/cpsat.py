"""CP-SAT on a subgraph of steps: the circuit model, a signal-safe run, and route listing.

The level method (:mod:`routesearch.search.solve.levels`) solves the same kind of model again
and again on growing subgraphs; the benchmark baseline on the complete graph. ``allowed[i, j]``
marks the steps a route may take; an open route closes through a depot node ``n``. Costs are
integers (CP-SAT's objective), ``round(SCALE * angle)``; callers measure the rounding error
against the real distances.

Signals: CP-SAT runs in a worker thread, so the main thread can take SIGINT/SIGTERM and stop the
search (CP-SAT's own SIGINT handler swallowed it); :func:`stops_on_signal` notes the signal and
:func:`interrupt_cause` tells the caller, which returns its best route.

Examples
--------
>>> import numpy as np
>>> allowed = ~np.eye(4, dtype=bool)
>>> sub = solve_subgraph(
...     allowed, None, None, None, True, hint=None, time_limit=5, seed=0, workers=1
... )
>>> sub.status, sorted(sub.order)
('OPTIMAL', [0, 1, 2, 3])
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from routesearch.errors import RouteSearchError, Terminated

__all__ = [
    "MAX_WINDOW_ROUTES",
    "SCALE",
    "SubgraphSolve",
    "arcs_cover",
    "build_model",
    "cp_solver",
    "interrupt_cause",
    "solve_subgraph",
    "stops_on_signal",
    "window_routes",
]

#: Integer cost units per radian for CP-SAT. 300 steps of at most π cost < 1e9: far from int64
#: limits, and a rounding window of k / SCALE radians that rarely holds a second route length.
SCALE = 1_000_000
#: At most this many routes are enumerated inside the rounding window in the exactness check.
MAX_WINDOW_ROUTES = 20_000


@dataclass
class SubgraphSolve:
    """Outcome of one CP-SAT solve on a subgraph."""

    status: str  # OPTIMAL, FEASIBLE, INFEASIBLE, UNKNOWN
    order: list[int] | None
    objective: int | None
    bound: float | None  # CP-SAT's proved lower bound on the integer objective


def arcs_cover(allowed, start, end, closed) -> bool:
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


def build_model(allowed, cost, start, end, closed):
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
        # arcs_cover rules this out; say so plainly rather than return a wrong route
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


#: Why the current search stopped early: the KeyboardInterrupt/SIGTERM caught while
#: CP-SAT ran, reset by each call wrapped in :func:`stops_on_signal`.
_INTERRUPT: dict = {"cause": None}


def interrupt_cause() -> BaseException | None:
    """The KeyboardInterrupt or Terminated that stopped the current search, or None."""
    return _INTERRUPT["cause"]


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


def stops_on_signal(fn):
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


def cp_solver(time_limit, seed, workers):
    """A CP-SAT solver with the time limit, seed and workers set, and SIGINT left to us."""
    from ortools.sat.python import cp_model

    solver = cp_model.CpSolver()
    solver.parameters.catch_sigint_signal = False  # the main thread takes it (see _run)
    solver.parameters.max_time_in_seconds = max(float(time_limit), 0.01)
    solver.parameters.random_seed = int(seed)
    solver.parameters.num_workers = int(workers)
    return solver


def solve_subgraph(
    allowed, cost, start, end, closed, *, hint, time_limit, seed, workers
) -> SubgraphSolve:
    """Solve the circuit model on ``allowed`` (minimising ``cost`` if given), from ``hint``."""
    from ortools.sat.python import cp_model

    n = allowed.shape[0]
    if not arcs_cover(allowed, start, end, closed):
        return SubgraphSolve("INFEASIBLE", None, None, None)
    model, lits = build_model(allowed, cost, start, end, closed)
    _hint(model, lits, hint, closed)
    solver = cp_solver(time_limit, seed, workers)
    st = _run(solver, model)
    name = solver.status_name(st)
    if st in (cp_model.OPTIMAL, cp_model.FEASIBLE):
        order = _order_from(lits, solver.boolean_value, n, closed, start)
        obj = int(round(solver.objective_value)) if cost is not None else None
        bound = float(solver.best_objective_bound) if cost is not None else None
        return SubgraphSolve(name, order, obj, bound)
    if st == cp_model.INFEASIBLE:
        return SubgraphSolve("INFEASIBLE", None, None, None)
    return SubgraphSolve(
        "UNKNOWN", None, None, None
    )  # time limit before any route (or MODEL_INVALID)


def window_routes(allowed, cost, start, end, closed, cap, *, time_limit, seed):
    """Every route of the subgraph with integer cost <= cap, or None if too many / too slow."""
    from ortools.sat.python import cp_model

    n = allowed.shape[0]
    if not arcs_cover(allowed, start, end, closed):
        return []
    model, lits = build_model(allowed, None, start, end, closed)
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

    solver = cp_solver(time_limit, seed, 1)  # enumeration needs a single worker
    solver.parameters.enumerate_all_solutions = True
    cb = _Collect()
    st = _run(solver, model, cb)
    if cb.overflow or st != cp_model.OPTIMAL:
        return None
    return cb.orders
