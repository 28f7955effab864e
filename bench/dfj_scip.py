"""Baseline: the textbook DFJ branch-and-cut in SCIP (PySCIPOpt).

Binary edge variables on the complete graph, degree constraints, subtour-elimination
constraints added lazily by a SCIP constraint handler: on integral points by connected
components, on fractional LP points by components and a Stoer-Wagner minimum cut (networkx).
Open routes through a dummy node of cost 0. SCIP's tolerances decide its proof (floating point),
which is one of the things routesearch's solver does differently.

PySCIPOpt (SCIP, Apache-2.0) is a benchmark-only dependency: rows are skipped without it.
"""

from __future__ import annotations

import math
import time

import numpy as np

__all__ = ["solve_dfj_scip"]


def _components(n, edges):
    import networkx as nx

    g = nx.Graph()
    g.add_nodes_from(range(n))
    g.add_edges_from(edges)
    return [list(c) for c in nx.connected_components(g)]


def _handler(model, x, n):
    import networkx as nx
    from pyscipopt import SCIP_RESULT, Conshdlr, quicksum

    class SubtourHandler(Conshdlr):
        def _cuts(self, sol, fractional):
            val = {e: model.getSolVal(sol, v) for e, v in x.items()}
            support = [e for e, v in val.items() if v > 1e-6]
            comps = _components(n, support)
            sets = comps if len(comps) > 1 else []
            if not sets and fractional:
                g = nx.Graph()
                g.add_nodes_from(range(n))
                for i, j in support:
                    g.add_edge(i, j, weight=val[i, j])
                cut, (side, _) = nx.stoer_wagner(g)
                if cut < 2 - 1e-6:
                    sets = [list(side)]
            return sets

        def _add(self, sets):
            for s in sets:
                ss = set(s)
                model.addCons(
                    quicksum(v for (i, j), v in x.items() if (i in ss) != (j in ss)) >= 2,
                    removable=False,
                )

        def conscheck(
            self, constraints, solution, checkintegrality, checklprows, printreason, completely
        ):
            return {
                "result": SCIP_RESULT.INFEASIBLE
                if self._cuts(solution, False)
                else SCIP_RESULT.FEASIBLE
            }

        def consenfolp(self, constraints, nusefulconss, solinfeasible):
            sets = self._cuts(None, False)
            self._add(sets)
            return {"result": SCIP_RESULT.CONSADDED if sets else SCIP_RESULT.FEASIBLE}

        def consenfops(self, constraints, nusefulconss, solinfeasible, objinfeasible):
            sets = self._cuts(None, False)
            self._add(sets)
            return {"result": SCIP_RESULT.CONSADDED if sets else SCIP_RESULT.FEASIBLE}

        def conssepalp(self, constraints, nusefulconss):
            sets = self._cuts(None, True)
            self._add(sets)
            return {"result": SCIP_RESULT.CONSADDED if sets else SCIP_RESULT.DIDNOTFIND}

        def conslock(self, constraint, locktype, nlockspos, nlocksneg):
            pass

    return SubtourHandler()


def solve_dfj_scip(
    a: np.ndarray, *, closed: bool, time_limit: float, scale: float = 1e6, tour=None
) -> dict:
    """Textbook DFJ in SCIP on the arc matrix ``a``; integer costs ``round(scale * a)``.

    ``tour`` (an order over the orientations) is given to SCIP as a start solution.
    Returns ``length`` (real), ``proved`` (SCIP OPTIMAL), ``bound`` (SCIP's dual bound over
    ``scale``, less the rounding of k steps), ``status`` and ``seconds``.
    """
    from pyscipopt import Model, quicksum

    t0 = time.perf_counter()
    n0 = len(a)
    n = n0 if closed else n0 + 1
    c = np.zeros((n, n))
    c[:n0, :n0] = np.round(a * scale)
    model = Model()
    model.hideOutput()
    x = {
        (i, j): model.addVar(vtype="B", obj=float(c[i, j]))
        for i in range(n)
        for j in range(i + 1, n)
    }
    for v in range(n):
        model.addCons(quicksum(x[min(v, u), max(v, u)] for u in range(n) if u != v) == 2)
    hdlr = _handler(model, x, n)
    model.includeConshdlr(
        hdlr,
        "subtour",
        "DFJ subtour elimination",
        chckpriority=-10,
        needscons=False,
        sepapriority=100,
        enfopriority=-10,
    )
    model.setParam("limits/time", float(time_limit))
    model.setParam("limits/gap", 0.0)
    if tour is not None:
        t = list(tour) if closed else [n0, *tour]
        sol = model.createSol()
        for i, j in zip(t, t[1:] + t[:1], strict=True):
            model.setSolVal(sol, x[min(i, j), max(i, j)], 1.0)
        model.addSol(sol, free=True)
    model.optimize()
    status = model.getStatus()
    length = math.nan
    if model.getNSols() > 0:
        best = model.getBestSol()
        edges = [e for e, v in x.items() if model.getSolVal(best, v) > 0.5]
        length = math.fsum(a[i, j] for i, j in edges if i < n0 and j < n0)
    k = n0 if closed else n0 - 1
    return {
        "length": length,
        "proved": status == "optimal",
        "bound": (model.getDualbound() - 0.5 * k) / scale,
        "status": status,
        "seconds": time.perf_counter() - t0,
    }
