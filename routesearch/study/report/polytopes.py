"""Report section: the five polytopes (vertices, orientations, smallest angles, degrees)."""

from __future__ import annotations

import pandas as pd

from routesearch.core.orientations import orientation_set
from routesearch.core.polytopes import POLYTOPES
from routesearch.study.paper import paper_claims
from routesearch.study.report.context import BuildContext
from routesearch.study.report.markup import fmt_fixed, frame_markdown
from routesearch.study.tables import polytope_summary

__all__ = ["TITLE", "build"]

TITLE = "The five polytopes"


def _angle_cell(symbol, rad: float, deg: float) -> str:
    return f"{symbol or fmt_fixed(rad)} ({fmt_fixed(deg, 4)}°)"


def build(ctx: BuildContext) -> str:
    """The polytope table (rotation angle first), and the paper's vertex counts checked."""
    rows = polytope_summary()
    ctx.data["polytopes"] = rows
    claims = paper_claims()
    printed = claims["vertex_counts"]["value"]
    ok = all(printed[name] == POLYTOPES[name] for name in POLYTOPES)
    n120 = len(orientation_set("120-cell"))
    raw = pd.DataFrame(rows)
    ctx.writer.csv(
        "data/polytopes.csv",
        raw.map(lambda v: fmt_fixed(v, 12) if isinstance(v, float) else v),
    )
    table = pd.DataFrame(
        {
            "polytope": raw["polytope"],
            "vertices": raw["vertices"],
            "orientations (quotient)": raw["orientations"],
            "smallest rotation angle (SO(3))": [
                _angle_cell(r["min_rotation_symbol"], r["min_rotation_rad"], r["min_rotation_deg"])
                for r in rows
            ],
            "smallest S³ arc (half of it)": [
                _angle_cell(r["min_arc_symbol"], r["min_arc_rad"], r["min_arc_deg"]) for r in rows
            ],
            "nearest-neighbour degree": raw["nn_degree"],
            "distance levels": raw["distance_levels"],
        }
    )
    ctx.data["paper_vertex_counts_agree"] = ok
    ctx.notes["vertex_counts"] = (
        "Section 1's polytope list names the 24-cell twice (\"двадцатичетырехчейник (24), "
        'двадцатичетырехчейник (600)"); the second, with 600 vertices, is the 120-cell.'
    )
    counts = ", ".join(f"{k} ({v})" for k, v in printed.items())
    agree_120 = "agrees" if n120 == claims["orientations_120cell"]["value"] else "DISAGREES"
    return f"""Vertices from closed-form coordinates (nothing downloaded), as unit quaternions; the
quotient keeps one representative per antipodal pair (`routesearch polytopes`). The smallest
angle is under the `quotient` metric; the nearest-neighbour degree is the same at every orientation
(vertex-transitivity, checked).

{frame_markdown(table)}

The vertex counts the paper prints in section 1 ({counts}) {"agree" if ok else "DISAGREE"} with
the computed ones, although the printed list names the 24-cell twice:
"{claims["vertex_counts"]["quote"]}"; the polytope with 600 vertices is the 120-cell. The
conclusion's "three hundred" orientations for the 120-cell: computed {n120} ({agree_120}).

Data: [`data/polytopes.csv`](data/polytopes.csv).
"""
