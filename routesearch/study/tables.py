"""Tabular summaries shared by the command line and the report: data first, text second."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from routesearch.core.angles import symbolic_angle
from routesearch.core.metrics import angle_matrix, distance_levels
from routesearch.core.orientations import orientation_set
from routesearch.core.polytopes import POLYTOPES

if TYPE_CHECKING:  # pragma: no cover
    import pandas as pd

__all__ = [
    "markdown",
    "markdown_table",
    "metric_disagreements",
    "polytope_summary",
    "table1_markdown",
]


def polytope_summary() -> list[dict]:
    """One row per polytope: vertex count, quotient size, smallest angle, degree, levels.

    Examples
    --------
    >>> [r["orientations"] for r in polytope_summary()]
    [4, 8, 12, 60, 300]
    """
    rows = []
    for name, nverts in POLYTOPES.items():
        s = orientation_set(name)
        a = angle_matrix(s.quaternions, "quotient")
        values, level = distance_levels(a)
        degree = (level == 0).sum(axis=1)
        arc = float(values[0])
        rows.append(
            {
                "polytope": name,
                "vertices": nverts,
                "orientations": len(s),
                "min_arc_rad": arc,
                "min_arc_deg": float(np.degrees(arc)),
                "min_arc_symbol": symbolic_angle(arc),
                "min_rotation_rad": 2 * arc,
                "min_rotation_deg": float(np.degrees(2 * arc)),
                "min_rotation_symbol": symbolic_angle(2 * arc),
                # vertex-transitive: one degree for all; report min == max as a check
                "nn_degree": int(degree.min()) if degree.min() == degree.max() else None,
                "distance_levels": int(len(values)),
            }
        )
    return rows


def metric_disagreements(vertices) -> list[dict]:
    """Pairs (i > j, 1-based) where the paper and quotient metrics give different angles."""
    p = angle_matrix(vertices, "paper")
    q = angle_matrix(vertices, "quotient")
    dots = np.asarray(vertices) @ np.asarray(vertices).T
    out = []
    for i in range(len(p)):
        for j in range(i):
            if abs(p[i, j] - q[i, j]) > 1e-9:
                out.append(
                    {
                        "row": i + 1,
                        "col": j + 1,
                        "dot": float(dots[i, j]),
                        "paper": symbolic_angle(p[i, j]) or f"{p[i, j]:.6f}",
                        "quotient": symbolic_angle(q[i, j]) or f"{q[i, j]:.6f}",
                    }
                )
    return out


def markdown(frame: pd.DataFrame) -> str:
    """A GitHub-flavoured Markdown table of a DataFrame: its columns, then its rows as text.

    Cells are ``str(value)``; None and NaN are empty. (pandas' own ``to_markdown`` needs the
    ``tabulate`` package and pads columns; this keeps tables byte-stable and compact.)

    Examples
    --------
    >>> import pandas as pd
    >>> print(markdown(pd.DataFrame({"a": [1, None], "b": ["x", "y"]}, dtype=object)))
    | a | b |
    | --- | --- |
    | 1 | x |
    |  | y |
    """

    def cell(c) -> str:
        return "" if c is None or (isinstance(c, float) and c != c) else str(c)

    header = [str(c) for c in frame.columns]
    lines = ["| " + " | ".join(header) + " |", "|" + " --- |" * len(header)]
    lines += ["| " + " | ".join(cell(c) for c in row) + " |" for row in frame.itertuples(False)]
    return "\n".join(lines)


def markdown_table(header: list[str], rows: list[list]) -> str:
    """:func:`markdown` of the DataFrame with columns ``header`` and rows ``rows``.

    Examples
    --------
    >>> print(markdown_table(["a", "b"], [[1, 2]]))
    | a | b |
    | --- | --- |
    | 1 | 2 |
    """
    import pandas as pd

    # dtype=object keeps every cell as given (no int -> float promotion where a cell is None).
    return markdown(pd.DataFrame(rows, columns=header, dtype=object))


def table1_markdown(symbols: list[list[str | None]], *, lower_only: bool = False) -> str:
    """Render a 12 x 12 grid of angle symbols with λ(i) headers."""
    n = len(symbols)
    header = [""] + [f"λ({j})" for j in range(1, n + 1)]
    rows = []
    for i in range(n):
        cells = [(symbols[i][j] or "") if (j <= i or not lower_only) else "" for j in range(n)]
        rows.append([f"λ({i + 1})"] + cells)
    return markdown_table(header, rows)
