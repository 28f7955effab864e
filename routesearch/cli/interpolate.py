"""``routesearch interpolate``: sample the smooth motion along a route."""

from __future__ import annotations

import argparse
import sys

from routesearch.cli.options import add_symmetry, limit_arg
from routesearch.cli.route_motion import angle_arg
from routesearch.errors import shown

__all__ = ["register", "run"]


def _sample_count(text: str) -> int:
    """An integer sample count; also accepts integral scientific notation such as 1e6. How
    many are accepted is the library's check (motion.sampling.check_samples), at sampling."""
    if len(text) > 30:
        raise argparse.ArgumentTypeError(f"expected an integer >= 2, got {text[:30]!r}...")
    try:
        return int(text)
    except ValueError:
        pass
    try:
        x = float(text)
    except ValueError:
        x = float("nan")
    if not x.is_integer():
        raise argparse.ArgumentTypeError(f"expected an integer >= 2 (1e6 allowed), got {text!r}")
    return int(x)


def _time_list(text: str) -> list[float]:
    try:
        return [float(x) for x in text.split(",")]
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"--times must be comma-separated numbers of seconds (t0,t1,...), got {text!r}"
        ) from None


def _shortest(args, route) -> bool:
    """--shortest / --as-given, else what the route's metric means (quotient: the short way)."""
    if args.signs is not None:
        return args.signs == "shortest"
    return route.metric == "quotient"


def _limits(args) -> dict:
    """The limits given; which combinations are accepted is the motion's own check."""
    given = {"omega_max": args.omega_max, "alpha_max": args.alpha_max, "jerk_max": args.jerk_max}
    return {k: v for k, v in given.items() if v is not None}


def _motion(args, route):
    from routesearch.errors import InvalidInputError
    from routesearch.motion.nonstop import NonstopMotion
    from routesearch.motion.rest import RouteMotion

    limits = _limits(args)
    shortest = _shortest(args, route)
    if args.mode == "nonstop":
        if args.times is not None:
            raise InvalidInputError("--times applies to --mode rest; non-stop motion sets them")
        if args.law is not None:
            raise InvalidInputError("--law applies to --mode rest; the non-stop motion has its own")
        return NonstopMotion(
            route.quaternions,
            shortest=shortest,
            closed=route.closed,
            duration=args.duration,
            **({} if args.tolerance is None else {"tolerance": args.tolerance}),
            **limits,
        )
    if args.tolerance is not None:
        raise InvalidInputError("--tolerance applies to --mode nonstop (rest passes every node)")
    if not limits and args.duration is None and args.times is None and route.times is None:
        raise InvalidInputError(
            "give --duration T (seconds), --times t0,t1,... or --omega-max W --alpha-max A; "
            "the route file has no times"
        )
    return RouteMotion.from_route(
        route, shortest=shortest, times=args.times, duration=args.duration, law=args.law, **limits
    )


def _summary(args, motion, samples) -> str:
    import numpy as np

    facts = motion.report()
    w = np.linalg.norm(samples.angular_velocity, axis=1).max()
    a = np.linalg.norm(samples.angular_acceleration, axis=1).max()
    signs = "the short way" if motion.shortest else "quaternions as given"
    text = (
        f"wrote {len(samples.t)} samples of the {args.mode} motion through {len(motion.nodes)} "
        f"nodes ({signs}), t in [{motion.times[0]:g}, {motion.times[-1]:g}] s, peak |omega| "
        f"{w:.6g} rad/s, peak |alpha| {a:.6g} rad/s^2"
    )
    if samples.jerk is not None:
        text += f", peak |jerk| {np.linalg.norm(samples.jerk, axis=1).max():.6g} rad/s^3"
    text += " (on the samples)"
    if args.mode == "nonstop" and getattr(motion, "method", None) == "spline":
        text += (
            "; the C2 spline through the nodes retimed time-optimally (faster here than arcs "
            "joined by corner blends)"
        )
    elif args.mode == "nonstop":
        text += "; great arcs and corner blends chosen node by node for the shortest time"
    elif "lower_bound_s" in facts:
        text += f"; the {facts['law']} law"
        if args.law is None:
            text += " (time-optimal under the limits)"
    if "lower_bound_s" in facts:
        text += (
            f"; duration {facts['duration_s']:.6g} s against the lower bound "
            f"{facts['lower_bound_s']:.6g} s of a motion through the nodes "
            f"(x{facts['ratio_to_bound']:.4f})"
        )
    stops = facts.get("stops") or []
    if stops:
        shown = ", ".join(str(k) for k in stops[:10]) + (", ..." if len(stops) > 10 else "")
        text += f"; stops at {len(stops)} node(s) where that is faster: {shown}"
    if "closest_approach_max_rad" in facts:
        text += f"; every node passed within {facts['closest_approach_max_rad']:.3g} rad"
    return (
        text + f", to {args.output} (q as w,x,y,z; omega space and body frame, alpha space frame)"
    )


