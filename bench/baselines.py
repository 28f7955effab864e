"""Baselines written the way a user without routesearch would write them.

* :func:`nx_hamiltonian_paths`: ``networkx.all_simple_paths`` on the subgraph of the smallest
  distance level, keeping the paths that visit every node (every such path is an optimal route,
  since each of its steps has the smallest distance in the graph).
* :func:`cpsat_enumerate_paths`: CP-SAT ``AddCircuit`` with a depot node on the same subgraph and
  ``enumerate_all_solutions``; every solution is one directed Hamiltonian path.
* :func:`scipy_slerp_warped`: scipy's ``Slerp`` over the node times, evaluated at times warped by
  the paper's quintic f(s) = 6s^5 - 15s^4 + 10s^3 inside each step.

Each baseline can stop at a deadline and reports whether it completed, so a caller can time a
limited run and extrapolate (and say so).
"""

from __future__ import annotations

import time
from typing import IO

import networkx as nx
import numpy as np

from routesearch import orientation_set
from routesearch.core.graph import quotient_graph

__all__ = [
    "cpsat_enumerate_paths",
    "knuth_naive_estimate",
    "nx_hamiltonian_paths",
    "scipy_slerp_warped",
    "smallest_level_subgraph",
]


def smallest_level_subgraph(polytope: str, metric: str) -> nx.Graph:
    """Graph on the labels whose edges are the pairs at the smallest distance (level 0)."""
    g = quotient_graph(orientation_set(polytope).quaternions, metric)
    h = nx.Graph()
    h.add_nodes_from(g)
    h.add_edges_from((u, v) for u, v, d in g.edges(data=True) if d["level"] == 0)
    return h


def nx_hamiltonian_paths(
    h: nx.Graph,
    sources=None,
    *,
    deadline: float | None = None,
    sink: IO[str] | None = None,
) -> dict:
    """Count (and optionally write) the Hamiltonian paths of ``h`` via ``all_simple_paths``.

    For each source, ``all_simple_paths(h, source, other_nodes, cutoff=n-1)`` yields every simple
    path from the source; those with n nodes are Hamiltonian. ``deadline`` is a
    ``time.perf_counter()`` value after which the search stops (``completed`` is then False).
    Each path written to ``sink`` is one JSON array of labels per line (routesearch's ``jsonl``).
    ``checkpoints`` in the result holds ``(paths found, seconds)`` at every power of ten.
    """
    n = h.number_of_nodes()
    sources = list(h) if sources is None else list(sources)
    found = explored = 0
    completed = True
    checkpoints: list[tuple[int, float]] = []
    mark = 1000
    t0 = time.perf_counter()
    for s in sources:
        targets = set(h) - {s}
        for p in nx.all_simple_paths(h, s, targets, cutoff=n - 1):
            explored += 1
            if len(p) == n:
                found += 1
                if sink is not None:
                    sink.write("[" + ",".join(map(str, p)) + "]\n")
                if found == mark:
                    checkpoints.append((found, time.perf_counter() - t0))
                    mark *= 10
            # Checking the clock every path costs ~5%; every 1024 paths is precise enough.
            if deadline is not None and not explored & 1023 and time.perf_counter() > deadline:
                completed = False
                break
        if not completed:
            break
    return {
        "found": found,
        "explored": explored,
        "completed": completed,
        "seconds": time.perf_counter() - t0,
        "checkpoints": checkpoints,
    }


