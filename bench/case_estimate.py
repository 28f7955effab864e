"""Estimating the number of optimal routes of the 600-cell quotient (free ends, directed).

Exact counting cannot reach 60 orientations (a 2^60-state subset table), so the work is an
estimate with a confidence interval, and the figure of merit is the time to a ±1 % interval
(95 %). For a Monte Carlo mean the relative half-width h shrinks as 1/sqrt(time), so the time to
±1 % is ``seconds * (h / 0.01)**2``: a projection from a measured run, flagged as extrapolated,
next to the measured seconds and half-width.

Rows:

* routesearch default (sequential Monte Carlo, ``method="smc"``) against independent probes
  with dead-end pruning and a degree proposal (sequential importance sampling, the estimator
  before the population methods; :func:`bench.sis_baseline.sis_estimate`);
* the same against naive Knuth probes (uniform, no pruning;
  :func:`bench.baselines.knuth_naive_estimate`);
* ``workers=2`` against ``workers=1`` on the same seed and samples: the estimate is identical,
  the ratio is the speed-up (the machine is shared with other jobs: read it as a lower bound);
* the 600-cell under ``--time-limit 10`` as a user runs it (default options: the machine's
  cores) against ``--workers 1`` (the half-width each reached: the ±1 % in 10 s target), and the
  120-cell under a time limit, ``--method frontier`` (the default there, ends fixed by symmetry
  when its race says so) against the same with free ends (``use_symmetry=False``) and against
  ``smc`` (projected time to ±10 %; heavy-tailed there, see the notes).
  The load average is recorded beside them.
"""

from __future__ import annotations

import os

from bench.baselines import knuth_naive_estimate, smallest_level_subgraph
from bench.harness import measure, row, side, skipped_side
from bench.sis_baseline import sis_estimate
from routesearch import orientation_set
from routesearch.errors import InvalidInputError
from routesearch.search.estimate import estimate_route_count
from routesearch.search.problem import RouteProblem

__all__ = ["TARGET", "run"]

#: Relative half-width the projections aim at.
TARGET = 0.01


def _t_target(seconds: float, rel: float) -> float:
    return seconds * (rel / TARGET) ** 2


def _ours(ctx, s600, samples, runs, workers=1):
    t = measure(
        lambda: estimate_route_count(s600, samples=samples, seed=ctx.seed, workers=workers),
        runs=runs,
    )
    r = t.result
    rel = r.relative_half_width
    return (
        t,
        r,
        side(
            f'estimate_route_count(orientation_set("600-cell"), samples={samples:,}, '
            f"seed={ctx.seed}, workers={workers}); CLI: routesearch estimate -p 600-cell "
            f"--samples {samples} --workers {workers}",
            short=f"estimate (smc, {workers} worker{'s' if workers > 1 else ''})",
            median_s=_t_target(t.median, rel),
            runs=t.runs,
            proved_optimal="estimate (no proof)",
            extrapolated=True,
            note=(
                f"measured {t.median:.3g} s for {r.samples:,} particles ({r.batches} batches): "
                f"estimate {r.estimate:.4g} ± {rel:.2%}, batch ESS {r.ess:.1f}; "
                f"{r.samples_per_second:,.0f} particles/s; median shown = projected time to "
                f"±{TARGET:.0%} = s·(h/{TARGET:g})²"
            ),
            measured_s=t.median,
            relative_half_width=rel,
            estimate=r.estimate,
            ci=[r.ci_low, r.ci_high],
            samples_per_second=r.samples_per_second,
        ),
    )


