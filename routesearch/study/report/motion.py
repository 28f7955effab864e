"""Report section: smooth motion along the route (checks on dense samples, formula (1) as printed).

The figures of the motion (the body at the nodes, the axis traces, the profile, the 120-cell
traces, the animation and the interactive view) are :mod:`routesearch.study.report.motion_figures`,
which this section calls with the motions it builds.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from routesearch import RouteMotion
from routesearch.core.angles import symbolic_angle
from routesearch.core.orientations import orientation_set
from routesearch.motion.interpolate import FORMULA_1_FINDINGS, closed_form_quaternions, time_law
from routesearch.study.paper import paper_claims
from routesearch.study.report.context import BuildContext
from routesearch.study.report.markup import fmt_fixed, fmt_sci, frame_markdown

__all__ = ["FINDING_KINDS", "SAMPLES_PER_STEP", "STEP_DURATION", "TITLE", "build", "travelled"]

TITLE = "Smooth motion along the route"
#: Duration of the illustrated motion: one time unit per step, as on the paper's grid Δ11.
STEP_DURATION = 1.0
#: Dense samples per step for the figures and the numerical checks.
SAMPLES_PER_STEP = 200

#: Formula (1)'s findings by kind: errors in the printed formula, constants that hold only for
#: the paper's special case, and hazards of evaluating it in floating point or out of range.
FINDING_KINDS = {
    "summation-range": "printed error",
    "node-notation": "printed error",
    "heaviside-at-nodes": "printed error",
    "ends": "printed error",
    "constant-factor": "specialisation (right for π/3 steps)",
    "outside-interval": "implementation hazard",
    "floating-point-sign": "implementation hazard",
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


def travelled(motion, t: np.ndarray) -> np.ndarray:
    """Rotation angle the body has turned through by time t: completed steps + 2θ_k f(s)."""
    k = motion.segment_index(t)
    done = np.concatenate([[0.0], np.cumsum(motion.rotation_angles)])
    s = (t - motion.times[k]) / np.diff(motion.times)[k]
    return done[k] + motion.rotation_angles[k] * time_law(s)


def _jump(f, inner: np.ndarray, eps: float) -> float:
    if not inner.size:
        return 0.0
    return float(np.linalg.norm(f(inner + eps) - f(inner - eps), axis=-1).max())


def _motion_checks(motion, t: np.ndarray) -> dict:
    """Numerical checks of a motion on dense samples, each against an independent quantity."""
    q = motion.quaternions(t)
    tk = motion.times
    R = motion.matrices(t)
    eps = 1e-7 * float(np.min(np.diff(tk)))
    return {
        "samples": int(t.size),
        "nan_samples": int(np.isnan(q).any(axis=-1).sum()),
        "max_unit_norm_error": float(np.abs(np.linalg.norm(q, axis=-1) - 1).max()),
        "max_node_error": float(np.abs(motion.quaternions(tk) - motion.nodes).max()),
        "max_speed_at_nodes": float(np.linalg.norm(motion.angular_velocity(tk), axis=-1).max()),
        "max_velocity_jump_at_nodes": _jump(motion.angular_velocity, tk[1:-1], eps),
        "max_acceleration_jump_at_nodes": _jump(motion.angular_acceleration, tk[1:-1], eps),
        "max_closed_form_difference": float(
            np.abs(closed_form_quaternions(motion.nodes, tk, t) - q).max()
        ),
        "max_Q_minus_R_transpose": float(
            np.abs(motion.direction_cosines(t) - np.swapaxes(R, -1, -2)).max()
        ),
        "max_R_orthogonality_error": float(np.abs(R @ np.swapaxes(R, -1, -2) - np.eye(3)).max()),
    }


def _printed_off(motion, t) -> dict:
    cf = closed_form_quaternions(motion.nodes, motion.times, t, printed_constants=True)
    return {
        "norm": float(np.abs(np.linalg.norm(cf, axis=-1) - 1).max()),
        "diff": float(np.abs(cf - motion.quaternions(t)).max()),
    }


def _formula_findings(ctx: BuildContext) -> str:
    rows = [
        [FINDING_KINDS.get(f["id"], "unclassified"), f["id"], f["printed"], f["problem"], f["code"]]
        for f in FORMULA_1_FINDINGS
    ]
    order = {k: i for i, k in enumerate(dict.fromkeys(FINDING_KINDS.values()))}
    rows.sort(key=lambda r: order.get(r[0], len(order)))
    counts: dict[str, int] = {}
    for r in rows:
        counts[r[0]] = counts.get(r[0], 0) + 1
    worst = max(
        c["max_closed_form_difference"] for c in ctx.data["interpolation"]["checks"].values()
    )
    ctx.notes["formula_1"] = (
        f"Formula (1) as printed: {len(rows)} findings ("
        + "; ".join(f"{kind}: {n}" for kind, n in counts.items())
        + f"); the corrected closed form agrees with the piecewise slerp to {fmt_sci(worst)} on "
        f"dense samples ({ctx.section_ref('motion')})."
    )
    return frame_markdown(
        pd.DataFrame(
            rows, columns=["kind", "finding", "as printed", "problem", "what the code does"]
        )
    )


def _paper_motion():
    claims = paper_claims()
    s = orientation_set("24-cell")
    route = claims["route"]["labels"]
    q = s.quaternions[[s.index(x) for x in route]]
    # The paper's own sign choice (its representatives; every step has λ_k·λ_{k+1} = +1/2).
    motion = RouteMotion(q, shortest=False, duration=STEP_DURATION * (len(route) - 1))
    return route, q, motion


def build(ctx: BuildContext) -> str:
    """Checks of the paper's motion and the solver routes' motions, formula (1), the figures."""
    from routesearch.study.report import motion_figures

    route, q, motion = _paper_motion()
    n_steps = len(route) - 1
    t = np.union1d(
        np.linspace(motion.times[0], motion.times[-1], SAMPLES_PER_STEP * n_steps + 1),
        motion.times,
    )
    checks = {"paper route, 24-cell": _motion_checks(motion, t)}
    # Printed constants of (1) (1/√3, π/3): right for π/3 steps, wrong for any other step.
    printed_off = {"paper route, 24-cell (steps π/3)": _printed_off(motion, t)}
    for key, r in ctx.routes.items():
        if key == "24-cell-paper-start1":
            continue
        mo = RouteMotion(r["quaternions"], shortest=True, duration=float(len(r["labels"]) - 1))
        steps = len(r["labels"]) - 1
        tt = np.union1d(np.linspace(0, mo.times[-1], 20 * steps + 1), mo.times)
        checks[f"{key} (solver route, shortest=True)"] = _motion_checks(mo, tt)
        syms = sorted(
            {symbolic_angle(x, max_denominator=60) or fmt_fixed(x) for x in mo.arc_angles}
        )
        printed_off[f"{key} (steps {', '.join(syms)})"] = _printed_off(mo, tt)
        if key.startswith("120-cell"):
            ctx.motion["120-cell"] = mo
    ctx.data["interpolation"] = {"checks": checks, "printed_constants": printed_off}
    speed = np.linalg.norm(motion.angular_velocity(t), axis=-1)
    acc = np.linalg.norm(motion.angular_acceleration(t), axis=-1)
    ctx.data["interpolation"]["profile_24cell"] = {
        "duration_s": float(motion.times[-1]),
        "rotation_angle_per_step": [float(x) for x in motion.rotation_angles],
        "max_speed": float(speed.max()),
        "max_acceleration": float(acc.max()),
    }
    figs = motion_figures.build(
        ctx, motion, route, t, travelled=travelled(motion, t), step_duration=STEP_DURATION
    )
    # The quintic law's peaks in closed form, as a check of the sampled ones: f' is largest at
    # s = 1/2 (15/8), |f''| at s = 1/2 ± √3/6 (10/√3).
    h = float(np.diff(motion.times).max())
    big = float(motion.rotation_angles.max())
    speed_cf = big * float(time_law(0.5, 1)) / h
    acc_cf = big * abs(float(time_law(0.5 - np.sqrt(3.0) / 6.0, 2))) / h**2
    rot = sorted({symbolic_angle(x) or fmt_fixed(x) for x in motion.rotation_angles})
    step_dots = np.einsum("ij,ij->i", q[:-1], q[1:])
    dots_route = " / ".join(sorted({fmt_fixed(d, 6) for d in step_dots}))
    short_way = (
        "positive, so it is also the short way"
        if np.all(step_dots > 0)
        else "NOT always positive: some steps take the long way round"
    )
    arcs = sorted({symbolic_angle(x) or fmt_fixed(x) for x in motion.arc_angles})
    check_frame = pd.DataFrame(
        [
            [label] + [str(c[key]) if fmt == "{}" else fmt_sci(c[key]) for c in checks.values()]
            for key, label, fmt in _CHECK_ROWS
        ],
        columns=["check", *checks],
    )
    printed_frame = pd.DataFrame(
        [[k, fmt_sci(v["norm"]), fmt_sci(v["diff"])] for k, v in printed_off.items()],
        columns=["route", "max | ‖λ(t)‖ − 1 |", "max difference from the slerp motion"],
    )
    return f"""The shared module `routesearch.motion` (`RouteMotion`): slerp between consecutive
