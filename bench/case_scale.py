"""Large sets: ``routesearch solve`` on 10^3..3*10^5 orientations, wall clock and peak memory.

each row runs the command line in a child process (the time limit is a wall-clock promise
counted from process start, so the child's whole life is timed) and reads its peak resident
memory from the operating system (``RUSAGE_CHILDREN``). LKH-3 alone is the baseline where its
input (a full matrix of N^2 numbers) fits; above that it is reported as not runnable.

``run(ctx)`` gives the default row (random 8,000 under a 3-s limit: the limit kept at a size
that used to take half a minute); ``python -m bench.case_scale --long`` adds Hopf r = 3 (36,864,
300 s), random 100,000 (600 s) and Hopf r = 4 (294,912, 1,800 s).
"""

from __future__ import annotations

import argparse
import re
import resource
import subprocess
import sys
import time

from bench.harness import row, side, skipped_side

__all__ = ["DEFAULT_ROWS", "LONG_ROWS", "measure_cli", "main", "run"]

#: (grid, time limit in s) of the default rows and of the long ones.
DEFAULT_ROWS = [("random:8000:1", 3)]
LONG_ROWS = [("hopf:3", 300), ("random:100000:1", 600), ("hopf:4", 1800)]


def measure_cli(grid: str, limit: float) -> dict:
    """``routesearch solve --grid GRID --time-limit LIMIT`` in a child: wall time, peak RSS
    (MiB), status, length, bound and relative gap as printed."""
    cmd = [sys.executable, "-m", "routesearch.cli", "solve", "--grid", grid]
    cmd += ["--time-limit", str(limit), "--quiet"]
    t0 = time.perf_counter()
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    out, err = proc.communicate()
    wall = time.perf_counter() - t0
    peak = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss

    def grab(name):
        m = re.search(rf"^{name}[^:\n]*: ([0-9.]+)", out, re.M)
        return float(m[1]) if m else float("nan")

    length, bound = grab("length"), grab("lower bound")
    status = re.search(r"^status: (\w+)", out, re.M)
    return {
        "seconds": wall,
        "peak_mib": peak / 1024.0,
        "status": status[1] if status else f"exit {proc.returncode}",
        "length": length,
        "bound": bound,
        "gap": (length - bound) / length if length == length and length > 0 else float("nan"),
        "exit": proc.returncode,
        "stderr": err.strip().splitlines()[-1:] if err.strip() else [],
    }


def rows_for(sets) -> list[dict]:
    rows = []
    for grid, limit in sets:
        r = measure_cli(grid, limit)
        ours = side(
            f"routesearch solve --grid {grid} --time-limit {limit}",
            median_s=r["seconds"],
            runs=1,
            short="routesearch",
            proved_optimal=r["status"] == "OPTIMAL",
            note=(
                f"{r['status']}, proved gap {100 * r['gap']:.3f}%, wall {r['seconds']:.1f} s for "
                f"a {limit} s limit, peak RSS {r['peak_mib']:.0f} MiB"
            ),
            peak_mib=r["peak_mib"],
            gap=r["gap"],
        )
        base = skipped_side(
            "LKH-3 alone (elkai)",
            "its input is a full matrix of N^2 numbers (no sparse input in elkai)",
            short="LKH-3",
        )
        rows.append(row("scale", f"shortest open route, {grid}, quotient metric", ours, base))
    return rows


def run(ctx) -> list[dict]:
    return rows_for(DEFAULT_ROWS + (LONG_ROWS if ctx.long else []))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--long", action="store_true", help="the big rows too")
    args = ap.parse_args(argv)
    for grid, limit in DEFAULT_ROWS + (LONG_ROWS if args.long else []):
        r = measure_cli(grid, limit)
        print(
            f"{grid:18s} limit {limit:5d} s: {r['status']}, gap {100 * r['gap']:.3f}%, wall "
            f"{r['seconds']:.1f} s, peak {r['peak_mib']:.0f} MiB {r['stderr']}",
            flush=True,
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