def _sis(ctx, probes, runs):
    problem = RouteProblem("600-cell")
    t = measure(lambda: sis_estimate(problem, samples=probes, seed=ctx.seed), runs=runs)
    r = t.result
    rel = (r["ci_high"] - r["ci_low"]) / 2 / r["estimate"]
    return side(
        f'sis_estimate(RouteProblem("600-cell"), samples={probes:,}) (bench/sis_baseline.py)',
        short="independent probes with pruning (sis)",
        median_s=_t_target(t.median, rel),
        runs=t.runs,
        proved_optimal="estimate (no proof)",
        extrapolated=True,
        note=(
            f"measured {t.median:.3g} s for {probes:,} probes: estimate {r['estimate']:.4g} "
            f"± {rel:.2%} (ESS {r['ess']:.0f}); median shown = projected time to ±{TARGET:.0%}"
        ),
        measured_s=t.median,
        relative_half_width=rel,
        estimate=r["estimate"],
    )


def _naive(ctx, probes, runs):
    h = smallest_level_subgraph("600-cell", "quotient")
    t = measure(lambda: knuth_naive_estimate(h, probes=probes, seed=ctx.seed), runs=runs)
    nb = t.result
    if nb["completed_probes"] == 0:
        return skipped_side(
            "knuth_naive_estimate",
            f"none of {probes:,} naive probes completed a route; no interval",
            short="naive Knuth probes (numpy)",
        )
    rel = nb["half_width"] / nb["estimate"]
    return side(
        f"naive Knuth random probes, uniform, no pruning (bench/baselines.py), probes={probes:,}",
        short="naive Knuth probes (numpy)",
        median_s=_t_target(t.median, rel),
        runs=t.runs,
        proved_optimal="estimate (no proof)",
        extrapolated=True,
        note=(
            f"measured {t.median:.3g} s for {probes:,} probes: estimate {nb['estimate']:.4g} "
            f"± {rel:.1%} ({nb['completed_probes']:,} completed, ESS {nb['ess']:.0f}); median "
            f"shown = projected time to ±{TARGET:.0%}"
        ),
        measured_s=t.median,
        relative_half_width=rel,
        estimate=nb["estimate"],
    )


def _given(**options) -> tuple[str, str]:
    """The options that are not the defaults, as keywords and as flags."""
    given = {k: v for k, v in options.items() if v is not None and v is not True}
    keywords = "".join(f", {k}={v!r}" for k, v in given.items())
    flags = "".join(
        " --no-symmetry" if k == "use_symmetry" else f" --{k.replace('_', '-')} {v}"
        for k, v in given.items()
    )
    return keywords, flags


def _limited(
    s, seconds, target, *, seed, workers=None, method=None, label="", population=None,
    use_symmetry=True,
):  # fmt: skip
    """One run under ``--time-limit seconds``; None options are the defaults (not given)."""
    options = {"workers": workers, "method": method, "population": population,
               "use_symmetry": use_symmetry}  # fmt: skip
    try:
        r = estimate_route_count(
            s, time_limit=seconds, seed=seed, **{k: v for k, v in options.items() if v is not None}
        )
    except InvalidInputError as exc:  # e.g. too few batches in the time limit
        return skipped_side(f"estimate ({method or 'auto'})", str(exc), short=label or method)
    rel = r.relative_half_width or float("inf")
    keywords, flags = _given(**options)
    return side(
        f'estimate_route_count(orientation_set("{r.name}"), time_limit={seconds:g}{keywords}); '
        f"CLI: routesearch estimate -p {r.name} --time-limit {seconds:g}{flags}",
        short=label or f"{r.estimator}, {r.workers} process(es)",
        median_s=seconds * (rel / target) ** 2,
        runs=1,
        proved_optimal="estimate (no proof)",
        extrapolated=True,
        note=(
            f"measured {r.seconds:.3g} s: estimate {r.estimate:.4g}, 95% CI {r.ci_low:.4g} .. "
            f"{r.ci_high:.4g} (±{rel:.2%}), {r.batches} batches, batch ESS {r.ess:.3g}; load "
            f"average {os.getloadavg()[0]:.2f}; median shown = projected time to ±{target:.0%}"
            + (f"; symmetry: {r.symmetry}" if getattr(r, "symmetry", "") else "")
        ),
        measured_s=r.seconds,
        relative_half_width=rel,
        estimate=r.estimate,
        ci=[r.ci_low, r.ci_high],
        batch_ess=r.ess,
        batches=r.batches,
    )


