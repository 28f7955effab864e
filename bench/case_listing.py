"""Listing every optimal route of the 24-cell quotient (free ends, directed) to a file.

routesearch: ``write_optimal_routes(..., fmt="jsonl")`` (= ``routesearch enumerate --polytope
24-cell -o routes.jsonl``), run in full. Baselines, writing the same one-JSON-array-per-line format:

* ``networkx.all_simple_paths`` on the smallest-level subgraph (:mod:`baselines`),
* CP-SAT ``AddCircuit`` + ``enumerate_all_solutions`` with one worker.

Neither baseline can list millions of routes within this benchmark's budget: each runs for a fixed
time, and its rate (routes written per second) is **extrapolated** to the full count. Files go to a
scratch folder and are deleted after each run.

The scaling panel times routesearch with ``limit=N`` for growing N, and the baselines' own
``(routes, seconds)`` checkpoints from their timed runs.
"""

from __future__ import annotations

import os
import subprocess
import sys
import time

from bench.baselines import cpsat_enumerate_paths, nx_hamiltonian_paths, smallest_level_subgraph
from bench.harness import measure, row, side, skipped_side
from routesearch import orientation_set

__all__ = ["run"]


def _cli_once(path, limit) -> str:
    """Time the command itself once, end to end (Python start-up and imports included)."""
    cmd = [sys.executable, "-m", "routesearch.cli", "enumerate", "--polytope", "24-cell"]
    cmd += ["-o", str(path), "--quiet", "--force"]
    if limit is not None:
        cmd += ["--limit", str(limit)]
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, capture_output=True, text=True)
    dt = time.perf_counter() - t0
    if path.exists():
        os.unlink(path)
    shown = " ".join(["routesearch"] + cmd[3:]).replace(str(path), path.name)
    if proc.returncode != 0:
        err = (proc.stderr.strip().splitlines() or ["no message"])[-1]
        return f"the CLI `{shown}` failed (exit {proc.returncode}: {err})"
    return f"the CLI `{shown}` took {dt:.2f} s end to end (one run, start-up included)"


def run(ctx) -> list[dict]:
    oset = orientation_set("24-cell")
    work = "list every optimal route of the 24-cell quotient (free ends, directed) to a .jsonl file"
    path = ctx.tmpdir / "routes.jsonl"
    limit = 200_000 if ctx.quick else None
    base_limit = 1.0 if ctx.quick else 10.0

    def clean():
        if path.exists():
            os.unlink(path)

    try:
        from routesearch.io.listing_files import write_optimal_routes
        from routesearch.search.counting import count_optimal_routes
        from routesearch.search.problem import RouteProblem
    except ImportError as exc:
        ours = skipped_side("write_optimal_routes", f"not importable ({exc})")
        total = None
    else:
        total = count_optimal_routes(RouteProblem(oset)).count
        target = total if limit is None else min(limit, total)

        def listing(n=limit):
            clean()
            return write_optimal_routes(
                RouteProblem(oset), path, fmt="jsonl", limit=n, progress=False, force=True
            )

        t = measure(listing, runs=3, max_seconds=40)  # a few seconds a run, 0.44 GB each
        res = t.result
        size = res.bytes
        clean()
        cli_note = _cli_once(path, limit)
        ours = side(
            'write_optimal_routes(RouteProblem("24-cell"), path, fmt="jsonl")'
            "; CLI: routesearch enumerate --polytope 24-cell -o routes.jsonl",
            t,
            short="enumerate -o routes.jsonl",
            proved_optimal="exact (every optimal route, by the subset programme)",
            note=(
                f"{res.written:,} routes, {size / 1e6:.0f} MB"
                + ("" if limit is None else f" (QUICK: limit {limit:,})")
                + f"; {cli_note}"
            ),
            routes=res.written,
            bytes=size,
        )
        # scaling: time against routes listed
        sizes = [1_000, 10_000, 100_000] if ctx.quick else [1_000, 10_000, 100_000, 1_000_000]
        sc_t = []
        for n in sizes:
            sc_t.append(measure(lambda n=n: listing(n), runs=3 if n <= 100_000 else 1).median)
        clean()
        ctx.scaling["listing"] = {
            "routes": sizes + [res.written],
            "routesearch_s": sc_t + [t.median],
        }

    rows = []
    h = smallest_level_subgraph("24-cell", "quotient")
    for key, short, name, fn in (
        (
            "networkx",
            "networkx.all_simple_paths",
            "networkx.all_simple_paths on the smallest-level subgraph, 12-node paths → .jsonl",
            lambda sink: nx_hamiltonian_paths(
                h, deadline=time.perf_counter() + base_limit, sink=sink
            ),
        ),
        (
            "cpsat",
            "CP-SAT enumerate_all_solutions",
            "CP-SAT add_circuit + enumerate_all_solutions (num_workers=1), each solution → .jsonl",
            lambda sink: cpsat_enumerate_paths(h, time_limit=base_limit, sink=sink),
        ),
    ):
        clean()
        with open(path, "w", encoding="utf-8") as fh:
            r = fn(fh)
        clean()
        rate = r["found"] / r["seconds"]
        ctx.scaling.setdefault("listing", {})[key] = {
            "routes": [c[0] for c in r["checkpoints"]] + [r["found"]],
            "seconds": [c[1] for c in r["checkpoints"]] + [r["seconds"]],
        }
        if r["completed"]:
            base = side(
                name,
                short=short,
                median_s=r["seconds"],
                runs=1,
                proved_optimal="exact (complete)",
                note=f"completed: {r['found']:,} routes",
            )
        elif total is None:
            base = skipped_side(
                name,
                short=short,
                reason=f"no full count to extrapolate to ({r['found']:,} in {r['seconds']:.1f} s)",
            )
        else:
            base = side(
                name,
                short=short,
                median_s=target / rate,
                runs=1,
                proved_optimal="would be exact; extrapolated",
                extrapolated=True,
                note=(
                    f"EXTRAPOLATED: stopped at its {base_limit:g} s limit after writing "
                    f"{r['found']:,} routes ({rate:,.0f} routes/s); time = {target:,} / rate"
                ),
                routes_per_second=rate,
                found_before_limit=r["found"],
            )
        rows.append(row("listing", work, ours, base))
    return rows
