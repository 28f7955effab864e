"""``routesearch enumerate``: count exactly, or list, every optimal route."""

from __future__ import annotations

import argparse
import sys

from routesearch.cli.common import (
    add_variant_options,
    describe_variant,
    nonneg_int,
    orientation_source,
    print_json,
    route_variant,
)
from routesearch.errors import EnumerationInterrupted, RouteSearchError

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
            f"cannot tell the format of {args.output!r} from its suffix; use .jsonl, .csv or "
            ".npy, or give --format jsonl|csv|npy"
        )
    return fmt


def run(args: argparse.Namespace) -> int:
    """Run ``routesearch enumerate``; return the exit status."""
    from routesearch.io.listing_files import stream_route_lines, write_optimal_routes
    from routesearch.search.counting import count_optimal_routes
    from routesearch.search.listing import route_orbits
    from routesearch.search.problem import RouteProblem

    s = orientation_source(args)
    kw = route_variant(args)
    unique = None if args.unique == "none" else args.unique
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
        r = count_optimal_routes(s, args.metric, **kw)
        d = r.to_dict()
        if unique == "symmetry":
            o = route_orbits(s, args.metric, **kw)
            d["orbits"] = {k: v for k, v in o.items() if k != "representatives"}
        if args.json:
            print_json(d)
            return 0
        print(
            f"{r.name} ({r.metric}), {describe_variant(kw)}: {r.count:,} optimal routes "
            f"(directed; {r.count_undirected:,} undirected), length "
            f"{r.optimal_length_symbol or f'{r.optimal_length:.9g} rad'} over {r.steps} steps, "
            f"exact ({r.method}, {r.seconds:.3g} s)"
        )
        print(f"  proof: {r.certificate}")
        print(f"  counting: {r.convention}")
        if "orbits" in d:
            o = d["orbits"]
            print(
                f"  up to the {o['group_order']} symmetries ({o['automorphisms']} label "
                f"permutations preserving every distance level): {o['orbits']:,} classes, "
                f"sizes {o['orbit_sizes']}"
            )
        return 0
    fmt = _enum_format(args)
    if args.output is None:
        # Stream to stdout (for pipes); the library writes files, this only prints lines.
        if fmt == "npy":
            raise RouteSearchError("npy needs a file: give --output FILE.npy")
        if args.force:
            raise RouteSearchError("--force applies to --output FILE; none was given")
        problem = RouteProblem.build(s, args.metric, **kw)
        stream_route_lines(sys.stdout.buffer, problem, fmt=fmt, limit=args.limit, unique=unique)
        return 0

    # write_optimal_routes defers SIGINT/SIGTERM while it writes: it stops between blocks,
    # finalises the file and raises EnumerationInterrupted.
    try:
        res = write_optimal_routes(
            s,
            args.metric,
            path=args.output,
            fmt=fmt,
            limit=args.limit,
            unique=unique,
            progress=not args.quiet,
            force=args.force,
            **kw,
        )
    except EnumerationInterrupted as exc:
        sys.stderr.write(
            f"routesearch: interrupted: {exc.written:,} complete routes written to {exc.path} "
            f"(partial; {args.output} not written)\n"
        )
        return 128 + exc.signum
    if args.json:
        print_json(res.to_dict())
    else:
        extra = ""
        if unique == "symmetry":
            extra = (
                f"; {res.written:,} classes under {res.group_order} symmetries, orbit sizes "
                f"{res.orbit_sizes} (sum {res.orbit_size_sum:,})"
            )
        elif unique == "reversal":
            extra = " (a route and its reverse once)"
        print(
            f"wrote {res.written:,} routes to {res.path} ({fmt}, {res.bytes:,} bytes, "
            f"{res.seconds:.3g} s) of {res.total_directed:,} directed optimal routes{extra}"
        )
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
    p.set_defaults(func=run)
