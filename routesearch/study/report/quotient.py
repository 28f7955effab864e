"""Report section: the quotient metric, where it disagrees with Table 1, and the graph it gives."""

from __future__ import annotations

import numpy as np
import pandas as pd

from routesearch.core.angles import symbolic_angle
from routesearch.core.graph import quotient_graph
from routesearch.core.metrics import angle_matrix, rotation_angle_matrix
from routesearch.study.paper import paper_claims, verify_table1
from routesearch.study.report.context import BuildContext, FigureRef
from routesearch.study.report.markup import fmt_fixed, frame_markdown, symbol_grid
from routesearch.study.report.table1 import grid_frame
from routesearch.study.tables import metric_disagreements

__all__ = ["TITLE", "build"]

TITLE = "The quotient metric and where it disagrees with Table 1"


def _span(values: list[int]) -> str:
    return str(values[0]) if len(values) == 1 else f"{min(values)} to {max(values)}"


def _graph_figure(ctx: BuildContext, vertices) -> FigureRef:
    from routesearch.study.plotting.graphs import plot_route_graph, shortest_level_groups
    from routesearch.study.plotting.style import pyplot

    route = paper_claims()["route"]["labels"]
    gp = quotient_graph(vertices, "paper")
    gq = quotient_graph(vertices, "quotient")
    both = [(u, w) for u, w, e in gp.edges(data=True) if e["level"] == 0]
    only_q = [
        (u, w)
        for u, w, e in gq.edges(data=True)
        if e["level"] == 0 and gp.edges[u, w]["level"] != 0
    ]
    fig, ax = pyplot().subplots(figsize=(7.5, 8.0))
    plot_route_graph(
        gq,
        route,
        ax,
        edge_sets=[
            (both, {"color": "0.45", "lw": 0.9}, "π/3 under both metrics"),
            (
                only_q,
                {"color": "tab:blue", "lw": 0.8, "ls": "--", "alpha": 0.7},
                "π/3 only under the quotient metric (paper: 2π/3)",
            ),
        ],
        node_labels={k: f"λ({k})" for k in gq.nodes},
        group_label="orientations π/2 apart (rotation angle π): no π/3 edge inside",
    )
    fig.tight_layout()
    groups = shortest_level_groups(gq)
    names = "; ".join("{" + ", ".join(f"λ({k})" for k in g) + "}" for g in groups)
    return ctx.add_figure(
        "quotient_graph_24cell",
        fig,
        f"The 24-cell's twelve orientations and their shortest-level (π/3) edges under the "
        f"quotient metric. They fall into {len(groups)} groups of {len(groups[0])} ({names}): "
        "inside a group every pair is π/2 apart, across groups every pair is π/3 apart, so the "
        f"graph is complete {len(groups)}-partite. Grey: edges of both metrics; dashed blue: "
        "edges only the quotient metric has. Red arrows: the paper's route "
        + " → ".join(map(str, route))
        + ", numbered by step; gold: its start.",
    )


def build(ctx: BuildContext) -> str:
    """The quotient-metric table, the disagreeing cells and why, and the quotient graph."""
    v = verify_table1()
    aq = angle_matrix(v.vertices, "quotient")
    sq = symbol_grid(aq)
    dis = metric_disagreements(v.vertices)
    ctx.data["quotient_table"] = {"symbols": sq, "disagreements": dis}
    ctx.writer.csv("data/table1_quotient_metric.csv", grid_frame(sq))
    dots = sorted({fmt_fixed(d["dot"], 6) for d in dis})
    cells = pd.DataFrame(
        {
            "cell (i,j)": [f"({d['row']},{d['col']})" for d in dis],
            "λ(i)·λ(j)": [fmt_fixed(d["dot"], 6) for d in dis],
            "paper metric": [d["paper"] for d in dis],
            "quotient metric": [d["quotient"] for d in dis],
        }
    )
    # Nearest-neighbour degree in each metric on the 24-cell: how much the choice matters.
    deg = {}
    for metric in ("paper", "quotient"):
        g = quotient_graph(v.vertices, metric)
        deg[metric] = sorted(
            {sum(1 for _, _, e in g.edges(n, data=True) if e["level"] == 0) for n in g.nodes}
        )
    ctx.data["quotient_table"]["nn_degree"] = deg
    ctx.notes["metric"] = (
        f"Metric: {len(dis)} of the 66 pairs of Table 1 differ between the paper's metric and the "
        f"distance between orientations: the paper's {sorted({d['paper'] for d in dis})[0]} "
        "there is the arc to the chosen representative, while the orientations are "
        f"{sorted({d['quotient'] for d in dis})[0]} apart ({ctx.section_ref('quotient')})."
    )
    rot = rotation_angle_matrix(v.vertices)
    ap = angle_matrix(v.vertices, "paper")
    pairs = [(d["row"] - 1, d["col"] - 1) for d in dis]
    rot_dis = ", ".join(
        sorted({symbolic_angle(rot[i, j]) or fmt_fixed(rot[i, j]) for i, j in pairs})
    )
    third = np.isclose(ap, np.pi / 3) & np.isclose(aq, np.pi / 3)
    rot_agree = ", ".join(sorted({symbolic_angle(x) or fmt_fixed(x) for x in rot[third]}))
    fig = _graph_figure(ctx, v.vertices)
    return f"""The same twelve orientations under the `quotient` metric arccos|λ⁽ⁱ⁾·λ⁽ʲ⁾| (S³ arcs):

{frame_markdown(grid_frame(sq, lower_only=True))}

The two metrics disagree on {len(dis)} of the 66 pairs:

{frame_markdown(cells)}

**Why:** in every disagreeing cell λ(i)·λ(j) = {" / ".join(dots)}, so the paper metric gives
arccos(λ(i)·λ(j)) = {" / ".join(sorted({d["paper"] for d in dis}))}, the arc to the
*representative* λ(j); but −λ(j) is the same orientation and lies at
arccos|λ(i)·λ(j)| = {" / ".join(sorted({d["quotient"] for d in dis}))}. The printed Table 1 is
correct for the representatives it uses, yet those entries are not distances between
orientations: the SO(3) rotation between the two orientations is {rot_dis} in every disagreeing
cell, the same as in every cell where both metrics give π/3 ({rot_agree}). Consequence for route
search: on the shortest level (π/3) an orientation has {_span(deg["paper"])} neighbours under the
paper metric (it depends on the orientation: the paper metric is not symmetric under the
24-cell's rotations) and {_span(deg["quotient"])} under the quotient metric, so the quotient
metric admits many more shortest routes ({ctx.section_ref("counting")}). {fig.Ref} shows the
structure behind this.

{fig.markdown()}
Data: [`data/table1_quotient_metric.csv`](data/table1_quotient_metric.csv).
"""
