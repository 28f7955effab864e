"""Report section: the paper's route checked, and the proved-optimal route of each polytope."""

from __future__ import annotations

import json
import time
from pathlib import Path

import numpy as np
import pandas as pd

from routesearch import route_from_labels, shortest_route, validate_route
from routesearch.core.angles import symbolic_angle
from routesearch.core.polytopes import POLYTOPES
from routesearch.study.paper import paper_claims
from routesearch.study.report.context import BuildContext
from routesearch.study.report.markup import fmt_angle, fmt_fixed, frame_markdown

__all__ = ["TITLE", "build", "solve_cases"]

TITLE = "Optimal route of each polytope"


def solve_cases(fast: bool) -> list[dict]:
    """The solved cases: every polytope under the quotient metric, the 24-cell's paper case."""
    cases: list[dict] = [{"polytope": p, "metric": "quotient", "start": None} for p in POLYTOPES]
    cases.insert(3, {"polytope": "24-cell", "metric": "paper", "start": 1})
    if fast:
        cases = [c for c in cases if c["polytope"] not in ("600-cell", "120-cell")]
    return cases


def _step_counts(q: np.ndarray, metric: str, *, factor: float = 1.0) -> dict[str, int]:
    """Symbol of each step's S³ arc (times ``factor``: 2 gives the rotation angle) -> count."""
    d = np.clip(np.einsum("ij,ij->i", q[:-1], q[1:]), -1.0, 1.0)
    ang = factor * np.arccos(np.abs(d) if metric == "quotient" else d)
    out: dict[str, int] = {}
    for a in ang:
        s = symbolic_angle(float(a), max_denominator=60) or fmt_fixed(a)
        out[s] = out.get(s, 0) + 1
    return dict(sorted(out.items()))


def _paper_route(ctx: BuildContext) -> str:
    claims = paper_claims()
    pr = route_from_labels(claims["route"]["labels"], "24-cell", "paper")
    val = validate_route(pr)
    steps = sorted({symbolic_angle(x) or fmt_fixed(x) for x in pr.step_angles})
    rot = sorted({symbolic_angle(2 * x) or fmt_fixed(2 * x) for x in pr.step_angles})
    ctx.data["paper_route"] = {
        "labels": pr.labels,
        "length": pr.length,
        "steps": steps,
        "valid": val.ok,
    }
    verdict = "visits every orientation once" if val.ok else "INVALID: " + "; ".join(val.problems)
    return (
        f"The paper's route {' → '.join(map(str, pr.labels))} under its own (paper) metric: "
        f"{verdict}, {len(pr.labels) - 1} steps, each a rotation by {', '.join(rot)} (S³ arc "
        f"{', '.join(steps)}), length {fmt_angle(pr.length, max_denominator=60)} "
        "(sum of S³ arcs).\n"
    )


def _solve_one(ctx: BuildContext, case: dict) -> list:
    t0 = time.perf_counter()
    res = shortest_route(case["polytope"], metric=case["metric"], start=case["start"])
    wall = time.perf_counter() - t0
    key = f"{case['polytope']}-{case['metric']}" + (
        f"-start{case['start']}" if case["start"] else ""
    )
    ctx.timings["solve_s"][key] = {"solve_time_s": float(res.solve_time_s), "wall_s": wall}
    labels = [int(x) for x in res.labels]
    q = np.asarray(res.quaternions, dtype=np.float64)
    step = _step_counts(q, case["metric"])
    rot = _step_counts(q, case["metric"], factor=2.0)
    ctx.data["routes"].append(
        {
            "key": key,
            **case,
            "orientations": len(labels),
            "labels": labels,
            "length": float(res.length),
            "lower_bound": float(res.lower_bound),
            "status": str(res.status),
            "proof": str(res.proof),
            "steps": step,
            # Every step on distance level 0, the smallest distance of the set: the route's
            # length is then (steps) x (smallest distance), a lower bound for any route.
            "all_smallest": bool(np.all(np.asarray(res.step_levels) == 0)),
        }
    )
    ctx.routes[key] = {"labels": labels, "quaternions": q, "metric": case["metric"]}
    r = route_from_labels(
        labels,
        case["polytope"],
        case["metric"],
        lower_bound=float(res.lower_bound),
        gap=float(res.length - res.lower_bound),
        status=str(res.status),
        proof=str(res.proof),
        constraints={"start": case["start"], "end": None},
    )
    # solve_time_s stays null here: measured times live in timings.json only.
    ctx.writer.json(f"routes/{key}.json", r.to_dict())
    return [
        case["polytope"],
        case["metric"],
        "λ(1)" if case["start"] else "free",
        len(labels),
        ", ".join(f"{k} × {v}" for k, v in rot.items()),
        fmt_angle(res.length, max_denominator=600),
        fmt_angle(res.lower_bound, max_denominator=600),
        " → ".join(map(str, labels)) if len(labels) <= 12 else f"see routes/{key}.json",
        f"**{res.status}**",
        str(res.proof),
    ]


