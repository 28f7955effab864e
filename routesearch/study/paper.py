"""What the paper printed, read critically: its 24-cell vertex list and its Table 1.

The printed data lives in ``data/`` exactly as printed. This module derives the corrections from
the paper's own internal evidence (the vertex list against the table) and compares cell by cell.
"""

from __future__ import annotations

import csv
import io
import itertools
import json
from dataclasses import dataclass, field
from functools import lru_cache
from importlib import resources
from pathlib import Path

import numpy as np

from routesearch.core.angles import parse_angle_symbol, symbolic_angle
from routesearch.core.metrics import angle_matrix
from routesearch.core.orientations import antipode_quotient
from routesearch.core.polytopes import polytope_vertices
from routesearch.core.quaternions import TOL

__all__ = [
    "Table1Verification",
    "VertexListFinding",
    "paper_claims",
    "paper_vertices",
    "printed_table1",
    "printed_vertices",
    "vertex_list_findings",
    "verify_table1",
]


def data_text(name: str) -> str:
    """Text of a file in ``data/``, found from the package's location, not the working directory."""
    local = Path(__file__).resolve().parent.parent / "data" / name
    if local.is_file():
        return local.read_text(encoding="utf-8")
    return resources.files("routesearch.study.data").joinpath(name).read_text(encoding="utf-8")


def _csv_rows(name: str) -> list[dict[str, str]]:
    lines = [ln for ln in data_text(name).splitlines() if not ln.startswith("#")]
    return list(csv.DictReader(io.StringIO("\n".join(lines))))


def printed_vertices() -> np.ndarray:
    """The twelve quaternions λ(1)..λ(12) exactly as printed, shape (12, 4), misprints included."""
    rows = _csv_rows("paper_24cell_vertices.csv")
    return np.array([[float(r[c]) for c in "wxyz"] for r in rows])


def printed_table1() -> list[list[str]]:
    """The printed Table 1 as a full symmetric 12 x 12 grid of symbols (upper half mirrored)."""
    rows = _csv_rows("paper_table1.csv")
    n = len(rows)
    grid = [[""] * n for _ in range(n)]
    for i, r in enumerate(rows):
        for j in range(i + 1):
            grid[i][j] = grid[j][i] = r[str(j + 1)].strip()
    return grid


def paper_claims() -> dict:
    """The paper's numeric claims about routes, with quotes (``data/paper_claims.json``)."""
    return json.loads(data_text("paper_claims.json"))


@dataclass(frozen=True)
class VertexListFinding:
    """A defect in the printed vertex list and how the printed table resolves it."""

    label: int
    printed: tuple[float, ...]
    corrected: tuple[float, ...]
    reason: str


def _table_mismatches(vertices: np.ndarray, printed: list[list[str]]) -> list[tuple[int, int]]:
    a = angle_matrix(vertices, "paper")
    out = []
    for i in range(len(vertices)):
        for j in range(i + 1):
            if abs(parse_angle_symbol(printed[i][j]) - a[i, j]) > 1e-9:
                out.append((i + 1, j + 1))
    return out


@lru_cache(maxsize=1)
def _correction() -> tuple[np.ndarray, tuple[VertexListFinding, ...]]:
    printed = printed_vertices()
    table = printed_table1()
    reps = antipode_quotient(polytope_vertices("24-cell"))
    # Which true representatives does the printed list miss, and which printed rows repeat?
    same = np.abs(np.abs(printed @ reps.T) - 1.0) < TOL
    missing = [k for k in range(len(reps)) if not same[:, k].any()]
    seen: dict[int, int] = {}
    repeated: list[int] = []
    for i in range(len(printed)):
        k = int(np.argmax(same[i]))
        if k in seen:
            repeated.extend([seen[k], i])
        seen[k] = i
    if not missing:
        return printed, ()
    # Try every placement of the missing orientations into the repeated rows; keep the unique
    # one under which the printed table agrees everywhere.

    candidates = []
    for rows in itertools.permutations(sorted(set(repeated)), len(missing)):
        v = printed.copy()
        for r, k in zip(rows, missing, strict=True):
            v[r] = reps[k]
        if len(antipode_quotient(v)) == len(v):
            candidates.append((len(_table_mismatches(v, table)), rows, v))
    candidates.sort(key=lambda c: c[0])
    best_err, rows, fixed = candidates[0]
    findings = []
    for r, k in zip(rows, missing, strict=True):
        others = [c for c in candidates[1:] if c[1] != rows]
        alt = (
            f"; placing it at the other duplicate leaves {others[0][0]} cell(s) wrong"
            if others
            else ""
        )
        dup = [i + 1 for i in repeated if i != r and np.allclose(printed[i], printed[r])]
        findings.append(
            VertexListFinding(
                label=r + 1,
                printed=tuple(printed[r].tolist()),
                corrected=tuple(float(c) + 0.0 for c in reps[k]),
                reason=(
                    f"printed λ({r + 1}) = {_fmt(printed[r])} repeats λ({dup[0] if dup else '?'})"
                    f" and the 24-cell orientation {_fmt(reps[k])} is missing from the list; with "
                    f"λ({r + 1}) = {_fmt(reps[k])} the printed Table 1 has {best_err} wrong "
                    f"cell(s){alt}"
                ),
            )
        )
    return fixed, tuple(findings)


