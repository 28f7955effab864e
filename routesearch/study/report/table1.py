"""Report section: Table 1 computed next to printed, the vertex list, the heat maps."""

from __future__ import annotations

import numpy as np
import pandas as pd

from routesearch.core.angles import symbolic_angle
from routesearch.core.metrics import angle_matrix
from routesearch.study.paper import printed_vertices, verify_table1
from routesearch.study.report.context import BuildContext, FigureRef
from routesearch.study.report.markup import fmt_fixed, frame_markdown, symbol_grid
from routesearch.study.tables import metric_disagreements

__all__ = ["LABELS", "TITLE", "build", "grid_frame"]

TITLE = "Table 1: computed next to printed"
#: The paper's names of the 24-cell's twelve orientations.
LABELS = [f"λ({k})" for k in range(1, 13)]


def grid_frame(cells, *, lower_only: bool = False) -> pd.DataFrame:
    """A 12 x 12 grid as a DataFrame with a label column (upper triangle blank if asked)."""
    rows = [
        [c if (j <= i or not lower_only) else "" for j, c in enumerate(r)]
        for i, r in enumerate(cells)
    ]
    return pd.DataFrame([[LABELS[i], *r] for i, r in enumerate(rows)], columns=["", *LABELS])


def _heatmaps(ctx: BuildContext, v, computed) -> FigureRef:
    from routesearch.study.plotting.heatmaps import angle_levels, plot_angle_heatmap
    from routesearch.study.plotting.style import pyplot

    plt = pyplot()
    aq = angle_matrix(v.vertices, "quotient")
    levels = angle_levels(v.angles, aq)  # one colour per value, the same in both panels
    names = [symbolic_angle(float(x)) or fmt_fixed(x) for x in levels]
    # One above the other: each panel keeps its width on a narrow screen.
    fig, axes = plt.subplots(2, 1, figsize=(8.2, 14.4))
    as_printed = [(m["row"] - 1, m["col"] - 1) for m in v.mismatches_as_printed]
    as_printed += [(j, i) for i, j in as_printed]
    plot_angle_heatmap(
        v.angles,
        axes[0],
        labels=LABELS,
        symbols=computed,
        levels=levels,
        level_labels=names,
        highlight=as_printed,
        title="Table 1 computed, paper metric arccos(λ(i)·λ(j))\n"
        "red: cells that change if λ(3) is taken as printed",
    )
    dis = [(d["row"] - 1, d["col"] - 1) for d in metric_disagreements(v.vertices)]
    dis += [(j, i) for i, j in dis]
    plot_angle_heatmap(
        aq,
        axes[1],
        labels=LABELS,
        symbols=symbol_grid(aq),
        levels=levels,
        level_labels=names,
        highlight=dis,
        title="Quotient metric arccos|λ(i)·λ(j)|\nred: cells where the two metrics disagree",
    )
    fig.tight_layout()
    cells = ", ".join(f"({m['row']},{m['col']})" for m in v.mismatches_as_printed) or "none"
    fig_ref = ctx.add_figure(
        "table1_heatmap",
        fig,
        "Table 1 as computed under the paper's metric (top) and the same twelve orientations "
        f"under the quotient metric (bottom), one colour per value ({', '.join(names)}). Top, "
        f"outlined: the cells that λ(3) as printed would break ({cells}); bottom, outlined: the "
        "cells where the two metrics disagree.",
    )
    return fig_ref


def build(ctx: BuildContext) -> str:
    """Table 1 computed and compared cell by cell with the transcribed printed table."""
    v = verify_table1()
    computed = symbol_grid(v.angles)
    combined = [
        [
            c if c == v.printed[i][j] else f"**{c}** (printed {v.printed[i][j]})"
            for j, c in enumerate(row)
        ]
        for i, row in enumerate(computed)
    ]
    ctx.writer.csv("data/table1_paper_metric.csv", grid_frame(computed))
    ctx.writer.csv("data/table1_printed.csv", grid_frame(v.printed))
    ctx.writer.csv(
        "data/table1_paper_metric_radians.csv",
        grid_frame([[fmt_fixed(x, 12) for x in row] for row in v.angles]),
    )
    printed = printed_vertices()
    vertices = pd.DataFrame(
        {
            "label": LABELS,
            "printed": ["(" + ", ".join(fmt_fixed(c, 1) for c in p) + ")" for p in printed],
            "used here": ["(" + ", ".join(fmt_fixed(c, 1) for c in q) + ")" for q in v.vertices],
            "": [
                "" if np.allclose(p, q) else "**corrected**"
                for p, q in zip(printed, v.vertices, strict=True)
            ],
        }
    )
    ctx.notes["table1"] = v.verdict().splitlines()[0]
    for k, f in enumerate(v.vertex_findings):
        ctx.notes[f"vertex_list{'' if k == 0 else k}"] = f"Vertex list: {f.reason}."
    ctx.data["table1"] = {
        "ok": v.ok,
        "cells_compared": v.cells,
        "mismatches": v.mismatches,
        "mismatches_with_vertices_as_printed": v.mismatches_as_printed,
        "vertex_findings": [f.__dict__ for f in v.vertex_findings],
        "verdict": v.verdict(),
    }
    fig = _heatmaps(ctx, v, computed)
    verdict = v.verdict().replace("\n", "\n\n")
    return f"""The twelve representatives in the paper's numbering, as printed and as used:

{frame_markdown(vertices)}

Table 1 computed, ϑᵢⱼ = arccos(λ⁽ⁱ⁾·λ⁽ʲ⁾) (paper metric, an S³ arc: the body turns by twice
it), lower triangle; a cell shows "**computed** (printed …)" wherever the printed table differs:

{frame_markdown(grid_frame(combined, lower_only=True))}

**Verdict** ({v.cells} cells compared, {len(v.mismatches)} mismatches):

{verdict}

{fig.Ref} shows both tables as heat maps.

{fig.markdown()}
Data: [`data/table1_paper_metric.csv`](data/table1_paper_metric.csv) (symbols),
[`data/table1_paper_metric_radians.csv`](data/table1_paper_metric_radians.csv),
[`data/table1_printed.csv`](data/table1_printed.csv) (transcribed).
"""
