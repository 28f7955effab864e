"""``routesearch enumerate``: count exactly, or list, every optimal route."""

from __future__ import annotations

import argparse
import sys

from routesearch.cli.inputs import describe_variant, problem_from_args, route_variant
from routesearch.cli.options import add_variant_options, limit_arg, nonneg_int
from routesearch.cli.output import print_json, time_left
from routesearch.errors import EnumerationInterrupted, RouteSearchError, shown

__all__ = ["register", "run"]


def _enum_format(args) -> str:
    from pathlib import Path

    if args.format:
        return args.format
    if args.output is None:
        return "jsonl"
    suffix = Path(args.output).suffix.lower()
    fmt = {".jsonl": "jsonl", ".json": "jsonl", ".csv": "csv", ".npy": "npy"}.get(suffix)
    if fmt is None:
        raise RouteSearchError(
            f"cannot tell the format of {shown(args.output)} from its suffix; use .jsonl, .csv or "
            ".npy, or give --format jsonl|csv|npy"
        )
    return fmt


def _refuse_before_reading(args) -> str:
    """Every refusal the options alone decide, before the orientation set is read or built
    (a 100,000-row file took seconds to read before an existing output was refused); the
    listing's format."""
    from routesearch.io.outputs import check_output_path

    _refuse_unused_rank_options(args)
    if args.rank and args.output:
        raise RouteSearchError("--rank prints the best routes (--top K); drop --output")
    if args.count_only:
        ignored = [
            flag
            for flag, given in (
                ("--output", args.output is not None),
                ("--limit", args.limit is not None),
                ("--format", args.format is not None),
                ("--force", args.force),
            )
            if given
        ]
        if ignored:
            raise RouteSearchError(
                f"--count-only lists nothing, so {', '.join(ignored)} would be ignored; drop "
                "them or --count-only"
            )
    if args.rank or args.count_only:
        return "jsonl"
    fmt = _enum_format(args)
    if args.output is None:
        if fmt == "npy":
            raise RouteSearchError("npy needs a file: give --output FILE.npy")
        if args.force:
            raise RouteSearchError("--force applies to --output FILE; none was given")
    else:
        check_output_path(args.output, force=args.force)
    return fmt


def run(args: argparse.Namespace) -> int:
    """Run ``routesearch enumerate``; return the exit status."""
    from routesearch.io.listing_files import stream_route_lines, write_optimal_routes
    from routesearch.search.counting import count_optimal_routes
    from routesearch.search.listing import route_orbits

    fmt = _refuse_before_reading(args)
    problem = problem_from_args(args)
    unique = None if args.unique == "none" else args.unique
    if args.rank:
        return _run_rank(args, problem, unique)
    if args.count_only:
        r = count_optimal_routes(problem)
        orbits = route_orbits(problem) if unique == "symmetry" else None
        if args.json:
            d = r.to_dict()
            if orbits is not None:
                d["orbits"] = {k: v for k, v in orbits.to_dict().items() if k != "representatives"}
            print_json(d)
            return 0
        print(r.summary())
        if orbits is not None:
            print(orbits.summary())
        return 0
    if args.output is None:
        # Stream to stdout (for pipes); the library writes files, this only prints lines.
        stream_route_lines(sys.stdout.buffer, problem, fmt=fmt, limit=args.limit, unique=unique)
        return 0

    # write_optimal_routes defers SIGINT/SIGTERM while it writes: it stops between blocks,
    # finalises the file and raises EnumerationInterrupted.
    try:
        res = write_optimal_routes(
            problem,
            args.output,
            fmt=fmt,
            limit=args.limit,
            unique=unique,
            progress=not args.quiet,
            force=args.force,
        )
    except EnumerationInterrupted as exc:
        sys.stderr.write(
            f"routesearch: interrupted: {exc.written:,} complete routes written to {exc.path} "
            f"(partial; {args.output} not written)\n"
        )
        return 128 + exc.signum
    print_json(res.to_dict()) if args.json else print(res.summary())
    return 0


