"""What ``plot`` and ``animate`` share: reading a route file into a motion, and its options."""

from __future__ import annotations

import argparse
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from routesearch.cli.options import add_symmetry
from routesearch.cli.output import note

if TYPE_CHECKING:
    from routesearch.motion.interpolate import RouteMotion

__all__ = ["RouteDrawing", "add_motion_options", "angle_arg", "positive_float", "route_drawing"]


def positive_float(text: str) -> float:
    """A float > 0 (argparse type)."""
    try:
        x = float(text)
    except ValueError:
        x = float("nan")
    if not x > 0 or x == float("inf"):
        raise argparse.ArgumentTypeError(f"expected a number > 0, got {text!r}")
    return x


def angle_arg(name: str):
    """An argparse type for an angle > 0 and < π: radians, or degrees with a ``deg`` suffix."""

    def parse(text: str) -> float:
        body = text.strip().lower()
        scale = 1.0
        for suffix in ("deg", "°"):
            if body.endswith(suffix):
                body, scale = body[: -len(suffix)], np.pi / 180.0
        try:
            x = float(body) * scale
        except ValueError:
            x = float("nan")
        if not 0 < x < np.pi:
            raise argparse.ArgumentTypeError(
                f"{name} must be an angle in (0, π) rad, e.g. 0.02 or 1deg; got {text[:30]!r}"
            )
        return x

    parse.__name__ = name
    return parse


def add_motion_options(p: argparse.ArgumentParser) -> None:
    """ROUTE, --duration, --shortest / --as-given, --force."""
    p.add_argument(
        "route", metavar="ROUTE", help="route file (schema routesearch.route/1; JSON or .npz)"
    )
    p.add_argument(
        "--duration",
        "-T",
        type=float,  # which durations are accepted is the motion's own check (check_duration)
        metavar="T",
        help="total time in seconds, nodes equally spaced (default: the route file's node times, "
        "else 1 s per step)",
    )
    signs = p.add_mutually_exclusive_group()
    signs.add_argument(
        "--shortest",
        action="store_true",
        help="sign-align the quaternions so each step is the smaller rotation (default for a "
        "quotient-metric route; see `interpolate`)",
    )
    signs.add_argument(
        "--as-given",
        action="store_true",
        help="use the file's quaternions as given (default for a paper-metric route)",
    )
    p.add_argument("--force", action="store_true", help="overwrite FILE if it exists")
    add_symmetry(p)


@dataclass
class RouteDrawing:
    """A route file read into a motion, with the names of its nodes."""

    motion: RouteMotion
    labels: list[str]
    title: str


def route_drawing(args: argparse.Namespace) -> RouteDrawing:
    """Load ``args.route`` and build its motion; a note on stderr for long-way steps."""
    from routesearch import RouteMotion, load_route
    from routesearch.cli.inputs import motion_route

    route = motion_route(args, load_route(args.route))
    duration = args.duration
    if duration is None and getattr(route, "times", None) is None:
        steps = len(route.quaternions) - (0 if getattr(route, "closed", False) else 1)
        duration = float(max(1, steps))
    # the signs follow the route's metric unless --shortest / --as-given say otherwise
    shortest = bool(args.shortest) or (
        not getattr(args, "as_given", False) and getattr(route, "metric", None) == "quotient"
    )
    motion = RouteMotion.from_route(route, shortest=shortest, duration=duration)
    labels = [str(x) for x in route.labels]
    if getattr(route, "closed", False):
        labels.append(labels[0])
    long_way = int(np.count_nonzero(motion.rotation_angles > np.pi))
    if long_way:
        note(
            f"note: {long_way} of {len(motion) - 1} steps have q_k·q_(k+1) < 0 and turn the body "
            "the long way (more than π); --shortest takes the smaller rotation"
        )
    source = route.polytope or route.grid or "route"
    metric = getattr(route, "metric", None)
    title = f"{source}" + (f", {metric} metric" if metric else "") + f": {len(labels)} nodes"
    return RouteDrawing(motion=motion, labels=labels, title=title)
