"""Report section: how many optimal routes (exact counts, classes up to symmetry, the listing)."""

from __future__ import annotations

import pandas as pd

from routesearch import RouteProblem, count_optimal_routes, route_orbits, write_optimal_routes
from routesearch.core.orientations import orientation_set
from routesearch.study.paper import paper_claims
from routesearch.study.report.context import BuildContext
from routesearch.study.report.markup import fmt_angle, fmt_int, frame_markdown

__all__ = ["COUNT_VARIANTS", "LISTING", "TITLE", "build"]

TITLE = "How many optimal routes?"
COUNT_VARIANTS: tuple[tuple[str, dict], ...] = (
    ("free ends", {}),
    ("start λ(1) / label 1", {"start": 1}),
    ("closed tour", {"closed": True}),
)
#: The listing of every optimal route from λ(1) under the paper's metric.
LISTING = "data/optimal_routes_24cell_paper_start1.csv"


def _exact_counts(ctx: BuildContext) -> str:
    rows = []
    ctx.data["counts"] = []
    ctx.timings["count_s"] = {}
    for p in ("16-cell", "tesseract", "24-cell"):
        oset = orientation_set(p)
        for metric in ("quotient", "paper"):
            for variant, kw in COUNT_VARIANTS:
                res = count_optimal_routes(oset, metric, **kw)
                d = res.to_dict()
                ctx.timings["count_s"][f"{p}/{metric}/{variant}"] = d.pop("seconds", None)
                ctx.data["counts"].append({"polytope": p, "variant": variant, **d})
                rows.append(
                    [
                        p,
                        metric,
                        variant,
                        fmt_angle(res.optimal_length, max_denominator=60),
                        fmt_int(res.count),
                        fmt_int(res.count_undirected),
                        "yes" if res.all_smallest else "no",
                        "exact (DP)" if res.exact else "not exact",
                    ]
                )
    claims = paper_claims()
    by = {(c["polytope"], c["metric"], c["variant"]): c for c in ctx.data["counts"]}
    pc = by[("24-cell", "paper", "start λ(1) / label 1")]
    qc = by[("24-cell", "quotient", "start λ(1) / label 1")]
    ctx.notes["shortest_count"] = (
        f'The paper selects "{claims["shortest_count"]["value"]}" shortest routes; computed '
        f"here (24-cell, from λ(1)): {fmt_int(pc['count'])} optimal routes of length "
        f"{pc['optimal_length_symbol']} under the paper's own metric and {fmt_int(qc['count'])} "
        "under the quotient metric"
        + (
            f", every one with all steps {pc['smallest_step_symbol']}."
            if pc["all_smallest"] and qc["all_smallest"]
            else "."
        )
    )
    conventions = "\n".join(f"- {c}" for c in sorted({c["convention"] for c in ctx.data["counts"]}))
    columns = [
        "polytope",
        "metric",
        "variant",
        "optimal length (sum of S³ arcs)",
        "directed routes",
        "undirected",
        "all steps smallest?",
        "kind",
    ]
    return f"""### Exact counts (16-cell, tesseract, 24-cell)

Counted by `routesearch.count_optimal_routes`, an exhaustive subset dynamic programme that counts
without listing. Counting conventions:

{conventions}

{frame_markdown(pd.DataFrame(rows, columns=columns))}
"""


def _orbits(ctx: BuildContext) -> str:
    cases = [("paper", {"start": 1}), ("paper", {})]
    if not ctx.fast:
        cases.append(("quotient", {"start": 1}))
    s = orientation_set("24-cell")
    rows = []
    ctx.data["orbits_24cell"] = []
    for metric, kw in cases:
        o = route_orbits(s, metric, **kw)
        fields = {k: v for k, v in o.to_dict().items() if k != "representatives"}
        ctx.data["orbits_24cell"].append({"metric": metric, **kw, **fields})
        rows.append(
            [
                metric,
                "λ(1)" if kw.get("start") else "free",
                fmt_int(o.automorphisms),
                fmt_int(o.group_order),
                fmt_int(o.total),
                fmt_int(o.orbits),
                ", ".join(f"{fmt_int(n)} of size {k}" for k, n in sorted(o.orbit_sizes.items())),
            ]
        )
    note = "" if not ctx.fast else "\n*Fast build: the quotient-metric case was skipped.*\n"
    columns = [
        "metric",
        "start",
        "graph automorphisms",
        "group acting on routes",
        "routes",
        "classes",
        "class sizes",
    ]
    return f"""### Up to symmetry (24-cell)

Optimal routes that are images of each other under a symmetry of the weighted graph (a label
permutation preserving every distance level, with reversal where it maps the set of routes to
itself) are one class (`routesearch.route_orbits`):

{frame_markdown(pd.DataFrame(rows, columns=columns))}
{note}"""


def _listing(ctx: BuildContext) -> str:
    path = ctx.writer.path(LISTING, "text")
    problem = RouteProblem("24-cell", metric="paper", start=1)
    res = write_optimal_routes(problem, path, fmt="csv", progress=False)
    ctx.timings["listing_24cell_paper_start1_s"] = float(res.seconds)
    claims = paper_claims()
    paper_route = ",".join(map(str, claims["route"]["labels"]))
    lines = path.read_text(encoding="utf-8").splitlines()[1:]
    position = lines.index(paper_route) + 1 if paper_route in lines else None
    ctx.data["listing_24cell_paper_start1"] = {
        "file": LISTING,
        "written": int(res.written),
        "paper_route_position": position,
    }
    where = (
        f"it is route number {fmt_int(position)} of {fmt_int(len(lines))} in lexicographic order"
        if position
        else "it is NOT among them"
    )
    return f"""### Every optimal route from λ(1) under the paper's metric

All {fmt_int(res.written)} are listed in [`{LISTING}`]({LISTING}) (one route per line, labels in
visiting order, lexicographic order; `routesearch.write_optimal_routes`). The paper's route
{" → ".join(map(str, claims["route"]["labels"]))}: {where}.
"""


def build(ctx: BuildContext) -> str:
    """Exact counts, the classes up to symmetry, the listing from λ(1), then the estimates."""
    from routesearch.study.report import estimates_frontier, estimates_smc, estimates_symmetry

    parts = [_exact_counts(ctx), _orbits(ctx), _listing(ctx)]
    later = [estimates_smc.build(ctx), estimates_frontier.build(ctx), estimates_symmetry.build(ctx)]
    return "\n".join([*parts, *later])
