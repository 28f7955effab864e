"""The study as a reproducible report: data -> Markdown + self-contained HTML + figures.

:func:`build_report` recomputes everything the report shows, in one run, from the other modules
(:mod:`routesearch.paper`, :mod:`routesearch.tables`, :mod:`routesearch.solve`,
:mod:`routesearch.enumeration`, :mod:`routesearch.estimate`, :mod:`routesearch.audit`,
:mod:`routesearch.interpolate`) and writes into one directory:

``README.md``
    The study in order: conventions, polytopes, Table 1 computed vs printed, the quotient metric,
    optimal routes, enumeration counts, the claims audit, interpolation checks, benchmarks.
``index.html``
    The same text rendered with ``markdown``, every figure embedded as a base64 data URI.
``figures/*.png``, ``figures/route_24cell.gif``
    The figures (metadata stripped so that the bytes depend only on the drawing).
``data/*.csv``, ``routes/*.json``, ``report.json``
    Every number of the text, machine-readable.
``timings.json``
    Measured wall times (solver and section times). They vary from run to run, so they are kept
    out of every other file; it is the only text file excluded from the reproducibility check,
    and it is not committed (``.gitignore``).
``manifest.json``
    The files this build wrote, with SHA-256 of each byte-reproducible text file.

A module that has not landed (ImportError) is reported as "not yet computed" rather than guessed.
Existing files are replaced only if a previous build listed them in ``manifest.json`` (they are the
report's own output) or with ``force``; a foreign file in the way stops the build before anything
is written.
"""

from __future__ import annotations

import base64
import csv
import hashlib
import importlib
import io
import json
import os
import re
import shutil
import sys
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .errors import OutputExistsError, RouteSearchError
from .graph import angle_matrix, quotient_graph, rotation_angle_matrix, symbolic_angle
from .outputs import atomic_output
from .paper import paper_claims, printed_vertices, verify_table1
from .polytopes import POLYTOPES, canonical_sign, orientation_set
from .tables import markdown_table, metric_disagreements, polytope_summary

__all__ = ["MANIFEST_SCHEMA", "ReportBuild", "build_report", "text_artifacts"]

MANIFEST_SCHEMA = "routesearch.report-manifest/1"
#: Text files whose bytes are *not* reproducible by design (measured wall times).
NON_REPRODUCIBLE = ("timings.json",)
#: Suffixes of the byte-reproducible text artifacts.
TEXT_SUFFIXES = (".md", ".html", ".csv", ".json")
#: Body whose motion the figures show: the paper's route through the 24-cell.
PAPER_ROUTE_METRIC = "paper"
#: Duration of the illustrated motion: one time unit per step, as on the paper's grid Δ11.
STEP_DURATION = 1.0
DPI = 110


# ----------------------------------------------------------------------------------- helpers
def _f(x: float, digits: int = 6) -> str:
    """Fixed float formatting for the text: same bytes on every run, never ``-0.000000``."""
    s = f"{float(x):.{digits}f}"
    return s[1:] if s.startswith("-") and float(s) == 0 else s


def _e(x: float, digits: int = 2) -> str:
    """Scientific notation for tiny numerical errors (bounded, so fixed across runs)."""
    x = float(x)
    return "0" if x == 0 else f"{x:.{digits}e}"


def _angle(x: float, *, max_denominator: int = 12) -> str:
    s = symbolic_angle(float(x), max_denominator=max_denominator)
    return f"{s} = {_f(x)}" if s and s != "0" else _f(x)


def _table(header: list[str], rows: list[list]) -> str:
    """:func:`markdown_table` with ``|`` inside cells escaped (``|x|`` would split a cell)."""

    def esc(c):
        return None if c is None else str(c).replace("|", "\\|")

    return markdown_table([esc(h) for h in header], [[esc(c) for c in r] for r in rows])


def _int(n: int) -> str:
    return f"{int(n):,}"


def _not_yet(module: str, what: str) -> str:
    return (
        f"> **Not yet computed.** {what} needs `routesearch.{module}`, which is not available in "
        "this build; nothing is shown rather than a number that was not computed here.\n"
    )


def _optional(module: str, *names: str):
    """``routesearch.<module>`` and the named attributes, or None if it has not landed."""
    name = f"routesearch.{module}"
    try:
        mod = importlib.import_module(name)
    except ImportError as exc:
        # Only the module itself being absent means "not landed"; a broken import inside it
        # is a bug to show, not a section to skip.
        if exc.name == name:
            return None
        raise
    if not all(hasattr(mod, n) for n in names):
        return None
    return mod


