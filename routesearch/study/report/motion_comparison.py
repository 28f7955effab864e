"""Report section part: rest-to-rest against non-stop motion, at the limits and across α_max.

For the paper's route and the 600-cell route: the paper's quintic rest-to-rest law, the
time-optimal rest-to-rest law (trapezoid; seven-phase with a jerk limit) and the non-stop motion
(:class:`~routesearch.motion.nonstop.NonstopMotion`), each with its time, its peaks measured on
dense samples and the lower bound Σθ/ω_max + ω_max/α_max of any motion through the nodes (θ the
body's rotation angle of a step, twice its S³ arc); then the same across α_max, with and without
a jerk limit (a figure). Every figure printed comes from these computations.
"""

from __future__ import annotations

import numpy as np

from routesearch.motion.limits import quintic_step_times
from routesearch.motion.nonstop import NonstopMotion
from routesearch.motion.profiles import Limits, rest_time
from routesearch.motion.rest import RouteMotion
from routesearch.motion.signs import motion_quaternions
from routesearch.study.report.context import BuildContext, FigureRef

__all__ = ["ALPHAS", "JERK", "compare", "figures", "markdown", "sweep"]

OMEGA_MAX, ALPHA_MAX = 1.0, 10.0  # rad/s, rad/s^2: the limits
SAMPLES = 20_001
#: α_max values of the sweep (rad/s²) and its jerk limit (rad/s³).
ALPHAS = (0.3, 1.0, 3.0, 10.0, 30.0)
JERK = 100.0


def _peaks(m, t1: float):
    t = np.linspace(0.0, t1, SAMPLES)
    w = np.linalg.norm(m.angular_velocity(t), axis=-1)
    a = np.linalg.norm(m.angular_acceleration(t), axis=-1)
    return {"time_s": float(t1), "peak_omega": float(w.max()), "peak_alpha": float(a.max())}, (
        t,
        w,
        a,
    )


def compare(name: str, q: np.ndarray, shortest: bool) -> tuple[dict, dict]:
    """The three motions of one route at the paper's limits: a row and the speed profiles."""
    nodes = motion_quaternions(q, shortest=shortest)
    theta = 2 * np.arccos(np.clip(np.einsum("ij,ij->i", nodes[:-1], nodes[1:]), -1, 1))
    times = np.concatenate([[0.0], np.cumsum(quintic_step_times(theta, OMEGA_MAX, ALPHA_MAX))])
    fly = NonstopMotion(q, shortest=shortest, omega_max=OMEGA_MAX, alpha_max=ALPHA_MAX)
    motions: dict[str, RouteMotion | NonstopMotion] = {
        "rest": RouteMotion(nodes, shortest=False, times=times),
        "rest_optimal": RouteMotion(
            nodes, shortest=False, omega_max=OMEGA_MAX, alpha_max=ALPHA_MAX
        ),
        "nonstop": fly,
    }
    out: dict = {"route": name}
    prof = {}
    for key, m in motions.items():
        out[key], prof[key] = _peaks(m, m.duration)
    facts = fly.report()
    out["lower_bound_s"] = facts["lower_bound_s"]
    out["nonstop"].update(method=fly.method, stops=[int(k) for k in fly.stops])
    out["speedup"] = out["rest"]["time_s"] / out["nonstop"]["time_s"]
    out["speedup_optimal"] = out["rest_optimal"]["time_s"] / out["nonstop"]["time_s"]
    out["node_error"] = float(np.abs(fly.quaternions(fly.times) - fly.nodes).max())
    return out, prof


def sweep(name: str, q: np.ndarray, shortest: bool) -> list[dict]:
    """Times of time-optimal stops and of the non-stop motion across :data:`ALPHAS`."""
    nodes = motion_quaternions(q, shortest=shortest)
    theta = 2 * np.arccos(np.clip(np.einsum("ij,ij->i", nodes[:-1], nodes[1:]), -1, 1))
    rows = []
    for alpha in ALPHAS:
        for jerk in (None, JERK):
            limits = Limits(OMEGA_MAX, alpha, jerk)
            fly = NonstopMotion(
                q, shortest=shortest, omega_max=OMEGA_MAX, alpha_max=alpha, jerk_max=jerk
            )
            bound = fly.report()["lower_bound_s"]
            rest = float(np.sum(rest_time(theta, limits)))
            rows.append(
                {
                    "route": name,
                    "alpha_max": alpha,
                    "jerk_max": jerk,
                    "rest_s": rest,
                    "nonstop_s": fly.duration,
                    "lower_bound_s": bound,
                    "method": fly.method,
                    "stops": len(fly.stops),
                }
            )
    return rows


