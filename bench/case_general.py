"""Shortest routes through general orientation sets: Haar-random sets and Hopf grids.

For each set, open and closed, routesearch's ``shortest_route`` against what a user would
otherwise run, each on the same arcs in the same process:

* LKH-3 alone (``elkai``, its default 10 runs): a heuristic, never a proof;
* the textbook DFJ branch-and-cut in SCIP (:mod:`bench.dfj_scip`), started from nothing;
* CP-SAT ``AddCircuit`` on the complete graph (``solve_complete_cpsat``);
* the OR-Tools routing solver with guided local search (``solve_routing_heuristic``);
* the previous solver, the level method (``shortest_route(..., method="levels")``).

Reported per side: time, length above the best route any side found, whether it proved
optimality, and routesearch's proved gap. The machine is shared (5 agents on 2 cores while
these were taken): timings are noisy, ratios within one run are what to read.

``run(ctx)`` gives the default rows for ``python -m bench``; the long rows (random 500 and 1000,
Hopf r = 1 and 2) run with ``python -m bench.case_general --long``.
"""

from __future__ import annotations

import argparse
import importlib.util
import math
import sys
import time

from bench.harness import row, side, skipped_side

__all__ = ["DEFAULT_SETS", "LONG_SETS", "compare", "main", "run"]

# Which primal heuristic routesearch itself used: LKH-3 when the optional elkai is installed
# (make bench installs it for the LKH baseline), else its own local search.
_FIRST_ROUTE = (
    "LKH-3 (elkai installed)"
    if importlib.util.find_spec("elkai") is not None
    else "the built-in local search (elkai not installed)"
)

#: (grid spec, closed) of the default rows.
DEFAULT_SETS = [
    ("random:50:1", False),
    ("random:100:1", False),
    ("random:100:1", True),
    ("random:200:1", False),
    ("hopf:0", False),
    ("hopf:0", True),
]
#: The long rows (minutes each).
LONG_SETS = [
    ("random:200:1", True),
    ("random:500:1", False),
    ("hopf:1", False),
    ("random:1000:1", False),
    ("hopf:2", False),
]


class _Skip(Exception):
    """A side not run on this set (the reason is the message)."""


def _limits(n: int, quick: bool) -> dict:
    if quick:
        return {"ours": 5, "dfj": 2, "cpsat": 1, "gls": 0.5, "levels": 2}
    if n <= 200:
        return {"ours": 60, "dfj": 30, "cpsat": 10, "gls": 2, "levels": 10}
    if n <= 1000:
        return {"ours": 300, "dfj": 120, "cpsat": 0, "gls": 30, "levels": 60}
    return {"ours": 300, "dfj": 0, "cpsat": 0, "gls": 0, "levels": 0}


def _timed(fn):
    t0 = time.perf_counter()
    out = fn()
    return out, time.perf_counter() - t0


def compare(spec: str, closed: bool, *, quick: bool = False) -> dict:
    """Every method on one set; returns ``{method: {length, seconds, proved, gap, note}}``."""
    from bench.solver_baselines import solve_complete_cpsat, solve_routing_heuristic
    from routesearch.core.grids import grid_set
    from routesearch.core.metrics import angle_matrix
    from routesearch.search.solve import shortest_route
    from routesearch.search.solve.exact.costs import tour_costs
    from routesearch.search.solve.exact.primal import lkh_available, lkh_tour

    oset = grid_set(spec)
    q = oset.quaternions
    n = len(q)
    lim = _limits(n, quick)
    out: dict[str, dict] = {}
    r, s = _timed(lambda: shortest_route(oset, closed=closed, time_limit=lim["ours"]))
    out["routesearch"] = {
        "length": r.length,
        "seconds": s,
        "proved": r.status == "OPTIMAL",
        "gap": r.gap / r.length if r.length else 0.0,
        "note": f"{r.status}, time limit {lim['ours']} s, first route from {_FIRST_ROUTE}",
    }
    a = angle_matrix(q, "quotient")
    if lkh_available():
        costs = tour_costs(n=n, closed=closed, start=None, end=None, angles=a)
        # the same wall-clock budget as routesearch's time limit
        t, s = _timed(lambda: lkh_tour(costs, budget=lim["ours"], runs=10))
        length = costs.tour_length(t) if t is not None else math.nan
        note = f"10 runs within {lim['ours']} s" + ("" if t is not None else ": no tour in time")
        out["lkh"] = {"length": length, "seconds": s, "proved": False, "note": note}
    try:
        from bench.dfj_scip import solve_dfj_scip

        if not lim["dfj"]:
            raise _Skip(f"the complete-graph model of {n} orientations is too large")
        d, s = _timed(lambda: solve_dfj_scip(a, closed=closed, time_limit=lim["dfj"]))
        out["dfj_scip"] = {
            "length": d["length"],
            "seconds": s,
            "proved": d["proved"],
            "note": f"SCIP {d['status']}, limit {lim['dfj']} s",
        }
    except ImportError as exc:
        out["dfj_scip"] = {"skipped": f"pyscipopt not importable ({exc})"}
    except _Skip as exc:
        out["dfj_scip"] = {"skipped": str(exc)}
    if lim["cpsat"]:
        b, s = _timed(lambda: solve_complete_cpsat(oset, "quotient", lim["cpsat"], closed=closed))
        out["cpsat"] = {"length": b.length, "seconds": s, "proved": b.proved, "note": b.status}
    else:
        out["cpsat"] = {"skipped": f"the complete-graph model of {n} orientations is too large"}
    if lim["gls"]:
        b, s = _timed(lambda: solve_routing_heuristic(oset, "quotient", lim["gls"], closed=closed))
        out["gls"] = {"length": b.length, "seconds": s, "proved": False, "note": f"{lim['gls']} s"}
    else:
        out["gls"] = {"skipped": f"a dense cost callback of {n} orientations"}
    if lim["levels"]:
        b, s = _timed(
            lambda: shortest_route(oset, closed=closed, time_limit=lim["levels"], method="levels")
        )
        out["levels"] = {
            "length": b.length,
            "seconds": s,
            "proved": b.status == "OPTIMAL",
            "note": f"{b.status}, limit {lim['levels']} s",
        }
    else:
        out["levels"] = {"skipped": f"the level method's dense model of {n} orientations"}
    best = min(v["length"] for v in out.values() if math.isfinite(v.get("length", math.nan)))
    for v in out.values():
        if "length" in v:
            v["above_best"] = v["length"] / best - 1.0 if math.isfinite(v["length"]) else math.nan
    return out


