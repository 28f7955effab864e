"""Shortest routes through sets shaped as measured ones are: clusters, curves, near-ties, mixtures.

For each family of :mod:`bench.families`, open and closed, in one run on the same arcs:

* routesearch's ``shortest_route`` under a 30-s limit, with its own local search as the first
  route (LKH-3 switched off, as in the default install);
* the textbook: LKH-3 (``elkai``, one run) for a start route, then the DFJ branch-and-cut in
  SCIP (:mod:`bench.dfj_scip`) on the complete graph, proving its optimum (SCIP's tolerances).

Reported per side: wall time to the proof (or to the limit), the proved gap, the length above
the best route either found, and the peak resident memory of the process that ran it (each
side runs in a forked child, so the figure is that child's peak: the parent's pages count only
where the child touches them). The machine is shared: read ratios within one run.

``run(ctx)`` gives the default rows for ``python -m bench`` (two families of 200); all
families with ``python -m bench.case_shapes --long``.
"""

from __future__ import annotations

import argparse
import math
import multiprocessing
import resource
import sys
import time

import numpy as np

from bench.families import FAMILIES, family
from bench.harness import row, side, skipped_side

__all__ = ["DEFAULT_ROWS", "compare", "main", "run"]

#: (family, closed) of the default rows.
DEFAULT_ROWS = [("clusters-10x20-3deg", True), ("clusters-10x20-3deg", False)]
#: routesearch's time limit (the target: proved within it).
OURS_LIMIT = 30.0
#: The textbook's time limit.
TEXTBOOK_LIMIT = 120.0


def _in_child(fn, *args):
    """``fn(*args)`` in a forked child; returns (its result, its peak RSS in MiB)."""
    ctx = multiprocessing.get_context("fork")
    parent, child = ctx.Pipe(duplex=False)

    def target():
        out = fn(*args)
        peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
        child.send((out, peak))
        child.close()

    proc = ctx.Process(target=target)
    proc.start()
    child.close()
    got = parent.recv()
    proc.join()
    return got


def _ours(q, closed, limit):
    import routesearch.search.solve.exact.primal as primal
    from routesearch.search.solve import shortest_route

    primal.lkh_available = lambda: False  # this child only: the default install's first route
    t0 = time.perf_counter()
    r = shortest_route(q, closed=closed, time_limit=limit)
    return {
        "seconds": time.perf_counter() - t0,
        "length": r.length,
        "proved": r.status == "OPTIMAL",
        "gap": r.gap / r.length if r.length else 0.0,
    }


def _textbook(q, closed, limit):
    from bench.dfj_scip import solve_dfj_scip
    from routesearch.core.metrics import angle_matrix
    from routesearch.search.solve.exact.costs import tour_costs
    from routesearch.search.solve.exact.primal import lkh_available, lkh_tour

    t0 = time.perf_counter()
    a = angle_matrix(q, "quotient")
    start = None
    if lkh_available():
        costs = tour_costs(n=len(q), closed=closed, start=None, end=None, angles=a)
        t = lkh_tour(costs, budget=limit / 4, runs=1)
        if t is not None:
            sp = costs.size - 1
            i = t.index(sp)
            t = t[i:] + t[:i]
            start = t if closed else t[1:]
    left = max(1.0, limit - (time.perf_counter() - t0))
    d = solve_dfj_scip(a, closed=closed, time_limit=left, tour=start)
    gap = (d["length"] - d["bound"]) / d["length"] if math.isfinite(d["length"]) else math.nan
    return {
        "seconds": time.perf_counter() - t0,
        "length": d["length"],
        "proved": d["proved"],
        "gap": max(gap, 0.0) if d["proved"] is False else 0.0,
        "lkh_start": start is not None,
    }


_WARM: list[bool] = []


def _warm_up() -> None:
    """Compile the solver's numba code once in this process (children inherit it), so that no
    row pays the one-off compilation (minutes on a loaded machine, cached on disk after)."""
    if _WARM:
        return
    import routesearch.search.solve.exact.primal as primal
    from routesearch.search.solve.exact import solve_exact
    from routesearch.search.solve.exact.costs import tour_costs
    from routesearch.search.solve.exact.lptour import greedy_tour

    q = family("clusters-10x20-3deg")[:60]
    saved = primal.lkh_available
    primal.lkh_available = lambda: False  # the local search is what must be compiled
    try:
        solve_exact(q, closed=True, time_limit=20)
    finally:
        primal.lkh_available = saved
    c = tour_costs(n=60, closed=False, start=None, end=None, q=q)
    greedy_tour(c, np.array([0]), np.array([1]), np.array([1.0]))
    _WARM.append(True)