def figures(ctx: BuildContext, profiles: dict, rows: list[dict]) -> tuple[FigureRef, FigureRef]:
    """The speed profiles at the paper's limits, and time / lower bound across α_max."""
    from routesearch.study.plotting.style import pyplot

    plt = pyplot()
    fig, axes = plt.subplots(len(profiles), 2, figsize=(10, 3 * len(profiles)), squeeze=False)
    labels = {
        "rest": "rest (quintic)",
        "rest_optimal": "rest (time-optimal)",
        "nonstop": "non-stop",
    }
    for row, (name, prof) in zip(axes, profiles.items(), strict=True):
        for key in ("rest", "rest_optimal", "nonstop"):
            t, w, a = prof[key]
            row[0].plot(t, w, "-", lw=0.8, label=labels[key])
            row[1].plot(t, a, "-", lw=0.8, label=labels[key])
        row[0].set_title(f"{name}: |ω| (rad/s)", fontsize=9)
        row[1].set_title(f"{name}: |α| (rad/s²)", fontsize=9)
        for ax in row:
            ax.set_xlabel("t (s)")
            ax.legend(fontsize=8)
    fig.tight_layout()
    prof_ref = ctx.add_figure(
        "nonstop_vs_rest",
        fig,
        f"Angular speed |ω| and acceleration |α| against time: the quintic and the time-optimal "
        f"rest-to-rest laws against the non-stop motion, under |ω| ≤ {OMEGA_MAX:g} rad/s and "
        f"|α| ≤ {ALPHA_MAX:g} rad/s².",
    )
    names = list(dict.fromkeys(r["route"] for r in rows))
    fig, axes = plt.subplots(1, len(names), figsize=(5 * len(names), 3.4), squeeze=False)
    for ax, name in zip(axes[0], names, strict=True):
        for jerk, style in ((None, "-"), (JERK, "--")):
            sel = [r for r in rows if r["route"] == name and r["jerk_max"] == jerk]
            x = [r["alpha_max"] for r in sel]
            tag = "" if jerk is None else f", jerk ≤ {jerk:g}"
            ax.plot(x, [r["rest_s"] / r["lower_bound_s"] for r in sel], style + "o", ms=3,
                    lw=0.9, label=f"time-optimal stops{tag}")  # fmt: skip
            ax.plot(x, [r["nonstop_s"] / r["lower_bound_s"] for r in sel], style + "s", ms=3,
                    lw=0.9, label=f"non-stop{tag}")  # fmt: skip
        ax.set_xscale("log")
        ax.set_xlabel("α_max (rad/s²)")
        ax.set_ylabel("time / lower bound")
        ax.set_title(name, fontsize=9)
        ax.legend(fontsize=7)
    fig.tight_layout()
    sweep_ref = ctx.add_figure(
        "nonstop_across_alpha",
        fig,
        f"Time over the lower bound Σθ/ω_max + ω_max/α_max across α_max (|ω| ≤ {OMEGA_MAX:g} "
        "rad/s): stopping at every node with the time-optimal law against the non-stop motion, "
        f"without and with |dα/dt| ≤ {JERK:g} rad/s³.",
    )
    plt.close("all")
    return prof_ref, sweep_ref


def markdown(comps: list[dict], rows: list[dict], figs: tuple[FigureRef, FigureRef]) -> str:
    """The subsection's text and tables."""
    prof, across = figs
    out = [
        f"### Rest-to-rest against non-stop, |ω| ≤ {OMEGA_MAX:g} rad/s, "
        f"|α| ≤ {ALPHA_MAX:g} rad/s²\n",
        "The paper's quintic law gives each step its own shortest quintic time, "
        "max(15θ/(8ω_max), √(10θ/(√3 α_max))) for a step turning the body by θ; the "
        "time-optimal rest-to-rest law (trapezoid) θ/ω_max + ω_max/α_max (or 2√(θ/α_max)). The "
        "non-stop motion follows the steps' great arcs joined by corner blends through every "
        "node, blend and speed (or a stop) chosen node by node for the shortest time, or the C² "
        "spline through the nodes retimed time-optimally where that is faster; it starts and "
        "ends at rest and is never slower than the time-optimal stops. The lower bound of any "
        "motion through the nodes is Σθ/ω_max + ω_max/α_max.\n",
        "| route | quintic rest | time-optimal rest | non-stop | lower bound | non-stop / "
        "bound | peak \\|ω\\| / \\|α\\| non-stop | nodes passed within |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for c in comps:
        n = c["nonstop"]
        out.append(
            f"| {c['route']} | {c['rest']['time_s']:.3f} s | {c['rest_optimal']['time_s']:.3f} s "
            f"| {n['time_s']:.3f} s ({n['method']}, {len(n['stops'])} stops) | "
            f"{c['lower_bound_s']:.3f} s | ×{n['time_s'] / c['lower_bound_s']:.3f} | "
            f"{n['peak_omega']:.4f} / {n['peak_alpha']:.4f} | {c['node_error']:.1e} |"
        )
    out.append(
        f"\nAgainst the quintic law the non-stop motion is ×{comps[0]['speedup']:.2f} faster on "
        f"the paper's route; against the time-optimal stops ×{comps[0]['speedup_optimal']:.3f}."
        f" {prof.Ref} compares the profiles.\n\n{prof.markdown()}"
    )
    out += [
        f"Across α_max (|ω| ≤ {OMEGA_MAX:g} rad/s; the rows with a jerk limit use "
        f"|dα/dt| ≤ {JERK:g} rad/s³ for both motions):\n",
        "| route | α_max (rad/s²) | jerk limit | time-optimal stops | non-stop | lower bound | "
        "non-stop / stops |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        jerk = "—" if r["jerk_max"] is None else f"{r['jerk_max']:g}"
        out.append(
            f"| {r['route']} | {r['alpha_max']:g} | {jerk} | {r['rest_s']:.3f} s | "
            f"{r['nonstop_s']:.3f} s ({r['method']}, {r['stops']} stops) | "
            f"{r['lower_bound_s']:.3f} s | {r['nonstop_s'] / r['rest_s']:.3f} |"
        )
    out.append(f"\n{across.Ref} shows the ratios to the bound.\n\n{across.markdown()}")
    return "\n".join(out) + "\n"
