"""Coverage and bias of the route-count estimator on every case with an exact count.

For each case the estimator runs ``--runs`` times with seeds ``1000 + i`` at a fixed sample
budget; the study records how often the 95 % interval contains the exact count (coverage, with
its binomial standard error) and the mean estimate's deviation from the truth in units of its
standard error (``z``; unbiasedness predicts |z| < 2 most of the time). Cases: the 16-cell,
tesseract and 24-cell under both metrics with free ends, fixed starts, fixed ends and closed
tours, and connected induced subgraphs of the 600-cell and 120-cell small enough for the
subset dynamic programme.

Usage::

    .venv/bin/python -m bench.study_estimate_coverage --runs 200 --out bench/data
    .venv/bin/python -m bench.study_estimate_coverage --runs 20 --quick   # a smoke run
    .venv/bin/python -m bench.study_estimate_coverage --method frontier --population 8 \
        --samples 160 --out bench/data

Writes ``estimate_coverage.json`` and ``estimate_coverage.md`` (``_frontier`` appended to the
names for that method; the report quotes them). The frontier method counts
these small cases exactly unless its budget binds, hence ``--population 8`` states per step.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

from routesearch import orientation_set
from routesearch.core.metrics import angle_matrix, distance_levels
from routesearch.search.counting import count_optimal_routes
from routesearch.search.estimate import estimate_path_count, estimate_route_count

__all__ = ["CASES", "SUBGRAPHS", "main", "run_case"]

#: (polytope, metric, 1-based options) of the polytope cases.
CASES = [
    ("16-cell", "quotient", {}),
    ("16-cell", "paper", {"start": 2}),
    ("tesseract", "paper", {}),
    ("tesseract", "paper", {"start": 1}),
    ("tesseract", "paper", {"closed": True}),
    ("24-cell", "quotient", {}),
    ("24-cell", "quotient", {"start": 1}),
    ("24-cell", "quotient", {"start": 1, "end": 4}),
    ("24-cell", "quotient", {"closed": True}),
    ("24-cell", "paper", {}),
    ("24-cell", "paper", {"start": 1}),
    ("24-cell", "paper", {"end": 5}),
    ("24-cell", "paper", {"closed": True}),
]
#: (polytope, vertices, seed, 0-based options) of induced subgraphs (quotient metric).
SUBGRAPHS = [
    ("600-cell", 12, 1, {}),
    ("600-cell", 16, 0, {}),
    ("600-cell", 16, 0, {"start": 0}),
    ("600-cell", 14, 2, {"closed": True}),
    ("120-cell", 14, 0, {}),
    ("120-cell", 18, 1, {}),
]


def smallest_graph(name: str) -> np.ndarray:
    s = orientation_set(name)
    return distance_levels(angle_matrix(s.quaternions, "quotient"))[1] == 0


def induced(name: str, size: int, seed: int) -> np.ndarray:
    """Connected induced subgraph grown by adding a vertex with most neighbours inside."""
    adj = smallest_graph(name)
    rng = np.random.default_rng(seed)
    keep = [int(rng.integers(len(adj)))]
    while len(keep) < size:
        inside = np.isin(np.arange(len(adj)), keep)
        links = adj[:, inside].sum(axis=1) * ~inside
        keep.append(int(rng.choice(np.flatnonzero(links == links.max()))))
    return adj[np.ix_(keep, keep)]


def exact_paths(adj: np.ndarray, start=None, closed=False) -> int:
    """Directed Hamiltonian paths (cycles from ``start`` if closed) by the subset recursion."""
    n = len(adj)
    s0 = 0 if closed and start is None else start
    f = np.zeros((1 << n, n), dtype=np.int64)
    for v in range(n) if s0 is None else [s0]:
        f[1 << v, v] = 1
    masks = np.arange(1 << n)
    size = np.zeros(1 << n, dtype=np.int64)
    for b in range(n):
        size += (masks >> b) & 1
    for k in range(1, n):
        layer = masks[size == k]
        for v in range(n):
            src = layer[(layer >> v) & 1 == 1]
            for w in np.flatnonzero(adj[v]):
                ok = src[(src >> w) & 1 == 0]
                f[ok | (1 << w), w] += f[ok, v]
    last = f[(1 << n) - 1]
    return int(last[adj[s0]].sum()) if closed else int(last.sum())


def _one(job):
    kind, spec, samples, seed, method, population = job
    if kind == "polytope":
        name, metric, kw = spec
        r = estimate_route_count(
            orientation_set(name), metric, samples=samples, seed=seed, method=method,
            population=population, **kw,
        )  # fmt: skip
    else:
        name, size, gseed, kw = spec
        r = estimate_path_count(
            induced(name, size, gseed), samples=samples, seed=seed, method=method,
            population=population, **kw,
        )  # fmt: skip
    return r.estimate, r.ci_low, r.ci_high, r.seconds


def run_case(kind, spec, truth, runs, samples, pool, method="smc", population=None) -> dict:
    jobs = [(kind, spec, samples, 1000 + i, method, population) for i in range(runs)]
    out = list(pool.map(_one, jobs, chunksize=4))
    est = np.array([o[0] for o in out])
    covered = float(np.mean([o[1] <= truth <= o[2] for o in out]))
    se = est.std(ddof=1) / math.sqrt(runs) if runs > 1 else math.inf
    return {
        "case": _label(kind, spec),
        "exact": truth,
        "runs": runs,
        "samples": samples,
        "coverage": covered,
        "coverage_se": math.sqrt(covered * (1 - covered) / runs),
        "mean_estimate": float(est.mean()),
        "relative_bias": float(est.mean() / truth - 1) if truth else None,
        # every run exact up to rounding (equal weights): no spread to measure a bias against
        "z": float((est.mean() - truth) / se) if se > 1e-12 * max(truth, 1) else 0.0,
        "relative_sd": float(est.std(ddof=1) / truth) if truth else None,
        "mean_seconds": float(np.mean([o[3] for o in out])),
    }


def _label(kind, spec) -> str:
    if kind == "polytope":
        name, metric, kw = spec
        ends = ", ".join(f"{k}={v}" for k, v in kw.items()) or "free ends"
        return f"{name} ({metric}), {ends}"
    name, size, seed, kw = spec
    ends = ", ".join(f"{k}={v}" for k, v in kw.items()) or "free ends"
    return f"{name} induced subgraph ({size} vertices, seed {seed}), {ends}"


def _truth(kind, spec) -> int:
    if kind == "polytope":
        name, metric, kw = spec
        c = count_optimal_routes(orientation_set(name), metric, **kw)
        return c.count if c.all_smallest else 0
    name, size, seed, kw = spec
    return exact_paths(induced(name, size, seed), **kw)


def render(rows: list[dict], meta: dict) -> str:
    head = (
        "| case | exact | runs × samples | coverage of the 95% CI | relative bias | z | "
        "relative sd of one run |\n|---|---:|---:|---:|---:|---:|---:|\n"
    )
    for r in rows:  # rows written before the rounding guard above
        if r["relative_sd"] is not None and r["relative_sd"] < 1e-12:
            r["z"] = 0.0

    def pct(x, fmt):
        return "" if x is None else f"{100 * x:{fmt}}%"

    body = "".join(
        f"| {r['case']} | {r['exact']:,} | {r['runs']} × {r['samples']:,} | "
        f"{100 * r['coverage']:.1f}% ± {100 * r['coverage_se']:.1f} | "
        f"{pct(r['relative_bias'], '+.2f')} | {r['z']:+.2f} | {pct(r['relative_sd'], '.2f')} |\n"
        for r in rows
    )
    cov = [r["coverage"] for r in rows if (r["relative_sd"] or 0) >= 1e-12]
    tail = (
        f"\nPooled coverage over the {len(cov)} cases whose estimates vary: "
        f"{100 * np.mean(cov):.1f}% (nominal 95%). "
        f"Command: `{meta['command']}`; {meta['seconds']:.0f} s on {meta['workers']} processes "
        "(shared 2-core machine).\n"
    )
    return head + body + tail


def _quoted(argv) -> list[str]:
    """The arguments as the stored study quotes them: written where stored studies live, not to
    the scratch folder of the machine that ran it."""
    args = list(sys.argv[1:] if argv is None else argv)
    for k, a in enumerate(args):
        if a == "--out" and k + 1 < len(args):
            args[k + 1] = "bench/data"
        elif a.startswith("--out="):
            args[k] = "--out=bench/data"
    return args


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=200)
    ap.add_argument("--samples", type=int, default=2000)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--quick", action="store_true", help="first three cases only")
    ap.add_argument("--method", choices=("smc", "frontier"), default="smc")
    ap.add_argument("--population", type=int, default=None, help="per batch (frontier: states)")
    ap.add_argument("--out", type=Path, default=None)
    args = ap.parse_args(argv)
    t0 = time.time()
    todo = [("polytope", c) for c in CASES] + [("subgraph", g) for g in SUBGRAPHS]
    if args.quick:
        todo = todo[:3]
    rows = []
    with ProcessPoolExecutor(args.workers) as pool:
        for kind, spec in todo:
            truth = _truth(kind, spec)
            row = run_case(
                kind, spec, truth, args.runs, args.samples, pool, args.method, args.population
            )
            rows.append(row)
            print(json.dumps(row), file=sys.stderr, flush=True)
    meta = {
        "command": "python -m bench.study_estimate_coverage " + " ".join(_quoted(argv)),
        "seconds": time.time() - t0,
        "workers": args.workers,
        "method": args.method,
        "load_average_after": os.getloadavg()[0],
    }
    text = render(rows, meta)
    print(text)
    if args.out is not None:
        args.out.mkdir(parents=True, exist_ok=True)
        stem = "estimate_coverage" + ("" if args.method == "smc" else f"_{args.method}")
        (args.out / f"{stem}.json").write_text(
            json.dumps({"meta": meta, "rows": rows}, indent=2) + "\n"
        )
        (args.out / f"{stem}.md").write_text(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
