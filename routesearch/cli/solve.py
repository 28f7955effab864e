"""``routesearch solve``: the shortest route, proved optimal."""

from __future__ import annotations

import argparse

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
        r = shortest_route(
            orientation_source(args),
            args.metric,
            start=args.start,
            end=args.end,
            closed=args.closed,
            max_step=args.max_step,
            time_limit=args.time_limit,
            seed=args.seed,
            workers=args.workers,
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
    name = r.polytope or "custom set"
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
    print(
        f"steps ({len(r.step_angles)}): "
        + ", ".join(f"{c} × {sym} (level {lv})" for (lv, sym), c in sorted(groups.items()))
    )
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
        "--quaternions FILE) under a metric, solved exactly with CP-SAT on the distance levels. "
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
    p.add_argument("--json", action="store_true", help="the route file as JSON on stdout")
    p.add_argument("--output", "-o", metavar="FILE", help="write the route file (JSON)")
    p.add_argument("--force", action="store_true", help="overwrite an existing --output")
    p.set_defaults(func=run)
