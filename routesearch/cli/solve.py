"""``routesearch solve``: the shortest route, proved optimal."""

from __future__ import annotations

import argparse
import math
import sys

from routesearch.cli.common import (
    add_route_options,
    orientation_source,
    print_json,
    seed_arg,
    workers_arg,
)
from routesearch.core.angles import format_angle
from routesearch.errors import RouteSearchError, SolveInterrupted

__all__ = ["register", "run"]


def _solve_angle_arg(value: str) -> float:
    from routesearch.core.angles import parse_angle_symbol

    try:
        x = parse_angle_symbol(value)
    except RouteSearchError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None
    if not x > 0:
        raise argparse.ArgumentTypeError(f"angle must be positive, got {value!r}")
    return x


class _Progress:
    """The progress line on stderr for long solves: at most one every few seconds."""

    def __init__(self, every: float = 5.0):
        self.every = every
        self.last = 0.0

    def __call__(self, best: float, bound: float, elapsed: float) -> None:
        if elapsed - self.last < self.every:
            return
        self.last = elapsed
        gap = (best - bound) / best if best > 0 else 0.0
        print(
            f"solve: best {best:.9f} rad, bound {bound:.9f} rad, gap {gap:.3%}, {elapsed:.1f} s",
            file=sys.stderr,
            flush=True,
        )


#: Up to this many distinct step distances the steps are listed by level; beyond, summarised.
MAX_STEP_GROUPS = 8


def step_summary(arcs, metric: str) -> str:
    """One line on steps of many distinct lengths: count, shortest, median, longest, as the
    metric's arc on S³ (radians) and as the SO(3) rotation angle between the orientations
    (degrees; ``2 * arc``, for the paper metric ``2 * min(arc, pi - arc)``).

    Examples
    --------
    >>> import numpy as np
    >>> step_summary(np.array([0.1, 0.2, 0.4]), "quotient")  # doctest: +NORMALIZE_WHITESPACE
    'steps (3, all of different lengths): arc on S³ shortest 0.100000, median 0.200000,
    longest 0.400000 rad; rotation angle 11.4592°, 22.9183°, 45.8366°'
    """
    import numpy as np

    a = np.asarray(arcs, dtype=float)
    picks = np.array([a.min(), np.median(a), a.max()])
    rot = 2.0 * (np.minimum(picks, np.pi - picks) if metric == "paper" else picks)
    distinct = len(np.unique(np.round(a, 9)))
    what = "all of different lengths" if distinct == len(a) else f"{distinct} distinct lengths"
    return (
        f"steps ({len(a)}, {what}): arc on S³ shortest {picks[0]:.6f}, median {picks[1]:.6f}, "
        f"longest {picks[2]:.6f} rad; rotation angle "
        + ", ".join(f"{np.degrees(x):.4f}°" for x in rot)
    )


def _process_age() -> float:
    """Seconds since this process started (Linux ``/proc``; 0 where unknown), so that
    ``--time-limit`` also covers start-up, imports and reading the input."""
    import os

    try:
        with open("/proc/self/stat", encoding="ascii") as f:
            start_ticks = float(f.read().rsplit(")", 1)[1].split()[19])
        with open("/proc/uptime", encoding="ascii") as f:
            up = float(f.read().split()[0])
        return max(0.0, up - start_ticks / os.sysconf("SC_CLK_TCK"))
    except (OSError, ValueError, IndexError):
        return 0.0


#: Seconds of ``--time-limit`` kept back for printing the route and leaving the process
#: (the interpreter's teardown alone took 0.2 s after a 2,000-orientation solve).
EXIT_RESERVE = 0.3


