"""``routesearch plot``: a figure of any route's motion (axis traces, |ω|, |ε|, step angles)."""

from __future__ import annotations

import argparse

from routesearch.cli.options import dpi_arg, positive_int
from routesearch.cli.route_motion import add_motion_options, route_drawing

__all__ = ["MAX_PLOT_SAMPLES", "register", "run"]

#: Most samples of the motion one figure draws (20,000 per step would be 50 times the default).
MAX_PLOT_SAMPLES = 200_000
#: PNG resolution when --dpi is not given.
DEFAULT_DPI = 200


def run(args: argparse.Namespace) -> int:
    """Run ``routesearch plot``; return the exit status."""
    import numpy as np

    from routesearch.errors import InvalidInputError, TooLargeError
    from routesearch.io.outputs import atomic_output, check_output_path
    from routesearch.study.plotting.overview import plot_route_overview
    from routesearch.study.plotting.style import figure_format, save_figure

    fmt = figure_format(args.output)
    if args.dpi is not None and fmt != "png":
        raise InvalidInputError(f"--dpi applies to .png figures; a .{fmt} figure has no pixels")
    check_output_path(args.output, force=args.force)  # before any work
    d = route_drawing(args)
    mo = d.motion
    steps = len(mo) - 1
    if args.samples_per_step * steps > MAX_PLOT_SAMPLES:
        raise TooLargeError(
            f"--samples-per-step {args.samples_per_step:,} x {steps} steps is "
            f"{args.samples_per_step * steps:,} samples; a figure draws at most "
            f"{MAX_PLOT_SAMPLES:,}"
        )
    t = np.union1d(
        np.linspace(mo.times[0], mo.times[-1], args.samples_per_step * steps + 1), mo.times
    )
    fig = plot_route_overview(
        t,
        mo.matrices(t),
        np.linalg.norm(mo.angular_velocity(t), axis=-1),
        np.linalg.norm(mo.angular_acceleration(t), axis=-1),
        node_times=mo.times,
        step_rotation_angles=mo.rotation_angles,
        step_labels=[f"{a}→{b}" for a, b in zip(d.labels[:-1], d.labels[1:], strict=True)],
        title=d.title,
    )
    with atomic_output(args.output, "wb", force=args.force) as fh:
        save_figure(fig, fh, fmt=fmt, dpi=DEFAULT_DPI if args.dpi is None else args.dpi)
    print(
        f"wrote {args.output}: axis traces on S², |ω|, |ε| and the rotation angle of each of "
        f"{steps} steps, t in [{mo.times[0]:g}, {mo.times[-1]:g}] s, shortest={mo.shortest}"
    )
    return 0


def register(sub) -> None:
    """Add the ``plot`` subcommand to the subparsers ``sub``."""
    p = sub.add_parser(
        "plot",
        help="draw a route's motion: body-axis traces on the sphere, |ω|, |ε|, step angles",
        description="One figure of the smooth motion along a route file (slerp with the paper's "
        "time law on each step): the traces of the body axes Ox1 (red), Ox2 (green), Ox3 (blue) on "
        "the unit sphere, the angular speed |ω| and acceleration |ε| against time, and the SO(3) "
        "rotation angle of each step (twice the S³ arc stored in the route file). The format "
        "follows FILE's suffix: .png, .svg or .pdf.",
    )
    add_motion_options(p)
    p.add_argument(
        "--output", "-o", required=True, metavar="FILE", help="figure file: .png, .svg or .pdf"
    )
    p.add_argument(
        "--dpi",
        type=dpi_arg,
        help=f"PNG resolution, at most 600 (default: {DEFAULT_DPI}, i.e. 2x)",
    )
    p.add_argument(
        "--samples-per-step",
        type=positive_int,
        default=100,
        metavar="N",
        help="samples of the motion per step (default: 100)",
    )
    p.set_defaults(func=run)