def _time_limited_rows(ctx, s600) -> list[dict]:
    secs = 2 if ctx.quick else 10
    pop = 100 if ctx.quick else 1000
    quick = {"population": pop} if ctx.quick else {}
    default = _limited(s600, secs, TARGET, seed=ctx.seed, label="default options", **quick)
    one = _limited(s600, secs, TARGET, seed=ctx.seed, workers=1, label="--workers 1", **quick)
    rows = [
        row(
            "estimate",
            f"600-cell estimate under --time-limit {secs} as a user runs it (default options: "
            f"the machine's cores) vs 1 worker (projected time to ±{TARGET:.0%})",
            default,
            one,
        )  # fmt: skip
    ]
    s120 = orientation_set("120-cell")
    secs = 20 if ctx.quick else (60 if ctx.long else 30)
    kw = {"seed": ctx.seed, "workers": 2, "method": "frontier", "population": 2 * pop}
    fr = _limited(s120, secs, 0.1, label="frontier, ends fixed by symmetry (default)", **kw)
    free = _limited(s120, secs, 0.1, label="frontier, free ends", use_symmetry=False, **kw)
    sm = _limited(s120, secs, 0.1, seed=ctx.seed, workers=2, method="smc", population=pop)
    head = f"120-cell estimate under --time-limit {secs}, 2 workers: frontier (the default there)"
    tail = " (projected time to ±10%; heavy-tailed, the projections are optimistic)"
    rows.append(row("estimate", head + " vs the same with free ends" + tail, fr, free))
    rows.append(
        row(
            "estimate",
            head + " vs smc" + tail + "; the smc estimate is far below the frontier one: read "
            "the estimates in the notes",
            fr,
            sm,
        )  # fmt: skip
    )
    return rows


def run(ctx) -> list[dict]:
    work = f"estimate the optimal routes of the 600-cell quotient, free ends: time to ±{TARGET:.0%}"
    s600 = orientation_set("600-cell")
    samples = 4_000 if ctx.quick else 60_000
    probes = 2_000 if ctx.quick else 20_000
    runs = 1 if ctx.quick else 2
    estimate_route_count(s600, samples=40, seed=0)  # compile / load the kernels first
    t1, r1, ours = _ours(ctx, s600, samples, runs)
    rows = [
        row("estimate", work + " vs independent probes", ours, _sis(ctx, probes, runs)),
        row("estimate", work + " vs naive Knuth probes", ours, _naive(ctx, 10 * probes, 1)),
    ]
    t2, r2, _ = _ours(ctx, s600, samples, runs, workers=2)
    same = r1.estimate == r2.estimate and r1.ci_high == r2.ci_high
    two = side(
        f"estimate_route_count(..., samples={samples:,}, workers=2)",
        t2,
        short="estimate, 2 workers",
        proved_optimal="estimate (no proof)",
        note=f"estimate identical to 1 worker: {same}; {r2.samples_per_second:,.0f} particles/s",
    )
    one = side(
        f"estimate_route_count(..., samples={samples:,}, workers=1)",
        t1,
        short="estimate, 1 worker",
        proved_optimal="estimate (no proof)",
        note=f"{r1.samples_per_second:,.0f} particles/s",
    )
    rows.append(
        row(
            "estimate",
            f"600-cell estimate, {samples:,} particles: 2 worker processes vs 1 (speed-up; "
            "shared machine)",
            two,
            one,
        )
    )
    rows += _time_limited_rows(ctx, s600)
    ctx.facts["estimate_600cell_workers_identical"] = same
    ctx.facts["estimate_600cell_speedup_2_workers"] = t1.median / t2.median
    ctx.facts["estimate_600cell"] = {
        "estimate": r1.estimate,
        "ci": [r1.ci_low, r1.ci_high],
        "relative_half_width": r1.relative_half_width,
        "log10": r1.log10_estimate,
        "seconds_1_worker": t1.median,
        "seconds_2_workers": t2.median,
    }
    return rows
