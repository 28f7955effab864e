"""Section builders of the report, part 2: sections 6-9.

How many optimal routes there are (exact counts, orbits, listings, seeded estimates), the audit
of the paper's claims, the interpolation checks and figures, and the quoted benchmarks. They use
the formatting helpers of :mod:`routesearch.study.report.sections`;
:mod:`routesearch.study.report.build` calls them in order and writes the files.
"""

from __future__ import annotations

import json
import re
from typing import TYPE_CHECKING

import numpy as np

from routesearch.core.angles import symbolic_angle
from routesearch.core.orientations import orientation_set
from routesearch.study.paper import paper_claims
from routesearch.study.report.sections import _angle, _e, _f, _int, _not_yet, _optional, _table

if TYPE_CHECKING:
    from routesearch.study.report.build import _Ctx

__all__: list[str] = []

#: Body whose motion the figures show: the paper's route through the 24-cell.
PAPER_ROUTE_METRIC = "paper"
#: Duration of the illustrated motion: one time unit per step, as on the paper's grid Δ11.
STEP_DURATION = 1.0


# --- enumeration ----------------------------------------------------------------------------
def _sec_enumeration(ctx: _Ctx) -> str:
    parts = ["## 6. How many optimal routes?\n"]
    from routesearch.io import listing_files
    from routesearch.search import counting, listing
    from routesearch.search import estimate as est

    parts.append(_exact_counts(ctx, counting))
    parts.append(_orbits(ctx, listing))
    parts.append(_listing(ctx, listing_files))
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

Counted by `routesearch.search.counting.count_optimal_routes`, an exhaustive subset dynamic
programme that counts without listing. Counting conventions:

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
        fields = {k: v for k, v in o.to_dict().items() if k != "representatives"}
        ctx.data["orbits_24cell"].append({"metric": metric, **kw, **fields})
        rows.append(
            [
                metric,
                "λ(1)" if kw.get("start") else "free",
                _int(o.automorphisms),
                _int(o.group_order),
                _int(o.total),
                _int(o.orbits),
                ", ".join(f"{_int(n)} of size {k}" for k, n in sorted(o.orbit_sizes.items())),
            ]
        )
    note = "" if not ctx.fast else "\n*Fast build: the quotient-metric case was skipped.*\n"
    return f"""### Up to symmetry (24-cell)

Optimal routes that are images of each other under a symmetry of the weighted graph (a label
permutation preserving every distance level, with reversal where it maps the set of routes to
itself) are one class (`routesearch.search.listing.route_orbits`):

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
order, lexicographic order; `routesearch.io.listing_files.write_optimal_routes`). The paper's route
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

`routesearch.search.estimate.estimate_route_count`: sequential importance sampling (Knuth's
estimator with dead-end pruning and a degree proposal), seed {ESTIMATE_SEED}. It estimates the
number of directed routes whose every step has the smallest distance (the optimal routes
whenever one exists). First checked against the exact counts above:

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
    from routesearch.study.readings import twelve_readings

    rr = twelve_readings()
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
`routesearch.study.audit.audit_claims` recomputes every numeric claim the paper makes about the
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
    from routesearch.study.plotting import figures as plots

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
        f"""The shared module `routesearch.motion.interpolate` (`RouteMotion`): slerp between
consecutive nodes with the paper's time law f(s) = 6s⁵ − 15s⁴ + 10s³, node times uniform,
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
        return "No findings recorded by `routesearch.motion.interpolate`."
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