def _fmt(q) -> str:
    def one(c: float) -> str:
        s = symbolic_angle(c * np.pi, max_denominator=2)
        return s.replace("π", "1") if s else f"{c:g}"

    return "(" + ", ".join(one(float(c)).replace("1/2", "½") for c in q) + ")"


def paper_vertices(*, corrected: bool = True) -> np.ndarray:
    """The paper's twelve 24-cell representatives in its numbering, shape (12, 4), ``(w, x, y, z)``.

    Parameters
    ----------
    corrected : bool
        If true (default), the misprinted entry is replaced by the orientation the printed Table 1
        implies (see :func:`vertex_list_findings`).

    Examples
    --------
    >>> paper_vertices()[2].tolist()
    [0.0, 0.0, 1.0, 0.0]
    >>> paper_vertices(corrected=False)[2].tolist()
    [0.0, 0.0, 0.0, 1.0]
    """
    return _correction()[0].copy() if corrected else printed_vertices()


def vertex_list_findings() -> list[VertexListFinding]:
    """Defects found in the printed vertex list (empty if none)."""
    return list(_correction()[1])


@dataclass
class Table1Verification:
    """Cell-by-cell comparison of the computed Table 1 with the printed one."""

    vertices: np.ndarray
    angles: np.ndarray
    symbols: list[list[str | None]]
    printed: list[list[str]]
    mismatches: list[dict] = field(default_factory=list)
    mismatches_as_printed: list[dict] = field(default_factory=list)
    vertex_findings: list[VertexListFinding] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        return not self.mismatches

    @property
    def cells(self) -> int:
        n = len(self.vertices)
        return n * (n + 1) // 2

    def verdict(self) -> str:
        """Plain-language summary: what matched, what was misprinted."""
        lines = []
        if self.ok:
            lines.append(
                f"Table 1: all {self.cells} printed cells (lower triangle, diagonal) agree with "
                f"arccos(λ(i)·λ(j)) computed from the corrected vertex list."
            )
        else:
            lines.append(
                f"Table 1: {len(self.mismatches)} of {self.cells} printed cells disagree with the "
                f"computation from the corrected vertex list."
            )
        for f in self.vertex_findings:
            lines.append(f"Vertex list misprint: {f.reason}.")
        if self.mismatches_as_printed:
            cells = ", ".join(f"({m['row']},{m['col']})" for m in self.mismatches_as_printed)
            lines.append(
                f"With the vertex list exactly as printed, {len(self.mismatches_as_printed)} cells "
                f"would disagree: {cells}."
            )
        return "\n".join(lines)


def _compare(vertices: np.ndarray, printed: list[list[str]]) -> list[dict]:
    a = angle_matrix(vertices, "paper")
    out = []
    for i, j in _table_mismatches(vertices, printed):
        out.append(
            {
                "row": i,
                "col": j,
                "printed": printed[i - 1][j - 1],
                "computed": symbolic_angle(a[i - 1, j - 1]) or f"{a[i - 1, j - 1]:.6f}",
            }
        )
    return out


def verify_table1() -> Table1Verification:
    """Compute Table 1 from the corrected vertices and compare it with the printed table.

    Examples
    --------
    >>> v = verify_table1()
    >>> v.ok, v.cells
    (True, 78)
    """
    vertices = paper_vertices(corrected=True)
    printed = printed_table1()
    a = angle_matrix(vertices, "paper")
    symbols = [[symbolic_angle(x) for x in row] for row in a]
    return Table1Verification(
        vertices=vertices,
        angles=a,
        symbols=symbols,
        printed=printed,
        mismatches=_compare(vertices, printed),
        mismatches_as_printed=_compare(printed_vertices(), printed),
        vertex_findings=vertex_list_findings(),
    )
