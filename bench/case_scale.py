"""Large sets: ``routesearch solve`` on 10^3..3*10^5 orientations, wall clock and peak memory.

each row runs the command line in a child process (the time limit is a wall-clock promise
counted from process start, so the child's whole life is timed) and reads that child's peak
resident memory from the operating system (``wait4`` in a small parent of its own: neither the
largest of all children so far nor the size of the bench process it was started from). LKH-3
alone is the baseline where its input (a full matrix of N^2 numbers) fits; above that it is
reported as not runnable.

``run(ctx)`` gives the default row (random 8,000 under a 3-s limit: the limit kept at a size
that used to take half a minute) and a sweep of random sets of 4,000..32,000 under limits in
proportion to the size, whose wall times and peaks go to the scaling figure (log-log, fitted
slopes); ``python -m bench.case_scale --long`` adds Hopf r = 3 (36,864, 300 s), random 100,000
(600 s) and Hopf r = 4 (294,912, 1,800 s). ``python -m bench.case_scale --primal GRID
--seconds S`` compares the first route alone: the built-in iterated local search for S seconds
against LKH-3 (elkai) on the full matrix, each in a child, with their lengths, times and peaks.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import subprocess
import sys
import time

from bench.harness import row, side, skipped_side

__all__ = [
    "DEFAULT_ROWS",
    "LONG_ROWS",
    "SWEEP_ROWS",
    "cli_side",
    "main",
    "measure_cli",
    "primal",
    "result_line",
    "run",
]

#: (grid, time limit in s) of the default rows, of the sweep and of the long ones.
DEFAULT_ROWS = [("random:8000:1", 3)]
SWEEP_ROWS = [("random:4000:1", 1.5), ("random:16000:1", 6), ("random:32000:1", 12)]
LONG_ROWS = [("hopf:3", 300), ("random:100000:1", 600), ("hopf:4", 1800)]
#: Largest set handed to LKH-3 as a full matrix by ``--primal`` (10^8 numbers, 2.4 GB peak).
LKH_FULL_MAX = 12_000


#: Runs its arguments as a command in a grandchild and writes the grandchild's own peak RSS
#: (KiB) to file descriptor ``argv[1]``. Linux counts into a child's peak the resident memory of
#: the process it was forked from (when it calls exec), so a child forked from a large bench
#: process would report that process's size; one forked from this small one does not.
_WRAP = """
import os, sys
fd, cmd = int(sys.argv[1]), sys.argv[2:]
pid = os.fork()
if pid == 0:
    os.close(fd)
    os.execvp(cmd[0], cmd)
