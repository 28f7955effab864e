"""Report section: the best of the equal-length optima, and non-stop against rest-to-rest motion.

:func:`build` takes the report's :class:`~routesearch.study.report.context.BuildContext` and
returns its Markdown (figures numbered through ``ctx.add_figure``). It ranks the paper's 4,848
routes from λ(1) (paper metric, paper numbering) under each criterion of
:mod:`routesearch.search.ranking` and the 24-cell quotient optima by turning, says how many are
best and where the paper's route stands, draws the distributions, and compares the rest-to-rest
quintic law with the non-stop motion on the paper's route and the 600-cell route at the same
limits (time, peak |ω| and |α|, profiles).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from routesearch.motion.criteria import motion_criterion
from routesearch.search.listing import optimal_route_array
from routesearch.search.problem import RouteProblem
from routesearch.search.ranking import rank_routes
from routesearch.search.solve import shortest_route
from routesearch.study.paper import paper_claims, paper_vertices
from routesearch.study.report import motion_comparison
from routesearch.study.report.context import BuildContext, FigureRef

__all__ = ["ALPHA_MAX", "OMEGA_MAX", "TITLE", "build"]

TITLE = "The best of the equal-length optima, and motion without stopping"

OMEGA_MAX, ALPHA_MAX = 1.0, 10.0  # rad/s, rad/s^2: the limits


def _standing(res, values_of_paper: float) -> dict:
    tol = res.tolerance if res.tolerance_kind == "absolute" else res.tolerance * res.best_value
    better = int(
        sum(
            c
            for v, c in zip(res.levels, res.level_counts, strict=True)
            if v < values_of_paper - tol
        )
    )
    tied = int(
        sum(
            c
            for v, c in zip(res.levels, res.level_counts, strict=True)
            if abs(v - values_of_paper) <= tol
        )
    )
    return {"value": values_of_paper, "better": better, "tied": tied, "rank": better + 1}


def _paper_ranking(ctx) -> tuple[list[dict], list]:
    q = paper_vertices()
    route = [int(x) for x in paper_claims()["route"]["labels"]]
    problem = RouteProblem(q, metric="paper", start=1)
    routes = optimal_route_array(problem)
    crits: list[tuple[str, object]] = [("turning", "turning")]
    crits.append(("peak-acceleration", motion_criterion("peak-acceleration", speed=OMEGA_MAX)))
    if not ctx.fast:
        crits.append(("time", motion_criterion("time", omega_max=OMEGA_MAX, alpha_max=ALPHA_MAX)))
    rows, results = [], []
    for name, crit in crits:
        res = rank_routes(problem, routes, criterion=crit, top=1)
        own = rank_routes(problem, [route], criterion=crit).best_value
        st = _standing(res, own)
        rows.append(
            {
                "criterion": name,
                "unit": res.unit,
                "count": res.count,
                "best": res.best_value,
                "best_count": res.best_count,
                "best_route": [int(x) for x in res.top_routes[0]],
                "levels": len(res.levels),
                "paper": st,
                "tolerance": f"{res.tolerance:g} {res.tolerance_kind}",
            }
        )
        results.append(res)
    return rows, results


def _quotient_turning():
    return rank_routes(RouteProblem("24-cell"), top=3)


def _figures(ctx: BuildContext, results, quotient) -> FigureRef:
    from routesearch.study.plotting.style import pyplot

    plt = pyplot()

    panels = [(f"paper's 4,848 routes from λ(1): {r.criterion} ({r.unit})", r) for r in results]
    if quotient is not None:
        panels.append(
            (f"24-cell quotient optima: turning (rad), {quotient.count:,} routes", quotient)
        )
    fig, axes = plt.subplots(len(panels), 1, figsize=(8, 2.6 * len(panels)), squeeze=False)
    for ax, (title, r) in zip(axes[:, 0], panels, strict=True):
        ax.bar(r.levels, r.level_counts, width=(np.ptp(r.levels) or 1.0) / 80)
        ax.set_title(title, fontsize=9)
        ax.set_ylabel("routes")
    fig.tight_layout()
    dist = ctx.add_figure(
        "ranking_distributions",
        fig,
        "How the equal-length optima spread under each criterion: number of routes at each "
        "value (the paper's 4,848 routes from λ(1)"
        + ("; the 24-cell quotient optima by turning" if quotient is not None else "")
        + ").",
    )
    plt.close("all")
    return dist


def build(ctx: BuildContext) -> str:
    """Markdown of the section (and its three figures, one CSV)."""
    rows, results = _paper_ranking(ctx)
    quotient = None if ctx.fast else _quotient_turning()
    paper_q = paper_vertices()[[int(x) - 1 for x in paper_claims()["route"]["labels"]]]
    r600 = shortest_route("600-cell", "quotient", time_limit=60).to_route()
    comps, profiles, across = [], {}, []
    for name, q, shortest in (
        ("paper's 24-cell route (paper metric)", paper_q, False),
        ("600-cell route (quotient metric)", r600.quaternions, True),
    ):
        c, p = motion_comparison.compare(name, q, shortest)
        comps.append(c)
        profiles[name] = p
        across += motion_comparison.sweep(name, q, shortest)
    ctx.data["motion_ranking"] = {
        "paper_routes": rows,
        "comparison": comps,
        "across_alpha": across,
        "quotient_turning": None if quotient is None else quotient.to_dict(),
    }
    qt = ctx.data["motion_ranking"]["quotient_turning"]
    if qt is not None:  # a measured wall time: timings.json, not the reproducible report.json
        ctx.timings["ranking_quotient_turning_s"] = qt.pop("seconds", None)
    ctx.writer.csv(
        "data/ranking_paper_routes.csv",
        pd.DataFrame(
            [
                [
                    r["criterion"],
                    r["unit"],
                    f"{r['best']:.12g}",
                    r["best_count"],
                    f"{r['paper']['value']:.12g}",
                    r["paper"]["rank"],
                    r["paper"]["tied"],
                ]
                for r in rows
            ],
            columns=[
                "criterion",
                "unit",
                "best",
                "best_count",
                "paper_value",
                "paper_rank",
                "paper_tied",
            ],
        ),
    )
    dist = _figures(ctx, results, quotient)
    text = _markdown(rows, quotient, ctx.fast, dist)
    figs = motion_comparison.figures(ctx, profiles, across)
    return text + "\n" + motion_comparison.markdown(comps, across, figs)


def _markdown(rows, quotient, fast: bool, dist: FigureRef) -> str:
    out = [
        "Every optimal route has the same length; they differ in the motion they make. Each "
        "criterion is computed on the quaternions the motion uses (the paper metric: its "
        "representatives as given; the quotient metric: sign-aligned, each step the short "
        "way). *Turning* sums, over the interior nodes, the angle on S³ between the outgoing "
        "arc and the continuation of the incoming one. *Peak acceleration* is the largest "
        f"|α| of the non-stop path flown at a constant {OMEGA_MAX:g} rad/s; *time* the "
        f"shortest non-stop traversal under |ω| ≤ {OMEGA_MAX:g} rad/s and "
        f"|α| ≤ {ALPHA_MAX:g} rad/s². Smaller is better.\n",
        "| criterion | routes | best value | routes at best | tie tolerance | the paper's "
        "route | its rank |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        p = r["paper"]
        out.append(
            f"| {r['criterion']} ({r['unit']}) | {r['count']:,} | {r['best']:.6f} | "
            f"{r['best_count']} | {r['tolerance']} | {p['value']:.6f} | {p['rank']:,} "
            f"(tied with {p['tied'] - 1:,} others) |"
        )
    if fast:
        out.append(
            "\n(Fast build: the time criterion and the 24-cell quotient ranking are "
            "computed only in the full build.)"
        )
    if quotient is not None:
        out.append(
            f"\nAll {quotient.count:,} directed 24-cell quotient optima by turning: best "
            f"{quotient.best_value:.6f} rad, attained by {quotient.best_count:,} routes "
            f"(ties within {quotient.tolerance:g} rad), {len(quotient.levels)} distinct "
            f"values up to {quotient.levels[-1]:.6f} rad; first best route "
            f"{' → '.join(str(int(x)) for x in quotient.top_routes[0])}."
        )
    out.append(f"\n{dist.Ref} shows the distributions.\n\n{dist.markdown()}")
    return "\n".join(out) + "\n"
