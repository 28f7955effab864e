"""Exact search on the edges that survive elimination: CP-SAT ``AddCircuit``, integer costs.

Integer costs are ``floor(S * (a_ij - base))`` computed exactly with :class:`fractions.Fraction`
(never above the real scaled arc), so CP-SAT's proved integer bound ``Z`` gives the real bound
``Z / S + k * base`` on every route using only these edges, with no rounding error to account
for. ``S`` is chosen so that a route's total rounding ``< k / S`` stays below a quarter of
:data:`LENGTH_TOL`: when CP-SAT proves its optimum, the real bound meets the best route within
the tolerance. ``base`` (the shortest arc in the model) keeps the integers small.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from routesearch.search.solve.exact.costs import TourCosts

__all__ = ["CircuitOutcome", "solve_circuit"]


@dataclass
class CircuitOutcome:
    """What CP-SAT established on the sparse graph."""

    status: str  # OPTIMAL, FEASIBLE, INFEASIBLE, UNKNOWN
    tour: list[int] | None  # over the N tour nodes, starting at the special node
    bound: float  # proved real lower bound on every tour of the sparse graph (-inf if none)
    scale: int


def _arcs(costs: TourCosts, edges: np.ndarray, special: np.ndarray):
    """Directed arcs ``(tail, head, real cost or None for a dummy arc)``."""
    sp = costs.size - 1
    arcs = []
    for i, j in edges.tolist():
        arcs.append((i, j))
        arcs.append((j, i))
    if costs.closed:
        for j in special.tolist():
            arcs += [(sp, j), (j, sp)]
        return arcs
    s, e = costs.start, costs.end
    for j in special.tolist():
        if s is None or j == s:
            arcs.append((sp, j))
        if e is None or j == e:
            arcs.append((j, sp))
    return arcs


def solve_circuit(
    costs: TourCosts,
    edges: np.ndarray,
    special: np.ndarray,
    *,
    hint: list[int] | None,
    tol: float,
    deadline: float,
    seed: int = 0,
    workers: int = 1,
    gap_abs: float = 0.0,
    on_bound=None,
) -> CircuitOutcome:
    """Shortest tour on the inner ``edges`` (array (E, 2)) and special edges to ``special``.

    ``hint`` is a tour over the N nodes (any rotation/direction) given to CP-SAT as a start.
    """
    from ortools.sat.python import cp_model

    sp = costs.size - 1
    k = costs.steps
    arcs = _arcs(costs, edges, special)
    real = [a for a in arcs if costs.closed or sp not in a]
    real_cost = costs.edge_cost(np.array([a[0] for a in real]), np.array([a[1] for a in real]))
    base = Fraction(float(real_cost.min())) if len(real) else Fraction(0)
    scale = max(1, math.ceil(4 * k / tol))
    cost_of = {}
    for a, c in zip(real, real_cost.tolist(), strict=True):
        cost_of[a] = math.floor((Fraction(c) - base) * scale)
    model = cp_model.CpModel()
    lits = {a: model.new_bool_var(f"x{a[0]}_{a[1]}") for a in arcs}
    model.add_circuit([(a[0], a[1], x) for a, x in lits.items()])
    model.minimize(sum(cost_of.get(a, 0) * x for a, x in lits.items()))
    if hint is not None:
        _add_hint(model, lits, hint)
    solver = cp_model.CpSolver()
    solver.parameters.max_time_in_seconds = max(0.05, deadline - time.perf_counter())
    solver.parameters.random_seed = int(seed)
    solver.parameters.num_workers = int(workers)
    # Level 2 adds the circuit cuts to the LP: without it the bound stays far below (measured)
    solver.parameters.linearization_level = 2
    if gap_abs > 0:
        solver.parameters.absolute_gap_limit = float(gap_abs * scale)
    st = solver.solve(model)
    name = solver.status_name(st)
    if st == cp_model.INFEASIBLE:
        return CircuitOutcome("INFEASIBLE", None, math.inf, scale)
    if st not in (cp_model.OPTIMAL, cp_model.FEASIBLE):
        return CircuitOutcome("UNKNOWN", None, -math.inf, scale)
    z = math.floor(solver.best_objective_bound)
    exact = Fraction(z, scale) + k * base
    bound = float(exact)
    if Fraction(bound) > exact:  # round down, never up
        bound = math.nextafter(bound, -math.inf)
    succ = {a[0]: a[1] for a, x in lits.items() if solver.boolean_value(x)}
    tour, node = [], sp
    for _ in range(costs.size):
        tour.append(node)
        node = succ[node]
    return CircuitOutcome(name, tour, bound, scale)


def _add_hint(model, lits, tour):
    used = set(zip(tour, tour[1:] + tour[:1], strict=True))
    rev = {(b, a) for a, b in used}
    if all(a in lits for a in used):
        chosen = used
    elif all(a in lits for a in rev):
        chosen = rev
    else:
        return  # the hint leaves the sparse graph
    for a, x in lits.items():
        model.add_hint(x, a in chosen)
