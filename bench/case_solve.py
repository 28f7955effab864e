"""Shortest route through each polytope's orientations (quotient metric, free ends).

routesearch's ``shortest_route`` (distance levels, certificate or CP-SAT proof) against two
baselines a user would try first, both from :mod:`routesearch.search.solve`, with one worker:

* ``solve_complete_cpsat``: CP-SAT ``AddCircuit`` on the complete graph with integer costs, under a
  time limit (60 s for the 120-cell, 10 s elsewhere). ``proved`` = CP-SAT said OPTIMAL.
* ``solve_routing_heuristic``: the OR-Tools routing solver with guided local search. It runs until
  its time limit by design and never proves anything; its time is the limit we gave it.
"""

from __future__ import annotations

import math

from bench.harness import measure, row, side

__all__ = ["CPSAT_LIMIT", "ROUTING_LIMIT", "run"]

POLYTOPES = ("16-cell", "tesseract", "24-cell", "600-cell", "120-cell")
#: Seconds for plain CP-SAT on the complete graph (it is the 120-cell that cannot be proved).
CPSAT_LIMIT = {"16-cell": 10, "tesseract": 10, "24-cell": 10, "600-cell": 10, "120-cell": 20}
#: Seconds for the routing heuristic, which always uses all of them.
ROUTING_LIMIT = {"16-cell": 1, "tesseract": 1, "24-cell": 1, "600-cell": 2, "120-cell": 5}


def _quality(length: float, best: float) -> str:
    if not math.isfinite(length):
        return "found no route"
    if abs(length - best) <= 1e-7:
        return f"length {length:.6f} rad (= routesearch's optimum)"
    return f"length {length:.6f} rad ({100 * (length / best - 1):.2f}% above routesearch's optimum)"


def run(ctx) -> list[dict]:
    from bench.solver_baselines import solve_complete_cpsat, solve_routing_heuristic
    from routesearch import orientation_set, shortest_route

    polytopes = POLYTOPES[:3] if ctx.quick else POLYTOPES
    rows = []
    sc = {
        "polytopes": [],
        "orientations": [],
        "routesearch_s": [],
        "cpsat_complete_s": [],
        "routing_s": [],
        "cpsat_proved": [],
    }
    shortest_route("16-cell")  # import OR-Tools once, outside any timing
    for p in polytopes:
        n = len(orientation_set(p))
        work = f"shortest route, {p} ({n} orientations), quotient metric, free ends"
        t = measure(lambda p=p: shortest_route(p, "quotient"), runs=5, max_seconds=30)
        res = t.result
        ours = side(
            f'shortest_route("{p}"); CLI: routesearch solve --polytope {p}',
            t,
            short="solve",
            proved_optimal=res.status == "OPTIMAL",
            note=f"{res.status}, length {res.length:.6f} rad; proof: {res.proof}",
            length=res.length,
            status=res.status,
        )
        limit = 1 if ctx.quick else CPSAT_LIMIT[p]
        tc = measure(
            lambda p=p, lim=limit: solve_complete_cpsat(p, "quotient", lim, workers=1),
            runs=5,
            max_seconds=min(20, 2 * limit),
        )
        b = tc.result
        cp = side(
            f'solve_complete_cpsat("{p}", time_limit={limit}, workers=1)',
            tc,
            short=f"CP-SAT complete graph ({limit} s limit)",
            proved_optimal=bool(b.proved),
            note=(
                f"CP-SAT {b.status} within {limit} s; {_quality(b.length, res.length)}"
                + ("" if b.proved else f"; lower bound {b.lower_bound:.6f} rad")
            ),
            length=b.length,
            status=b.status,
            time_limit_s=limit,
            timed_out=not b.proved,
        )
        rows.append(row("solve", work, ours, cp))
        rlimit = 0.2 if ctx.quick else ROUTING_LIMIT[p]
        tr = measure(
            lambda p=p, lim=rlimit: solve_routing_heuristic(p, "quotient", lim),
            runs=3,
            max_seconds=4,
        )
        br = tr.result
        rt = side(
            f'solve_routing_heuristic("{p}", time_limit={rlimit})',
            tr,
            short=f"OR-Tools routing GLS ({rlimit} s limit)",
            proved_optimal=False,
            note=f"heuristic (guided local search runs to its {rlimit} s limit by design); "
            + _quality(br.length, res.length),
            length=br.length,
            time_limit_s=rlimit,
        )
        rows.append(row("solve", work, ours, rt))
        sc["polytopes"].append(p)
        sc["orientations"].append(n)
        sc["routesearch_s"].append(t.median)
        sc["cpsat_complete_s"].append(tc.median)
        sc["routing_s"].append(tr.median)
        sc["cpsat_proved"].append(bool(b.proved))
        ctx.log(f"  solve {p}: ours {t.median:.3g} s, cp-sat {tc.median:.3g} s ({b.status})")
    ctx.scaling["solve"] = sc
    return rows