def _jsonable(obj):
    """Plain JSON types with fixed float formatting (12 significant digits)."""
    if isinstance(obj, dict):
        return {str(k): _jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return _jsonable(obj.tolist())
    if isinstance(obj, (bool, np.bool_)):
        return bool(obj)
    if isinstance(obj, (int, np.integer)):
        return int(obj)
    if isinstance(obj, (float, np.floating)):
        x = float(obj)
        if not np.isfinite(x):
            return None
        return float(f"{x:.12g}") + 0.0
    return obj


def text_artifacts(out: str | os.PathLike) -> dict[str, bytes]:
    """The byte-reproducible text files of a built report, relative path -> bytes.

    Everything with a text suffix except :data:`NON_REPRODUCIBLE` (the measured timings).

    Examples
    --------
    >>> import tempfile
    >>> text_artifacts(tempfile.mkdtemp())
    {}
    """
    out = Path(out)
    res = {}
    for p in sorted(out.rglob("*")):
        rel = p.relative_to(out).as_posix()
        if any(part.startswith(".") for part in p.relative_to(out).parts):
            continue  # a staging area left by a killed build, editor files, ...
        if p.is_file() and p.suffix in TEXT_SUFFIXES and rel not in NON_REPRODUCIBLE:
            res[rel] = p.read_bytes()
    return res


# ------------------------------------------------------------------------------------ writer
class _Writer:
    """Writes the report's files into a staging directory, then moves them into place.

    Nothing in ``out`` changes until every section has been computed and every target has been
    checked, so a failed or interrupted build leaves the previous report intact.
    """

    def __init__(self, out: Path, stage: Path, *, force: bool, own: set[str]):
        self.out = out
        self.stage = stage
        self.force = force
        self.own = own  # files a previous build wrote: ours to replace
        self.written: dict[str, str] = {}  # rel path -> kind

    def check(self, rel: str) -> None:
        p = self.out / rel
        if p.is_dir():
            raise OutputExistsError(
                f"{p.as_posix()} is a directory; the report writes a file there"
            )
        if p.exists() and not self.force and rel not in self.own:
            raise OutputExistsError(
                f"{p.as_posix()} exists and was not written by a previous report build; "
                "pass --force to overwrite it"
            )

    def _path(self, rel: str, kind: str) -> Path:
        p = self.stage / rel
        p.parent.mkdir(parents=True, exist_ok=True)
        self.written[rel] = kind
        return p

    def text(self, rel: str, content: str, *, kind: str = "text") -> None:
        with atomic_output(self._path(rel, kind), force=True) as fh:
            fh.write(content)

    def json(self, rel: str, obj, *, kind: str = "text") -> None:
        self.text(rel, json.dumps(_jsonable(obj), indent=2, ensure_ascii=False) + "\n", kind=kind)

    def csv(self, rel: str, header: list[str], rows: list[list]) -> None:
        buf = io.StringIO()
        w = csv.writer(buf, lineterminator="\n")
        w.writerow(header)
        w.writerows(rows)
        self.text(rel, buf.getvalue())

    def figure(self, rel: str, fig) -> None:
        import matplotlib.pyplot as plt

        with atomic_output(self._path(rel, "figure"), "wb", force=True) as fh:
            # No Software/date chunks: the bytes depend only on the drawing.
            fig.savefig(fh, format="png", dpi=DPI, metadata={"Software": None})
        plt.close(fig)

    def gif(self, rel: str, draw: Callable[[str], object]) -> None:
        # Pillow picks the format from the suffix, so draw straight into the staging path.
        draw(str(self._path(rel, "figure")))

    def staged(self, rel: str) -> Path:
        return self.stage / rel

    def commit(self) -> None:
        """Check every target, then move the staged files into ``out`` (each atomically)."""
        for rel in sorted(self.written):
            self.check(rel)
        for rel in sorted(self.written):
            target = self.out / rel
            target.parent.mkdir(parents=True, exist_ok=True)
            src = self.stage / rel
            src.chmod(0o644)  # mkstemp makes files private; a report is for reading
            os.replace(src, target)


# ----------------------------------------------------------------------------------- context
@dataclass
class _Ctx:
    fast: bool
    writer: _Writer
    data: dict = field(default_factory=dict)  # -> report.json
    timings: dict = field(default_factory=dict)  # -> timings.json
    missing: list[str] = field(default_factory=list)
    # Findings for the summary, keyed by the audit claim they correspond to (the audit's own
    # verdict replaces the report's remark when the audit has run).
    notes: dict[str, str] = field(default_factory=dict)
    routes: dict = field(default_factory=dict)  # key -> dict(labels, quaternions, metric, ...)
    audit_notes: dict[str, str] = field(default_factory=dict)
    audit_claim_ids: set[str] = field(default_factory=set)
    motion: dict = field(default_factory=dict)


@dataclass
class ReportBuild:
    """What :func:`build_report` produced.

    Attributes
    ----------
    out : Path
        The report directory.
    files : list of str
        Files written, relative to ``out``.
    missing : list of str
        Modules that had not landed; their sections say "not yet computed".
    timings : dict
        Wall time per section (seconds) and solver times, as in ``timings.json``.
    """

    out: Path
    files: list[str]
    missing: list[str]
    timings: dict


# ---------------------------------------------------------------------------------- sections
def _sec_conventions(ctx: _Ctx) -> str:
    # A worked example of the two metrics, computed: q = λ(1) and p = (-½, ½, ½, ½), whose
    # representative -p is λ(12).
    s = orientation_set("24-cell")
    q1 = s.quaternion(1)
    p = np.array([-0.5, 0.5, 0.5, 0.5])
    rep = canonical_sign(p)[0]
    rep_label = 1 + int(np.argmax(np.abs(s.quaternions @ rep)))
    a_paper = float(angle_matrix(np.stack([q1, p]), "paper")[0, 1])
    a_quot = float(angle_matrix(np.stack([q1, p]), "quotient")[0, 1])
    a_rep = float(angle_matrix(np.stack([q1, rep]), "paper")[0, 1])
    return f"""## 1. Conventions

- **Quaternions are scalar-first**, `(w, x, y, z)`, as in the paper
  (λ = λ0 + λ1 i + λ2 j + λ3 k). scipy's `Rotation` is scalar-last unless `scalar_first=True`.
- **q and −q are the same rotation** (S³ covers SO(3) twice), so the orientations of a polytope
  are its *antipode-quotient*: one representative per pair {{q, −q}}. **Representative rule:**
  the one whose first non-zero coordinate is positive (the paper's choice for the 24-cell).
  Labels are 1-based; for the 24-cell they are the paper's numbering λ(1)..λ(12), for the other
  polytopes the representatives in descending lexicographic order of (w, x, y, z).
- **Two metrics** between orientations i, j:
  - `paper`: ϑᵢⱼ = arccos(λ⁽ⁱ⁾·λ⁽ʲ⁾) on the chosen representatives, as in the paper's Table 1.
    It depends on the representatives and can exceed π/2;
  - `quotient`: arccos|λ⁽ⁱ⁾·λ⁽ʲ⁾|, the arc on S³ between the *orientations* (minimum over both
    signs), i.e. half the SO(3) rotation angle of the relative rotation.

  Example, computed: for λ(1) = (1, 0, 0, 0) and p = (−½, ½, ½, ½), arccos(λ(1)·p) =
  {_angle(a_paper)} but arccos|λ(1)·p| = {_angle(a_quot)}. The representative of p is
  −p = λ({rep_label}), and arccos(λ(1)·λ({rep_label})) = {_angle(a_rep)}: the paper metric
  changes with the choice of sign, the quotient metric does not.
- **Rotation matrix** R(t) as printed in the paper (body to space, r = R r₀); the paper's
  direction-cosine matrix is Q = Rᵀ, so the body axis Ox_k in space is column k of R (row k of Q).
- Angles in this report are radians unless marked °, written symbolically where they are simple
  multiples of π (e.g. `π/3 = 1.047198`).
"""


def _sec_polytopes(ctx: _Ctx) -> str:
    rows = polytope_summary()
    ctx.data["polytopes"] = rows
    claims = paper_claims()
    printed = claims["vertex_counts"]["value"]
    ok = all(printed[name] == POLYTOPES[name] for name in POLYTOPES)
    n120 = len(orientation_set("120-cell"))
    ctx.writer.csv(
        "data/polytopes.csv",
        list(rows[0].keys()),
        [[_f(v, 12) if isinstance(v, float) else v for v in r.values()] for r in rows],
    )
    table = _table(
        [
            "polytope",
            "vertices",
            "orientations (quotient)",
            "smallest S³ arc",
            "smallest SO(3) angle",
            "nearest-neighbour degree",
            "distance levels",
        ],
        [
            [
                r["polytope"],
                r["vertices"],
                r["orientations"],
                f"{r['min_arc_symbol'] or _f(r['min_arc_rad'])} ({_f(r['min_arc_deg'], 4)}°)",
                f"{r['min_rotation_symbol'] or _f(r['min_rotation_rad'])} "
                f"({_f(r['min_rotation_deg'], 4)}°)",
                r["nn_degree"],
                r["distance_levels"],
            ]
            for r in rows
        ],
    )
    ctx.data["paper_vertex_counts_agree"] = ok
    ctx.notes["vertex_counts"] = (
        "Section 1's polytope list names the 24-cell twice (\"двадцатичетырехчейник (24), "
        'двадцатичетырехчейник (600)"); the second, with 600 vertices, is the 120-cell.'
    )
    return f"""## 2. The five polytopes

Vertices from closed-form coordinates (nothing downloaded), as unit quaternions; the quotient
keeps one representative per antipodal pair (`routesearch polytopes`). The smallest angle is
under the `quotient` metric; the nearest-neighbour degree is the same at every orientation
(vertex-transitivity, checked).

{table}

The vertex counts the paper prints in section 1 ({
        ", ".join(f"{k} ({v})" for k, v in printed.items())
    }) {"agree" if ok else "DISAGREE"} with the computed ones, although the printed
list names the 24-cell twice: "{claims["vertex_counts"]["quote"]}"; the polytope with 600 vertices
is the 120-cell. The conclusion's "three hundred" orientations for the 120-cell: computed
{n120} ({"agrees" if n120 == claims["orientations_120cell"]["value"] else "DISAGREES"}).

Data: [`data/polytopes.csv`](data/polytopes.csv).
"""


def _sym_grid(a: np.ndarray) -> list[list[str]]:
    return [[symbolic_angle(x) or _f(x) for x in row] for row in a]


def _sec_table1(ctx: _Ctx) -> str:
    from . import plots

    v = verify_table1()
    labels = [f"λ({k})" for k in range(1, 13)]
    computed = _sym_grid(v.angles)
    # One table: computed value, and the printed one where it differs.
    rows = []
    for i in range(12):
        cells = []
        for j in range(12):
            if j > i:
                cells.append("")
            elif computed[i][j] == v.printed[i][j]:
                cells.append(computed[i][j])
            else:
                cells.append(f"**{computed[i][j]}** (printed {v.printed[i][j]})")
        rows.append([labels[i]] + cells)
    combined = _table([""] + labels, rows)
    ctx.writer.csv(
        "data/table1_paper_metric.csv",
        ["", *labels],
        [[labels[i], *computed[i]] for i in range(12)],
    )
    ctx.writer.csv(
        "data/table1_printed.csv", ["", *labels], [[labels[i], *v.printed[i]] for i in range(12)]
    )
    ctx.writer.csv(
        "data/table1_paper_metric_radians.csv",
        ["", *labels],
        [[labels[i], *[_f(x, 12) for x in v.angles[i]]] for i in range(12)],
    )
    printed = printed_vertices()
    vrows = []
    for k in range(12):
        changed = not np.allclose(printed[k], v.vertices[k])
        vrows.append(
            [
                labels[k],
                "(" + ", ".join(_f(c, 1) for c in printed[k]) + ")",
                "(" + ", ".join(_f(c, 1) for c in v.vertices[k]) + ")",
                "**corrected**" if changed else "",
            ]
        )
    vtable = _table(["label", "printed", "used here", ""], vrows)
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
    # Heat maps: Table 1 (paper metric) next to the quotient metric, disagreeing cells outlined.
    import matplotlib.pyplot as plt

    aq = angle_matrix(v.vertices, "quotient")
    top = float(max(v.angles.max(), aq.max()))  # one colour scale for both panels
    fig, axes = plt.subplots(1, 2, figsize=(15, 6.6))
    as_printed = [(m["row"] - 1, m["col"] - 1) for m in v.mismatches_as_printed]
    as_printed += [(j, i) for i, j in as_printed]
    plots.plot_angle_heatmap(
        v.angles,
        axes[0],
        labels=labels,
        symbols=computed,
        highlight=as_printed,
        vmax=top,
        title="Table 1 computed, paper metric arccos(λ(i)·λ(j))\n"
        "red: cells that change if λ(3) is taken as printed",
    )
    dis = [(d["row"] - 1, d["col"] - 1) for d in metric_disagreements(v.vertices)]
    dis += [(j, i) for i, j in dis]
    plots.plot_angle_heatmap(
        aq,
        axes[1],
        labels=labels,
        symbols=_sym_grid(aq),
        highlight=dis,
        vmax=top,
        title="Quotient metric arccos|λ(i)·λ(j)|\nred: cells where the two metrics disagree",
    )
    fig.tight_layout()
    ctx.writer.figure("figures/table1_heatmap.png", fig)
    verdict = v.verdict().replace("\n", "\n\n")
    as_printed_cells = ", ".join(f"({m['row']},{m['col']})" for m in v.mismatches_as_printed)
    return f"""## 3. Table 1: computed next to printed

The twelve representatives in the paper's numbering, as printed and as used:

{vtable}

Table 1 computed, ϑᵢⱼ = arccos(λ⁽ⁱ⁾·λ⁽ʲ⁾) (paper metric), lower triangle; a cell shows
"**computed** (printed …)" wherever the printed table differs:

{combined}

**Verdict** ({v.cells} cells compared, {len(v.mismatches)} mismatches):

{verdict}

In the heat map below (left), the cells that λ(3) as printed would break
({as_printed_cells or "none"}) are outlined in red.

![Table 1 heat map](figures/table1_heatmap.png)

Data: [`data/table1_paper_metric.csv`](data/table1_paper_metric.csv) (symbols),
[`data/table1_paper_metric_radians.csv`](data/table1_paper_metric_radians.csv),
[`data/table1_printed.csv`](data/table1_printed.csv) (transcribed).
"""


def _span(values: list[int]) -> str:
    return str(values[0]) if len(values) == 1 else f"{min(values)} to {max(values)}"


def _sec_quotient(ctx: _Ctx) -> str:
    from . import plots

    v = verify_table1()
    labels = [f"λ({k})" for k in range(1, 13)]
    aq = angle_matrix(v.vertices, "quotient")
    sq = _sym_grid(aq)
    dis = metric_disagreements(v.vertices)
    ctx.data["quotient_table"] = {"symbols": sq, "disagreements": dis}
    ctx.writer.csv(
        "data/table1_quotient_metric.csv", ["", *labels], [[labels[i], *sq[i]] for i in range(12)]
    )
    rows = [[labels[i]] + [sq[i][j] if j <= i else "" for j in range(12)] for i in range(12)]
    dots = sorted({_f(d["dot"], 6) for d in dis})
    drows = [[f"({d['row']},{d['col']})", _f(d["dot"], 6), d["paper"], d["quotient"]] for d in dis]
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
        f"{sorted({d['quotient'] for d in dis})[0]} apart (section 4)."
    )
    rot = rotation_angle_matrix(v.vertices)
    ap = angle_matrix(v.vertices, "paper")
    pairs = [(d["row"] - 1, d["col"] - 1) for d in dis]
    rot_dis = ", ".join(sorted({symbolic_angle(rot[i, j]) or _f(rot[i, j]) for i, j in pairs}))
    third = np.isclose(ap, np.pi / 3) & np.isclose(aq, np.pi / 3)
    rot_agree = ", ".join(sorted({symbolic_angle(x) or _f(x) for x in rot[third]}))
    # Graph drawing: the paper's route on the 24-cell quotient.
    claims = paper_claims()
    route = claims["route"]["labels"]
    gp = quotient_graph(v.vertices, "paper")
    gq = quotient_graph(v.vertices, "quotient")
    both = [(u, w) for u, w, e in gp.edges(data=True) if e["level"] == 0]
    only_q = [
        (u, w)
        for u, w, e in gq.edges(data=True)
        if e["level"] == 0 and gp.edges[u, w]["level"] != 0
    ]
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7.5, 7.8))
    plots.plot_route_graph(
        gq,
        route,
        ax,
        edge_sets=[
            (both, {"color": "0.55", "lw": 0.9}, "π/3 under both metrics"),
            (
                only_q,
                {"color": "tab:blue", "lw": 0.8, "ls": "--", "alpha": 0.6},
                "π/3 only under the quotient metric (paper: 2π/3)",
            ),
        ],
        node_labels={k: f"λ({k})" for k in gq.nodes},
        title="24-cell quotient graph (12 orientations), shortest-level edges,\n"
        "with the paper's route " + " → ".join(map(str, route)),
    )
    fig.tight_layout()
    ctx.writer.figure("figures/quotient_graph_24cell.png", fig)
    return f"""## 4. The quotient metric and where it disagrees with Table 1

The same twelve orientations under the `quotient` metric arccos|λ⁽ⁱ⁾·λ⁽ʲ⁾|:

{_table([""] + labels, rows)}

The two metrics disagree on {len(dis)} of the 66 pairs:

{_table(["cell (i,j)", "λ(i)·λ(j)", "paper metric", "quotient metric"], drows)}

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
metric admits many more shortest routes (section 6).

![24-cell quotient graph](figures/quotient_graph_24cell.png)

Data: [`data/table1_quotient_metric.csv`](data/table1_quotient_metric.csv).
"""


