"""Figures of the motion section: the body at the nodes (Fig. 1), the axis traces (Fig. 2), the
profile, the 120-cell traces, the animation, and the interactive 3-D view.

Called by :mod:`routesearch.study.report.motion` with the motion it built; returns the figures'
Markdown and references.
"""

from __future__ import annotations

import numpy as np

from routesearch.study.report.context import BuildContext
from routesearch.study.report.markup import fmt_fixed, not_computed

__all__ = ["GIF_FRAMES_PER_STEP", "GIF_SIZE_PX", "VIEWER", "build"]

#: Animation: frames per step of the route and width in pixels.
GIF_FRAMES_PER_STEP = 12
GIF_SIZE_PX = 480
#: The interactive view's page, in the report directory.
VIEWER = "viewer_24cell.html"


def _fig1(ctx: BuildContext, motion, names):
    from routesearch.study.plotting.bodies import plot_body_grid

    axes = plot_body_grid(
        motion.matrices(motion.times),
        titles=[
            f"t{k} = {fmt_fixed(tk, 0)} s: {nm}"
            for k, (tk, nm) in enumerate(zip(motion.times, names, strict=True))
        ],
        ncols=4,
    )
    return ctx.add_figure(
        "fig1_body_orientations",
        axes[0].figure,
        "Analogue of the paper's Fig. 1: the rigid body at the 12 node orientations of the "
        "paper's 24-cell route, in visiting order (box faces and arrows: body axes Ox1 red, "
        "Ox2 green, Ox3 blue; grey lines: the fixed space axes).",
    )


def _fig2(ctx: BuildContext, motion, t):
    from routesearch.study.plotting.traces import plot_axis_traces

    ax = plot_axis_traces(motion.matrices(t), node_matrices=motion.matrices(motion.times))
    ax.figure.tight_layout()
    return ctx.add_figure(
        "fig2_axis_traces_24cell",
        ax.figure,
        "Analogue of the paper's Fig. 2: the traces of the body axes Ox1 (red), Ox2 (green) and "
        "Ox3 (blue) on the unit sphere S² (the rows of the paper's Q) along the paper's 24-cell "
        "route; dots: the 12 nodes. Where two axes run along the same great circle the wider "
        "line lies under the narrower, so every colour stays visible.",
    )


def _profile(ctx: BuildContext, motion, t, travelled, step_duration: float):
    from routesearch.study.plotting.profiles import plot_motion_profile

    q0 = motion.nodes[0]
    start_angle = 2 * np.arccos(np.clip(np.abs(motion.quaternions(t) @ q0), -1.0, 1.0))
    axes = plot_motion_profile(
        t,
        travelled,
        np.linalg.norm(motion.angular_velocity(t), axis=-1),
        np.linalg.norm(motion.angular_acceleration(t), axis=-1),
        node_times=motion.times,
        angle_label="rotation angle travelled (rad)",
        extra_angle=start_angle,
        extra_angle_label="rotation angle from the start orientation (rad)",
    )
    axes[0].figure.tight_layout()
    return ctx.add_figure(
        "motion_profile_24cell",
        axes[0].figure,
        f"Rotation angle, angular speed |ω| and angular acceleration |ε| against time along the "
        f"paper's 24-cell route, {fmt_fixed(step_duration, 0)} s per step (grey lines: node "
        "times). Speed and acceleration vanish at every node (rest to rest).",
    )


def _traces_120(ctx: BuildContext):
    from routesearch.study.plotting.traces import plot_axis_trace_panels

    mo = ctx.motion.get("120-cell")
    if mo is None:
        return None
    steps = len(mo.times) - 1
    tt = np.linspace(0, mo.times[-1], 12 * steps + 1)
    axes = plot_axis_trace_panels(mo.matrices(tt), node_matrices=mo.matrices(mo.times))
    return ctx.add_figure(
        "axis_traces_120cell",
        axes[0].figure,
        f"The same for the optimal 120-cell route ({ctx.section_ref('routes')}) through all "
        f"{len(mo.times)} orientations (`shortest=True`, 1 s per step), one sphere per body "
        "axis: Ox1, Ox2, Ox3; dots: the nodes.",
    )


def _animation(ctx: BuildContext, motion, names):
    from routesearch.study.plotting.animation import save_body_animation

    steps = len(motion.times) - 1
    tg = np.linspace(motion.times[0], motion.times[-1], GIF_FRAMES_PER_STEP * steps + 1)
    seg = motion.segment_index(tg)
    titles = [f"t = {x:.2f} s: {names[k]} → {names[k + 1]}" for x, k in zip(tg, seg, strict=True)]
    mats = motion.matrices(tg)
    return ctx.add_drawn(
        "figures/route_24cell.gif",
        lambda path: save_body_animation(
            mats,
            path,
            fps=GIF_FRAMES_PER_STEP,
            size_px=GIF_SIZE_PX,
            titles=titles,
            suptitle="paper's 24-cell route",
        ),
        f"The body along the paper's route: {len(tg)} frames, {GIF_FRAMES_PER_STEP} per step, "
        f"one step per second, {GIF_SIZE_PX} px wide.",
    )


def _viewer(ctx: BuildContext, motion, names) -> str:
    from routesearch.study.plotting.viewer3d import viewer_html

    steps = len(motion.times) - 1
    t = np.linspace(motion.times[0], motion.times[-1], 40 * steps + 1)
    ctx.writer.text(
        VIEWER,
        viewer_html(
            motion.quaternions(t),
            t,
            title="The paper's 24-cell route: the body, its axes and their traces",
            node_times=motion.times,
            node_labels=names,
        ),
    )
    return f"""### Interactive 3-D view

[`{VIEWER}`]({VIEWER}) shows the body moving along the paper's route: drag to turn the view, move
the time slider or press Play. It is one self-contained page (plotly's JavaScript is inside it;
nothing is fetched), written by `routesearch animate ROUTE -o FILE.html` for any route file.

<iframe class="viewer" src="{VIEWER}" title="interactive 3-D view of the paper's route"
loading="lazy"></iframe>
"""


def build(ctx: BuildContext, motion, route, t, *, travelled, step_duration: float) -> dict:
    """Draw the figures; returns ``{"profile": FigureRef, "text": Markdown}``.

    ``t`` are dense sample times of ``motion`` (the paper's route, node labels ``route``),
    ``travelled`` the rotation angle turned through by each of them.
    """
    names = [f"λ({x})" for x in route]
    f1 = _fig1(ctx, motion, names)
    f2 = _fig2(ctx, motion, t)
    prof = _profile(ctx, motion, t, travelled, step_duration)
    parts = [
        "### Figures\n",
        f"{f1.Ref} shows the body at each node, {f2.ref} the traces of its axes, {prof.ref} the "
        "angle, speed and acceleration.\n",
        f1.markdown(),
        f2.markdown(),
        prof.markdown(),
    ]
    if ctx.fast:
        parts.append("*Fast build: the 120-cell figure and the animation were skipped.*\n")
    else:
        f120 = _traces_120(ctx)
        if f120 is None:
            parts.append(not_computed("The 120-cell axis-trace figure", "no 120-cell route"))
        else:
            parts += [
                f"{f120.Ref} shows the traces of the 300-orientation route.\n",
                f120.markdown(),
            ]
        gif = _animation(ctx, motion, names)
        parts += [f"{gif.Ref} animates the body along the route.\n", gif.markdown()]
    parts.append(_viewer(ctx, motion, names))
    return {"profile": prof, "text": "\n".join(parts)}