NAMES = {
    "lkh": "LKH-3 alone (elkai, 10 runs)",
    "dfj_scip": "textbook DFJ branch-and-cut (SCIP)",
    "cpsat": "CP-SAT complete graph",
    "gls": "OR-Tools routing GLS",
    "levels": "previous solver (level method)",
}


def run(ctx) -> list[dict]:
    """Harness rows: routesearch against each baseline on the default sets."""
    rows = []
    if ctx.quick:
        sets = DEFAULT_SETS[:1]
    else:  # the default run keeps to ten minutes; the rest are long rows
        sets = DEFAULT_SETS + LONG_SETS if ctx.long else DEFAULT_SETS[:3]
    for spec, closed in sets:
        kind = "closed tour" if closed else "open route"
        work = f"shortest {kind}, {spec}, quotient metric"
        res = compare(spec, closed, quick=ctx.quick)
        o = res["routesearch"]
        ours = side(
            f"shortest_route(grid_set({spec!r}), closed={closed}); CLI: routesearch solve "
            f"--grid {spec}" + (" --closed" if closed else ""),
            median_s=o["seconds"],
            runs=1,
            short="routesearch",
            proved_optimal=o["proved"],
            note=f"{o['note']}, length {o['length']:.9f} rad, proved gap {o['gap']:.2e}",
            length=o["length"],
        )
        for key, name in NAMES.items():
            b = res.get(key)
            if b is None or "skipped" in b:
                base = skipped_side(name, (b or {}).get("skipped", "not installed"), short=name)
            else:
                base = side(
                    name,
                    median_s=b["seconds"],
                    runs=1,
                    short=name,
                    proved_optimal=b["proved"],
                    note=f"{b['note']}; "
                    + (
                        f"{100 * b['above_best']:.3f}% above the best route found"
                        if math.isfinite(b["length"])
                        else "no route"
                    ),
                    length=b["length"],
                )
            rows.append(row("general", work, ours, base))
        ctx.log(f"  general {spec} closed={closed}: ours {o['seconds']:.3g} s ({o['note']})")
    return rows


def _table(results) -> str:
    cols = ["routesearch", *NAMES]
    head = (
        "| set | n | kind | "
        + " | ".join("routesearch" if c == "routesearch" else NAMES[c] for c in cols)
        + " |"
    )
    lines = [head, "|" + " --- |" * (len(cols) + 3)]
    for (spec, closed, n), res in results:
        cells = []
        for c in cols:
            v = res.get(c, {})
            if "skipped" in v or not v:
                cells.append("—")
                continue
            proof = "proved" if v["proved"] else "not proved"
            extra = f", gap {100 * v['gap']:.3f}%" if c == "routesearch" and not v["proved"] else ""
            if not math.isfinite(v["length"]):
                cells.append(f"{v['seconds']:.2f} s, no route")
                continue
            cells.append(f"{v['seconds']:.2f} s, +{100 * v['above_best']:.3f}%, {proof}{extra}")
        kind = "closed" if closed else "open"
        lines.append(f"| {spec} | {n} | {kind} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def main(argv=None) -> int:
    """``python -m bench.case_general [--long] [--quick]``: print a markdown table."""
    from routesearch.core.grids import grid_orientations

    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--long", action="store_true", help="the long rows (tens of minutes)")
    p.add_argument("--quick", action="store_true", help="tiny limits (a smoke test)")
    p.add_argument("--only", nargs="*", help="grid specs to run (default: all of the table)")
    args = p.parse_args(argv)
    sets = LONG_SETS if args.long else DEFAULT_SETS
    if args.only:
        sets = [s for s in sets if s[0] in args.only]
    results = []
    for spec, closed in sets:
        res = compare(spec, closed, quick=args.quick)
        results.append(((spec, closed, len(grid_orientations(spec))), res))
        print(f"done {spec} closed={closed}", file=sys.stderr, flush=True)
        print(_table(results[-1:]), file=sys.stderr, flush=True)
    print(_table(results))
    return 0


if __name__ == "__main__":
    sys.exit(main())