# --- optimal routes -------------------------------------------------------------------------
def _solve_cases(fast: bool) -> list[dict]:
    cases = [{"polytope": p, "metric": "quotient", "start": None} for p in POLYTOPES]
    cases.insert(3, {"polytope": "24-cell", "metric": "paper", "start": 1})
    if fast:
        cases = [c for c in cases if c["polytope"] not in ("600-cell", "120-cell")]
    return cases


def _sec_routes(ctx: _Ctx) -> str:
    solve = _optional("solve", "shortest_route")
    rf = _optional("routefile", "route_from_labels", "validate_route")
    parts = ["## 5. Optimal route of each polytope\n"]
    # The paper's own route, validated independently of any solver.
    claims = paper_claims()
    if rf is not None:
        pr = rf.route_from_labels(claims["route"]["labels"], "24-cell", "paper")
        val = rf.validate_route(pr)
        steps = sorted({symbolic_angle(x) or _f(x) for x in pr.step_angles})
        ctx.data["paper_route"] = {
            "labels": pr.labels,
            "length": pr.length,
            "steps": steps,
            "valid": val["ok"],
        }
        verdict = (
            "visits every orientation once"
            if val["ok"]
            else "INVALID: " + "; ".join(val["problems"])
        )
        parts.append(
            f"The paper's route {' → '.join(map(str, pr.labels))} under its own (paper) metric: "
            f"{verdict}, "
            f"{len(pr.labels) - 1} steps, each {', '.join(steps)}, length "
            f"{_angle(pr.length, max_denominator=60)}.\n"
        )
    if solve is None:
        parts.append(_not_yet("solve", "The proved-optimal route of each polytope"))
        ctx.missing.append("solve")
        return "\n".join(parts)
    rows = []
    ctx.data["routes"] = []
    ctx.timings["solve_s"] = {}
    for case in _solve_cases(ctx.fast):
        t0 = time.perf_counter()
        res = solve.shortest_route(case["polytope"], metric=case["metric"], start=case["start"])
        wall = time.perf_counter() - t0
        key = f"{case['polytope']}-{case['metric']}" + (
            f"-start{case['start']}" if case["start"] else ""
        )
        ctx.timings["solve_s"][key] = {
            "solve_time_s": float(getattr(res, "solve_time_s", wall)),
            "wall_s": wall,
        }
        labels = [int(x) for x in res.labels]
        q = np.asarray(res.quaternions, dtype=np.float64)
        step = _step_symbols(q, case["metric"])
        entry = {
            "key": key,
            **case,
            "orientations": len(labels),
            "labels": labels,
            "length": float(res.length),
            "lower_bound": float(res.lower_bound),
            "status": str(res.status),
            "proof": str(res.proof),
            "steps": step,
            # Every step on distance level 0, the smallest distance of the set: the route's
            # length is then (steps) x (smallest distance), a lower bound for any route.
            "all_smallest": bool(np.all(np.asarray(getattr(res, "step_levels", [1])) == 0)),
        }
        ctx.data["routes"].append(entry)
        ctx.routes[key] = {"labels": labels, "quaternions": q, "metric": case["metric"]}
        if rf is not None:
            r = rf.route_from_labels(
                labels,
                case["polytope"],
                case["metric"],
                lower_bound=float(res.lower_bound),
                gap=float(res.length - res.lower_bound),
                status=str(res.status),
                proof=str(res.proof),
                constraints={"start": case["start"], "end": None},
            )
            # solve_time_s stays null here: measured times live in timings.json only.
            ctx.writer.json(f"routes/{key}.json", r.to_dict())
        rows.append(
            [
                case["polytope"],
                case["metric"],
                "λ(1)" if case["start"] else "free",
                len(labels),
                _angle(res.length, max_denominator=600),
                _angle(res.lower_bound, max_denominator=600),
                ", ".join(f"{k}×{v}" for k, v in step.items()),
                " → ".join(map(str, labels)) if len(labels) <= 12 else f"see routes/{key}.json",
                f"**{res.status}**",
                str(res.proof),
            ]
        )
    parts.append(
        _table(
            [
                "polytope",
                "metric",
                "start",
                "orientations",
                "length",
                "lower bound",
                "steps (angle × count)",
                "route",
                "status",
                "proof",
            ],
            rows,
        )
    )
    proved = [e for e in ctx.data["routes"] if e["status"] == "OPTIMAL"]
    smallest = [e for e in ctx.data["routes"] if e["all_smallest"]]
    ctx.notes["routes"] = (
        f"Optimal routes: {len(proved)} of {len(ctx.data['routes'])} solved cases are proved "
        f"optimal, and in {len(smallest)} of them every step has the smallest distance of the "
        "set ("
        + "; ".join(f"{e['polytope']} {e['metric']}: {', '.join(e['steps'])}" for e in smallest)
        + "), section 5."
    )
    skipped = (
        ""
        if not ctx.fast
        else ("\n*Fast build: the 600-cell and 120-cell were skipped (`--fast`).*\n")
    )
    parts.append(
        f"""{skipped}
A route is called optimal only with solver status OPTIMAL and bound = length, or an explicit
lower-bound certificate, as stated in the proof column. Route files (schema `routesearch.route/1`)
are in [`routes/`](routes/); their `solve_time_s` is left null so that they are byte-reproducible.
"""
    )
    parts.append(_bench_solve_times(ctx.writer.out))
    return "\n".join(parts)