def run(args: argparse.Namespace) -> int:
    """Run ``routesearch solve``; return the exit status."""
    from routesearch.io.outputs import check_output_path
    from routesearch.io.routefile import save_route
    from routesearch.search.solve import shortest_route

    if args.output is not None:
        check_output_path(args.output, force=args.force)  # refuse before a long solve
    elif args.force:
        raise RouteSearchError("--force applies to --output FILE; none was given")
    interrupted = None
    try:
        source = orientation_source(args)
        tl = args.time_limit
        if math.isfinite(tl) and tl > 0:  # else refused as given, by shortest_route
            tl = max(tl - _process_age() - EXIT_RESERVE, min(tl, 0.05))
        r = shortest_route(
            source,
            args.metric,
            start=args.start,
            end=args.end,
            closed=args.closed,
            max_step=args.max_step,
            time_limit=tl,
            seed=args.seed,
            workers=args.workers,
            gap=args.gap,
            progress=None if args.quiet else _Progress(),
        )
    except SolveInterrupted as exc:  # the best route so far, said to be interrupted
        r, interrupted = exc.result, exc.cause
    if args.output is not None:
        save_route(r.to_route(), args.output, force=args.force)
    if interrupted is not None:
        _print(args, r)
        if isinstance(interrupted, KeyboardInterrupt):  # the guard: one line, exit 130 / 143
            raise KeyboardInterrupt(
                f"interrupted (SIGINT) after {r.solve_time_s:.1f} s: the best route found is "
                f"printed{' and written' if args.output is not None else ''}, {r.status}"
            )
        raise interrupted
    return _print(args, r)


def _print(args, r) -> int:
    from collections import Counter

    if args.json:
        d = r.to_dict()
        d["output"] = args.output
        print_json(d)
        return 0
    name = r.polytope or (getattr(args, "grid", None) or "custom set")
    ends = ", ".join(
        x
        for x in (
            f"start {r.start}" if r.start is not None else "",
            f"end {r.end}" if r.end is not None else "",
        )
        if x
    )
    kind = "closed tour" if r.closed else "open route"
    print(f"{name}, metric {r.metric}, {kind}" + (f", {ends}" if ends else ""))
    arrow = " → ".join(str(x) for x in r.labels) + (f" → {r.labels[0]}" if r.closed else "")
    print(f"route ({len(r.labels)} orientations): {arrow}")
    groups = Counter(
        (int(lv), sym or f"{x:.6f}")
        for lv, sym, x in zip(r.step_levels, r.step_symbols, r.step_angles, strict=True)
    )
    if len(groups) <= MAX_STEP_GROUPS:
        print(
            f"steps ({len(r.step_angles)}): "
            + ", ".join(f"{c} × {sym} (level {lv})" for (lv, sym), c in sorted(groups.items()))
        )
    else:
        print(step_summary(r.step_angles, r.metric))
    print(f"length: {format_angle(r.length)}")
    print(f"lower bound: {format_angle(r.lower_bound)}  (gap {r.gap:.3g} rad)")
    print(f"status: {r.status}")
    print(f"proof: {r.proof}")
    print(f"time: {r.solve_time_s:.3f} s")
    if args.output:
        print(f"route file: {args.output}")
    return 0


def register(sub) -> None:
    """Add the ``solve`` subcommand to the subparsers ``sub``."""
    p = sub.add_parser(
        "solve",
        help="the shortest route through every orientation, proved optimal",
        description="Shortest Hamiltonian route through the orientations of a polytope (or "
        "--quaternions FILE, or --grid SPEC) under a metric, solved exactly: polytopes by a "
        "certificate on the distance levels, other sets by branch-and-cut from an LKH-3 or 2-opt "
        "route with bounds proved in real arithmetic. "
        "Prints the route, its steps, length, proved lower bound, status (OPTIMAL only with a "
        "proof) and the proof.",
    )
    add_route_options(p, closed_help="closed tour back to the start")
    p.add_argument(
        "--max-step", type=_solve_angle_arg, metavar="ANGLE", help="forbid longer steps, e.g. π/3"
    )
    p.add_argument(
        "--time-limit", type=float, default=60.0, metavar="S", help="seconds (default: 60)"
    )
    p.add_argument("--workers", type=workers_arg, default=1, help="CP-SAT workers (default: 1)")
    p.add_argument("--seed", type=seed_arg, default=0, help="CP-SAT random seed (default: 0)")
    p.add_argument(
        "--gap",
        type=float,
        default=0.0,
        metavar="G",
        help="stop once the route is proved within relative gap G, e.g. 0.01 (default: 0, "
        "prove optimality)",
    )
    p.add_argument(
        "--quiet", action="store_true", help="no progress line on stderr during long solves"
    )
    p.add_argument("--json", action="store_true", help="the route file as JSON on stdout")
    p.add_argument("--output", "-o", metavar="FILE", help="write the route file (JSON)")
    p.add_argument("--force", action="store_true", help="overwrite an existing --output")
    p.set_defaults(func=run)
