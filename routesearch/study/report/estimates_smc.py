"""Report section: the route counts estimated by sequential Monte Carlo, with their validation.

:func:`build` renders Markdown from

* one live estimate on a case with an exact count (fixed seed and samples: reproducible);
* the stored results of the long studies, in ``bench/data/`` of the repository checkout
  (:data:`STUDIES`; benchmark output, not package data):
  ``estimate_large.json`` (600-cell and 120-cell, ``python -m bench.study_estimate_large``),
  checked against ``estimate_large_frontier.json`` (a row whose interval the frontier
  estimate of the same count does not overlap is marked withdrawn, with both figures),
  and ``estimate_coverage.json`` (coverage and bias of ``--method smc``,
  ``python -m bench.study_estimate_coverage``).

It takes the report's context object (anything with ``fast`` and a ``data`` dict) and records
what it shows under ``data["estimates_smc"]``; the text is byte-reproducible.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

from routesearch.search.counting import count_optimal_routes
from routesearch.search.estimate import REGISTRY, EstimateOptions, estimate_route_count
from routesearch.search.problem import RouteProblem

__all__ = [
    "LIVE_SAMPLES",
    "STUDIES",
    "LIVE_SEED",
    "batch_spread",
    "coverage_table",
    "figure",
    "intervals_overlap",
    "large_table",
    "stored_study",
    "tail_note",
    "withdrawn",
    "withdrawn_note",
]

#: Where the stored studies are: ``bench/data/`` of the checkout this package is imported from.
STUDIES = Path(__file__).resolve().parents[3] / "bench" / "data"
#: The live check: 24-cell, paper metric, start at label 1.
LIVE_SEED = 2024
LIVE_SAMPLES = 20_000


def stored_study(name: str) -> dict | None:
    """A stored study result from :data:`STUDIES` (None if absent: an installed package
    without the repository, whose sections then leave the stored parts out)."""
    try:
        text = (STUDIES / name).read_text(encoding="utf-8")
    except (FileNotFoundError, NotADirectoryError):
        return None
    return json.loads(text)


def _sci(x: float) -> str:
    return f"{x:.4g}"


def figure(row: dict) -> str:
    """A stored row's estimate and 95% interval, as the sections quote them."""
    return f"{_sci(row['estimate'])} (95% CI {_sci(row['ci_low'])} .. {_sci(row['ci_high'])})"


def intervals_overlap(a: dict, b: dict) -> bool:
    """Whether the confidence intervals of two stored rows overlap."""
    return a["ci_high"] >= b["ci_low"] and b["ci_high"] >= a["ci_low"]


def withdrawn(rows: list[dict], checks: list[dict]) -> dict[str, dict]:
    """The rows of ``rows`` that a row of ``checks`` contradicts: the same case (or that case
    with a qualifier in parentheses after it) and intervals that do not overlap. Maps each such
    row's case to the contradicting row of ``checks``."""
    out = {}
    for r in rows:
        for c in checks:
            same = r["case"] == c["case"] or r["case"].startswith(c["case"] + " (")
            if same and not intervals_overlap(r, c):
                out[r["case"]] = c
                break
    return out


def withdrawn_note(row: dict, check: dict) -> str:
    """Plain words that ``check`` (a frontier row) contradicts ``row``, with both figures."""
    ratio = check["estimate"] / row["estimate"] if row["estimate"] else math.inf
    return (
        f"**Withdrawn:** {row['case']}: this figure, {figure(row)}, is contradicted by the "
        f"frontier estimate of the same count, {figure(check)} from `{check['command']}`, "
        f"{ratio:.3g} times as large; the intervals do not overlap (see the frontier section "
        "below)."
    )


def large_table(
    rows: list[dict], unit: str = "particles", marks: dict[str, dict] | None = None
) -> str:
    """Markdown table of stored large-set estimates (``unit``: what a batch's size counts). A
    row whose case ``marks`` holds (as :func:`withdrawn` returns) says next to its case that the
    marked row contradicts it."""
    marks = marks or {}
    out = [
        f"| case | estimate | 95% CI | ± | batches × {unit} | seconds | command |",
        "|---|---:|---:|---:|---:|---:|---|",
    ]
    for r in rows:
        rel = r["relative_half_width"]
        case = r["case"]
        if case in marks:
            case += f" — **withdrawn**: contradicted by the frontier estimate {figure(marks[case])}"
        out.append(
            f"| {case} | {_sci(r['estimate'])} | {_sci(r['ci_low'])} .. "
            f"{_sci(r['ci_high'])} | {'' if rel is None else f'{100 * rel:.2g}%'} | "
            f"{r['batches']} × {r['population']:,} | {r['seconds']:.0f} | `{r['command']}` |"
        )
    return "\n".join(out)