_, status, usage = os.wait4(pid, 0)
os.write(fd, str(usage.ru_maxrss).encode())
sys.exit(os.waitstatus_to_exitcode(status))
"""


def _child(cmd: list[str]) -> tuple[str, str, int, float, float]:
    """Run ``cmd``; its stdout, stderr, exit status, wall seconds and own peak RSS (MiB)."""
    read, write = os.pipe()
    t0 = time.perf_counter()
    try:
        proc = subprocess.Popen(
            [sys.executable, "-c", _WRAP, str(write), *cmd],
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
            pass_fds=(write,),
        )
        os.close(write)
        write = -1
        out, err = proc.communicate()
        wall = time.perf_counter() - t0
        with os.fdopen(read, "rb") as fh:
            read = -1
            kib = fh.read().decode() or "nan"
    finally:
        for fd in (read, write):
            if fd >= 0:
                os.close(fd)
    return out, err, proc.returncode, wall, float(kib) / 1024.0


def measure_cli(grid: str, limit: float, extra: tuple[str, ...] = ()) -> dict:
    """``routesearch solve --grid GRID --time-limit LIMIT [EXTRA]`` in a child: wall time, peak
    RSS (MiB), status, length, bound and relative gap as printed."""
    cmd = [sys.executable, "-m", "routesearch.cli", "solve", "--grid", grid, *extra]
    out, err, code, wall, peak = _child([*cmd, "--time-limit", str(limit), "--quiet"])

    def grab(name):
        m = re.search(rf"^{name}[^:\n]*: ([0-9.]+)", out, re.M)
        return float(m[1]) if m else float("nan")

    length, bound = grab("length"), grab("lower bound")
    status = re.search(r"^status: (\w+)", out, re.M)
    return {
        "orientations": _size(grid),
        "seconds": wall,
        "peak_mib": peak,
        "status": status[1] if status else f"exit {code}",
        "length": length,
        "bound": bound,
        "gap": (length - bound) / length if length == length and length > 0 else float("nan"),
        "exit": code,
        "stderr": err.strip().splitlines()[-1:] if err.strip() else [],
    }


def _size(grid: str) -> int:
    from routesearch.core.grids import grid_orientations

    return len(grid_orientations(grid))


def cli_side(name: str, short: str, limit: float, r: dict) -> dict:
    """The side of a row for one :func:`measure_cli` result ``r`` under ``limit``."""
    return side(
        name,
        median_s=r["seconds"],
        runs=1,
        short=short,
        proved_optimal=r["status"] == "OPTIMAL",
        note=(
            f"{r['status']}, proved gap {100 * r['gap']:.3f}%, wall {r['seconds']:.1f} s for "
            f"a {limit} s limit, peak RSS {r['peak_mib']:.0f} MiB"
        ),
        peak_mib=r["peak_mib"],
        gap=r["gap"],
    )


def result_line(r: dict) -> str:
    """One :func:`measure_cli` result as the command-line listing prints it."""
    return (
        f"{r['status']}, gap {100 * r['gap']:.3f}%, wall {r['seconds']:.1f} s, peak "
        f"{r['peak_mib']:.0f} MiB {r['stderr']}"
    )


def _row(grid: str, limit: float, r: dict) -> dict:
    name = f"routesearch solve --grid {grid} --time-limit {limit}"
    ours = cli_side(name, "routesearch", limit, r)
    base = skipped_side(
        "LKH-3 alone (elkai)",
        "its input is a full matrix of N^2 numbers (no sparse input in elkai)",
        short="LKH-3",
    )
    return row("scale", f"shortest open route, {grid}, quotient metric", ours, base)


def rows_for(sets, scaling: dict | None = None) -> list[dict]:
    """The rows of ``sets``; their sizes, wall times, limits and peaks into ``scaling``."""
    rows = []
    for grid, limit in sets:
        r = measure_cli(grid, limit)
        rows.append(_row(grid, limit, r))
        if scaling is not None:
            for key, value in (
                ("grids", grid),
                ("orientations", r["orientations"]),
                ("seconds", r["seconds"]),
                ("limit_s", limit),
                ("peak_mib", r["peak_mib"]),
            ):
                scaling.setdefault(key, []).append(value)
    return rows


def run(ctx) -> list[dict]:
    sets = DEFAULT_ROWS + ([] if ctx.quick else SWEEP_ROWS) + (LONG_ROWS if ctx.long else [])
    scaling: dict = {}
    rows = rows_for(sorted(sets, key=lambda s: _size(s[0])), scaling)
    ctx.scaling["scale"] = scaling
    return rows


# --- the first route alone: the iterated local search against LKH-3 ------------------------


#: Integer units per radian of the matrix handed to LKH-3 (lengths are summed again in floats).
LKH_UNITS = 1_000_000


def _full_matrix(costs) -> str:
    """The TSPLIB text of the open route's tour problem (the dummy node last, 0 to every
    orientation), as a FULL_MATRIX: the only explicit format elkai's LKH-3 reads."""
    import numpy as np

    m = costs.size - 1
    lines = []
    for i0 in range(0, m, 256):
        block = np.round(costs.rows(np.arange(i0, min(m, i0 + 256))) * LKH_UNITS).astype(np.int64)
        block[np.arange(len(block)), np.arange(i0, i0 + len(block))] = 0
        lines += [" ".join(map(str, r)) + " 0" for r in block.tolist()]
    lines.append(" ".join(["0"] * (m + 1)))
    head = (
        f"TYPE : TSP\nDIMENSION : {costs.size}\nEDGE_WEIGHT_TYPE : EXPLICIT\n"
        "EDGE_WEIGHT_FORMAT : FULL_MATRIX\nEDGE_WEIGHT_SECTION\n"
    )
    return head + "\n".join(lines) + "\nEOF\n"