#: The options of ``--rank`` and the criteria that use each (``None``: any criterion).
RANK_OPTIONS = {
    "--top": ("top", None),
    "--time-limit": ("time_limit", ("turning",)),
    "--omega-max": ("omega_max", ("time", "peak-acceleration")),
    "--alpha-max": ("alpha_max", ("time",)),
    "--speed": ("speed", ("peak-acceleration",)),
}
#: ``--top`` and ``--time-limit`` when not given.
DEFAULT_TOP, DEFAULT_TIME_LIMIT = 10, 60.0


def _refuse_unused_rank_options(args) -> None:
    """A ranking option the command would ignore is refused (it was given for a reason)."""
    for flag, (dest, criteria) in RANK_OPTIONS.items():
        if getattr(args, dest) is None:
            continue
        if not args.rank:
            raise RouteSearchError(f"{flag} applies to --rank only; drop it or give --rank")
        if criteria is not None and args.rank not in criteria:
            raise RouteSearchError(
                f"--rank {args.rank} does not use {flag} (it applies to --rank "
                f"{' or '.join(criteria)}); drop it"
            )
    if args.rank and args.count_only and args.top is not None:
        raise RouteSearchError("--count-only prints only the counts, so --top would be ignored")


#: Most routes ranked by a motion criterion (a few milliseconds each): more is refused.
MAX_MOTION_RANK = 20_000


#: Above this many orientations the optima cannot be listed (the subset tables' limit): turning
#: is then searched for directly (CP-SAT), with a proved bound.
MAX_LISTED_N = 18


def _check_least_turning_fits(problem, closed: bool) -> None:
    """Refuse, before any model is built, a search that cannot succeed (named in flags)."""
    import numpy as np
    from scipy.sparse import csr_matrix
    from scipy.sparse.csgraph import connected_components

    from routesearch.errors import InvalidInputError

    n = problem.n
    smallest = problem.levels == 0
    np.fill_diagonal(smallest, False)
    pairs = int(smallest.sum()) // 2
    parts = connected_components(csr_matrix(smallest), directed=False)[0]
    if pairs < n - (0 if closed else 1) or parts > 1:
        raise InvalidInputError(
            f"--rank turning on {n} orientations searches the routes made of smallest steps "
            f"only, but the smallest distance joins {pairs:,} pairs here ({parts:,} connected "
            "part(s)): no route uses only it, so the shortest routes are not ranked this way "
            f"(--rank works on sets of up to {MAX_LISTED_N} orientations, or on the polytopes)"
        )


def _run_least_turning(args, problem) -> int:
    from routesearch.search.lexicographic import least_turning_route

    limit = DEFAULT_TIME_LIMIT if args.time_limit is None else args.time_limit
    # the limit counts from the process's start, as for solve (imports and set-up inside it)
    res = least_turning_route(problem, time_limit=time_left(args, limit, "the search"))
    if args.json:
        print_json(res.to_dict())
    else:
        print(
            f"too many orientations to list the optima; searched for the least turning among "
            f"the shortest routes directly (time limit {limit:g} s)"
        )
        print(res.summary())
    return 0


def _criterion(args):
    if args.rank == "turning":
        return "turning"  # without the motion package (numba, pandas: seconds of a time limit)
    from routesearch.motion.criteria import motion_criterion

    return motion_criterion(
        args.rank, omega_max=args.omega_max, alpha_max=args.alpha_max, speed=args.speed
    )