def _bench_solve_times(out: Path) -> str:
    """Solve times quoted from benchmarks.json (written by make bench, an input of this build).

    Wall times vary from run to run, so the byte-reproducible report quotes the benchmark's
    medians instead of timing the solves again; this build's own times go to timings.json,
    which is not committed.
    """
    path = out / "benchmarks.json"
    rows = []
    if path.is_file():
        data = json.loads(path.read_text(encoding="utf-8"))
        for row in data.get("rows", []):
            ours = row.get("routesearch") or {}
            if row.get("case") != "solve" or not ours.get("ran"):
                continue
            base = row.get("baseline") or {}
            rows.append(
                [
                    row.get("work", ""),
                    f"{ours['median_s'] * 1000:.1f} ms",
                    ours.get("runs", ""),
                    base.get("short", base.get("name", "")),
                    "yes" if base.get("proved_optimal") else "no",
                    # a baseline stopped by its time limit makes the ratio a lower bound
                    (">= " if base.get("timed_out") else "") + f"{row['ratio']:.3g}"
                    if row.get("ratio")
                    else "n/a",
                ]
            )
    if not rows:
        return (
            "Solve times: not yet measured (`make bench` writes them to `benchmarks.json`; "
            "this build's own wall times are in the uncommitted `timings.json`).\n"
        )
    return (
        "Solve times, quoted from `benchmarks.json` (median of the runs shown, measured by "
        "`make bench` on the machine described in section 9; ratio = baseline median / "
        "routesearch median):\n\n"
        + _table(
            ["work", "routesearch solve", "runs", "baseline", "baseline proved", "ratio"], rows
        )
        + "\n"
    )


def _step_symbols(q: np.ndarray, metric: str) -> dict[str, int]:
    d = np.clip(np.einsum("ij,ij->i", q[:-1], q[1:]), -1.0, 1.0)
    ang = np.arccos(np.abs(d) if metric == "quotient" else d)
    out: dict[str, int] = {}
    for a in ang:
        s = symbolic_angle(float(a), max_denominator=60) or _f(a)
        out[s] = out.get(s, 0) + 1
    return dict(sorted(out.items()))


# --- enumeration ----------------------------------------------------------------------------
def _sec_enumeration(ctx: _Ctx) -> str:
    parts = ["## 6. How many optimal routes?\n"]
    en = _optional("enumeration", "count_optimal_routes")
    est = _optional("estimate", "estimate_route_count")
    if en is None:
        parts.append(_not_yet("enumeration", "The exact counts of optimal routes"))
        ctx.missing.append("enumeration")
    else:
        parts.append(_exact_counts(ctx, en))
        if hasattr(en, "route_orbits"):
            parts.append(_orbits(ctx, en))
        if hasattr(en, "write_optimal_routes"):
            parts.append(_listing(ctx, en))
    if est is None:
        parts.append(_not_yet("estimate", "The estimated counts (600-cell, 120-cell)"))
        ctx.missing.append("estimate")
    else:
        parts.append(_estimates(ctx, est))
    return "\n".join(parts)


_COUNT_VARIANTS = (
    ("free ends", {}),
    ("start λ(1) / label 1", {"start": 1}),
    ("closed tour", {"closed": True}),
)


