"""Least turning among the shortest routes where the optima are too many to list (CP-SAT).

Lexicographic: length first, then turning. Where every optimal route uses only the smallest
distance between orientations (the polytopes' case: the length certificate of
:mod:`routesearch.search.solve`), the shortest routes are exactly the Hamiltonian paths (tours)
of the smallest-step graph, so the second stage is a CP-SAT model on that graph alone: a circuit
over its arcs (a depot node closes an open path) and, for every two consecutive arcs i→j→k, a
literal y_ijk >= x_ij + x_jk - 1 weighted by the turning at j
(:func:`~routesearch.search.ranking.turning_triples`, on the quaternions the motion uses).
Minimising forces y_ijk = x_ij ∧ x_jk.

Rows Σ_k y_ijk <= x_ij, Σ_i y_ijk <= x_jk and Σ_ik y_ijk = 1 at every node but the two ends of
an open path (the quadratic-TSP linearisation) make the relaxation's bound useful.

CP-SAT takes integer weights: round(turning × S) with S = 2m / TURNING_TOL for the route's m
turning nodes. Each weight is then off by at most 1/(2S), so CP-SAT's proved integer bound B gives
the real lower bound (B - m/2) / S on the turning of every shortest route; the result states the
found route's real turning (recomputed in float64), that bound and the gap, and is ``OPTIMAL``
only when the gap is within :data:`routesearch.search.ranking.TURNING_TOL`; otherwise
``FEASIBLE`` with its bound.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from routesearch.core.orientations import Label
from routesearch.core.seeds import check_seed
from routesearch.errors import InvalidInputError
from routesearch.results import Result
from routesearch.search.problem import ProblemInput, RouteProblem, as_problem
from routesearch.search.ranking import TURNING_TOL, turning_triples
from routesearch.search.solve.bounds import admits_route
from routesearch.search.solve.options import check_solve_options

__all__ = ["TurningSearchResult", "least_turning_route"]


@dataclass
class TurningSearchResult(Result):
    """The least-turning shortest route found, with its proved bound."""

    status: str  # "OPTIMAL" | "FEASIBLE" | "UNKNOWN"
    labels: list[int]
    length: float
    turning: float
    lower_bound: float
    gap: float
    seconds: float
    method: str = "CP-SAT on the smallest-step graph, turning weights scaled to integers"

    def summary(self) -> str:
        """The text the command line prints."""
        route = " → ".join(str(x) for x in self.labels) if self.labels else "(none found)"
        return (
            f"least turning among the shortest routes: {self.status}, turning "
            f"{self.turning:.9f} rad, proved lower bound {self.lower_bound:.9f} rad "
            f"(gap {self.gap:.3g} rad), length {self.length:.9f} rad, {self.seconds:.3g} s\n"
            f"route: {route}"
        )


_NO_SMALLEST_STEP_ROUTE = (
    "no route uses only the smallest step here, so the shortest routes are not the "
    "smallest-step graph's Hamiltonian paths; rank a listing instead (enumerate --rank)"
)


def _model(allowed, weights, start, end, closed):
    from ortools.sat.python import cp_model

    n = allowed.shape[0]
    model = cp_model.CpModel()
    x = {(i, j): model.new_bool_var(f"x{i}_{j}") for i, j in zip(*np.nonzero(allowed), strict=True)}
    arcs = [(i, j, v) for (i, j), v in x.items()]
    ends = {j: [] for j in range(n)}  # depot arcs at each node
    if not closed:
        for i in range(n):
            if start in (None, i):
                arcs.append((n, i, v := model.new_bool_var(f"s{i}")))
                ends[i].append(v)
            if end in (None, i):
                arcs.append((i, n, v := model.new_bool_var(f"e{i}")))
                ends[i].append(v)
    model.add_circuit(arcs)
    terms, coefs = [], []
    into: dict = {a: [] for a in x}  # y_ijk grouped by their first arc (i, j)
    out: dict = {a: [] for a in x}  # ... and by their second arc (j, k)
    at: dict = {j: [] for j in range(n)}  # ... and by their middle node j
    for (i, j), a in x.items():
        for k in np.flatnonzero(allowed[j]).tolist():
            if k == i:
                continue
            y = model.new_bool_var(f"y{i}_{j}_{k}")
            model.add(y >= a + x[j, k] - 1)
            into[i, j].append(y)
            out[j, k].append(y)
            at[j].append(y)
            terms.append(y)
            coefs.append(weights[i, j, k])
    # the quadratic-TSP linking rows: they make the LP bound useful
    for a, ys in into.items():
        model.add(sum(ys) <= x[a])
    for a, ys in out.items():
        model.add(sum(ys) <= x[a])
    for j, ys in at.items():  # one turn at every node but the two ends of an open path
        model.add(sum(ys) == 1 - sum(ends[j]))
    model.minimize(cp_model.LinearExpr.weighted_sum(terms, coefs))
    return model, x, arcs


def _hint(model, arcs, order: list[int], n: int, closed: bool) -> None:
    """Start CP-SAT from a known shortest route (the solver's): its arcs and its turns."""
    path = order + ([order[0]] if closed else [])
    used = set(zip(path[:-1], path[1:], strict=True))
    if not closed:
        used |= {(n, order[0]), (order[-1], n)}
    names = {f"y{a}_{b}_{c}" for a, b, c in zip(path[:-2], path[1:-1], path[2:], strict=True)}
    if closed:
        names.add(f"y{path[-2]}_{path[0]}_{path[1]}")
    for i, j, v in arcs:
        model.add_hint(v, (i, j) in used)
    proto = model.proto
    for idx, var in enumerate(proto.variables):
        if var.name.startswith("y"):
            model.add_hint(model.get_bool_var_from_proto_index(idx), var.name in names)


def _order(arcs, value, n, closed, start) -> list[int]:
    succ = {i: j for i, j, v in arcs if value(v)}
    node = (start or 0) if closed else succ.get(n)
    order: list[int] = []
    while node is not None and node != n and len(order) < n:
        order.append(int(node))
        node = succ.get(node)
        if closed and node == order[0]:
            break
    return order


def _solver_route(p: RouteProblem, time_limit, allowed):
    """A shortest route by the solver, if it stays on ``allowed`` steps (a hint), else None."""
    from routesearch.search.solve import shortest_route

    try:
        res = shortest_route(p, time_limit=time_limit)
    except InvalidInputError as err:
        if err.param != "time_limit":
            raise
        return None  # too little of the limit left to build its tables: search without a hint
    order = [int(x) - 1 for x in res.to_route().labels]
    path = order + ([order[0]] if p.closed else [])
    ok = all(allowed[a, b] for a, b in zip(path[:-1], path[1:], strict=True))
    return order if ok else None


def least_turning_route(
    problem: ProblemInput,
    metric: str | None = None,
    *,
    start: Label | None = None,
    end: Label | None = None,
    closed: bool | None = None,
    time_limit: float = 60.0,
    workers: int = 1,
    seed: int = 0,
) -> TurningSearchResult:
    """The shortest route of least turning, or the best found with its proved bound.

    Supported where every shortest route uses only the smallest distance (true of the
    polytopes); otherwise :class:`InvalidInputError`. The motion's signs follow the metric
    (quotient: sign-aligned; paper: as given).

    Examples
    --------
    >>> from routesearch.search.problem import RouteProblem
    >>> r = least_turning_route(RouteProblem("16-cell"), time_limit=10)
    >>> r.status, round(r.turning / np.pi, 9)
    ('OPTIMAL', 1.0)
    """
    from ortools.sat.python import cp_model

    t0 = time.perf_counter()
    limit, workers = check_solve_options(time_limit, workers)
    seed = check_seed(seed)
    deadline = t0 + limit
    p = as_problem(problem, metric, start=start, end=end, closed=closed)
    closed = p.closed
    if p.quaternions is None:
        raise InvalidInputError("needs the orientations, not distances alone", param="problem")
    allowed = p.levels == 0
    if not admits_route(allowed, p.start, p.end, closed):  # before any model is built
        raise InvalidInputError(_NO_SMALLEST_STEP_ROUTE, param="problem")
    # only the turns along the smallest-step graph enter the model (a few per node, not n³)
    ii, jj = np.nonzero(allowed)
    triples = [(i, j, k) for i, j in zip(ii.tolist(), jj.tolist(), strict=True)
               for k in np.flatnonzero(allowed[j]).tolist() if k != i]  # fmt: skip
    shortest = p.metric == "quotient"
    turns = turning_triples(p.quaternions, triples, shortest=shortest)
    m = p.n if closed else p.n - 2  # nodes that turn
    scale = 2.0 * max(m, 1) / TURNING_TOL
    weights = dict(zip(triples, np.rint(turns * scale).astype(np.int64).tolist(), strict=True))
    model, _, arcs = _model(allowed, weights, p.start, p.end, closed)
    left = deadline - time.perf_counter()
    hint = None
    if left > 0:
        hint = _solver_route(p, max(left / 4, 0.01), allowed)
    if hint is not None:
        _hint(model, arcs, hint, p.n, closed)
    solver = cp_model.CpSolver()
    solver.parameters.max_time_in_seconds = max(deadline - time.perf_counter(), 0.01)
    solver.parameters.num_workers = int(workers)
    solver.parameters.random_seed = int(seed)
    st = solver.solve(model)
    if st == cp_model.INFEASIBLE:
        raise InvalidInputError(_NO_SMALLEST_STEP_ROUTE, param="problem")
    secs = time.perf_counter() - t0
    if st not in (cp_model.OPTIMAL, cp_model.FEASIBLE):
        bound = max(0.0, (solver.best_objective_bound - m / 2) / scale)
        return TurningSearchResult(
            "UNKNOWN", [], float("nan"), float("nan"), bound, float("inf"), secs
        )
    order = _order(arcs, solver.boolean_value, p.n, closed, p.start)
    ext = ([order[-1]] + order + [order[0]]) if closed else order
    route_triples = list(zip(ext[:-2], ext[1:-1], ext[2:], strict=True))
    real = math.fsum(turning_triples(p.quaternions, route_triples, shortest=shortest).tolist())
    bound = max(0.0, (solver.best_objective_bound - m / 2) / scale)
    idx = np.array(order + ([order[0]] if closed else []))
    length = float(p.angles[idx[:-1], idx[1:]].sum())
    gap = max(0.0, real - bound)
    status = "OPTIMAL" if st == cp_model.OPTIMAL and gap <= TURNING_TOL else "FEASIBLE"
    return TurningSearchResult(status, [i + 1 for i in order], length, real, bound, gap, secs)