def compare(name: str, closed: bool, *, ours_limit=OURS_LIMIT, textbook_limit=TEXTBOOK_LIMIT):
    """Both sides on one family; ``{side: {seconds, length, proved, gap, peak_mib}}``."""
    _warm_up()
    q = family(name)
    out = {}
    res, peak = _in_child(_ours, q, closed, ours_limit)
    out["routesearch"] = {**res, "peak_mib": peak}
    try:
        import pyscipopt  # noqa: F401
    except ImportError as exc:
        out["textbook"] = {"skipped": f"pyscipopt not importable ({exc})"}
    else:
        res, peak = _in_child(_textbook, q, closed, textbook_limit)
        out["textbook"] = {**res, "peak_mib": peak}
    lengths = [v["length"] for v in out.values() if math.isfinite(v.get("length", math.nan))]
    best = min(lengths)
    for v in out.values():
        if "length" in v:
            v["above_best"] = v["length"] / best - 1.0 if math.isfinite(v["length"]) else math.nan
    out["n"] = len(q)
    return out


def _note(v: dict) -> str:
    state = "proved optimal" if v["proved"] else f"not proved, gap {100 * v['gap']:.3f}%"
    return (
        f"{state}; {100 * v['above_best']:.4f}% above the best route found; "
        f"peak RSS {v['peak_mib']:.0f} MiB"
    )


def _side(name: str, short: str, v: dict, extra: str) -> dict:
    return side(
        name,
        median_s=v["seconds"],
        runs=1,
        short=short,
        proved_optimal=v["proved"],
        note=_note(v) + extra,
        length=v["length"],
        peak_mib=v["peak_mib"],
    )


def rows_for(sets, **limits) -> list[dict]:
    rows = []
    for name, closed in sets:
        res = compare(name, closed, **limits)
        kind = "closed tour" if closed else "open route"
        work = f"shortest {kind}, {name} ({res['n']} orientations), quotient metric"
        ours = _side(
            f"shortest_route(family({name!r}), closed={closed}, "
            f"time_limit={limits.get('ours_limit', OURS_LIMIT):g})",
            "routesearch",
            res["routesearch"],
            "",
        )
        t = res["textbook"]
        label = "textbook DFJ branch-and-cut (SCIP, LKH-3 start)"
        if "skipped" in t:
            base = skipped_side(label, t["skipped"], short=label)
        else:
            start = "" if t["lkh_start"] else "; no LKH-3 start (elkai missing)"
            base = _side(label, label, t, start)
        rows.append(row("shapes", work, ours, base))
    return rows


def run(ctx) -> list[dict]:
    """Harness rows: the default families (quick: one open row, short limits)."""
    if ctx.quick:
        return rows_for(DEFAULT_ROWS[1:], ours_limit=5.0, textbook_limit=5.0)
    if ctx.long:
        return rows_for([(name, closed) for name in FAMILIES for closed in (False, True)])
    # one row by default, the textbook at half its long limit (it proves none in either)
    return rows_for(DEFAULT_ROWS[1:], textbook_limit=TEXTBOOK_LIMIT / 2)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--long", action="store_true", help="every family, open and closed")
    ap.add_argument("--only", nargs="*", help="family names")
    args = ap.parse_args(argv)
    names = args.only or (list(FAMILIES) if args.long else [n for n, _ in DEFAULT_ROWS[:1]])
    for name in names:
        for closed in (False, True):
            res = compare(name, closed)
            line = f"{name:22s} {'closed' if closed else 'open  '} n={res['n']:4d}"
            for key in ("routesearch", "textbook"):
                v = res[key]
                if "skipped" in v:
                    continue
                state = "proved" if v["proved"] else f"gap {100 * v['gap']:.3f}%"
                line += (
                    f" | {key} {v['seconds']:6.1f} s {state} +{100 * v['above_best']:.4f}%"
                    f" {v['peak_mib']:.0f} MiB"
                )
            print(line, flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
