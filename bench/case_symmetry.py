"""Routes under a crystal symmetry: routesearch against orix's distances routed by LKH-3.

What a texture analyst would otherwise do: orix's ``Orientation.angle_with_outer`` (the
symmetry-reduced distances, orix's numba kernel) and a plain TSP solver on that matrix, LKH-3
(``elkai``, the same wall-clock budget as routesearch's time limit; 10 runs up to 100
orientations, one run above: one run of LKH took 13-19 s on the 265-orientation sample here,
whose many equal distances slow it). routesearch solves
``RouteProblem(active quaternions, symmetry="432")`` and proves what it can. Both sides get the
same orientations: orix's passive data, conjugated for routesearch (its active convention).

A second kind of row times the distance levels a solve builds first (inside its time limit):
``RouteProblem(q, symmetry="432").levels`` (the misorientation table and its levels) against
the same set's ``RouteProblem(q).levels`` without symmetry, in one run, so that the ratio says
what the symmetry costs (1,000 Haar-random orientations; 300 in quick mode).

Sets: orix's 15° and 10° cubic samples of the fundamental zone
(``get_sample_fundamental(resolution, point_group=Oh)``: 265 and 791 orientations) and 200
Haar-random cubic orientations. Reported: time, length (S³ arcs, half the rotation), whether it
is proved, and the plain route (no symmetry) for scale. The machine is shared: read the ratios.

``python -m bench.case_symmetry`` prints the table.
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np

from bench.harness import measure, row, side, skipped_side

__all__ = ["SETS", "compare", "main", "run"]

#: (name, how to make the passive orix data, time limit in seconds).
#: Seconds for the plain route (without symmetry) beside each symmetric one.
PLAIN_LIMIT = 20.0
SETS = [
    ("orix FZ sample 15°, 432", ("fundamental", 15), 60.0),
    ("orix FZ sample 10°, 432", ("fundamental", 10), 60.0),
    ("200 random cubic, 432", ("random", 200), 60.0),
]


def _passive(kind: tuple) -> np.ndarray:
    from orix.quaternion import symmetry as orix_symmetry
    from orix.sampling import get_sample_fundamental

    from routesearch.core.grids import random_orientations

    if kind[0] == "fundamental":
        s = get_sample_fundamental(resolution=kind[1], point_group=orix_symmetry.Oh)
        return np.asarray(s.data, dtype=np.float64)
    return random_orientations(kind[1], 1)


def _timed(fn):
    t0 = time.perf_counter()
    out = fn()
    return out, time.perf_counter() - t0


def compare(kind: tuple, limit: float) -> dict:
    """routesearch (symmetric and plain) and orix + LKH-3 on one set."""
    from orix.quaternion import Orientation
    from orix.quaternion import symmetry as orix_symmetry

    from routesearch.search.problem import RouteProblem
    from routesearch.search.solve import shortest_route
    from routesearch.search.solve.exact.costs import tour_costs
    from routesearch.search.solve.exact.primal import lkh_available, lkh_tour

    g = _passive(kind)
    q = g * np.array([1.0, -1.0, -1.0, -1.0])  # passive -> active
    out: dict[str, dict] = {"n": {"value": len(q)}}
    r, s = _timed(lambda: shortest_route(RouteProblem(q, symmetry="432"), time_limit=limit))
    out["routesearch"] = {"length": r.length, "seconds": s, "proved": r.status == "OPTIMAL",
                          "gap": r.gap / r.length if r.length else 0.0}  # fmt: skip
    # the plain route only shows how much longer it is: its proved bound after a shorter solve
    plain, s = _timed(lambda: shortest_route(RouteProblem(q), time_limit=min(limit, PLAIN_LIMIT)))
    out["plain"] = {"length": plain.length, "lower_bound": plain.lower_bound, "seconds": s,
                    "proved": plain.status == "OPTIMAL"}  # fmt: skip
    o = Orientation(g, symmetry=orix_symmetry.Oh)
    angles, s_orix = _timed(lambda: o.angle_with_outer(o))
    arcs = np.asarray(angles, dtype=np.float64) / 2.0
    np.fill_diagonal(arcs, 0.0)
    if lkh_available():
        costs = tour_costs(n=len(q), closed=False, start=None, end=None, angles=arcs)
        runs = 10 if len(q) <= 100 else 1
        t, s = _timed(lambda: lkh_tour(costs, budget=limit, runs=runs))
        length = costs.tour_length(t) if t is not None else math.nan
        out["orix_lkh"] = {"length": length, "seconds": s + s_orix, "orix_seconds": s_orix,
                           "proved": False, "runs": runs}  # fmt: skip
    else:
        out["orix_lkh"] = {"skipped": "elkai (LKH-3) not installed: pip install elkai"}
    return out


#: Orientations of the levels row (quick mode: 300).
LEVELS_N = 1_000


def levels_row(n: int) -> dict:
    """The distance levels of ``n`` random orientations with and without the symmetry 432."""
    from routesearch.core.grids import random_orientations
    from routesearch.search.problem import RouteProblem

    q = random_orientations(n, 1)
    timed = {
        sym: measure(lambda sym=sym: RouteProblem(q, symmetry=sym).levels, runs=3, warmup=1)
        for sym in ("432", None)
    }  # the warm-up run loads the compiled misorientation kernel
    ours = side(
        "RouteProblem(q, symmetry='432').levels (misorientation table + levels)",
        timed["432"],
        short="levels under 432",
    )
    plain = side("RouteProblem(q).levels (no symmetry)", timed[None], short="levels, plain")
    work = f"distance levels of {n:,} random orientations (random:{n}:1), with and without 432"
    return row("symmetry", work, ours, plain, note="ratio: plain / symmetric time")


def run(ctx) -> list[dict]:
    """Harness rows: routesearch under 432 against orix distances + LKH-3, and the cost of the
    symmetry in the distance levels."""
    rows = [levels_row(300 if ctx.quick else LEVELS_N)]
    ctx.log(f"  symmetry levels: ratio plain / symmetric {rows[0]['ratio']:.2f}")
    if ctx.quick:
        sets = [("60 random cubic, 432", ("random", 60), 10.0)]
    else:  # the 10-degree sample (791 orientations, two minutes) is a long row
        sets = SETS if ctx.long else [s for s in SETS if s[1] != ("fundamental", 10)]
    for name, kind, limit in sets:
        res = compare(kind, limit)
        o, p = res["routesearch"], res["plain"]
        work = f"shortest open route under 432, {name} ({res['n']['value']} orientations)"
        ours = side(
            "shortest_route(RouteProblem(q, symmetry='432')); CLI: routesearch solve -q FILE "
            "--passive --symmetry m-3m",
            median_s=o["seconds"],
            runs=1,
            short="routesearch",
            proved_optimal=o["proved"],
            note=f"length {o['length']:.9f} rad (S³ arcs), proved gap {o['gap']:.2e}; the plain "
            f"route without symmetry {p['length']:.6f} rad (lower bound {p['lower_bound']:.6f}, "
            f"{100 * (p['lower_bound'] / o['length'] - 1):.2f}% above the symmetric route at "
            "least)",
            length=o["length"],
        )
        b = res["orix_lkh"]
        if "skipped" in b:
            base = skipped_side("orix angle_with_outer + LKH-3", b["skipped"])
        else:
            above = 100 * (b["length"] / o["length"] - 1) if math.isfinite(b["length"]) else None
            base = side(
                f"orix Orientation.angle_with_outer, then LKH-3 (elkai, {b['runs']} runs)",
                median_s=b["seconds"],
                runs=1,
                short="orix + LKH-3",
                proved_optimal=False,
                note=f"orix distances {b['orix_seconds']:.2f} s; length {b['length']:.9f} rad"
                + ("" if above is None else f", {above:+.3f}% against routesearch"),
                length=b["length"],
            )
        rows.append(row("symmetry", work, ours, base))
        ctx.log(f"  symmetry {name}: ours {o['seconds']:.3g} s, proved {o['proved']}")
    return rows


def main(argv=None) -> int:
    """``python -m bench.case_symmetry``: print the comparison as a markdown table."""
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.parse_args(argv)
    print("| set | n | routesearch (symmetric) | orix + LKH-3 | plain route (no symmetry) |")
    print("| --- | --- | --- | --- | --- |")
    for name, kind, limit in SETS:
        r = compare(kind, limit)
        o, b, pl = r["routesearch"], r["orix_lkh"], r["plain"]
        lkh = (
            b["skipped"]
            if "skipped" in b
            else f"{b['seconds']:.1f} s, {b['length']:.6f} rad, {b['runs']} run(s), not proved"
        )
        proof = "proved" if o["proved"] else "gap {:.3f}%".format(100 * o["gap"])
        print(
            f"| {name} | {r['n']['value']} | {o['seconds']:.1f} s, {o['length']:.6f} rad, "
            f"{proof} | {lkh} | {pl['length']:.6f} rad (bound {pl['lower_bound']:.6f}) |"
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
