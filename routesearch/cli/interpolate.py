"""``routesearch interpolate``: sample the smooth motion along a route."""

from __future__ import annotations

import argparse
import sys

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


def run(args: argparse.Namespace) -> int:
    """Run ``routesearch interpolate``; return the exit status."""
    from pathlib import Path

    import numpy as np

    from routesearch.errors import InvalidInputError
    from routesearch.io.outputs import check_output_path
    from routesearch.io.routefile import load_route
    from routesearch.io.samples import write_samples
    from routesearch.motion.interpolate import BYTES_PER_SAMPLE, RouteMotion

    fmt = Path(args.output).suffix.lower()
    if fmt not in BYTES_PER_SAMPLE or fmt == "array":
        raise InvalidInputError(
            f"output {args.output!r}: unknown format {Path(args.output).suffix!r}; "
            "use .csv, .npz or .json"
        )
    check_output_path(args.output, force=args.force)  # before any work
    route = load_route(args.route)
    if args.duration is None and args.times is None and route.times is None:
        raise InvalidInputError(
            "give --duration T (seconds) or --times t0,t1,...; the route file has no times"
        )
    motion = RouteMotion.from_route(
        route, shortest=args.shortest, duration=args.duration, times=args.times
    )
    samples = motion.sample(args.samples, fmt=fmt)
    write_samples(samples, args.output, motion=motion, force=args.force)
    long_way = int(np.count_nonzero(motion.rotation_angles > np.pi))
    if long_way:
        # Not an error (the paper's convention), but rarely what a quotient-metric route means.
        sys.stderr.write(
            f"note: {long_way} of {len(motion) - 1} steps have q_k·q_(k+1) < 0 and turn the body "
            "the long way (more than π); --shortest takes the smaller rotation\n"
        )
    print(
        f"wrote {len(samples.t)} samples of the motion through {len(motion)} nodes, t in "
        f"[{motion.times[0]:g}, {motion.times[-1]:g}] s, shortest={motion.shortest}, to "
        f"{args.output} (q as w,x,y,z; omega in rad/s, space frame)"
    )
    return 0


def register(sub) -> None:
    """Add the ``interpolate`` subcommand to the subparsers ``sub``."""
    p = sub.add_parser(
        "interpolate",
        help="sample the smooth motion along a route (q, R, angular velocity) to a file",
        description="Smooth motion through the route's orientations: slerp on each step with the "
        "paper's time law f(s) = 6s^5 - 15s^4 + 10s^3 (zero angular velocity and acceleration at "
        "every node). Writes N equally spaced samples from t_0 to t_n inclusive. Columns: t (s), "
        "q_w, q_x, q_y, q_z, R11..R33 (row-major rotation matrix, r = R r0), omega_x, omega_y, "
        "omega_z (angular velocity, rad/s, space frame). A closed route returns to its start.",
    )
    p.add_argument("route", metavar="ROUTE.json", help="route file (schema routesearch.route/1)")
    p.add_argument(
        "--duration",
        "-T",
        type=float,
        metavar="T",
        help="total time in seconds, nodes equally spaced from 0 (required unless --times is "
        "given or the route file has times; with --times it must equal t_n - t_0)",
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
        "--shortest",
        action="store_true",
        help="flip quaternion signs so each step is the smaller rotation between q and -q "
        "(default: interpolate between the file's quaternions as given, as the paper does)",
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