def cpsat_enumerate_paths(
    h: nx.Graph,
    *,
    time_limit: float,
    sink: IO[str] | None = None,
    num_workers: int = 1,
) -> dict:
    """Enumerate directed Hamiltonian paths of ``h`` with CP-SAT ``enumerate_all_solutions``.

    The open path is a circuit through an extra depot node 0 joined to every node both ways.
    Solutions go to ``sink`` as JSON arrays of labels, one per line, like routesearch's ``jsonl``;
    ``checkpoints`` holds ``(solutions, seconds)`` at every power of ten from 1000.
    """
    from ortools.sat.python import cp_model

    model = cp_model.CpModel()
    arcs: list[tuple[int, int, object]] = []
    lits: dict[tuple[int, int], object] = {}
    nodes = list(h)
    index = {v: i + 1 for i, v in enumerate(nodes)}
    for v in nodes:
        for a, b in ((0, index[v]), (index[v], 0)):
            lits[a, b] = model.new_bool_var(f"x{a}_{b}")
            arcs.append((a, b, lits[a, b]))
    for u, v in h.edges():
        for a, b in ((index[u], index[v]), (index[v], index[u])):
            lits[a, b] = model.new_bool_var(f"x{a}_{b}")
            arcs.append((a, b, lits[a, b]))
    model.add_circuit(arcs)

    class Writer(cp_model.CpSolverSolutionCallback):
        def __init__(self) -> None:
            super().__init__()
            self.count = 0
            self.mark = 1000
            self.checkpoints: list[tuple[int, float]] = []

        def on_solution_callback(self) -> None:
            self.count += 1
            if self.count == self.mark:
                self.checkpoints.append((self.count, time.perf_counter() - t0))
                self.mark *= 10
            if sink is None:
                return
            succ = {a: b for (a, b), lit in lits.items() if self.value(lit)}
            route, cur = [], succ[0]
            while cur != 0:
                route.append(nodes[cur - 1])
                cur = succ[cur]
            sink.write("[" + ",".join(map(str, route)) + "]\n")

    solver = cp_model.CpSolver()
    solver.parameters.enumerate_all_solutions = True
    solver.parameters.num_workers = num_workers
    solver.parameters.max_time_in_seconds = time_limit
    cb = Writer()
    t0 = time.perf_counter()
    status = solver.solve(model, cb)
    return {
        "found": cb.count,
        "completed": solver.status_name(status) == "OPTIMAL",  # OPTIMAL = search space exhausted
        "status": solver.status_name(status),
        "seconds": time.perf_counter() - t0,
        "checkpoints": cb.checkpoints,
    }


def scipy_slerp_warped(q: np.ndarray, times: np.ndarray, t: np.ndarray):
    """q(t) (scalar-first) and R(t) by scipy ``Slerp`` with the quintic warp inside each step.

    ``q`` are the route's node quaternions ``(w, x, y, z)``, ``times`` the increasing node times,
    ``t`` the sample times. scipy always takes the shorter arc between rotations, so this matches a
    route whose consecutive representatives have non-negative dot products.
    """
    from scipy.spatial.transform import Rotation, Slerp

    slerp = Slerp(times, Rotation.from_quat(q, scalar_first=True))
    k = np.clip(np.searchsorted(times, t, side="right") - 1, 0, len(times) - 2)
    h = times[k + 1] - times[k]
    s = (t - times[k]) / h
    f = s * s * s * (10.0 - 15.0 * s + 6.0 * s * s)
    warped = np.clip(times[k] + f * h, times[0], times[-1])
    r = slerp(warped)
    return r.as_quat(scalar_first=True), r.as_matrix()


def knuth_naive_estimate(h: nx.Graph, *, probes: int, seed: int, batch: int = 20_000) -> dict:
    """Knuth's random-probe estimate of the number of directed Hamiltonian paths of ``h``.

    Each probe starts at a uniformly random node and steps to a uniformly random unvisited
    neighbour until it completes a path or gets stuck; the product of the numbers of choices
    (times n for the random start) is an unbiased estimate of the count. No pruning, no better
    proposal: what a user would write first. Vectorised over probes in batches.

    Returns the mean, the 95% normal half-width, the effective sample size (Σw)²/Σw², the number
    of completed probes, and the time.
    """
    nodes = list(h)
    n = len(nodes)
    adj = nx.to_numpy_array(h, nodelist=nodes, dtype=bool)
    rng = np.random.default_rng(seed)
    t0 = time.perf_counter()
    s1 = s2 = 0.0
    hits = 0
    done = 0
    while done < probes:
        m = min(batch, probes - done)
        cur = rng.integers(0, n, size=m)
        visited = np.zeros((m, n), dtype=bool)
        visited[np.arange(m), cur] = True
        weight = np.full(m, float(n))
        alive = np.ones(m, dtype=bool)
        for _ in range(n - 1):
            cand = adj[cur] & ~visited
            deg = cand.sum(axis=1)
            alive &= deg > 0
            weight *= np.where(alive, deg, 0)
            # A uniform choice among the candidates: the largest of masked uniform keys.
            keys = np.where(cand, rng.random((m, n)), -1.0)
            cur = np.where(alive, keys.argmax(axis=1), cur)
            visited[np.arange(m), cur] = True
        w = np.where(alive, weight, 0.0)
        s1 += float(w.sum())
        s2 += float((w * w).sum())
        hits += int(alive.sum())
        done += m
    mean = s1 / done
    var = max(s2 / done - mean * mean, 0.0) * done / max(done - 1, 1)
    return {
        "estimate": mean,
        "half_width": 1.96 * np.sqrt(var / done),
        "ess": s1 * s1 / s2 if s2 > 0 else 0.0,
        "probes": done,
        "completed_probes": hits,
        "seconds": time.perf_counter() - t0,
    }