def build(ctx: BuildContext) -> str:
    """Solve every case, write the route files, and quote the benchmark's solve times."""
    parts = [_paper_route(ctx)]
    ctx.data["routes"] = []
    ctx.timings["solve_s"] = {}
    rows = [_solve_one(ctx, case) for case in solve_cases(ctx.fast)]
    columns = [
        "polytope",
        "metric",
        "start",
        "orientations",
        "steps: rotation angle × count",
        "length (sum of S³ arcs)",
        "lower bound",
        "route",
        "status",
        "proof",
    ]
    parts.append(frame_markdown(pd.DataFrame(rows, columns=columns)))
    proved = [e for e in ctx.data["routes"] if e["status"] == "OPTIMAL"]
    smallest = [e for e in ctx.data["routes"] if e["all_smallest"]]
    ctx.notes["routes"] = (
        f"Optimal routes: {len(proved)} of {len(ctx.data['routes'])} solved cases are proved "
        f"optimal, and in {len(smallest)} of them every step has the smallest distance of the "
        "set (S³ arcs: "
        + "; ".join(f"{e['polytope']} {e['metric']}: {', '.join(e['steps'])}" for e in smallest)
        + f"), {ctx.section_ref('routes')}."
    )
    skipped = (
        "\n*Fast build: the 600-cell and 120-cell were skipped (`--fast`).*\n" if ctx.fast else ""
    )
    parts.append(
        f"""{skipped}
A route is called optimal only with solver status OPTIMAL and bound = length, or an explicit
lower-bound certificate, as stated in the proof column. Route files (schema `routesearch.route/1`)
are in [`routes/`](routes/); their `solve_time_s` is left null so that they are byte-reproducible.
Plot or animate any of them: `routesearch plot routes/24-cell-quotient.json -o r.svg`,
`routesearch animate routes/24-cell-quotient.json --shortest -o r.html`.
"""
    )
    parts.append(_bench_solve_times(ctx))
    return "\n".join(parts)


def _bench_solve_times(ctx: BuildContext) -> str:
    """Solve times quoted from benchmarks.json (written by make bench, an input of this build).

    Wall times vary from run to run, so the byte-reproducible report quotes the benchmark's
    medians instead of timing the solves again; this build's own times go to timings.json,
    which is not committed.
    """
    path = Path(ctx.writer.out) / "benchmarks.json"
    rows = []
    if path.is_file():
        data = json.loads(path.read_text(encoding="utf-8"))
        for row in data.get("rows", []):
            ours = row.get("routesearch") or {}
            if row.get("case") != "solve" or not ours.get("ran"):
                continue
            base = row.get("baseline") or {}
            ratio = row.get("ratio")
            rows.append(
                [
                    row.get("work", ""),
                    f"{ours['median_s'] * 1000:.1f} ms",
                    ours.get("runs", ""),
                    base.get("short", base.get("name", "")),
                    "yes" if base.get("proved_optimal") else "no",
                    # a baseline stopped by its time limit makes the ratio a lower bound
                    ((">= " if base.get("timed_out") else "") + f"{ratio:.3g}") if ratio else "n/a",
                ]
            )
    if not rows:
        return (
            "Solve times: not yet measured (`make bench` writes them to `benchmarks.json`; "
            "this build's own wall times are in the uncommitted `timings.json`).\n"
        )
    columns = ["work", "routesearch solve", "runs", "baseline", "baseline proved", "ratio"]
    return (
        "Solve times, quoted from `benchmarks.json` (median of the runs shown, measured by "
        f"`make bench` on the machine described in {ctx.section_ref('benchmarks')}; ratio = "
        "baseline median / routesearch median):\n\n"
        + frame_markdown(pd.DataFrame(rows, columns=columns))
        + "\n"
    )
