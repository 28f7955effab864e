"""``routesearch interpolate``: sample the smooth motion along a route."""

from __future__ import annotations

import argparse
import sys

from routesearch.cli.options import limit_arg

__all__ = ["register", "run"]


def _sample_count(text: str) -> int:
    """An integer sample count; also accepts integral scientific notation such as 1e6."""
    if len(text) > 30:
        raise argparse.ArgumentTypeError(f"samples must be an integer >= 2, got {text[:30]!r}...")
    try:
        return int(text)
    except ValueError:
        pass
    try:
        x = float(text)
    except ValueError:
        x = float("nan")
    if not x.is_integer():
        raise argparse.ArgumentTypeError(f"samples must be an integer >= 2, got {text!r}")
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


def _rest_times(args, route, shortest: bool):
    """Node times for the rest-to-rest law: from the limits (each step its quintic minimum)."""
    import numpy as np

    from routesearch.errors import InvalidInputError
    from routesearch.motion.limits import quintic_step_times
    from routesearch.motion.signs import motion_quaternions

    if args.times is not None:
        raise InvalidInputError("give --times or --omega-max/--alpha-max, not both")
    q = motion_quaternions(route.quaternions, shortest=shortest, closed=route.closed)
    theta = 2.0 * np.arctan2(
        np.linalg.norm(q[1:] - q[:-1], axis=1), np.linalg.norm(q[1:] + q[:-1], axis=1)
    )
    steps = quintic_step_times(2.0 * theta, args.omega_max, args.alpha_max)
    if args.duration is not None:
        if args.duration < steps.sum() * (1 - 1e-12):
            raise InvalidInputError(
                f"--duration {args.duration:g} s is shorter than the {steps.sum():.6g} s the "
                "limits allow the rest-to-rest law"
            )
        steps = steps * (args.duration / steps.sum())
    return np.concatenate([[0.0], np.cumsum(steps)])


def _motion(args, route):
    from routesearch.errors import InvalidInputError
    from routesearch.motion.nonstop import NonstopMotion
    from routesearch.motion.rest import RouteMotion

    if (args.omega_max is None) != (args.alpha_max is None):
        raise InvalidInputError("give both --omega-max and --alpha-max, or neither")
    limited = args.omega_max is not None
    shortest = _shortest(args, route)
    if args.mode == "nonstop":
        if args.times is not None:
            raise InvalidInputError("--times applies to --mode rest; non-stop motion sets them")
        if not limited and args.duration is None:
            raise InvalidInputError(
                "give --omega-max W --alpha-max A (the time follows) or --duration T"
            )
        return NonstopMotion(
            route.quaternions,
            shortest=shortest,
            closed=route.closed,
            omega_max=args.omega_max,
            alpha_max=args.alpha_max,
            duration=args.duration,
        )
    if limited:
        times = _rest_times(args, route, shortest)
        return RouteMotion.from_route(route, shortest=shortest, times=times)
    if args.duration is None and args.times is None and route.times is None:
        raise InvalidInputError(
            "give --duration T (seconds), --times t0,t1,... or --omega-max W --alpha-max A; "
            "the route file has no times"
        )
    return RouteMotion.from_route(
        route, shortest=shortest, duration=args.duration, times=args.times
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
            f"output {args.output!r}: {what}; use a name ending in .csv, .npz or .json"
        )
    check_output_path(args.output, force=args.force)  # before any work
    route = load_route(args.route)
    motion = _motion(args, route)
    samples = motion.sample(args.samples, fmt=fmt)
    write_samples(samples, args.output, motion=motion, force=args.force)
    q = motion.nodes
    long_way = int(np.count_nonzero(np.einsum("ij,ij->i", q[:-1], q[1:]) < 0))
    if long_way:
        # Not an error (what --as-given asks for), but rarely what a route means.
        sys.stderr.write(
            f"note: {long_way} of {len(q) - 1} steps have q_k·q_(k+1) < 0 and turn the body "
            "the long way (more than π); --shortest takes the smaller rotation\n"
        )
    w = np.linalg.norm(samples.angular_velocity, axis=1).max()
    a = np.linalg.norm(samples.angular_acceleration, axis=1).max()
    print(
        f"wrote {len(samples.t)} samples of the {args.mode} motion through {len(q)} nodes "
        f"({'the short way' if motion.shortest else 'quaternions as given'}), t in "
        f"[{motion.times[0]:g}, {motion.times[-1]:g}] s, peak |omega| {w:.6g} rad/s, peak "
        f"|alpha| {a:.6g} rad/s^2 (on the samples), to {args.output} (q as w,x,y,z; omega "
        "space and body frame, alpha space frame)"
    )
    return 0


def register(sub) -> None:
    """Add the ``interpolate`` subcommand to the subparsers ``sub``."""
    p = sub.add_parser(
        "interpolate",
        help="sample the smooth motion along a route (q, R, angular velocity, acceleration)",
        description="Smooth motion through the route's orientations. --mode rest (default): "
        "slerp on each step with the paper's time law f(s) = 6s^5 - 15s^4 + 10s^3, at rest at "
        "every node. --mode nonstop: a C2 path through every node, from rest to rest without "
        "stopping, time-optimal under --omega-max and --alpha-max. With the limits the time "
        "follows from them (rest: each step its quintic minimum); --duration stretches it. "
        "Signs: a quotient-metric route moves the short way (sign-aligned quaternions), a "
        "paper-metric route between its quaternions as given; --shortest / --as-given override. "
        "Writes N equally spaced samples from start to end inclusive. Columns: t (s), q_w..q_z, "
        "R11..R33 (row-major, r = R r0), omega_x..z (rad/s, space frame), omega_body_x..z (body "
        "frame), alpha_x..z (rad/s^2, space frame). A closed route returns to its start.",
    )
    p.add_argument("route", metavar="ROUTE.json", help="route file (schema routesearch.route/1)")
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
        "--samples", "-n", type=_sample_count, required=True, metavar="N", help="samples (>= 2)"
    )
    p.add_argument(
        "--mode",
        choices=("rest", "nonstop"),
        default="rest",
        help="rest: stop at every node (the paper's law); nonstop: fly through (default rest)",
    )
    p.add_argument(
        "--omega-max", type=limit_arg("omega_max"), metavar="W", help="|omega| limit, rad/s"
    )
    p.add_argument(
        "--alpha-max", type=limit_arg("alpha_max"), metavar="A", help="|alpha| limit, rad/s^2"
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
    p.set_defaults(func=run)
