"""How fixing the ends by symmetry changes the frontier method's spread (a study the report quotes).

Usage::

    .venv/bin/python -m bench.study_frontier_symmetry \\
        --out bench/data/frontier_symmetry.json

On vertex-transitive graphs the free-ends count is ``n`` times the routes from vertex 0
(``routesearch.search.estimate.frontier.transitivity``), and those are ``k`` times the routes
from 0 to a uniformly drawn one of ``k`` possible last vertices. Per graph and budget this runs
the three ways, each with its own pilot-fitted guide (the drawn-end way shares the start-fixed
guide, as the estimator does), on seeds ``0 .. runs-1``, and reports per way the mean (log10),
the relative variance of one run's estimate and the standard deviation of its log10 (over the
runs that found a route; the others are counted): the lower, the fewer batches an interval of a
given width needs. ``setup_frontier`` races the free and the drawn-end ways on 10 batches each;
this study shows why neither can be the fixed rule.

The relative variance is heavy-tailed: over a few dozen runs it understates the long-run value
(the 120-cell's start-fixed way: 0.9 over 60 runs, 2.7 over 543 batches of a 600-s run).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import time
from pathlib import Path

import numpy as np

from bench.harness import write_study
from routesearch.search.estimate import hamilton_target
from routesearch.search.estimate.frontier.guide import fit_guide
from routesearch.search.estimate.frontier.plan import frontier_plan
from routesearch.search.estimate.frontier.setup import run_frontier_batch
from routesearch.search.estimate.frontier.transitivity import end_candidates

__all__ = ["CASES", "main", "measure"]

#: (name, budget, runs): the polytopes' quotient graphs and networkx's named graphs.
CASES = [
    ("120-cell", 2000, 40),
    ("600-cell", 2000, 40),
    ("hypercube Q5", 30, 300),
    ("dodecahedron", 30, 600),
    ("Desargues", 10, 600),
]
WAYS = ("free ends", "start fixed", "both ends fixed")


def graph(name: str) -> np.ndarray:
    """Adjacency of a case (the polytopes: their quotient graphs of smallest steps)."""
    if name.endswith("-cell"):
        from routesearch import orientation_set
        from routesearch.search.problem import RouteProblem

        return RouteProblem(orientation_set(name), metric="quotient").levels == 0
    import networkx as nx

    g = {"hypercube Q5": nx.hypercube_graph(5), "dodecahedron": nx.dodecahedral_graph(),
         "Desargues": nx.desargues_graph()}[name]  # fmt: skip
    g = nx.convert_node_labels_to_integers(g, ordering="sorted")
    return nx.to_numpy_array(g, nodelist=sorted(g.nodes)).astype(bool)


def measure(adj: np.ndarray, budget: int, runs: int, way: str) -> dict:
    """Run one way ``runs`` times; the spread of its estimates of the free-ends count."""
    n = len(adj)
    t = hamilton_target(adj) if way == "free ends" else hamilton_target(adj, start=0)
    plan = frontier_plan(t)
    t0 = time.perf_counter()
    guide = fit_guide(t, plan, np.random.SeedSequence(1), budget=max(budget, 50))
    ends = end_candidates(t) if way == "both ends fixed" else None
    scale = 0.0 if way == "free ends" else math.log(n)
    logs = []
    t1 = time.perf_counter()
    for s in range(runs):
        res = run_frontier_batch(
            t, plan, budget, np.random.default_rng(s), guide=guide, end_candidates=ends
        )
        logs.append(res.log_estimate + scale)
    e = np.array(logs)
    z = np.exp(e - e.max())
    finite = e[np.isfinite(e)]  # a run that found no route estimates 0 (log -inf)
    return {
        "way": way,
        "log10_mean": float((e.max() + math.log(z.mean())) / math.log(10)),
        "relative_variance": float(z.var(ddof=1) / z.mean() ** 2),
        "sd_log10": float(finite.std(ddof=1) / math.log(10)),
        "zero_runs": int(e.size - finite.size),
        "pilot_seconds": t1 - t0,
        "seconds_per_run": (time.perf_counter() - t1) / runs,
    }


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="a tenth of the runs")
    ap.add_argument("--out", type=Path, default=None)
    args = ap.parse_args(argv)
    load0 = os.getloadavg()[0]
    rows = []
    for name, budget, runs in CASES:
        adj = graph(name)
        k = max(10, runs // 10) if args.quick else runs
        for way in WAYS:
            row = {"case": name, "n": len(adj), "budget": budget, "runs": k,
                   **measure(adj, budget, k, way)}  # fmt: skip
            rows.append(row)
            print(json.dumps(row), file=sys.stderr, flush=True)
    command = "python -m bench.study_frontier_symmetry" + (" --quick" if args.quick else "")
    out = {"generated": time.strftime("%Y-%m-%d"), "command": command,
           "load_average_before": load0, "rows": rows}  # fmt: skip
    write_study(args.out, out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