def _primal_child(kind: str, grid: str, seconds: float, seed: int) -> dict:
    """In a child: a first route of ``grid`` (open, quotient metric) by ``kind``, "ils" (from
    the greedy route, ``seconds`` of kicks) or "lkh" (LKH-3 on the full matrix, its TIME_LIMIT
    ``seconds``); its length and the seconds it took."""
    import numpy as np

    from routesearch.core.grids import grid_orientations
    from routesearch.search.solve.exact.costs import tour_costs

    q = grid_orientations(grid)
    c = tour_costs(n=len(q), closed=False, start=None, end=None, q=q)
    t0 = time.perf_counter()
    if kind == "ils":
        from routesearch.search.solve.exact.ils import ils_tour, neighbour_lists
        from routesearch.search.solve.exact.primal import start_tour

        nbr = neighbour_lists(c)
        first = start_tour(c, nbr)
        tour, kicks = ils_tour(c, first, kicks=10**12, deadline=t0 + seconds, seed=seed, nbr=nbr)
        what = f"{kicks} kicks"
    else:
        import elkai

        problem = _full_matrix(c)
        params = (
            f"PROBLEM_FILE = :stdin:\nRUNS = 1\nSEED = {seed + 1}\nINITIAL_PERIOD = 100\n"
            f"TIME_LIMIT = {seconds}\nTRACE_LEVEL = 0\n"
        )
        tour = [x - 1 for x in elkai._elkai.solve_problem(params, problem)]
        what = f"arcs in units of 1/{LKH_UNITS} rad"
    assert sorted(tour) == list(range(c.size))
    return {
        "kind": kind,
        "length": c.tour_length(np.asarray(tour)),
        "seconds": time.perf_counter() - t0,
        "what": what,
    }


def primal(grid: str, seconds: float, seed: int = 0, kinds=("ils", "lkh")) -> list[dict]:
    """The first route of ``grid`` by each of ``kinds`` (see :func:`_primal_child`), each in a
    child process: its length, wall time and peak RSS."""
    out = []
    for kind in kinds:
        if kind == "lkh" and _size(grid) > LKH_FULL_MAX:
            out.append({"kind": kind, "skipped": f"more than {LKH_FULL_MAX} orientations"})
            continue
        cmd = [sys.executable, "-m", "bench.case_scale", "--child", kind, grid, str(seconds)]
        text, err, code, wall, peak = _child([*cmd, str(seed)])
        if code != 0:
            out.append({"kind": kind, "failed": err.strip().splitlines()[-1:]})
            continue
        out.append({**json.loads(text.strip().splitlines()[-1]), "wall_s": wall, "peak_mib": peak})
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--long", action="store_true", help="the big rows too")
    ap.add_argument("--primal", metavar="GRID", help="first route alone: ILS against LKH-3")
    ap.add_argument("--seconds", type=float, default=60.0, help="time of each --primal side")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--kinds", default="ils,lkh", help="sides of --primal (ils, lkh)")
    ap.add_argument("--child", nargs=4, help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.child:
        kind, grid, seconds, seed = args.child
        print(json.dumps(_primal_child(kind, grid, float(seconds), int(seed))))
        return 0
    if args.primal:
        for r in primal(args.primal, args.seconds, args.seed, args.kinds.split(",")):
            print(json.dumps(r), flush=True)
        return 0
    sets = DEFAULT_ROWS + SWEEP_ROWS + (LONG_ROWS if args.long else [])
    for grid, limit in sorted(sets, key=lambda s: _size(s[0])):
        print(f"{grid:18s} limit {limit:6g} s: {result_line(measure_cli(grid, limit))}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
