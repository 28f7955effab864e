"""Solver baselines for the benchmarks: what a user would otherwise run.

* :func:`solve_complete_cpsat` -- CP-SAT ``AddCircuit`` on the complete graph;
* :func:`solve_routing_heuristic` -- the OR-Tools routing solver with guided local search.

Neither uses distance levels or a certificate; ``proved`` is only ever what the solver itself
reports for its integer-scaled objective.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from routesearch.core.metrics import angle_matrix, check_metric
from routesearch.core.orientations import as_orientation_set
from routesearch.search.route_ends import check_route_ends
from routesearch.search.solve.bounds import route_length
from routesearch.search.solve.cpsat import SCALE, solve_subgraph
from routesearch.search.solve.options import check_solve_options

__all__ = ["BaselineResult", "solve_complete_cpsat", "solve_routing_heuristic"]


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
    s, e = check_route_ends(len(oset), start, end, closed, name=oset.name)
    n = len(a)
    k = n if closed else n - 1
    allowed = ~np.eye(n, dtype=bool)
    cost = np.round(a * SCALE).astype(np.int64)
    sub = solve_subgraph(
        allowed, cost, s, e, closed, hint=None, time_limit=tl, seed=seed, workers=workers
    )
    if sub.order is None:
        return BaselineResult(
            "cpsat-complete", [], math.nan, math.nan, sub.status, False, time.perf_counter() - t0
        )
    length = route_length(sub.order, a, closed)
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
    s, e = check_route_ends(len(oset), start, end, closed, name=oset.name)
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
        route_length(order, a, closed),
        k * v0,
        "FEASIBLE",
        False,
        time.perf_counter() - t0,
    )