def coverage_table(study: dict) -> str:
    """Markdown table of a stored coverage study, with the pooled coverage under it."""
    out = [
        "| case | exact | runs × samples | coverage of the 95% CI | relative bias | z |",
        "|---|---:|---:|---:|---:|---:|",
    ]
    for r in study["rows"]:
        bias = r["relative_bias"]
        z = 0.0 if (r["relative_sd"] or 0) < 1e-12 else r["z"]
        out.append(
            f"| {r['case']} | {r['exact']:,} | {r['runs']} × {r['samples']:,} | "
            f"{100 * r['coverage']:.1f}% ± {100 * r['coverage_se']:.1f} | "
            f"{'' if bias is None else f'{100 * bias:+.2f}%'} | {z:+.2f} |"
        )
    varied = [r["coverage"] for r in study["rows"] if (r["relative_sd"] or 0) >= 1e-12]
    out.append("")
    out.append(
        f"Pooled over the {len(varied)} cases whose estimates vary (the others are exact in "
        f"every run: all weights equal): {100 * sum(varied) / len(varied):.1f}% coverage "
        f"(nominal 95%). Command: `{study['meta']['command']}`."
    )
    return "\n".join(out)


def batch_spread(row: dict) -> tuple[list, float, float, float] | None:
    """``(log10 estimates, largest, its share of the sum, sd of log10)`` of a stored row's
    batches (None with fewer than two positive batches)."""
    logs = [x for x in row.get("batch_log10") or [] if x is not None]
    if len(logs) < 2:
        return None
    top = max(logs)
    share = 1.0 / sum(10 ** (x - top) for x in logs)
    mean = sum(logs) / len(logs)
    sd = (sum((x - mean) ** 2 for x in logs) / (len(logs) - 1)) ** 0.5
    return logs, top, share, sd


def tail_note(row: dict) -> str:
    """What the batch estimates of a heavy-tailed row look like (computed from them)."""
    spread = batch_spread(row)
    if spread is None:
        return ""
    logs, top, share, sd = spread
    return (
        f"{row['case']}: the {len(logs)} batch estimates span 1e{min(logs):.2f} .. 1e{top:.2f} "
        f"(standard deviation of log10 {sd:.2f}); the largest carries {100 * share:.0f}% of "
        f"their sum and the batch ESS is {row['ess']:.3g}, so the Student t interval is not "
        "trustworthy there (its coverage cannot be measured on a set this size). With forced-edge "
        f"and overload pruning {row['batches_positive']} of the {row['batches']} populations "
        "completed routes; what is left is the spread of "
        "the completions a partial route has, which the degree-based proposal predicts only "
        "in part; what it misses accumulates over the stages."
    )


def build(ctx) -> str:
    """The Markdown of the section (see the module docstring)."""
    problem = RouteProblem("24-cell", metric="paper", start=1)
    samples = 4_000 if getattr(ctx, "fast", False) else LIVE_SAMPLES
    r = estimate_route_count(
        problem, EstimateOptions(method="smc", samples=samples, seed=LIVE_SEED)
    )
    exact = count_optimal_routes(problem).count
    inside = r.ci_low <= exact <= r.ci_high
    large = stored_study("estimate_large.json")
    coverage = stored_study("estimate_coverage.json")
    frontier = stored_study("estimate_large_frontier.json")
    marks = {} if large is None or frontier is None else withdrawn(large["rows"], frontier["rows"])
    ctx.data["estimates_smc"] = {
        "live": {"estimate": r.estimate, "ci": [r.ci_low, r.ci_high], "exact": exact},
        "large": None if large is None else large["rows"],
        "coverage": None if coverage is None else coverage["rows"],
        "withdrawn": {
            case: {"by": c["command"], "estimate": c["estimate"], "ci": [c["ci_low"], c["ci_high"]]}
            for case, c in marks.items()
        },
    }
    parts = [
        "### Estimates by sequential Monte Carlo (`--method smc`, the default on dense graphs "
        "such as the 600-cell)\n",
        f"Method: {REGISTRY['smc'].description}.\n",
        f"Live check, 24-cell (paper metric), start at label 1, {samples:,} particles, seed "
        f"{LIVE_SEED}: {_sci(r.estimate)} (95% CI {_sci(r.ci_low)} .. {_sci(r.ci_high)}); the "
        f"exact count {exact:,} is {'inside' if inside else 'OUTSIDE'} the interval.\n",
    ]
    if large is not None:
        parts += ["Large polytopes (stored study, a shared 2-core machine):\n",
                  large_table(large["rows"], marks=marks), ""]  # fmt: skip
        parts += [withdrawn_note(r, marks[r["case"]]) + "\n" for r in large["rows"]
                  if r["case"] in marks]  # fmt: skip
        notes = [tail_note(r) for r in large["rows"] if r.get("ess", 1e9) < 0.5 * r["batches"]]
        parts += [n + "\n" for n in notes if n]
    if coverage is not None:
        parts += ["Coverage and bias over seeds on every case with an exact count (smc):\n",
                  coverage_table(coverage), ""]  # fmt: skip
    return "\n".join(parts) + "\n"
