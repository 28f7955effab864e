"""``routesearch animate``: the body moving along any route, as GIF, MP4 or an interactive page."""

from __future__ import annotations

import argparse
from pathlib import Path

from routesearch.cli.options import positive_int
from routesearch.cli.route_motion import add_motion_options, positive_float, route_drawing
from routesearch.errors import shown

__all__ = ["FORMATS", "register", "run"]

#: Suffix -> what is written.
FORMATS = {".gif": "animated GIF", ".mp4": "MP4 video", ".html": "interactive 3-D page"}
#: GIF/MP4 width (pixels) when --size is not given.
DEFAULT_SIZE = 520
#: A GIF or MP4 is drawn frame by frame into memory (size x 1.05 size RGB pictures): at most
#: this many bytes of frames (the default 520 px, 177 frames is about 150 MB).
MAX_FRAME_BYTES = 1 << 30
#: Most frames of an .html page (each one a time the slider can show).
MAX_PAGE_FRAMES = 100_000


def run(args: argparse.Namespace) -> int:
    """Run ``routesearch animate``; return the exit status."""
    import numpy as np

    from routesearch.errors import InvalidInputError
    from routesearch.io.outputs import atomic_output, check_output_path

    suffix = Path(args.output).suffix.lower()
    if suffix not in FORMATS:
        raise InvalidInputError(
            f"output {shown(args.output)}: unknown format {shown(Path(args.output).suffix)}; "
            "use .gif, .mp4 or .html"
        )
    if suffix == ".mp4":
        from routesearch.study.plotting.animation import mp4_encoder

        if mp4_encoder() is None:
            raise InvalidInputError(
                "no MP4 encoder on this machine (pip install imageio-ffmpeg, or install ffmpeg); "
                "write .gif or .html instead"
            )
    if suffix == ".html" and args.size is not None:
        raise InvalidInputError("--size applies to .gif and .mp4; an .html page fits its window")
    check_output_path(args.output, force=args.force)  # before any work
    d = route_drawing(args)
    mo = d.motion
    steps = len(mo) - 1
    _check_frames(args.frames_per_step * steps + 1, suffix, args.size or DEFAULT_SIZE)
    span = float(mo.times[-1] - mo.times[0])
    fps = _frame_rate(args, steps, span, suffix)  # before any frame is drawn
    t = np.linspace(mo.times[0], mo.times[-1], args.frames_per_step * steps + 1)
    if suffix == ".html":
        from routesearch.study.plotting.viewer3d import viewer_html

        dense = np.union1d(np.linspace(mo.times[0], mo.times[-1], 60 * steps + 1), t)
        page = viewer_html(
            mo.quaternions(dense),
            dense,
            title=d.title,
            node_times=mo.times,
            node_labels=d.labels,
            max_frames=len(t),
            seconds_per_unit=1.0 / args.speed,
        )
        with atomic_output(args.output, force=args.force) as fh:
            fh.write(page)
        frames = min(len(t), len(dense))
    else:
        from routesearch.study.plotting.animation import save_body_animation

        seg = mo.segment_index(t)
        titles = [
            f"t = {x:.2f} s: {d.labels[k]} → {d.labels[k + 1]}" for x, k in zip(t, seg, strict=True)
        ]
        with atomic_output(args.output, "wb", force=args.force) as fh:
            frames = save_body_animation(
                mo.matrices(t),
                fh,
                fmt=suffix[1:],
                fps=fps,
                size_px=args.size or DEFAULT_SIZE,
                titles=titles,
                suptitle=d.title,
            )
    print(f"wrote {args.output}: {FORMATS[suffix]}, {frames} frames over {steps} steps")
    return 0


def _frame_rate(args, steps: int, span: float, suffix: str) -> float:
    """Frames per second that play the motion's ``span`` seconds at ``--speed`` (motion seconds
    per real second), exactly; refused when the format cannot play that rate."""
    from routesearch.errors import InvalidInputError
    from routesearch.study.plotting.animation import frame_delays_ms

    fps = args.frames_per_step * steps * args.speed / span
    if suffix == ".html":
        return fps  # the page plays any speed
    try:
        frame_delays_ms(2, fps, suffix[1:])
    except InvalidInputError as exc:
        raise InvalidInputError(
            f"{args.speed:g} with --frames-per-step {args.frames_per_step} over a {span:g}-s "
            f"motion: {exc.message}; change --speed or --frames-per-step, or write .html",
            param="speed",
        ) from None
    return fps


def _check_frames(frames: int, suffix: str, size: int) -> None:
    """Refuse, before drawing anything, an animation that cannot fit (TooLargeError)."""
    from routesearch.errors import TooLargeError

    if suffix == ".html":
        if frames > MAX_PAGE_FRAMES:
            raise TooLargeError(
                f"{frames:,} frames (--frames-per-step x steps + 1); an .html page takes at "
                f"most {MAX_PAGE_FRAMES:,}"
            )
        return
    need = frames * size * round(1.05 * size) * 3
    if need > MAX_FRAME_BYTES:
        raise TooLargeError(
            f"{frames:,} frames of {size} px need about {need / 1e9:.3g} GB of memory; at most "
            f"{MAX_FRAME_BYTES / 1e9:.3g} GB: lower --frames-per-step or --size"
        )


def register(sub) -> None:
    """Add the ``animate`` subcommand to the subparsers ``sub``."""
    p = sub.add_parser(
        "animate",
        help="animate the body along a route: .gif, .mp4 or an interactive 3-D .html page",
        description="The rigid body (a box with its axes Ox1 red, Ox2 green, Ox3 blue) moving "
        "along a route file with the paper's time law. FILE's suffix picks the format: .gif, "
        ".mp4 (needs "
        "an ffmpeg encoder: the imageio-ffmpeg package or ffmpeg on the PATH), or .html: a "
        "self-contained page (works offline) with the body, the axis traces on the sphere, a time "
        "slider and a play button.",
    )
    add_motion_options(p)
    p.add_argument(
        "--output", "-o", required=True, metavar="FILE", help="animation: .gif, .mp4 or .html"
    )
    p.add_argument(
        "--frames-per-step",
        type=positive_int,
        default=16,
        metavar="N",
        help="frames per step of the route (default: 16)",
    )
    p.add_argument(
        "--size",
        type=positive_int,
        metavar="PX",
        help=f"GIF/MP4 width in pixels (default: {DEFAULT_SIZE})",
    )
    p.add_argument(
        "--speed",
        type=positive_float,
        default=1.0,
        help="playback speed: motion seconds per real second (default: 1)",
    )
    p.set_defaults(func=run)
