"""``routesearch solve``: the shortest route, proved optimal."""

from __future__ import annotations

import argparse
import math
import sys
import time

from routesearch.cli.inputs import problem_from_args
from routesearch.cli.options import add_route_options, seed_arg, step_angle_arg, workers_arg
from routesearch.cli.output import print_json, time_left
from routesearch.errors import RouteSearchError, SolveInterrupted

__all__ = ["register", "run"]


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


def run(args: argparse.Namespace) -> int:
    """Run ``routesearch solve``; return the exit status.

    ``--time-limit`` counts from the start of the process (``args.started``, set by
    :func:`routesearch.cli.main.main`; from here when run without it): start-up, reading the
    input and building the distance tables are inside it, and
    :data:`~routesearch.cli.output.EXIT_RESERVE` is kept for printing and leaving. A limit
    that leaves nothing after that, or less than the quickest answer for the set, is refused
    (:func:`~routesearch.cli.output.time_left`, then ``shortest_route``).
    """
    if not hasattr(args, "started"):
        args.started = time.perf_counter()
    tl = args.time_limit
    timed = math.isfinite(tl) and tl > 0  # else refused as given, by shortest_route
    if timed:
        # refused before the solver is imported when nothing is left
        time_left(args, tl, "loading the solver, reading the input and the quickest answer")
    from routesearch.io.outputs import check_output_path
    from routesearch.io.routefile import save_route
    from routesearch.search.solve import shortest_route
    from routesearch.search.solve.options import check_first_route

    check_first_route(args.first_route)  # before reading the input
    if args.output is not None:
        check_output_path(args.output, force=args.force)  # refuse before a long solve
    elif args.force:
        raise RouteSearchError("--force applies to --output FILE; none was given")
    interrupted = None
    try:
        problem = problem_from_args(args)
        if timed:
            tl = time_left(args, tl, "the quickest answer")
        r = shortest_route(
            problem,
            max_step=args.max_step,
            time_limit=tl,
            seed=args.seed,
            workers=args.workers,
            gap=args.gap,
            progress=None if args.quiet else _Progress(),
            first_route=args.first_route,
        )
    except SolveInterrupted as exc:  # the best route so far, said to be interrupted
        r, interrupted = exc.result, exc.cause
    route = r.to_route()
    if getattr(args, "input_passive", False) and (args.output is not None or args.json):
        from routesearch.cli.output import note

        route.convention = "passive"
        note(
            f"routesearch: note: the route {'file is written' if args.output else 'is printed'}"
            " passive, as the input: its quaternions map world (sample) to body (crystal) "
            "coordinates"
        )
    if args.output is not None:
        save_route(route, args.output, force=args.force)
    if interrupted is not None:
        _print(args, r, route)
        if isinstance(interrupted, KeyboardInterrupt):  # the guard: one line, exit 130 / 143
            raise KeyboardInterrupt(
                f"interrupted (SIGINT) after {r.solve_time_s:.1f} s: the best route found is "
                f"printed{' and written' if args.output is not None else ''}, {r.status}"
            )
        raise interrupted
    return _print(args, r, route)


def _print(args, r, route) -> int:
    if args.json:  # the route file's fields, in its convention, and the search's own
        d = r.to_dict()
        d.update({k: route.to_dict()[k] for k in ("quaternions", "convention")})
        d["output"] = args.output
        print_json(d)
        return 0
    print(r.summary(name=getattr(args, "grid", None)))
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
        "certificate on the distance levels, other sets by branch-and-cut from a first route "
        "(LKH-3 when elkai is installed, else iterated 2-opt/3-opt/Or-opt) with bounds proved "
        "in real arithmetic. "
        "Prints the route, its steps, length, proved lower bound, status (OPTIMAL only with a "
        "proof) and the proof.",
    )
    add_route_options(p, closed_help="closed tour back to the start")
    p.add_argument(
        "--max-step",
        type=step_angle_arg,
        metavar="ANGLE",
        help="forbid longer steps: an S³ arc (π/3, 0.5) or, with a unit, the rotation angle the "
        "body makes (25deg, 25°, 0.4rad)",
    )
    p.add_argument(
        "--time-limit", type=float, default=60.0, metavar="S", help="seconds (default: 60)"
    )
    p.add_argument(
        "--workers",
        type=workers_arg,
        default=1,
        help="CP-SAT workers of the level method (the polytopes, --max-step); the exact solver "
        "for other sets runs on one core and does not use it (default: 1)",
    )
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
        "--first-route",
        default="auto",
        metavar="HOW",
        help="where the exact solver's first route comes from, one of auto, lkh, "
        "local-search: LKH-3 when elkai is installed "
        "and the set has at most 2,500 orientations, else the built-in local search (auto); "
        "LKH-3, refused when it cannot run (lkh); the built-in iterated 2-opt/3-opt/Or-opt "
        "alone (local-search). The proof names the one that ran (default: auto)",
    )
    p.add_argument(
        "--quiet", action="store_true", help="no progress line on stderr during long solves"
    )
    p.add_argument("--json", action="store_true", help="the route file as JSON on stdout")
    p.add_argument(
        "--output",
        "-o",
        metavar="FILE",
        help="write the route file (JSON; the binary form for a name ending in .npz)",
    )
    p.add_argument("--force", action="store_true", help="overwrite an existing --output")
    p.set_defaults(func=run)
