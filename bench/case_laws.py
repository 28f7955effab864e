"""Rest-to-rest laws against ruckig, the time-optimal jerk-limited trajectory generator.

Row 1: the paper's route (11 steps of 120°), ω_max = 1 rad/s, α_max = 10 rad/s²: the node times
of the trapezoid law (:class:`routesearch.motion.rest.RouteMotion` with the limits) against
ruckig per step (one degree of freedom, rest to rest, infinite jerk). Row 2: the same with
|jerk| <= 100 rad/s³ (the scurve law). Each row notes both durations; the targets are equality
within 0.1 %.

Row 3: through the waypoints without stopping. ruckig's open-source version computes
trajectories through intermediate waypoints only through its cloud API, which this machine
cannot reach: the row says so, and the non-stop motion's time is noted against ruckig's
per-step stops.
"""

from __future__ import annotations

from bench.harness import measure, row, side, skipped_side
from routesearch.motion.nonstop import NonstopMotion
from routesearch.motion.rest import RouteMotion
from routesearch.study.paper import paper_vertices

__all__ = ["run"]

PAPER_ROUTE = [1, 12, 11, 3, 8, 10, 2, 7, 9, 6, 5, 4]
OMEGA_MAX, ALPHA_MAX, JERK_MAX = 1.0, 10.0, 100.0


def _ruckig_steps(angles, jerk):
    import ruckig

    total = 0.0
    for theta in angles:
        inp = ruckig.InputParameter(1)
        inp.current_position, inp.target_position = [0.0], [float(theta)]
        inp.max_velocity, inp.max_acceleration = [OMEGA_MAX], [ALPHA_MAX]
        inp.max_jerk = [float("inf") if jerk is None else jerk]
        traj = ruckig.Trajectory(1)
        ruckig.Ruckig(1).calculate(inp, traj)
        total += traj.duration
    return total


def run(ctx) -> list[dict]:
    q = paper_vertices()[[k - 1 for k in PAPER_ROUTE]]
    angles = RouteMotion(q, shortest=False).rotation_angles
    runs = 3 if ctx.quick else 20
    rows = []
    for law, jerk in (("trapezoid", None), ("scurve", JERK_MAX)):
        to = measure(
            lambda jerk=jerk, law=law: (
                RouteMotion(
                    q,
                    shortest=False,
                    law=law,
                    omega_max=OMEGA_MAX,
                    alpha_max=ALPHA_MAX,
                    jerk_max=jerk,
                ).duration
            ),
            runs=runs,
        )
        limits = f"ω <= 1, α <= 10{'' if jerk is None else ', jerk <= 100'}"
        ours = side(
            f"RouteMotion(q, law={law!r}, omega_max=1, alpha_max=10"
            + ("" if jerk is None else ", jerk_max=100")
            + ").duration",
            to,
            short=f"RouteMotion {law}",
            motion_time_s=to.result,
        )
        try:
            tb = measure(lambda jerk=jerk: _ruckig_steps(angles, jerk), runs=runs)
        except ImportError as exc:
            base = skipped_side("ruckig", f"ruckig not installed ({exc})")
        else:
            base = side(
                "ruckig.Ruckig(1).calculate per step, rest to rest",
                tb,
                short="ruckig",
                motion_time_s=tb.result,
                note=f"duration {tb.result:.6f} s vs ours {to.result:.6f} s "
                f"(relative difference {abs(to.result - tb.result) / tb.result:.1e})",
            )
            ctx.facts[f"rest_{law}_ours_s"] = to.result
            ctx.facts[f"rest_{law}_ruckig_s"] = tb.result
        rows.append(row("laws", f"rest-to-rest per step, paper route, {limits}", ours, base))
    fly = measure(
        lambda: (
            NonstopMotion(
                q, shortest=False, omega_max=OMEGA_MAX, alpha_max=ALPHA_MAX, jerk_max=JERK_MAX
            ).duration
        ),
        runs=3,
    )
    ours = side(
        "NonstopMotion(q, omega_max=1, alpha_max=10, jerk_max=100).duration",
        fly,
        short="NonstopMotion",
        motion_time_s=fly.result,
        note=f"{fly.result:.4f} s against ruckig's stops at every node, "
        f"{ctx.facts.get('rest_scurve_ruckig_s', float('nan')):.4f} s",
    )
    base = skipped_side(
        "ruckig through waypoints (intermediate_positions)",
        "the open-source ruckig computes waypoint trajectories through its cloud API only, "
        "which this machine cannot reach",
    )
    rows.append(row("laws", "through the paper route's waypoints, jerk <= 100", ours, base))
    return rows
