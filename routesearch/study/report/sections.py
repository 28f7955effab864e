"""Section builders of the report, part 1: formatting helpers and sections 1-5.

The helpers (fixed number formatting, Markdown tables, the "not yet computed" notice and
:func:`_optional`, which imports a module that may not have landed), the introduction, the
summary of findings, the list of files, and the sections on conventions, polytopes, Table 1, the
quotient metric and the optimal routes. Sections 6-9 are in
:mod:`routesearch.study.report.analysis`; :mod:`routesearch.study.report.build` calls them in
order and writes the files. Every builder takes the build context
(:class:`routesearch.study.report.build._Ctx`) and returns its Markdown.
"""

from __future__ import annotations

import importlib
import json
import time
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from routesearch.core.angles import symbolic_angle
from routesearch.core.graph import quotient_graph
from routesearch.core.metrics import angle_matrix, rotation_angle_matrix
from routesearch.core.orientations import orientation_set
from routesearch.core.polytopes import POLYTOPES
from routesearch.core.quaternions import canonical_sign
from routesearch.study.paper import paper_claims, printed_vertices, verify_table1
from routesearch.study.tables import markdown_table, metric_disagreements, polytope_summary

if TYPE_CHECKING:
    from routesearch.study.report.build import _Ctx, _Writer

__all__: list[str] = []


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


# Where each module named by the sections lives in the layered package.
_MODULES = {
    "solve": "search.solve",
    "routefile": "io.routefile",
    "enumeration": "search.counting",
    "estimate": "search.estimate",
    "audit": "study.audit",
    "interpolate": "motion.interpolate",
}


def _optional(module: str, *names: str):
    """``routesearch.<module>`` and the named attributes, or None if it has not landed."""
    name = f"routesearch.{_MODULES.get(module, module)}"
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
    - `paper`: ϑᵢⱼ = arccos(λ⁽ⁱ⁾·λ⁽ʲ⁾) on the chosen representatives, as in the paper's
      Table 1. It depends on the representatives and can exceed π/2;
    - `quotient`: arccos|λ⁽ⁱ⁾·λ⁽ʲ⁾|, the arc on S³ between the *orientations* (minimum over
      both signs), i.e. half the SO(3) rotation angle of the relative rotation.
- **Example**, computed: for λ(1) = (1, 0, 0, 0) and p = (−½, ½, ½, ½), arccos(λ(1)·p) =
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
    from routesearch.study.plotting import figures as plots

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
    from routesearch.study.plotting import figures as plots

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


# ------------------------------------------------------------- introduction, summary, files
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