nodes with the paper's time law f(s) = 6s⁵ − 15s⁴ + 10s³, node times uniform,
{fmt_fixed(STEP_DURATION, 0)} s per step (T = {fmt_fixed(motion.times[-1], 0)} s for the paper's
route). Signs: the paper's route is interpolated between its representatives as given
(`shortest=False`, the paper's choice; on that route λ_k·λ_(k+1) is {dots_route} at every step,
{short_way}); the solver routes under the quotient metric use `shortest=True` (each step the
smaller rotation).

On the paper's route the body turns by {", ".join(rot)} per step (rotation angle; the S³ arc is
half of it, {", ".join(arcs)}). Peak angular speed {fmt_fixed(speed.max(), 4)} rad/s on the
samples, {fmt_fixed(speed_cf, 4)} rad/s from the time law (2θ·f′(½)/h at mid-step); peak angular
acceleration {fmt_fixed(acc.max(), 4)} rad/s² on the samples, {fmt_fixed(acc_cf, 4)} rad/s² from
the time law (2θ·|f″|/h² at s = ½ − √3/6); {figs["profile"].ref}.

### Checks, computed on dense samples

{frame_markdown(check_frame)}

### Formula (1) as printed

Its findings fall into three kinds: **printed errors** (the formula as printed is wrong or
undefined), a **specialisation** (a constant right for the paper's π/3 steps, wrong for any other
step) and **implementation hazards** (what evaluating it naively in floating point, or outside its
interval, gets wrong).

{_formula_findings(ctx)}

Evaluated with the printed constants 1/√3 and π/3 instead of 1/(2 sin ϑ_k) and ϑ_k:

{frame_markdown(printed_frame)}

{figs["text"]}"""