def run(args: argparse.Namespace) -> int:
    """Run ``routesearch interpolate``; return the exit status."""
    from pathlib import Path

    import numpy as np

    from routesearch.errors import InvalidInputError
    from routesearch.io.outputs import check_output_path
    from routesearch.io.routefile import load_route
    from routesearch.io.samples import write_samples
    from routesearch.motion.sampling import BYTES_PER_SAMPLE

    fmt = Path(args.output).suffix.lower()
    if fmt not in BYTES_PER_SAMPLE or fmt == "array":
        suffix = Path(args.output).suffix
        what = f"unknown format {suffix!r}" if suffix else "no suffix to tell the format"
        raise InvalidInputError(
            f"output {shown(args.output)}: {what}; use a name ending in .csv, .npz or .json"
        )
    if args.samples is None and not args.at_nodes:
        raise InvalidInputError("give --samples N, --at-nodes, or both")
    if args.degrees and not args.euler_columns:
        raise InvalidInputError(
            "only with --euler-columns SEQ (the unit of those columns)", param="degrees"
        )
    check_output_path(args.output, force=args.force)  # before any work
    from routesearch.cli.inputs import motion_route

    loaded = load_route(args.route)
    route_convention = loaded.convention
    route = motion_route(args, loaded)
    motion = _motion(args, route)
    samples = motion.sample(args.samples, fmt=fmt, at_nodes=args.at_nodes)
    if args.euler_columns:  # from the active quaternions, before any passive conversion
        samples = samples.with_euler(args.euler_columns, degrees=args.degrees)
    if args.passive or route_convention == "passive":
        import dataclasses

        # the orientation columns in the passive convention (q*, Rᵀ: world -> body); angular
        # velocities and accelerations are physical vectors and stay as they are
        samples = dataclasses.replace(
            samples,
            quaternions=samples.quaternions * np.array([1.0, -1.0, -1.0, -1.0]) + 0.0,
            matrices=np.ascontiguousarray(np.swapaxes(samples.matrices, 1, 2)),
        )
        sys.stderr.write(
            "note: q and R are written passive (world -> body coordinates)"
            + (", as the route file" if route_convention == "passive" else "")
            + "\n"
        )
    write_samples(samples, args.output, motion=motion, force=args.force)
    q = motion.nodes
    long_way = int(np.count_nonzero(np.einsum("ij,ij->i", q[:-1], q[1:]) < 0))
    if long_way:
        # Not an error (what --as-given asks for), but rarely what a route means.
        sys.stderr.write(
            f"note: {long_way} of {len(q) - 1} steps have q_k·q_(k+1) < 0 and turn the body "
            "the long way (more than π); --shortest takes the smaller rotation\n"
        )
    print(_summary(args, motion, samples))
    return 0


