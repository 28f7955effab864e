"""Estimating the number of optimal routes of the 600-cell quotient (free ends, directed).

Exact counting cannot reach 60 orientations (a 2^60-state subset table), so the work is an
estimate with a confidence interval, and the figure of merit is how narrow the interval gets per
second of sampling. For a Monte Carlo mean the relative 95% half-width h shrinks as 1/sqrt(time),
so ``h * sqrt(seconds)`` is a constant of each method, and the time needed for a ±10% interval is
``seconds * (h / 0.10)**2``. Both sides are reported that way (a projection from the measured run,
flagged as extrapolated), next to the measured seconds and half-width.

* routesearch: ``estimate_route_count`` (sequential importance sampling with dead-end pruning),
  with its default degree proposal and with ``proposal="uniform"``;
* baseline: Knuth's naive random probes (uniform choice among unvisited nearest neighbours, no
  pruning), vectorised in numpy (:func:`baselines.knuth_naive_estimate`).

Both are first checked on the 24-cell quotient, where the exact count is known.
"""

from __future__ import annotations

import math

from bench.baselines import knuth_naive_estimate, smallest_level_subgraph
from bench.harness import measure, row, side, skipped_side
from routesearch import orientation_set

__all__ = ["TARGET", "run"]

#: Relative half-width the projections aim at.
TARGET = 0.10


def _t_target(seconds: float, rel: float) -> float:
    return seconds * (rel / TARGET) ** 2


def run(ctx) -> list[dict]:
    work = "estimate the number of optimal routes, 600-cell quotient, free ends (95% CI)"
    s600 = orientation_set("600-cell")
    probes = 10_000 if ctx.quick else 100_000
    samples = 2_000 if ctx.quick else 20_000
    runs = 1 if ctx.quick else 3

    h = smallest_level_subgraph("600-cell", "quotient")
    tb = measure(lambda: knuth_naive_estimate(h, probes=probes, seed=ctx.seed), runs=runs)
    nb = tb.result
    if nb["completed_probes"] == 0:
        base = skipped_side(
            "knuth_naive_estimate",
            f"none of {probes:,} naive probes completed a route; no interval",
            short="naive Knuth probes (numpy)",
        )
    else:
        rel_b = nb["half_width"] / nb["estimate"]
        base = side(
            f"naive Knuth random probes, uniform, no pruning (bench/baselines.py), "
            f"probes={probes:,}",
            short="naive Knuth probes (numpy)",
            median_s=_t_target(tb.median, rel_b),
            runs=tb.runs,
            proved_optimal="estimate (no proof)",
            extrapolated=True,
            note=(
                f"measured {tb.median:.3g} s for {probes:,} probes: estimate {nb['estimate']:.4g} "
                f"± {rel_b:.1%} ({nb['completed_probes']:,} probes completed, "
                f"ESS {nb['ess']:.0f}); "
                "relative half-width after 1 s of sampling h·√s = "
                f"{rel_b * math.sqrt(tb.median):.1%}; median shown = projected time to "
                f"±{TARGET:.0%} = s·(h/{TARGET:g})²"
            ),
            measured_s=tb.median,
            relative_half_width=rel_b,
            estimate=nb["estimate"],
            ess=nb["ess"],
        )

    try:
        from routesearch.search.estimate import estimate_route_count
    except ImportError as exc:
        ours = skipped_side("estimate_route_count", f"not importable ({exc})", short="estimate")
        return [row("estimate", work, ours, base)]

    # Validation where the truth is known (24-cell quotient, free ends).
    from routesearch.search.counting import count_optimal_routes

    s24 = orientation_set("24-cell")
    exact24 = count_optimal_routes(s24, "quotient").count
    v = estimate_route_count(s24, "quotient", samples=samples, seed=ctx.seed)
    h24 = smallest_level_subgraph("24-cell", "quotient")
    vb = knuth_naive_estimate(h24, probes=probes, seed=ctx.seed)
    ctx.facts["estimate_validation_24cell_quotient_free_ends"] = {
        "exact": exact24,
        "routesearch": [v.estimate, v.ci_low, v.ci_high],
        "routesearch_inside_ci": bool(v.ci_low <= exact24 <= v.ci_high),
        "naive": [
            vb["estimate"],
            vb["estimate"] - vb["half_width"],
            vb["estimate"] + vb["half_width"],
        ],
        "naive_inside_ci": bool(abs(vb["estimate"] - exact24) <= vb["half_width"]),
    }

    rows = []
    for proposal in ("degree", "uniform"):
        opt = "" if proposal == "degree" else ', proposal="uniform"'
        cli = "" if proposal == "degree" else " --proposal uniform"
        to = measure(
            lambda p=proposal: estimate_route_count(
                s600, "quotient", samples=samples, seed=ctx.seed, proposal=p
            ),
            runs=runs,
        )
        r = to.result
        rel = (r.ci_high - r.ci_low) / 2 / r.estimate
        ours = side(
            f'estimate_route_count(orientation_set("600-cell"), samples={samples:,}, '
            f"seed={ctx.seed}{opt}); CLI: routesearch estimate --polytope 600-cell --samples "
            f"{samples}{cli}",
            short="estimate"
            + (" (default: degree proposal)" if not opt else " --proposal uniform"),
            median_s=_t_target(to.median, rel),
            runs=to.runs,
            proved_optimal="estimate (no proof)",
            extrapolated=True,
            note=(
                f"measured {to.median:.3g} s for {samples:,} probes: estimate {r.estimate:.4g} "
                f"± {rel:.1%} ({r.successes:,} probes completed, ESS {r.ess:.0f}, largest weight "
                f"{r.max_weight_share:.1%} of the total); relative half-width after 1 s of "
                f"sampling h·√s = {rel * math.sqrt(to.median):.1%}"
                f"; median shown = projected time to ±{TARGET:.0%}"
                + (
                    f". 24-cell check: exact {exact24:,}, estimate {v.estimate:.4g} in "
                    f"[{v.ci_low:.4g}, {v.ci_high:.4g}]"
                    if proposal == "degree"
                    else ""
                )
            ),
            measured_s=to.median,
            relative_half_width=rel,
            estimate=r.estimate,
            ci=[r.ci_low, r.ci_high],
            ess=r.ess,
        )
        rows.append(row("estimate", work + f", time to ±{TARGET:.0%}", ours, base))

    # Half-width against sampling time (one run each; the seed fixes the result).
    budgets = [500, 2_000] if ctx.quick else [2_000, 8_000, 32_000]
    sweep = []
    for n in budgets:
        t = measure(lambda n=n: estimate_route_count(s600, samples=n, seed=ctx.seed), runs=1)
        e = t.result
        sweep.append(
            {
                "samples": n,
                "seconds": t.median,
                "estimate": e.estimate,
                "relative_half_width": (e.ci_high - e.ci_low) / 2 / e.estimate,
                "ess": e.ess,
            }
        )
    ctx.facts["estimate_600cell_sweep_default_proposal"] = sweep
    return rows