def _exact_counts(ctx: _Ctx, en) -> str:
    rows = []
    ctx.data["counts"] = []
    ctx.timings["count_s"] = {}
    for p in ("16-cell", "tesseract", "24-cell"):
        oset = orientation_set(p)
        for metric in ("quotient", "paper"):
            for variant, kw in _COUNT_VARIANTS:
                res = en.count_optimal_routes(oset, metric, **kw)
                d = res.to_dict()
                ctx.timings["count_s"][f"{p}/{metric}/{variant}"] = d.pop("seconds", None)
                ctx.data["counts"].append({"polytope": p, "variant": variant, **d})
                rows.append(
                    [
                        p,
                        metric,
                        variant,
                        _angle(res.optimal_length, max_denominator=60),
                        _int(res.count),
                        _int(res.count_undirected),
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
        f"here (24-cell, from λ(1)): {_int(pc['count'])} optimal routes of length "
        f"{pc['optimal_length_symbol']} under the paper's own metric and {_int(qc['count'])} "
        "under the quotient metric"
        + (
            f", every one with all steps {pc['smallest_step_symbol']}."
            if pc["all_smallest"] and qc["all_smallest"]
            else "."
        )
    )
    conventions = sorted({c["convention"] for c in ctx.data["counts"]})
    conv = "\n".join(f"- {c}" for c in conventions)
    return f"""### Exact counts (16-cell, tesseract, 24-cell)

Counted by `routesearch.enumeration.count_optimal_routes`, an exhaustive subset dynamic programme
that counts without listing. Counting conventions:

{conv}

{
        _table(
            [
                "polytope",
                "metric",
                "variant",
                "optimal length",
                "directed routes",
                "undirected",
                "all steps smallest?",
                "kind",
            ],
            rows,
        )
    }
"""


def _orbits(ctx: _Ctx, en) -> str:
    cases = [("paper", {"start": 1}), ("paper", {})]
    if not ctx.fast:
        cases.append(("quotient", {"start": 1}))
    s = orientation_set("24-cell")
    rows = []
    ctx.data["orbits_24cell"] = []
    for metric, kw in cases:
        o = en.route_orbits(s, metric, **kw)
        o = {k: v for k, v in o.items() if k != "representatives"}
        ctx.data["orbits_24cell"].append({"metric": metric, **kw, **o})
        rows.append(
            [
                metric,
                "λ(1)" if kw.get("start") else "free",
                _int(o["automorphisms"]),
                _int(o["group_order"]),
                _int(o["total"]),
                _int(o["orbits"]),
                ", ".join(f"{_int(n)} of size {k}" for k, n in sorted(o["orbit_sizes"].items())),
            ]
        )
    note = "" if not ctx.fast else "\n*Fast build: the quotient-metric case was skipped.*\n"
    return f"""### Up to symmetry (24-cell)

Optimal routes that are images of each other under a symmetry of the weighted graph (a label
permutation preserving every distance level, with reversal where it maps the set of routes to
itself) are one class (`routesearch.enumeration.route_orbits`):

{
        _table(
            [
                "metric",
                "start",
                "graph automorphisms",
                "group acting on routes",
                "routes",
                "classes",
                "class sizes",
            ],
            rows,
        )
    }
{note}"""


def _listing(ctx: _Ctx, en) -> str:
    rel = "data/optimal_routes_24cell_paper_start1.csv"
    path = ctx.writer._path(rel, "text")
    res = en.write_optimal_routes(
        orientation_set("24-cell"), "paper", path=path, start=1, fmt="csv", progress=False
    )
    ctx.timings["listing_24cell_paper_start1_s"] = float(getattr(res, "seconds", 0.0))
    claims = paper_claims()
    paper_route = ",".join(map(str, claims["route"]["labels"]))
    lines = path.read_text(encoding="utf-8").splitlines()[1:]
    position = lines.index(paper_route) + 1 if paper_route in lines else None
    ctx.data["listing_24cell_paper_start1"] = {
        "file": rel,
        "written": int(res.written),
        "paper_route_position": position,
    }
    where = (
        f"it is route number {_int(position)} of {_int(len(lines))} in lexicographic order"
        if position
        else "it is NOT among them"
    )
    return f"""### Every optimal route from λ(1) under the paper's metric

All {_int(res.written)} are listed in [`{rel}`]({rel}) (one route per line, labels in visiting
order, lexicographic order; `routesearch.enumeration.write_optimal_routes`). The paper's route
{" → ".join(map(str, claims["route"]["labels"]))}: {where}.
"""


#: Seed and sample budgets of the estimates (fixed, so the estimates are reproducible).
ESTIMATE_SEED = 2024
ESTIMATE_SAMPLES_CHECK = 20_000
ESTIMATE_SAMPLES_LARGE = {"600-cell": 20_000, "120-cell": 2_000}
ESTIMATE_SAMPLES_FAST = 2_000


def _estimates(ctx: _Ctx, est) -> str:
    ctx.data["estimates"] = []
    ctx.timings["estimate_s"] = {}
    exact = {
        (c["polytope"], c["metric"], c.get("start"), c.get("closed", False)): c["count"]
        for c in ctx.data.get("counts", [])
    }

    def one(p, metric, samples, **kw):
        r = est.estimate_route_count(
            orientation_set(p), metric, samples=samples, seed=ESTIMATE_SEED, **kw
        )
        d = r.to_dict()
        variant = "start 1" if kw.get("start") else "free ends"
        ctx.timings["estimate_s"][f"{p}/{metric}/{variant}"] = d.pop("seconds", None)
        key = (p, metric, kw.get("start"), kw.get("closed", False))
        d["exact_count"] = exact.get(key)
        ctx.data["estimates"].append({"polytope": p, **d})
        return r, d["exact_count"]

    def fmt_row(p, metric, kw, r, ex):
        # A zero-variance estimate (every probe the same weight) is exact up to rounding.
        tol = 1e-9 * max(1.0, abs(r.estimate))
        ok = ex is not None and r.ci_low - tol <= ex <= r.ci_high + tol
        inside = "" if ex is None else ("yes" if ok else "**NO**")
        return [
            p,
            metric,
            "λ(1) / label 1" if kw.get("start") else "free ends",
            _int(r.samples),
            f"{_int(r.successes)} ({_f(100 * r.success_rate, 1)}%)",
            _sci(r.estimate),
            f"{_sci(r.ci_low)} .. {_sci(r.ci_high)}",
            _f(r.ess, 0),
            "" if ex is None else _int(ex),
            inside,
        ]

    header = [
        "polytope",
        "metric",
        "start",
        "probes",
        "completed",
        "estimate",
        f"{_f(100 * 0.95, 0)}% CI",
        "effective sample size",
        "exact count",
        "exact inside CI?",
    ]
    check_rows = []
    checks = [
        ("tesseract", "quotient", {}),
        ("24-cell", "quotient", {}),
        ("24-cell", "quotient", {"start": 1}),
        ("24-cell", "paper", {"start": 1}),
    ]
    for p, metric, kw in checks:
        r, ex = one(p, metric, ESTIMATE_SAMPLES_CHECK, **kw)
        check_rows.append(fmt_row(p, metric, kw, r, ex))
    large_rows = []
    summaries = []
    large = [("600-cell", {}), ("600-cell", {"start": 1})]
    if not ctx.fast:
        large.append(("120-cell", {}))
    for p, kw in large:
        n = ESTIMATE_SAMPLES_FAST if ctx.fast else ESTIMATE_SAMPLES_LARGE[p]
        r, ex = one(p, "quotient", n, **kw)
        large_rows.append(fmt_row(p, "quotient", kw, r, ex))
        summaries.append(f"- {r.summary()}")
    solved = {e["polytope"]: e for e in ctx.data.get("routes", []) if e["metric"] == "quotient"}
    exist = []
    zero = {e["polytope"] for e in ctx.data["estimates"] if not e["exists"]}
    for p in sorted(zero):
        e = solved.get(p)
        if e is not None and len(e["steps"]) == 1:
            (sym,) = e["steps"]
            exist.append(
                f"The solver's {p} route (section 5) uses only smallest steps ({sym}), so routes "
                f"with every step at the smallest distance exist for the {p}: an estimate of 0 "
                "means only that the probes failed, not that there are none."
            )
    note = "" if not ctx.fast else "\n*Fast build: small sample budgets, no 120-cell.*\n"
    return f"""### Estimates where counting cannot reach

`routesearch.estimate.estimate_route_count`: sequential importance sampling (Knuth's estimator
with dead-end pruning and a degree proposal), seed {ESTIMATE_SEED}. It estimates the number of
directed routes whose every step has the smallest distance (the optimal routes whenever one
exists). First checked against the exact counts above:

{_table(header, check_rows)}

Then on the polytopes too large for the dynamic programme:

{_table(header, large_rows)}

{chr(10).join(summaries)}

{" ".join(exist)}
{note}"""


def _sci(x: float) -> str:
    x = float(x)
    return "0" if x == 0 else f"{x:.4g}"


def _as_dict(res) -> dict:
    if isinstance(res, dict):
        return res
    if hasattr(res, "to_dict"):
        return res.to_dict()
    if hasattr(res, "__dataclass_fields__"):
        import dataclasses

        return dataclasses.asdict(res)
    return {"count": int(res), "exact": True}


# --- audit ----------------------------------------------------------------------------------
def _short(value) -> str:
    """A claim's paper/computed value in one table cell."""
    if isinstance(value, (list, tuple)) and value and all(v == value[0] for v in value):
        return f"{value[0]} (all {len(value)})" if len(value) > 1 else str(value[0])
    if isinstance(value, float):
        return _f(value)
    if isinstance(value, int):
        return _int(value)
    text = str(value)
    return text if len(text) <= 60 else "see below"


def _sec_audit(ctx: _Ctx) -> str:
    au = _optional("audit", "audit_claims")
    head = "## 7. The paper's claims, one by one\n"
    if au is None:
        ctx.missing.append("audit")
        return head + "\n" + _not_yet("audit", "The claim-by-claim audit")
    if ctx.fast:
        return head + "\n*Fast build: the audit was skipped (`--fast`); run the full build.*\n"
    claims = au.audit_claims()
    ctx.audit_claim_ids = {c.id for c in claims}
    ctx.data["audit"] = [c.to_dict() for c in claims]
    verdicts = getattr(au, "VERDICTS", sorted({c.verdict for c in claims}))
    tally = ", ".join(f"{sum(c.verdict == v for c in claims)} {v}" for v in verdicts)
    rows = [
        [k, c.claim, _short(c.paper_value), _short(c.computed), f"**{c.verdict}**"]
        for k, c in enumerate(claims, 1)
    ]
    blocks = []
    for k, c in enumerate(claims, 1):
        quote = c.quote.replace("\n", " ")
        blocks.append(
            f"**{k}. {c.claim}** — **{c.verdict}** (`{c.id}`)\n\n> {quote}\n\n{c.explanation}\n"
        )
        if c.verdict != "holds":
            ctx.audit_notes[c.id] = f'Claim "{c.claim}": **{c.verdict}**. {c.explanation}'
    readings = ""
    if hasattr(au, "twelve_readings"):
        rr = au.twelve_readings()
        cols = list(rr[0].keys())
        ctx.writer.csv("data/twelve_readings.csv", cols, [[r[c] for c in cols] for r in rr])
        hits = [r for r in rr if 12 in (r["directed"], r["undirected"], r["orbits"])]
        readings = (
            f'\nEvery reading of "twelve shortest" that was tried ({len(rr)} combinations of '
            "vertex list, metric and route variant, each counted directed, undirected and up to "
            f"symmetry) is in [`data/twelve_readings.csv`](data/twelve_readings.csv); "
            f"{len(hits)} of them give 12.\n"
        )
    return f"""{head}
`routesearch.audit.audit_claims` recomputes every numeric claim the paper makes about the
polytopes, the routes and the steps, under the paper's own conventions (its representatives, its
Table 1 metric, routes from λ(1)), with the quotient metric alongside. Verdicts: {tally}.

{_table(["#", "claim", "paper says", "computed", "verdict"], rows)}

{chr(10).join(blocks)}{readings}"""


#: Dense samples per step for the figures and the numerical checks.
SAMPLES_PER_STEP = 200
GIF_FRAMES = 61


def _travelled(ip, motion, t: np.ndarray) -> np.ndarray:
    """Rotation angle the body has turned through by time t: completed steps + 2θ_k f(s)."""
    k = motion.segment_index(t)
    done = np.concatenate([[0.0], np.cumsum(motion.rotation_angles)])
    s = (t - motion.times[k]) / np.diff(motion.times)[k]
    return done[k] + motion.rotation_angles[k] * ip.time_law(s)


def _motion_checks(ip, motion, t: np.ndarray) -> dict:
    """Numerical checks of a motion on dense samples, each against an independent quantity."""
    q = motion.quaternions(t)
    tk = motion.times
    qk = motion.quaternions(tk)
    R = motion.matrices(t)
    Q = motion.direction_cosines(t)
    cf = ip.closed_form_quaternions(motion.nodes, tk, t)
    eps = 1e-7 * float(np.min(np.diff(tk)))
    inner = tk[1:-1]
    w_left = motion.angular_velocity(inner - eps)
    w_right = motion.angular_velocity(inner + eps)
    a_left = motion.angular_acceleration(inner - eps)
    a_right = motion.angular_acceleration(inner + eps)
    return {
        "samples": int(t.size),
        "nan_samples": int(np.isnan(q).any(axis=-1).sum()),
        "max_unit_norm_error": float(np.abs(np.linalg.norm(q, axis=-1) - 1).max()),
        "max_node_error": float(np.abs(qk - motion.nodes).max()),
        "max_speed_at_nodes": float(np.linalg.norm(motion.angular_velocity(tk), axis=-1).max()),
        "max_velocity_jump_at_nodes": float(np.linalg.norm(w_right - w_left, axis=-1).max())
        if inner.size
        else 0.0,
        "max_acceleration_jump_at_nodes": float(np.linalg.norm(a_right - a_left, axis=-1).max())
        if inner.size
        else 0.0,
        "max_closed_form_difference": float(np.abs(cf - q).max()),
        "max_Q_minus_R_transpose": float(np.abs(Q - np.swapaxes(R, -1, -2)).max()),
        "max_R_orthogonality_error": float(np.abs(R @ np.swapaxes(R, -1, -2) - np.eye(3)).max()),
    }


_CHECK_ROWS = [
    ("samples", "dense samples (nodes and both ends included)", "{}"),
    ("nan_samples", "samples that are NaN", "{}"),
    ("max_unit_norm_error", "max | ‖q(t)‖ − 1 |", "e"),
    ("max_node_error", "max |q(t_k) − λ_k| at the node times", "e"),
    ("max_speed_at_nodes", "max |ω(t_k)| at the nodes (rad/s)", "e"),
    ("max_velocity_jump_at_nodes", "max |ω(t_k+δ) − ω(t_k−δ)|, δ = 1e-7·step (rad/s)", "e"),
    ("max_acceleration_jump_at_nodes", "max |ε(t_k+δ) − ε(t_k−δ)| (rad/s²)", "e"),
    ("max_closed_form_difference", "max |closed form (1), corrected − piecewise slerp|", "e"),
    ("max_Q_minus_R_transpose", "max |Q(t) − R(t)ᵀ|", "e"),
    ("max_R_orthogonality_error", "max |R Rᵀ − I|", "e"),
]


def _checks_table(columns: list[tuple[str, dict]]) -> str:
    rows = []
    for key, label, fmt in _CHECK_ROWS:
        rows.append([label] + [str(c[key]) if fmt == "{}" else _e(c[key]) for _, c in columns])
    return _table(["check"] + [name for name, _ in columns], rows)


def _sec_interpolation(ctx: _Ctx) -> str:
    head = "## 8. Smooth motion along the route\n"
    ip = _optional("interpolate", "RouteMotion", "closed_form_quaternions", "time_law")
    if ip is None:
        ctx.missing.append("interpolate")
        return head + "\n" + _not_yet("interpolate", "The motion checks and figures")
    from . import plots

    claims = paper_claims()
    s = orientation_set("24-cell")
    route = claims["route"]["labels"]
    q = s.quaternions[[s.index(x) for x in route]]
    n_steps = len(route) - 1
    # The paper's own sign choice (its representatives; every step has λ_k·λ_{k+1} = +1/2).
    motion = ip.RouteMotion(q, shortest=False, duration=STEP_DURATION * n_steps)
    t = np.linspace(motion.times[0], motion.times[-1], SAMPLES_PER_STEP * n_steps + 1)
    t = np.union1d(t, motion.times)
    checks = {"paper route, 24-cell": _motion_checks(ip, motion, t)}
    # Printed constants of (1) (1/√3, π/3): right for π/3 steps, wrong for any other step.
    printed_off = {}
    cf_p = ip.closed_form_quaternions(motion.nodes, motion.times, t, printed_constants=True)
    printed_off["paper route, 24-cell (steps π/3)"] = {
        "norm": float(np.abs(np.linalg.norm(cf_p, axis=-1) - 1).max()),
        "diff": float(np.abs(cf_p - motion.quaternions(t)).max()),
    }
    other = [k for k in ctx.routes if k != "24-cell-paper-start1"]
    for key in other:
        r = ctx.routes[key]
        mo = ip.RouteMotion(r["quaternions"], shortest=True, duration=float(len(r["labels"]) - 1))
        steps = len(r["labels"]) - 1
        tt = np.union1d(np.linspace(0, mo.times[-1], 20 * steps + 1), mo.times)
        checks[f"{key} (solver route, shortest=True)"] = _motion_checks(ip, mo, tt)
        cf_p = ip.closed_form_quaternions(mo.nodes, mo.times, tt, printed_constants=True)
        step_syms = sorted({symbolic_angle(x, max_denominator=60) or _f(x) for x in mo.arc_angles})
        printed_off[f"{key} (steps {', '.join(step_syms)})"] = {
            "norm": float(np.abs(np.linalg.norm(cf_p, axis=-1) - 1).max()),
            "diff": float(np.abs(cf_p - mo.quaternions(tt)).max()),
        }
        if key.startswith("120-cell"):
            ctx.motion["120-cell"] = mo
    ctx.data["interpolation"] = {"checks": checks, "printed_constants": printed_off}

    # --- figures: Fig. 1 and Fig. 2 analogues, the motion profile.
    import matplotlib.pyplot as plt

    names = [f"λ({x})" for x in route]
    node_R = motion.matrices(motion.times)
    axes = plots.plot_body_grid(
        node_R,
        titles=[
            f"t{k} = {_f(tk, 0)} s: {nm}"
            for k, (tk, nm) in enumerate(zip(motion.times, names, strict=True))
        ],
        ncols=4,
        suptitle="Rigid body at the 12 node orientations of the paper's 24-cell route "
        "(box faces and arrows: body axes Ox1 red, Ox2 green, Ox3 blue)",
    )
    ctx.writer.figure("figures/fig1_body_orientations.png", axes[0].figure)
    R = motion.matrices(t)
    ax = plots.plot_axis_traces(
        R,
        node_matrices=node_R,
        title="Traces of the body axes on the unit sphere, paper's 24-cell route\n"
        "(Ox1 red, Ox2 green, Ox3 blue; dots: the 12 nodes)",
    )
    ctx.writer.figure("figures/fig2_axis_traces_24cell.png", ax.figure)
    start_angle = 2 * np.arccos(np.clip(np.abs(motion.quaternions(t) @ q[0]), -1.0, 1.0))
    axes = plots.plot_motion_profile(
        t,
        _travelled(ip, motion, t),
        np.linalg.norm(motion.angular_velocity(t), axis=-1),
        np.linalg.norm(motion.angular_acceleration(t), axis=-1),
        node_times=motion.times,
        angle_label="rotation angle travelled (rad)",
        extra_angle=start_angle,
        extra_angle_label="rotation angle from the start orientation (rad)",
        title=f"Motion along the paper's 24-cell route, {_f(STEP_DURATION, 0)} s per step",
    )
    ctx.writer.figure("figures/motion_profile_24cell.png", axes[0].figure)
    plt.close("all")
    speed = np.linalg.norm(motion.angular_velocity(t), axis=-1)
    acc = np.linalg.norm(motion.angular_acceleration(t), axis=-1)
    ctx.data["interpolation"]["profile_24cell"] = {
        "duration_s": float(motion.times[-1]),
        "rotation_angle_per_step": [float(x) for x in motion.rotation_angles],
        "max_speed": float(speed.max()),
        "max_acceleration": float(acc.max()),
    }
    # The quintic law's peaks in closed form, as a check of the sampled ones: f' is largest at
    # s = 1/2 (15/8), |f''| at s = 1/2 ± √3/6 (10/√3).
    h = float(np.diff(motion.times).max())
    big = float(motion.rotation_angles.max())
    speed_cf = big * float(ip.time_law(0.5, 1)) / h
    s_acc = 0.5 - np.sqrt(3.0) / 6.0
    acc_cf = big * abs(float(ip.time_law(s_acc, 2))) / h**2
    rot = sorted({symbolic_angle(x) or _f(x) for x in motion.rotation_angles})
    step_dots = np.einsum("ij,ij->i", q[:-1], q[1:])
    dots_route = " / ".join(sorted({_f(d, 6) for d in step_dots}))
    short_way = (
        "positive, so it is also the short way"
        if np.all(step_dots > 0)
        else "NOT always positive: some steps take the long way round"
    )
    arcs = sorted({symbolic_angle(x) or _f(x) for x in motion.arc_angles})
    parts = [
        head,
        f"""The shared module `routesearch.interpolate` (`RouteMotion`): slerp between consecutive
nodes with the paper's time law f(s) = 6s⁵ − 15s⁴ + 10s³, node times uniform,
{_f(STEP_DURATION, 0)} s per step (T = {_f(motion.times[-1], 0)} s for the paper's route). Signs:
the paper's route is interpolated between its representatives as given (`shortest=False`, the
paper's choice; on that route λ_k·λ_(k+1) is {dots_route} at every step, {short_way}); the solver
routes under the quotient metric use `shortest=True` (each step the smaller rotation).

On the paper's route every step is an S³ arc of {", ".join(arcs)}, i.e. the body turns by
{", ".join(rot)} per step (twice the arc). Peak angular speed {_f(speed.max(), 4)} rad/s on the
samples, {_f(speed_cf, 4)} rad/s from the time law (2θ·f′(½)/h at mid-step); peak angular
acceleration {_f(acc.max(), 4)} rad/s² on the samples, {_f(acc_cf, 4)} rad/s² from the time law
(2θ·|f″|/h² at s = ½ − √3/6).

### Checks, computed on dense samples

{_checks_table(list(checks.items()))}

### Formula (1) as printed

{_formula_findings(ip, ctx)}

Evaluated with the printed constants 1/√3 and π/3 instead of 1/(2 sin ϑ_k) and ϑ_k:

{
            _table(
                ["route", "max | ‖λ(t)‖ − 1 |", "max difference from the slerp motion"],
                [[k, _e(v["norm"]), _e(v["diff"])] for k, v in printed_off.items()],
            )
        }

### Figures

Analogue of the paper's Fig. 1, the body at each node orientation:

![Fig. 1 analogue](figures/fig1_body_orientations.png)

Analogue of Fig. 2, the traces of the body axes on the unit sphere S² (the paper's Q rows):

![Fig. 2 analogue](figures/fig2_axis_traces_24cell.png)

Angle, angular speed and angular acceleration against time (grey lines: node times):

![angle, angular speed, angular acceleration](figures/motion_profile_24cell.png)
""",
    ]
    if ctx.fast:
        parts.append("*Fast build: the 120-cell figure and the animation were skipped.*\n")
        return "\n".join(parts)
    mo = ctx.motion.get("120-cell")
    if mo is None:
        parts.append(
            _not_yet("solve", "The 120-cell axis-trace figure (it needs the solver's route)")
        )
    else:
        steps = len(mo.times) - 1
        tt = np.linspace(0, mo.times[-1], 12 * steps + 1)
        # One panel per body axis, then all three: 300 orientations overplot in one panel.
        fig = plt.figure(figsize=(11, 11))
        mats, nodes_r = mo.matrices(tt), mo.matrices(mo.times)
        for i, shown in enumerate([(0,), (1,), (2,), (0, 1, 2)]):
            ax = fig.add_subplot(2, 2, i + 1, projection="3d")
            which = " + ".join(f"Ox{k + 1}" for k in shown)
            plots.plot_axis_traces(
                mats,
                ax,
                node_matrices=nodes_r,
                linewidth=0.5 if len(shown) == 1 else 0.35,
                axes_shown=shown,
                node_size=3,
                title=which,
            )
        fig.suptitle(
            f"Traces of the body axes on the unit sphere, optimal 120-cell route through all "
            f"{len(mo.times)} orientations (Ox1 red, Ox2 green, Ox3 blue; dots: nodes)",
            fontsize=11,
        )
        fig.tight_layout()
        ctx.writer.figure("figures/axis_traces_120cell.png", fig)
        parts.append(
            f"The same for the optimal 120-cell route (section 5) through all {len(mo.times)} "
            f"orientations, `shortest=True`, {_f(1.0, 0)} s per step:\n\n"
            "![120-cell axis traces](figures/axis_traces_120cell.png)\n"
        )
    tg = np.linspace(motion.times[0], motion.times[-1], GIF_FRAMES)
    seg = motion.segment_index(tg)
    titles = [
        f"t = {_f(x, 2)} s: {names[k]} → {names[k + 1]}" for x, k in zip(tg, seg, strict=True)
    ]
    mats = motion.matrices(tg)
    ctx.writer.gif(
        "figures/route_24cell.gif",
        lambda path: plots.save_body_animation(
            mats, path, fps=8, dpi=80, titles=titles, suptitle="paper's 24-cell route"
        ),
    )
    parts.append(
        f"Animation of the body along the paper's route ({GIF_FRAMES} frames):\n\n"
        "![animation](figures/route_24cell.gif)\n"
    )
    return "\n".join(parts)


def _formula_findings(ip, ctx: _Ctx | None = None) -> str:
    findings = getattr(ip, "FORMULA_1_FINDINGS", None)
    if findings and ctx is not None:
        ctx.notes["formula_1"] = (
            f"Formula (1) as printed: {len(findings)} problems ("
            + ", ".join(f["id"] for f in findings)
            + "); the corrected closed form agrees with the piecewise slerp to "
            + _e(
                max(
                    c["max_closed_form_difference"]
                    for c in ctx.data["interpolation"]["checks"].values()
                )
            )
            + " on dense samples (section 8)."
        )
    if not findings:
        return "No findings recorded by `routesearch.interpolate`."
    rows = [[f["id"], f["printed"], f["problem"], f["code"]] for f in findings]
    return _table(["finding", "as printed", "problem", "what the code does"], rows)


# --- benchmarks -----------------------------------------------------------------------------
def _sec_benchmarks(ctx: _Ctx) -> str:
    out = ctx.writer.out
    md = out / "benchmarks.md"
    js = out / "benchmarks.json"
    head = "## 9. Benchmarks\n\n"
    if not md.is_file() and not js.is_file():
        ctx.missing.append("benchmarks")
        return head + (
            "> **Not yet computed.** `benchmarks.md` is not present in the report directory; "
            "run `make bench` (the benchmark harness writes it), then `make reports` to quote "
            "it here.\n"
        )
    text = head + (
        "Quoted from [`benchmarks.md`](benchmarks.md) and `benchmarks.json`, written by "
        "`make bench` (not by this build: they are inputs here, so their numbers change only "
        "when the benchmarks are re-run). Ratio = baseline median / routesearch median, both "
        "measured in the same bench run; > 1 means routesearch is faster.\n\n"
    )
    data = None
    if js.is_file():
        try:
            data = json.loads(js.read_text(encoding="utf-8"))
        except ValueError:
            data = None
    if isinstance(data, dict) and isinstance(data.get("rows"), list):
        m = data.get("machine") if isinstance(data.get("machine"), dict) else {}
        if m:
            text += (
                f"Machine of that run: {m.get('cpu_model', '?')}, {m.get('usable_cores', '?')} "
                f"usable core(s), Python {m.get('python', '?')}"
                + (" (quick pass: `--quick`)" if data.get("quick") else "")
                + ".\n\n"
            )
        results = _md_section(md.read_text(encoding="utf-8"), "Results") if md.is_file() else ""
        # Their own summary table, verbatim, if it is there; else one built from the JSON.
        text += results if results else _benchmark_table(data)
        text += "\nEvery row in full (both commands, what ran, extrapolations): `benchmarks.md`.\n"
        errors = data.get("errors") or {}
        if errors:
            text += (
                "\nCases that did not run: "
                + "; ".join(f"`{k}`: {v}" for k, v in sorted(errors.items()))
                + ".\n"
            )
    elif md.is_file():
        text += _quote_benchmarks(md.read_text(encoding="utf-8"))
    if (out / "figures" / "scaling.png").is_file():
        text += "\n![scaling](figures/scaling.png)\n"
    return text


def _md_section(md: str, title: str) -> str:
    """The body of the ``## title`` section of a Markdown text ('' if absent)."""
    m = re.search(rf"^## {re.escape(title)}\s*$(.*?)(?=^## |\Z)", md, flags=re.M | re.S)
    return m.group(1).strip() + "\n" if m else ""


def _bench_side(sd: dict) -> str:
    if not isinstance(sd, dict):
        return ""
    name = f"`{sd.get('short') or sd.get('name', '?')}`"
    if not sd.get("ran") or sd.get("median_s") is None:
        return f"{name}: {sd.get('note') or 'did not run'}"
    t = _seconds(sd["median_s"])
    extra = " (extrapolated)" if sd.get("extrapolated") else ""
    proved = sd.get("proved_optimal")
    if proved is None:
        pr = ""
    elif isinstance(proved, str):
        pr = f"; proved optimal: {proved}"
    else:
        pr = f"; proved optimal: {'yes' if proved else 'no'}"
    return f"{name}: {t}{extra}, {sd.get('runs')} run(s){pr}"


def _seconds(x: float) -> str:
    x = float(x)
    if x >= 1:
        return f"{x:.3g} s"
    if x >= 1e-3:
        return f"{x * 1e3:.3g} ms"
    return f"{x * 1e6:.3g} µs"


def _benchmark_table(data: dict) -> str:
    rows = []
    for r in data["rows"]:
        ratio = r.get("ratio")
        rows.append(
            [
                r.get("case", ""),
                r.get("work", ""),
                _bench_side(r.get("routesearch")),
                _bench_side(r.get("baseline")),
                "—" if ratio is None else f"{ratio:.3g}×",
            ]
        )
    return _table(["case", "work", "routesearch", "baseline", "ratio"], rows) + "\n"


def _quote_benchmarks(md: str) -> str:
    # Demote the benchmark file's headings below this section's, keep its tables verbatim.
    lines = []
    for line in md.splitlines():
        m = re.match(r"^(#+)\s", line)
        lines.append(("###" + line[len(m.group(1)) :]) if m else line)
    return "\n".join(lines).strip() + "\n"


# ------------------------------------------------------------------------------------- build
_SECTIONS: list[tuple[str, Callable[[_Ctx], str]]] = [
    ("conventions", _sec_conventions),
    ("polytopes", _sec_polytopes),
    ("table1", _sec_table1),
    ("quotient metric", _sec_quotient),
    ("optimal routes", _sec_routes),
    ("enumeration", _sec_enumeration),
    ("audit", _sec_audit),
    ("interpolation", _sec_interpolation),
    ("benchmarks", _sec_benchmarks),
]


def _intro(ctx: _Ctx) -> str:
    mode = " (fast build: `--fast`)" if ctx.fast else ""
    return f"""# routesearch: the study{mode}

A reproduction and audit of Mityushov, Misyura & Berestova, *Smooth movement of a rigid body in
orientational space along the shortest path through the uniform lattice of the points on SO(3)*:
orientations from the vertices of the regular 4-polytopes (as unit quaternions, one per antipodal
pair), the shortest route through all of them, the count of such routes, and the smooth
quaternion interpolation along the route.

**Rebuild:** `make reports` (runs `routesearch report --out reports`). Every number and figure
below is computed by `routesearch` in the same run; nothing is copied in by hand. The text files
(`README.md`, `index.html`, `*.csv`, `*.json`) are byte-for-byte reproducible, except
`timings.json`, which holds this build's measured wall times; it is therefore excluded from the
reproducibility check and not committed (solve times in section 5 are quoted from
`make bench`). `manifest.json` lists every file with the SHA-256 of
each reproducible text file. `index.html` is this page with the figures embedded; the figures
are PNGs without timestamps or software tags, so they (and hence `index.html`) repeat byte for
byte with the same matplotlib and fonts. Sections 5 to 7 quote exact results (proved optima,
exhaustive counts) and seeded estimates; section 9 quotes `benchmarks.md`, which `make bench`
writes and which changes only when the benchmarks are re-run.
"""


def _findings(ctx: _Ctx) -> str:
    merged = dict(ctx.notes)
    if ctx.audit_notes:
        # The audit's verdicts supersede the report's own remarks on the same claims.
        merged = {k: v for k, v in merged.items() if k not in ctx.audit_claim_ids}
        merged.update(ctx.audit_notes)
    notes = list(merged.values())
    if not notes and not ctx.missing:
        return ""
    lines = ["## Summary of findings\n"]
    lines += [f"- {n}" for n in notes]
    if ctx.missing:
        lines.append(
            "- Not yet computed in this build: "
            + ", ".join(f"`{m}`" for m in sorted(set(ctx.missing)))
            + "."
        )
    return "\n".join(lines) + "\n"


_FIXED_FILES = {
    "README.md": "this report",
    "index.html": "this report as one self-contained HTML page (figures embedded)",
    "report.json": "every number of the report, machine-readable",
    "manifest.json": "the files of this build, with SHA-256 of each reproducible text file",
    "timings.json": "this build's wall times (solver, counts, sections); not reproducible, "
    "not committed",
}


def _files_section(writer: _Writer) -> str:
    rows = [[f"`{k}`", v] for k, v in _FIXED_FILES.items()]
    for rel in sorted(writer.written):
        if rel in _FIXED_FILES:
            continue
        kind = {
            "figures": "figure",
            "data": "data (CSV)",
            "routes": "route file, schema routesearch.route/1",
        }.get(rel.split("/")[0], "")
        rows.append([f"[`{rel}`]({rel})", kind])
    others = [n for n in ("benchmarks.md", "benchmarks.json") if (writer.out / n).is_file()]
    if (writer.out / "figures" / "scaling.png").is_file():
        others.append("figures/scaling.png")
    for rel in others:
        rows.append([f"[`{rel}`]({rel})", "written by `make bench`, not by this build"])
    return "## Files in this directory\n\n" + _table(["file", "what"], rows) + "\n"


_HTML = """<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>routesearch: the study</title>
<style>
body {{ font-family: system-ui, sans-serif; max-width: 72rem; margin: 2rem auto; padding: 0 1rem;
       line-height: 1.45; color: #222; }}
table {{ border-collapse: collapse; margin: 1rem 0; font-size: 0.85rem; }}
th, td {{ border: 1px solid #ccc; padding: 0.2rem 0.45rem; text-align: left; }}
th {{ background: #f3f3f3; }}
img {{ max-width: 100%; }}
blockquote {{ border-left: 4px solid #e0a000; margin: 1rem 0; padding: 0.3rem 1rem;
             background: #fff8e6; }}
code {{ background: #f5f5f5; padding: 0 0.2rem; }}
</style>
</head>
<body>
{body}
</body>
</html>
"""


def _render_html(md_text: str, *dirs: Path) -> str:
    """Markdown to one self-contained page; figures are looked up in ``dirs`` in order."""
    import markdown

    body = markdown.markdown(md_text, extensions=["tables", "fenced_code"], output_format="html")

    def embed(m: re.Match) -> str:
        rel = m.group(1)
        # figures of this build are in the staging dir; the benchmark's scaling.png is not
        p = next((d / rel for d in dirs if (d / rel).is_file()), None)
        if p is None:
            return m.group(0)
        mime = "image/gif" if rel.endswith(".gif") else "image/png"
        data = base64.b64encode(p.read_bytes()).decode("ascii")
        return f'src="data:{mime};base64,{data}"'

    body = re.sub(r'src="((?:figures)/[^"]+\.(?:png|gif))"', embed, body)
    return _HTML.format(body=body)


def build_report(
    out: str | os.PathLike, *, fast: bool = False, force: bool = False, progress: bool = True
) -> ReportBuild:
    """Compute the study and write the report into ``out``.

    Parameters
    ----------
    out : path-like
        Report directory; created if missing (its parent must exist).
    fast : bool
        Skip the 600-cell and 120-cell solves, the 120-cell figure and the animated GIF (for tests).
    force : bool
        Overwrite files that a previous build did not write.
    progress : bool
        Show a progress bar on stderr (one step per section).

    Returns
    -------
    ReportBuild

    Raises
    ------
    OutputExistsError
        A file in the way was not written by a previous build and ``force`` is false.

    Examples
    --------
    >>> b = build_report("reports", fast=True)  # doctest: +SKIP
    >>> b.missing  # doctest: +SKIP
    []
    """

    out = Path(out)
    if out.exists() and not out.is_dir():
        raise RouteSearchError(f"report output {out.as_posix()!r} exists and is not a directory")
    if not out.parent.is_dir():
        raise RouteSearchError(f"parent directory of {out.as_posix()!r} does not exist")
    own = _previous_files(out)
    out.mkdir(exist_ok=True)
    for old in out.glob(".report-staging-*"):
        # Left behind by a build that was killed outright (SIGKILL); ours by name.
        shutil.rmtree(old, ignore_errors=True)
    stage = Path(tempfile.mkdtemp(prefix=".report-staging-", dir=out))
    try:
        return _build(out, stage, fast=fast, force=force, own=own, progress=progress)
    finally:
        shutil.rmtree(stage, ignore_errors=True)


def _build(out: Path, stage: Path, *, fast: bool, force: bool, own: set[str], progress: bool):
    from tqdm import tqdm

    writer = _Writer(out, stage, force=force, own=own)
    # Refuse before computing anything if a foreign file is in the way of the fixed names.
    for rel in ("README.md", "index.html", "report.json", "manifest.json", "timings.json"):
        writer.check(rel)
    ctx = _Ctx(fast=fast, writer=writer)
    texts = [_intro(ctx)]
    t_all = time.perf_counter()
    ctx.timings["sections_s"] = {}
    bar = tqdm(_SECTIONS, desc="report", unit="section", file=sys.stderr, disable=not progress)
    for name, fn in bar:
        bar.set_postfix_str(name)
        t0 = time.perf_counter()
        texts.append(fn(ctx))
        ctx.timings["sections_s"][name] = time.perf_counter() - t0
    bar.close()
    findings = _findings(ctx)
    texts.insert(1, findings)
    texts.append(_files_section(writer))
    md_text = "\n".join(t.rstrip() + "\n" for t in texts if t)
    writer.text("README.md", md_text)
    writer.text("index.html", _render_html(md_text, stage, out))
    ctx.data["missing"] = sorted(set(ctx.missing))
    ctx.data["fast"] = fast
    writer.json("report.json", ctx.data)
    ctx.timings["total_s"] = time.perf_counter() - t_all
    ctx.timings["_note"] = "measured wall times; they vary between runs and are not reproducible"
    writer.json("timings.json", _round_timings(ctx.timings), kind="timings")
    _write_manifest(writer, fast)
    writer.commit()
    _remove_stale(out, own, set(writer.written))
    return ReportBuild(
        out=out,
        files=sorted(writer.written),
        missing=sorted(set(ctx.missing)),
        timings=ctx.timings,
    )


def _round_timings(t):
    if isinstance(t, dict):
        return {k: _round_timings(v) for k, v in t.items()}
    if isinstance(t, float):
        return round(t, 4)
    return t


def _previous_files(out: Path) -> set[str]:
    m = out / "manifest.json"
    if not m.is_file():
        return set()
    try:
        data = json.loads(m.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return set()
    if not isinstance(data, dict) or data.get("schema") != MANIFEST_SCHEMA:
        return set()
    files = data.get("files", {})
    return {str(k) for k in files} | {"manifest.json"}


def _remove_stale(out: Path, own: set[str], keep: set[str]) -> None:
    """Delete files a previous build wrote that this build did not (e.g. after --fast)."""
    for rel in sorted(own - keep):
        p = out / rel
        if p.is_file():
            p.unlink()


def _write_manifest(writer: _Writer, fast: bool) -> None:
    files = {}
    for rel in sorted(writer.written):
        kind = writer.written[rel]
        entry = {"kind": kind}
        if kind == "text":
            entry["sha256"] = hashlib.sha256(writer.staged(rel).read_bytes()).hexdigest()
        files[rel] = entry
    writer.json(
        "manifest.json",
        {
            "schema": MANIFEST_SCHEMA,
            "fast": fast,
            "reproducible_text": [r for r in files if files[r]["kind"] == "text"],
            "not_reproducible": list(NON_REPRODUCIBLE),
            "files": files,
        },
    )
