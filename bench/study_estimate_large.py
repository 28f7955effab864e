"""The 600-cell and 120-cell route counts with their intervals (a long study the report quotes).

Usage::

    .venv/bin/python -m bench.study_estimate_large --workers 2 \\
        --out bench/data/estimate_large.json

Runs, each with seed 2024 (the commands are recorded in the output):

* 600-cell quotient, free ends: ``--samples-600`` particles (default 200,000);
* 600-cell quotient, start at label 1: the same budget;
* 120-cell quotient, free ends: ``--time-limit-120`` seconds (default 600) with populations of
  ``--population-120`` particles (or, with ``--store-120 JSON COMMAND``, the row of a
  ``routesearch estimate ... --json`` run stored with its command).

Timings depend on the machine and its load (this one is shared by several jobs), the estimates
for a fixed seed and sample count do not.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path
from types import SimpleNamespace

from bench.harness import write_study
from routesearch import orientation_set
from routesearch.search.estimate import estimate_route_count

__all__ = ["main"]

SEED = 2024


def _row(label: str, command: str, r) -> dict:
    d = r.to_dict()
    keep = [
        "name",
        "estimate",
        "ci_low",
        "ci_high",
        "confidence",
        "std_error",
        "relative_half_width",
        "log10_estimate",
        "batches",
        "population",
        "samples",
        "ess",
        "batches_positive",
        "exists",
        "seconds",
        "samples_per_second",
        "workers",
        "time_limited",
        "seed",
        "method",
        "symmetry",
    ]
    return {"case": label, "command": command, **{k: d[k] for k in keep}}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--samples-600", type=int, default=200_000)
    ap.add_argument("--time-limit-120", type=float, default=600.0)
    ap.add_argument("--population-120", type=int, default=1000)
    ap.add_argument("--skip-120", action="store_true")
    ap.add_argument("--skip-600", action="store_true")
    ap.add_argument("--method", default="smc", help="estimator of the 120-cell row")
    ap.add_argument("--no-symmetry", action="store_true", help="frontier: free ends only")
    ap.add_argument(
        "--store-120",
        nargs=2,
        metavar=("JSON", "COMMAND"),
        default=None,
        help="take the 120-cell row from the --json output of COMMAND (a routesearch "
        "estimate run) instead of running it",
    )
    ap.add_argument("--out", type=Path, default=None)
    args = ap.parse_args(argv)
    load0 = os.getloadavg()[0]
    rows = []
    s600 = orientation_set("600-cell")
    cases = [] if args.skip_600 else [("600-cell quotient, free ends", {}),
                                      ("600-cell quotient, start 1", {"start": 1})]  # fmt: skip
    for label, kw in cases:
        r = estimate_route_count(
            s600, samples=args.samples_600, seed=SEED, workers=args.workers, **kw
        )
        extra = " --start 1" if kw else ""
        cmd = (
            f"routesearch estimate -p 600-cell --samples {args.samples_600} --seed {SEED} "
            f"--workers {args.workers}{extra}"
        )
        rows.append(_row(label, cmd, r))
        rows[-1]["load_average_after"] = os.getloadavg()[0]
        print(json.dumps(rows[-1]), file=sys.stderr, flush=True)
    if args.store_120 is not None:
        path, cmd = args.store_120
        d = json.loads(Path(path).read_text())
        rows.append(_row("120-cell quotient, free ends", cmd, SimpleNamespace(to_dict=lambda: d)))
        rows[-1]["batch_log10"] = d["batch_log10"]
    elif not args.skip_120:
        r = estimate_route_count(
            orientation_set("120-cell"),
            time_limit=args.time_limit_120,
            population=args.population_120,
            seed=SEED,
            workers=args.workers,
            method=args.method,
            use_symmetry=not args.no_symmetry,
        )
        cmd = (
            f"routesearch estimate -p 120-cell --time-limit {args.time_limit_120:g} "
            f"--population {args.population_120} --seed {SEED} --workers {args.workers} "
            f"--method {args.method}" + (" --no-symmetry" if args.no_symmetry else "")
        )
        rows.append(_row("120-cell quotient, free ends", cmd, r))
        rows[-1]["batch_log10"] = r.batch_log10
        rows[-1]["load_average_after"] = os.getloadavg()[0]
        print(json.dumps(rows[-1]), file=sys.stderr, flush=True)
    out = {"generated": time.strftime("%Y-%m-%d"), "load_average_before": load0, "rows": rows}
    write_study(args.out, out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