def _run_rank(args, problem, unique) -> int:
    """``--rank``: the optimal routes ranked by a secondary criterion, best first."""
    from routesearch.errors import TooLargeError
    from routesearch.search.listing import iter_route_blocks
    from routesearch.search.ranking import rank_routes

    criterion = _criterion(args)
    if criterion == "turning" and problem.n > MAX_LISTED_N:
        _check_least_turning_fits(problem, problem.closed)
        return _run_least_turning(args, problem)
    tables, _, blocks = iter_route_blocks(problem, limit=args.limit, unique=unique)
    ranked = tables.count if args.limit is None else min(args.limit, tables.count)
    if criterion != "turning" and ranked > MAX_MOTION_RANK:
        raise TooLargeError(
            f"ranking {ranked:,} routes by {args.rank} takes a few milliseconds each; at most "
            f"{MAX_MOTION_RANK:,} (--limit N ranks the first N listed, or rank by turning)"
        )
    res = rank_routes(
        problem,
        (reps + 1 for _, reps, _ in blocks),
        criterion=criterion,
        top=0 if args.count_only else DEFAULT_TOP if args.top is None else args.top,
    )
    d = res.to_dict()
    d.update(
        optimal_routes=tables.count,
        optimal_length=tables.optimum,
        metric=args.metric,
        name=problem.name,
        variant=describe_variant(route_variant(args)),
        unique=unique,
    )
    if args.count_only:
        d.pop("top")
    if args.json:
        print_json(d)
        return 0
    print(
        f"{problem.name} ({args.metric}), {describe_variant(route_variant(args))}: "
        f"{tables.count:,} optimal "
        f"routes of length {tables.optimum:.9g} rad; the motion moves "
        f"{'the short way (sign-aligned)' if args.metric == 'quotient' else 'as given'}"
    )
    print(res.summary())
    return 0


def register(sub) -> None:
    """Add the ``enumerate`` subcommand to the subparsers ``sub``."""
    p = sub.add_parser(
        "enumerate",
        help="count exactly, or list, every optimal route",
        description="All optimal routes (minimum total length under the metric) through the "
        "orientations. --count-only: exact count by a subset dynamic programme, with the proof "
        "of the length. Otherwise the routes, in lexicographic order, to --output (jsonl: one "
        "JSON array of labels per line; csv; npy) or to stdout. Directed: a route and its "
        "reverse are two (--unique reversal: once). Closed tours are listed from the start "
        "label, once per direction. Refuses up front what cannot fit (see `estimate`). "
        "Ctrl-C or SIGTERM keeps the complete routes written so far in FILE.partial.EXT "
        "(never under FILE's name) and exits 130 or 143.",
    )
    add_variant_options(p)
    p.add_argument("--count-only", action="store_true", help="count exactly, list nothing")
    p.add_argument("--output", "-o", metavar="FILE", help="output file (.jsonl, .csv, .npy)")
    p.add_argument("--format", "-f", choices=("jsonl", "csv", "npy"), help="default: suffix")
    p.add_argument("--limit", type=nonneg_int, metavar="N", help="at most N routes")
    p.add_argument(
        "--unique",
        choices=("none", "reversal", "symmetry"),
        default="none",
        help="reversal: a route and its reverse once; symmetry: one route per orbit of the "
        "symmetries of the weighted graph, with its orbit size (default: none)",
    )
    p.add_argument("--force", action="store_true", help="overwrite an existing --output")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.add_argument("--json", action="store_true", help="machine-readable summary on stdout")
    p.add_argument(
        "--rank",
        choices=("turning", "peak-acceleration", "time"),
        help="rank the optimal routes by a secondary criterion, best first: turning (rad, the "
        "sum of the angles between consecutive arcs on S^3), peak-acceleration (rad/s^2 of the "
        "non-stop motion at constant speed --speed) or time (s, the non-stop motion's minimum "
        "under --omega-max and --alpha-max); with --count-only only the counts",
    )
    p.add_argument(
        "--top", type=nonneg_int, metavar="K", help=f"with --rank: K best (default {DEFAULT_TOP})"
    )
    p.add_argument(
        "--time-limit",
        type=limit_arg("time_limit"),
        metavar="S",
        help="--rank turning on sets too large to list (over 18 orientations): seconds for the "
        "direct search, which reports its proved bound (default: 60)",
    )
    p.add_argument("--omega-max", type=limit_arg("omega_max"), metavar="W", help="rad/s")
    p.add_argument("--alpha-max", type=limit_arg("alpha_max"), metavar="A", help="rad/s^2")
    p.add_argument(
        "--speed", type=limit_arg("speed"), metavar="V", help="rad/s (default --omega-max)"
    )
    p.set_defaults(func=run)
