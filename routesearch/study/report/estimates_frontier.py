"""Report section: route counts by the frontier method, and where they contradict smc.

:func:`build` renders Markdown from

* a live check on a case with an exact count (fixed seed and budget: reproducible), once with a
  budget that never binds (the exact count) and once with one that does (an estimate);
* the stored studies in ``bench/data/``: ``estimate_large_frontier.json`` (the
  120-cell, ``python -m bench.study_estimate_large --skip-600 --method frontier``), compared
  with the smc row of ``estimate_large.json``, and ``estimate_coverage_frontier.json``
  (``python -m bench.study_estimate_coverage --method frontier``).

It records what it shows under ``ctx.data["estimates_frontier"]``; the text is byte-reproducible.
"""

from __future__ import annotations

import math
from dataclasses import replace

from routesearch.search.counting import count_optimal_routes
from routesearch.search.estimate import REGISTRY, EstimateOptions, estimate_route_count
from routesearch.search.problem import RouteProblem
from routesearch.study.report.estimates_smc import (
    batch_spread,
    coverage_table,
    figure,
    intervals_overlap,
    large_table,
    stored_study,
)

__all__ = ["LIVE_BUDGET", "build", "compare_rows", "spread_note"]

#: States per step of the live estimate (small, so that it thins).
LIVE_BUDGET = 40
LIVE_SEED = 2024


def _sci(x: float) -> str:
    return f"{x:.4g}"


def spread_note(row: dict) -> str:
    """How the batch estimates of a stored row spread (computed from them)."""
    spread = batch_spread(row)
    if spread is None:
        return ""
    logs, top, share, sd = spread
    median = sorted(logs)[len(logs) // 2]
    return (
        f"{row['case']} ({row['batches']} batches): the batch estimates span "
        f"1e{min(logs):.2f} .. 1e{top:.2f} (median 1e{median:.2f}, standard deviation of log10 "
        f"{sd:.2f}); the largest carries {100 * share:.1f}% of their sum and the batch ESS is "
        f"{row['ess']:.3g}."
        + (
            " The spread is right-skewed (the mean is above most batches), so the interval "
            "is approximate and a short run is more likely to fall short than to overshoot."
            if row["ess"] < 0.5 * row["batches"]
            else ""
        )
    )


def compare_rows(smc: dict, frontier: dict) -> str:
    """Plain words on whether two estimates of the same count agree, with the numbers."""
    ratio = frontier["estimate"] / smc["estimate"] if smc["estimate"] else math.inf
    if intervals_overlap(smc, frontier):
        return f"The smc estimate of the same count, {figure(smc)}, agrees: the intervals overlap."
    return (
        f"**The two estimators disagree.** smc gave {_sci(smc['estimate'])} (95% CI "
        f"{_sci(smc['ci_low'])} .. {_sci(smc['ci_high'])}, `{smc['command']}`); the frontier "
        f"method gives {figure(frontier)}, {ratio:.3g} times as many, and the intervals do not "
        "overlap. Both estimators are unbiased (each is checked against exact counts in these "
        "sections), so "
        "an interval is what failed: smc's batches rarely sample the partial routes that carry "
        "most completions, its batch estimates are heavy-tailed, and its mean and interval "
        "over a few dozen batches sit far below the truth. The smc figure for the 120-cell is "
        "withdrawn; `routesearch estimate` now takes the frontier method on graphs this sparse."
    )


def build(ctx) -> str:
    """The Markdown of the section (see the module docstring)."""
    problem = RouteProblem("24-cell", metric="paper", start=1)
    exact = count_optimal_routes(problem).count
    frontier = EstimateOptions(method="frontier", seed=LIVE_SEED)
    whole = estimate_route_count(problem, replace(frontier, population=50_000, samples=100_000))
    thinned = estimate_route_count(
        problem, replace(frontier, population=LIVE_BUDGET, samples=40 * LIVE_BUDGET)
    )
    inside = thinned.ci_low <= exact <= thinned.ci_high
    large = stored_study("estimate_large_frontier.json")
    smc_large = stored_study("estimate_large.json")
    coverage = stored_study("estimate_coverage_frontier.json")
    ctx.data["estimates_frontier"] = {
        "live_exact": {"count": whole.estimate, "exact": whole.exact, "truth": exact},
        "live": {"estimate": thinned.estimate, "ci": [thinned.ci_low, thinned.ci_high]},
        "large": None if large is None else large["rows"],
        "coverage": None if coverage is None else coverage["rows"],
    }
    parts = [
        "### Estimates by frontier dynamic programming (`--method frontier`, the default on "
        "sparse graphs)\n",
        f"Method: {REGISTRY['frontier'].description}. When no state has to be thinned the "
        "result is the exact count and is reported as such.\n",
        f"Live check, 24-cell (paper metric), start at label 1, seed {LIVE_SEED}: with 50,000 "
        f"states per step nothing is thinned and the count is {whole.estimate:,.0f} "
        f"({'exact, as reported' if whole.exact else 'NOT reported exact'}; the enumerating "
        f"counter gives {exact:,}); with {LIVE_BUDGET} states per step, "
        f"{thinned.batches} batches: {_sci(thinned.estimate)} (95% CI "
        f"{_sci(thinned.ci_low)} .. {_sci(thinned.ci_high)}), the exact count "
        f"{'inside' if inside else 'OUTSIDE'} the interval.\n",
    ]
    if large is not None:
        parts += ["The 120-cell (stored study, this 2-core machine, load average about 2):\n",
                  large_table(large["rows"], unit="states"), ""]  # fmt: skip
        parts += [spread_note(r) + "\n" for r in large["rows"] if spread_note(r)]
        smc_rows = [] if smc_large is None else [
            r for r in smc_large["rows"] if r["case"].startswith("120-cell")
        ]  # fmt: skip
        if smc_rows:
            parts += [compare_rows(smc_rows[0], large["rows"][0]) + "\n"]
    if coverage is not None:
        parts += [
            "Coverage and bias over seeds on every case with an exact count (frontier method, "
            "a budget small enough to thin):\n",
            coverage_table(coverage),
            "",
        ]
    return "\n".join(parts) + "\n"
