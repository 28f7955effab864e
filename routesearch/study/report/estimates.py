"""Report subsection (of "How many optimal routes?"): seeded estimates where counting cannot reach.

Checked first against the exact counts of :mod:`routesearch.study.report.counting` (which must
run before, filling ``ctx.data["counts"]``), then run on the 600-cell and 120-cell.
"""

from __future__ import annotations

import pandas as pd

from routesearch import estimate_route_count
from routesearch.core.orientations import orientation_set
from routesearch.search.estimate import EstimateResult
from routesearch.study.report.context import BuildContext
from routesearch.study.report.markup import fmt_fixed, fmt_int, frame_markdown

__all__ = [
    "ESTIMATE_SAMPLES_CHECK",
    "ESTIMATE_SAMPLES_FAST",
    "ESTIMATE_SAMPLES_LARGE",
    "ESTIMATE_SEED",
    "build",
]

#: Seed and sample budgets of the estimates (fixed, so the estimates are reproducible).
ESTIMATE_SEED = 2024
ESTIMATE_SAMPLES_CHECK = 20_000
ESTIMATE_SAMPLES_LARGE = {"600-cell": 20_000, "120-cell": 2_000}
ESTIMATE_SAMPLES_FAST = 2_000

_CHECKS = [
    ("tesseract", "quotient", {}),
    ("24-cell", "quotient", {}),
    ("24-cell", "quotient", {"start": 1}),
    ("24-cell", "paper", {"start": 1}),
]
_COLUMNS = [
    "polytope",
    "metric",
    "start",
    "probes",
    "completed",
    "estimate",
    "95% CI",
    "effective sample size",
    "exact count",
    "exact inside CI?",
]


def _sci(x: float) -> str:
    x = float(x)
    return "0" if x == 0 else f"{x:.4g}"


def _one(
    ctx: BuildContext, exact: dict, p: str, metric: str, samples: int, kw: dict
) -> tuple[list, EstimateResult]:
    r = estimate_route_count(
        orientation_set(p), metric, method="sis", samples=samples, seed=ESTIMATE_SEED, **kw
    )
    d = r.to_dict()
    variant = "start 1" if kw.get("start") else "free ends"
    ctx.timings["estimate_s"][f"{p}/{metric}/{variant}"] = d.pop("seconds", None)
    ex = exact.get((p, metric, kw.get("start"), kw.get("closed", False)))
    d["exact_count"] = ex
    ctx.data["estimates"].append({"polytope": p, **d})
    # A zero-variance estimate (every probe the same weight) is exact up to rounding.
    tol = 1e-9 * max(1.0, abs(r.estimate))
    ok = ex is not None and r.ci_low - tol <= ex <= r.ci_high + tol
    return [
        p,
        metric,
        "λ(1) / label 1" if kw.get("start") else "free ends",
        fmt_int(r.samples),
        f"{fmt_int(r.successes)} ({fmt_fixed(100 * r.success_rate, 1)}%)",
        _sci(r.estimate),
        f"{_sci(r.ci_low)} .. {_sci(r.ci_high)}",
        fmt_fixed(r.ess, 0),
        "" if ex is None else fmt_int(ex),
        "" if ex is None else ("yes" if ok else "**NO**"),
    ], r


def build(ctx: BuildContext) -> str:
    """The estimator checked against exact counts, then the large polytopes (Markdown ``###``)."""
    ctx.data["estimates"] = []
    ctx.timings["estimate_s"] = {}
    exact = {
        (c["polytope"], c["metric"], c.get("start"), c.get("closed", False)): c["count"]
        for c in ctx.data.get("counts", [])
    }
    check_rows = [
        _one(ctx, exact, p, metric, ESTIMATE_SAMPLES_CHECK, kw)[0] for p, metric, kw in _CHECKS
    ]
    large_rows, summaries = [], []
    large = [("600-cell", {}), ("600-cell", {"start": 1})]
    if not ctx.fast:
        large.append(("120-cell", {}))
    for p, kw in large:
        n = ESTIMATE_SAMPLES_FAST if ctx.fast else ESTIMATE_SAMPLES_LARGE[p]
        row, r = _one(ctx, exact, p, "quotient", n, kw)
        large_rows.append(row)
        summaries.append(f"- {r.summary()}")
    solved = {e["polytope"]: e for e in ctx.data.get("routes", []) if e["metric"] == "quotient"}
    exist = []
    for p in sorted({e["polytope"] for e in ctx.data["estimates"] if not e["exists"]}):
        e = solved.get(p)
        if e is not None and len(e["steps"]) == 1:
            (sym,) = e["steps"]
            exist.append(
                f"The solver's {p} route ({ctx.section_ref('routes')}) uses only smallest steps "
                f"(S³ arc {sym}), so routes with every step at the smallest distance exist for "
                f"the {p}: an estimate of 0 means only that the probes failed, not that there "
                "are none."
            )
    note = "" if not ctx.fast else "\n*Fast build: small sample budgets, no 120-cell.*\n"
    return f"""### Estimates where counting cannot reach

`routesearch.estimate_route_count`: sequential importance sampling (Knuth's estimator with
dead-end pruning and a degree proposal), seed {ESTIMATE_SEED}. It estimates the number of directed
routes whose every step has the smallest distance (the optimal routes whenever one exists). First
checked against the exact counts above:

{frame_markdown(pd.DataFrame(check_rows, columns=_COLUMNS))}

Then on the polytopes too large for the dynamic programme:

{frame_markdown(pd.DataFrame(large_rows, columns=_COLUMNS))}

{chr(10).join(summaries)}

{" ".join(exist)}
{note}"""
