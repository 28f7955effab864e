"""The report's opening: title, what the study is, the paper cited, how to rebuild."""

from __future__ import annotations

from routesearch.study.report.context import BuildContext

__all__ = ["PAPER_CITATION", "build"]

#: The paper as its own text identifies it: it names no journal, year or DOI.
PAPER_CITATION = (
    "E. A. Mityushov, N. E. Misyura, S. A. Berestova, *Smooth movement of a rigid body in "
    "orientational space along the shortest path through the uniform lattice of the points on "
    "SO(3)* (Russian title: «Плавное перемещение твердого тела в пространстве ориентаций по "
    "кратчайшей траектории через узлы однородной решетки на группе SO(3)»), Ural Federal "
    "University named after B. N. Yeltsin, Ekaterinburg. The text gives no journal, year or DOI; "
    "its latest reference is dated 21 January 2017"
)


def build(ctx: BuildContext) -> str:
    """Title and introduction (Markdown, with the ``#`` heading)."""
    mode = " (fast build: `--fast`)" if ctx.fast else ""
    return f"""# routesearch: the study{mode}

A reproduction and audit of the paper below: orientations from the vertices of the regular
4-polytopes (as unit quaternions, one per antipodal pair), the shortest route through all of them,
the count of such routes, and the smooth quaternion interpolation along the route.

**Paper:** {PAPER_CITATION}.

**Rebuild:** `make reports` (runs `routesearch report --out reports`). Every number and figure
below is computed by `routesearch` in the same run; nothing is copied in by hand. The text files
(`README.md`, `index.html`, `viewer_24cell.html`, `*.csv`, `*.json`) are byte-for-byte
reproducible, except `timings.json`, which holds this build's measured wall times; it is
therefore excluded from the reproducibility check and not committed (solve times are quoted from
`make bench`). `manifest.json` lists every file with the SHA-256 of each reproducible text file.
`index.html` is this page with the figures embedded; the figures are SVG (and one GIF) without
timestamps or software tags, so they (and hence `index.html`) repeat byte for byte with the same
matplotlib and fonts. From {ctx.section_ref("routes")} to {ctx.section_ref("claims")} the
report quotes exact results (proved optima, exhaustive counts) and seeded estimates;
{ctx.section_ref("benchmarks")} quotes `benchmarks.md`, which `make bench` writes and which
changes only when the benchmarks are re-run.
"""