def register(sub) -> None:
    """Add the ``interpolate`` subcommand to the subparsers ``sub``."""
    p = sub.add_parser(
        "interpolate",
        help="sample the smooth motion along a route (q, R, angular velocity, acceleration)",
        description="Smooth motion through the route's orientations. --mode rest (default): "
        "slerp on each step, at rest at every node, with the paper's time law f(s) = 6s^5 - "
        "15s^4 + 10s^3 (without limits) or --law. --mode nonstop: through every node (or "
        "within --tolerance of it), from "
        "rest to rest, stopping only at nodes where that is faster, under --omega-max and "
        "--alpha-max (and --jerk-max): great arcs joined by corner blends, or the C2 spline "
        "through the nodes retimed, whichever is faster. With the limits the time follows "
        "from them (rest: each step the shortest its --law allows, by default the "
        "time-optimal law); --duration stretches it. "
        "Signs: a quotient-metric route moves the short way (sign-aligned quaternions), a "
        "paper-metric route between its quaternions as given; --shortest / --as-given override. "
        "Writes N equally spaced samples from start to end inclusive. Columns: t (s), q_w..q_z, "
        "R11..R33 (row-major, r = R r0), omega_x..z (rad/s, space frame), omega_body_x..z (body "
        "frame), alpha_x..z (rad/s^2, space frame). A closed route returns to its start "
        "(under a symmetry, to the start's "
        "equivalent nearest the last node).",
    )
    p.add_argument(
        "route", metavar="ROUTE", help="route file (schema routesearch.route/1; JSON or .npz)"
    )
    p.add_argument(
        "--duration",
        "-T",
        type=float,
        metavar="T",
        help="total time in seconds (rest: nodes equally spaced from 0). Needed unless "
        "--times, the route file's times or --omega-max/--alpha-max give the timing; with "
        "--times it must equal t_n - t_0; with the limits it stretches the fastest timing",
    )
    p.add_argument(
        "--times",
        type=_time_list,
        metavar="t0,t1,...",
        help="node times in seconds, strictly increasing, one per node (closed route: one more)",
    )
    p.add_argument(
        "--samples", "-n", type=_sample_count, metavar="N", help="equally spaced samples (>= 2)"
    )
    p.add_argument(
        "--at-nodes",
        action="store_true",
        help="sample at every node time too (alone without --samples); the columns node (last "
        "node passed) and at_node (1 at a node time) mark them",
    )
    p.add_argument(
        "--law",
        choices=("quintic", "trapezoid", "scurve"),
        help="rest mode's time law per step: quintic (the paper's), trapezoid (time-optimal "
        "under --omega-max and --alpha-max) or scurve (seven phases, also under --jerk-max). "
        "Default: with limits the time-optimal one, else quintic",
    )
    p.add_argument(
        "--mode",
        choices=("rest", "nonstop"),
        default="rest",
        help="rest: stop at every node (time law: --law); nonstop: pass the nodes without "
        "stopping where that is faster (default rest)",
    )
    p.add_argument(
        "--omega-max", type=limit_arg("omega_max"), metavar="W", help="|omega| limit, rad/s"
    )
    p.add_argument(
        "--alpha-max", type=limit_arg("alpha_max"), metavar="A", help="|alpha| limit, rad/s^2"
    )
    p.add_argument(
        "--jerk-max",
        type=limit_arg("jerk_max"),
        metavar="J",
        help="|d alpha/dt| limit, rad/s^3 (rest: the scurve law; nonstop: alpha continuous); "
        "adds the columns jerk_x..z",
    )
    p.add_argument(
        "--tolerance",
        type=angle_arg("tolerance"),
        metavar="ANGLE",
        help="nonstop: pass within ANGLE of each interior node instead of through it (blended "
        "corners, faster); radians, or degrees with a 'deg' suffix (e.g. 2deg)",
    )
    signs = p.add_mutually_exclusive_group()
    signs.add_argument(
        "--shortest",
        dest="signs",
        action="store_const",
        const="shortest",
        help="sign-align the quaternions so each step is the smaller rotation (default for a "
        "quotient-metric route)",
    )
    signs.add_argument(
        "--as-given",
        dest="signs",
        action="store_const",
        const="as-given",
        help="use the file's quaternions as given (default for a paper-metric route)",
    )
    p.add_argument(
        "--output",
        "-o",
        required=True,
        metavar="FILE",
        help="output file: .csv, .npz or .json (.npz is much faster for millions of samples)",
    )
    p.add_argument("--force", action="store_true", help="overwrite FILE if it exists")
    p.add_argument(
        "--passive",
        action="store_true",
        help="write q and R passive (world -> body coordinates, as orix and MTEX); the "
        "default for a route file written passive",
    )
    p.add_argument(
        "--euler-columns",
        type=euler_sequence_arg,
        metavar="SEQ",
        help="add the orientation's Euler angles as three columns: scipy's sequence SEQ (ZYZ "
        "intrinsic, xyz extrinsic, ...) as euler1..3 in rad (degrees with --degrees), or bunge: "
        "phi1, Phi, phi2 in degrees, as --euler SEQ FILE reads them back",
    )
    p.add_argument(
        "--degrees", action="store_true", help="--euler-columns in degrees (bunge always is)"
    )
    add_symmetry(p)
    p.set_defaults(func=run)


def euler_sequence_arg(text: str) -> str:
    """An Euler sequence for the output columns, checked as the samples check it."""
    from routesearch.errors import InvalidInputError
    from routesearch.motion.sampling import check_euler_sequence

    try:
        check_euler_sequence(text)
    except InvalidInputError as exc:
        raise argparse.ArgumentTypeError(exc.message) from None
    return text
