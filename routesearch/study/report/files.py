"""The list of the report directory's files, written last."""

from __future__ import annotations

import pandas as pd

from routesearch.study.report.context import ReportWriter
from routesearch.study.report.markup import frame_markdown

__all__ = ["FIXED_FILES", "TITLE", "build"]

TITLE = "Files in this directory"

#: Files every build writes, and what they are.
FIXED_FILES = {
    "README.md": "this report",
    "index.html": "this report as one self-contained HTML page (figures embedded)",
    "report.json": "every number of the report, machine-readable",
    "manifest.json": "the files of this build, with SHA-256 of each reproducible text file",
    "timings.json": "this build's wall times (solver, counts, sections); not reproducible, "
    "not committed",
}

_KINDS = {
    "figures": "figure",
    "data": "data (CSV)",
    "routes": "route file, schema routesearch.route/1",
}


def build(writer: ReportWriter) -> str:
    """The file table (every file this build wrote, and the benchmark's inputs)."""
    rows = [[f"`{k}`", v] for k, v in FIXED_FILES.items()]
    for rel in sorted(writer.written):
        if rel in FIXED_FILES:
            continue
        kind = _KINDS.get(rel.split("/")[0], "")
        if rel.endswith(".html"):
            kind = "interactive 3-D view (self-contained page, plotly embedded)"
        rows.append([f"[`{rel}`]({rel})", kind])
    others = [n for n in ("benchmarks.md", "benchmarks.json") if (writer.out / n).is_file()]
    if (writer.out / "figures" / "scaling.png").is_file():
        others.append("figures/scaling.png")
    for rel in others:
        rows.append([f"[`{rel}`]({rel})", "written by `make bench`, not by this build"])
    table = frame_markdown(pd.DataFrame(rows, columns=["file", "what"]))
    return f"## {TITLE}\n\n{table}\n"
