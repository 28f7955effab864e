"""Report section: the frontier method on vertex-transitive graphs, ends fixed by symmetry.

:func:`build` renders Markdown from

* a live check (fixed seed and budget: reproducible): the 24-cell's quotient graph, counted
  exactly by the enumerating counter, estimated by the frontier method with a budget that
  thins, saying which way the race chose and whether the exact count is inside the interval;
* the stored studies in ``bench/data/``: ``estimate_large_symmetry.json`` (the
  120-cell by the default method, ``python -m bench.study_estimate_large --skip-600 --method
  auto``), set against the free-ends row of ``estimate_large_frontier.json``, and
  ``frontier_symmetry.json`` (``python -m bench.study_frontier_symmetry``: the three ways'
  spread on five graphs).

It records what it shows under ``ctx.data["estimates_symmetry"]``; the text is
byte-reproducible.
"""

from __future__ import annotations

from routesearch.search.counting import count_optimal_routes
from routesearch.search.estimate import EstimateOptions, estimate_route_count
from routesearch.search.estimate.frontier.setup import RACE_BATCHES, RACE_MARGIN
from routesearch.search.problem import RouteProblem
from routesearch.study.report.estimates_smc import (
    figure,
    intervals_overlap,
    large_table,
    stored_study,
)

__all__ = ["LIVE_BUDGET", "build", "spread_table"]

#: States per step of the live estimate (small, so that it thins and the race runs).
LIVE_BUDGET = 40
LIVE_SEED = 2024
LIVE_BATCHES = 200


def spread_table(study: dict) -> str:
    """Markdown table of the stored study of the three ways (one row per case and way)."""
    out = [
        "| graph | n | states per step | runs | way | mean (log10) | relative variance of a "
        "run | sd of log10 | runs estimating 0 |",
        "|---|---:|---:|---:|---|---:|---:|---:|---:|",
    ]
    best = _best_by_case(study)
    for r in study["rows"]:
        var = f"{r['relative_variance']:.3g}"
        if r is best[r["case"]]:
            var = f"**{var}**"
        out.append(
            f"| {r['case']} | {r['n']} | {r['budget']:,} | {r['runs']} | {r['way']} | "
            f"{r['log10_mean']:.3f} | {var} | {r['sd_log10']:.3f} | {r['zero_runs']} |"
        )
    return "\n".join(out)


def _best_by_case(study: dict) -> dict[str, dict]:
    """Per graph, the row (way) with the lowest relative variance (the first of equals)."""
    best: dict[str, dict] = {}
    for r in study["rows"]:
        if r["case"] not in best or r["relative_variance"] < best[r["case"]]["relative_variance"]:
            best[r["case"]] = r
    return best


def _winners(study: dict) -> str:
    """Which way had the lowest relative variance on which graphs (computed from the rows)."""
    by_way: dict[str, list[str]] = {}
    for case, r in _best_by_case(study).items():
        by_way.setdefault(r["way"], []).append(case)
    return (
        "Lowest relative variance: "
        + "; ".join(f"{way} on {', '.join(cases)}" for way, cases in by_way.items())
        + "."
    )


def _against_free(sym: dict, free: dict) -> str:
    ratio = free["relative_half_width"] / sym["relative_half_width"]
    agree = "agree: the intervals overlap" if intervals_overlap(sym, free) else (
        "**disagree: the intervals do not overlap**"
    )  # fmt: skip
    return (
        f"Against the free-ends run of the same method ({figure(free)}, {free['batches']} "
        f"batches), the two {agree}; the interval is {ratio:.3g} times narrower with the ends "
        f"fixed ({sym['batches']} batches in {sym['seconds']:.0f} s against {free['batches']} in "
        f"{free['seconds']:.0f} s)."
    )


def build(ctx) -> str:
    """The Markdown of the section (see the module docstring)."""
    problem = RouteProblem("24-cell")
    exact = count_optimal_routes(problem).count
    options = EstimateOptions(
        method="frontier", population=LIVE_BUDGET, samples=LIVE_BATCHES * LIVE_BUDGET,
        seed=LIVE_SEED,
    )  # fmt: skip
    live = estimate_route_count(problem, options)
    inside = live.ci_low <= exact <= live.ci_high
    large = stored_study("estimate_large_symmetry.json")
    free = stored_study("estimate_large_frontier.json")
    spread = stored_study("frontier_symmetry.json")
    ctx.data["estimates_symmetry"] = {
        "live": {
            "estimate": live.estimate,
            "ci": [live.ci_low, live.ci_high],
            "truth": exact,
            "symmetry": live.symmetry,
        },  # fmt: skip
        "large": None if large is None else large["rows"],
        "spread": None if spread is None else spread["rows"],
    }
    parts = [
        "### Fixing the ends by symmetry (frontier method, vertex-transitive graphs)\n",
        "On a vertex-transitive graph every vertex starts equally many routes, so the routes "
        "with free ends are exactly n times those from vertex 1; those are k times the routes "
        "from vertex 1 to a last vertex drawn uniformly from the k that parity allows. The "
        "transitivity is proved by automorphisms found with networkx's VF2++ and checked edge "
        "by edge. Whether fixing the ends narrows the interval depends on the graph, so the "
        f"estimator races both ways for {RACE_BATCHES} batches each on their own seeds and "
        f"keeps free ends only if their log estimates spread less than {RACE_MARGIN:g} times "
        "as much.\n",
        f"Live check, 24-cell (quotient), free ends, seed {LIVE_SEED}, {LIVE_BUDGET} states "
        f"per step, {live.batches} batches: {figure(live.to_dict())}; the enumerating counter "
        f"gives {exact:,}, {'inside' if inside else 'OUTSIDE'} the interval. "
        f"Symmetry: {live.symmetry or 'not used'}.\n",
    ]
    if large is not None:
        rows = large["rows"]
        parts += ["The 120-cell by the default method (stored study, this 2-core machine):\n",
                  large_table(rows, unit="states"), ""]  # fmt: skip
        parts += [f"Symmetry: {r['symmetry']}.\n" for r in rows if r.get("symmetry")]
        if free is not None:
            parts += [_against_free(rows[0], free["rows"][0]) + "\n"]
    if spread is not None:
        parts += [
            "The three ways on five graphs, each run with its own fitted guide (the drawn-end "
            "way shares the start-fixed guide, as the estimator does); the lowest relative "
            f"variance in bold (`{spread['command']}`):\n",
            spread_table(spread),
            "",
            _winners(spread) + " Where the routes to different last vertices differ widely, "
            "drawing the last vertex adds that spread; hence the race. The relative variance "
            "over a few dozen runs understates a heavy tail.\n",
        ]
    return "\n".join(parts) + "\n"
