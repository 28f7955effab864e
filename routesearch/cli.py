"""Command line: a thin layer over the Python API.

Each sub-command is a ``_cmd_<name>(args)`` function registered in :func:`build_parser`. Every
:class:`~routesearch.errors.RouteSearchError` becomes one line on stderr and exit status 2;
``--debug`` shows the traceback instead.
"""

from __future__ import annotations

import argparse
import json
import sys

from . import __version__
from .errors import RouteSearchError
from .graph import METRICS, angle_matrix, symbolic_angle
from .polytopes import POLYTOPES, polytope_name

__all__ = ["build_parser", "main"]


class _Parser(argparse.ArgumentParser):
    """argparse with one-line errors (exit status 2) instead of usage dumps."""

    def error(self, message: str):  # noqa: D401 - argparse API
        self.exit(2, f"{self.prog}: error: {message} (see --help)\n")


def _polytope_arg(value: str) -> str:
    try:
        return polytope_name(value)
    except RouteSearchError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def _add_polytope(p: argparse.ArgumentParser, *, default: str | None = "24-cell") -> None:
    p.add_argument(
        "--polytope",
        "-p",
        type=_polytope_arg,
        default=default,
        metavar="NAME",
        help=f"one of {', '.join(POLYTOPES)} (default: {default})",
    )


def _add_metric(p: argparse.ArgumentParser, default: str = "quotient") -> None:
    p.add_argument(
        "--metric",
        "-m",
        choices=METRICS,
        default=default,
        help="quotient: arccos|q_i.q_j| (true distance between orientations); "
        f"paper: arccos(q_i.q_j) on the representatives, as in Table 1 (default: {default})",
    )


def _add_source(p: argparse.ArgumentParser, *, default: str | None = "24-cell") -> None:
    """--polytope NAME, or --quaternions FILE for a user's own orientation set."""
    _add_polytope(p, default=default)
    p.add_argument(
        "--quaternions",
        "-q",
        metavar="FILE",
        help="your own orientations instead of a polytope: .csv (w,x,y,z), .npy (n, 4) or .json",
    )


def _add_route_options(p: argparse.ArgumentParser, *, closed_help: str) -> None:
    """The orientation set, the metric and the route variant: --start, --end, --closed."""
    _add_source(p)
    _add_metric(p)
    p.add_argument("--start", metavar="LABEL", help="first orientation (1-based label)")
    p.add_argument("--end", metavar="LABEL", help="last orientation (open routes only)")
    p.add_argument("--closed", action="store_true", help=closed_help)


def _orientation_source(args):
    """The OrientationSet chosen by --quaternions FILE, else by --polytope."""
    from .polytopes import orientation_set

    if getattr(args, "quaternions", None):
        from .quatfile import load_orientation_set

        return load_orientation_set(args.quaternions)
    return orientation_set(args.polytope)


def _print_json(obj) -> None:
    sys.stdout.write(json.dumps(obj, indent=2, ensure_ascii=False) + "\n")


# --------------------------------------------------------------------------------- polytopes
def _cmd_polytopes(args) -> int:
    from .tables import polytope_summary

    rows = polytope_summary()
    if args.json:
        _print_json(rows)
        return 0
    from .tables import markdown_table

    print(
        markdown_table(
            [
                "polytope",
                "vertices",
                "orientations",
                "min S^3 arc",
                "min SO(3) angle",
                "NN degree",
                "levels",
            ],
            [
                [
                    r["polytope"],
                    r["vertices"],
                    r["orientations"],
                    f"{r['min_arc_symbol'] or ''} {r['min_arc_deg']:.4f}°".strip(),
                    f"{r['min_rotation_symbol'] or ''} {r['min_rotation_deg']:.4f}°".strip(),
                    r["nn_degree"],
                    r["distance_levels"],
                ]
                for r in rows
            ],
        )
    )
    return 0


# ------------------------------------------------------------------------------------ table1
def _cmd_table1(args) -> int:
    from .paper import paper_vertices, verify_table1
    from .tables import metric_disagreements, table1_markdown

    vertices = paper_vertices(corrected=True)
    if args.verify:
        v = verify_table1()
        if args.format == "json":
            _print_json(
                {
                    "ok": v.ok,
                    "cells_compared": v.cells,
                    "mismatches": v.mismatches,
                    "mismatches_with_vertices_as_printed": v.mismatches_as_printed,
                    "vertex_list_findings": [f.__dict__ for f in v.vertex_findings],
                    "metric_disagreements": metric_disagreements(vertices),
                    "verdict": v.verdict(),
                }
            )
        else:
            print(v.verdict())
            for m in v.mismatches:
                print(
                    f"  MISMATCH cell ({m['row']},{m['col']}): printed {m['printed']}, "
                    f"computed {m['computed']}"
                )
            dis = metric_disagreements(vertices)
            print(
                f"Under the quotient metric arccos|λ(i)·λ(j)| {len(dis)} of the 66 off-diagonal "
                "pairs differ from the printed table: λ(i)·λ(j) = -1/2 there, so the printed "
                "2π/3 is the arc to the representative, while -λ(j), the same orientation, is "
                "at π/3: " + ", ".join(f"({d['row']},{d['col']})" for d in dis) + "."
            )
        return 0 if v.ok else 1
    a = angle_matrix(vertices, args.metric)
    symbols = [[symbolic_angle(x) for x in row] for row in a]
    if args.format == "json":
        _print_json(
            {
                "metric": args.metric,
                "labels": list(range(1, 13)),
                "vertices": vertices.tolist(),
                "angles": a.tolist(),
                "symbols": symbols,
            }
        )
    elif args.format == "csv":
        print("," + ",".join(f"λ({j})" for j in range(1, 13)))
        for i, row in enumerate(symbols, 1):
            print(f"λ({i})," + ",".join(row))
    else:
        print(table1_markdown(symbols))
    return 0


# [solve functions]
def _solve_angle_arg(value: str) -> float:
    from .graph import parse_angle_symbol

    try:
        x = parse_angle_symbol(value)
    except RouteSearchError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None
    if not x > 0:
        raise argparse.ArgumentTypeError(f"angle must be positive, got {value!r}")
    return x


def _solve_fmt_angle(x: float) -> str:
    s = symbolic_angle(x, max_denominator=60)
    return f"{s} = {x:.6f} rad" if s else f"{x:.6f} rad"


def _cmd_solve(args) -> int:
    from collections import Counter

    from .outputs import check_output_path
    from .routefile import save_route
    from .solve import shortest_route

    if args.output:
        check_output_path(args.output, force=args.force)  # refuse before a long solve
    r = shortest_route(
        _orientation_source(args),
        args.metric,
        start=args.start,
        end=args.end,
        closed=args.closed,
        max_step=args.max_step,
        time_limit=args.time_limit,
        seed=args.seed,
        workers=args.workers,
    )
    if args.output:
        save_route(r.to_route(), args.output, force=args.force)
    if args.json:
        d = r.to_dict()
        d["output"] = args.output
        _print_json(d)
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
    print(f"length: {_solve_fmt_angle(r.length)}")
    print(f"lower bound: {_solve_fmt_angle(r.lower_bound)}  (gap {r.gap:.3g} rad)")
    print(f"status: {r.status}")
    print(f"proof: {r.proof}")
    print(f"time: {r.solve_time_s:.3f} s")
    if args.output:
        print(f"route file: {args.output}")
    return 0


def _cmd_validate(args) -> int:
    from .routefile import load_route, validate_route

    route = load_route(args.route)
    ref = _orientation_source(args) if args.quaternions else None
    v = validate_route(route, ref)
    if args.json:
        _print_json({**v, "path": args.route, "claimed_status": route.status})
        return 0 if v["ok"] else 1
    state = "valid" if v["ok"] else "INVALID"
    name = route.polytope or (f"custom-set ({args.quaternions})" if ref else "custom-set")
    of = f"of {v['orientations']} " if v["orientations"] is not None else ""
    print(
        f"{args.route}: {state} {name} route, metric {route.metric}, {v['visited']} {of}"
        f"orientations, recomputed length {_solve_fmt_angle(v['length'])}"
    )
    for p in v["problems"]:
        print(f"  problem: {p}")
    if not v["coverage_checked"]:
        print(
            "  coverage not checked: the file names no polytope; give the set with "
            "--quaternions FILE"
        )
    if v["minimum_step_certificate"]:
        print(
            "  optimal: every step has the minimum distance between two orientations "
            "(certificate checked independently)"
        )
    elif v["ok"]:
        print(f"  claimed status {route.status}; optimality not independently checked here")
    return 0 if v["ok"] else 1


# [enumerate functions]
def _enum_nonneg_int(text: str) -> int:
    try:
        v = int(text)
    except ValueError:
        v = -1
    if v < 0:
        raise argparse.ArgumentTypeError(f"expected a non-negative integer, got {text!r}")
    return v


def _enum_pos_int(text: str) -> int:
    try:
        v = int(float(text)) if "e" in text.lower() else int(text)
        if "e" in text.lower() and float(text) != v:
            v = 0
    except ValueError:
        v = 0
    if v < 1:
        raise argparse.ArgumentTypeError(f"expected a positive integer, got {text!r}")
    return v


def _enum_confidence(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        v = float("nan")
    if not 0 < v < 1:
        raise argparse.ArgumentTypeError(f"confidence must be in (0, 1), e.g. 0.95; got {text!r}")
    return v


def _enum_variant(args) -> dict:
    return {"start": args.start, "end": args.end, "closed": bool(args.closed)}


def _enum_describe(kw: dict) -> str:
    if kw["closed"]:
        return f"closed tours from label {kw['start'] or 1}"
    if kw["start"] and kw["end"]:
        return f"from label {kw['start']} to label {kw['end']}"
    if kw["start"]:
        return f"from label {kw['start']}"
    if kw["end"]:
        return f"ending at label {kw['end']}"
    return "free ends"


def _enum_format(args) -> str:
    from pathlib import Path

    if args.format:
        return args.format
    if not args.output:
        return "jsonl"
    suffix = Path(args.output).suffix.lower()
    fmt = {".jsonl": "jsonl", ".json": "jsonl", ".csv": "csv", ".npy": "npy"}.get(suffix)
    if fmt is None:
        raise RouteSearchError(
            f"cannot tell the format of {args.output!r} from its suffix; use .jsonl, .csv or "
            ".npy, or give --format jsonl|csv|npy"
        )
    return fmt


def _cmd_enumerate(args) -> int:
    from . import enumeration as en

    s = _orientation_source(args)
    kw = _enum_variant(args)
    unique = None if args.unique == "none" else args.unique
    if args.count_only:
        if args.output:
            raise RouteSearchError("--count-only writes no file; drop --output or --count-only")
        r = en.count_optimal_routes(s, args.metric, **kw)
        d = r.to_dict()
        if unique == "symmetry":
            o = en.route_orbits(s, args.metric, **kw)
            d["orbits"] = {k: v for k, v in o.items() if k != "representatives"}
        if args.json:
            _print_json(d)
            return 0
        print(
            f"{r.name} ({r.metric}), {_enum_describe(kw)}: {r.count:,} optimal routes "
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
    if not args.output:
        # Stream to stdout (for pipes); the library writes files, this only prints lines.
        if fmt == "npy":
            raise RouteSearchError("npy needs a file: give --output FILE.npy")
        t, _, blocks = en._iter_blocks(
            s,
            args.metric,
            kw["start"],
            kw["end"],
            kw["closed"],
            limit=args.limit,
            unique=unique,
            max_states=en.MAX_DP_STATES,
            chunk=en.CHUNK,
        )
        tables = en._token_table(t.p.n, fmt)
        out = sys.stdout.buffer
        if fmt == "csv":
            cols = ",".join(f"v{k}" for k in range(1, t.p.n + 1))
            out.write((cols + (",orbit_size" if unique == "symmetry" else "") + "\n").encode())
        for _, reps, sizes in blocks:
            out.write(en._text_block(reps + 1, tables, fmt, sizes))
        out.flush()
        return 0

    # write_optimal_routes defers SIGINT/SIGTERM while it writes: it stops between blocks,
    # finalises the file and raises EnumerationInterrupted.
    try:
        res = en.write_optimal_routes(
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
    except en.EnumerationInterrupted as exc:
        sys.stderr.write(
            f"routesearch: interrupted: {exc.written:,} complete routes written to {exc.path}\n"
        )
        return 130
    if args.json:
        _print_json(res.to_dict())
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


def _cmd_estimate(args) -> int:
    from .estimate import estimate_route_count

    s = _orientation_source(args)
    kw = _enum_variant(args)
    r = estimate_route_count(
        s,
        args.metric,
        samples=args.samples,
        seed=args.seed,
        proposal=args.proposal,
        beta=args.beta,
        confidence=args.confidence,
        **kw,
    )
    d = r.to_dict()
    if args.compare_exact:
        from .enumeration import count_optimal_routes

        c = count_optimal_routes(s, args.metric, **kw)
        d["exact_count"] = c.count
        d["exact_all_smallest"] = c.all_smallest
        d["exact_inside_ci"] = bool(r.ci_low <= c.count <= r.ci_high) if c.all_smallest else None
    if args.json:
        _print_json(d)
        return 0
    print(f"{_enum_describe(kw)}: {r.summary()}")
    print(
        f"  {r.samples:,} probes, seed {r.seed}, proposal {r.proposal} (beta {r.beta:g}), "
        f"{r.seconds:.3g} s; counts {r.counts}"
    )
    if "exact_count" in d:
        inside = d["exact_inside_ci"]
        print(
            f"  exact count {d['exact_count']:,}"
            + ("" if inside is None else f" ({'inside' if inside else 'OUTSIDE'} the interval)")
            + ("" if d["exact_all_smallest"] else " (optimum not all-smallest: estimator n/a)")
        )
    return 0


def _cmd_audit(args) -> int:
    from .audit import audit_claims, audit_text, twelve_readings

    claims = audit_claims()
    if args.json:
        obj = {"claims": [c.to_dict() for c in claims]}
        if args.readings:
            obj["twelve_readings"] = twelve_readings()
        _print_json(obj)
        return 0
    print(audit_text(claims))
    if args.readings:
        from .tables import markdown_table

        rows = twelve_readings()
        print()
        print(
            markdown_table(
                [
                    "vertices",
                    "metric",
                    "routes",
                    "directed",
                    "undirected",
                    "classes",
                    "symmetries",
                    "length",
                ],
                [
                    [
                        r["vertices"],
                        r["metric"],
                        r["variant"],
                        r["directed"],
                        r["undirected"],
                        r["orbits"],
                        r["symmetries"],
                        r["optimal_length"],
                    ]
                    for r in rows
                ],
            )
        )
    return 0


# [interpolate functions]
def _sample_count(text: str) -> int:
    """An integer sample count; also accepts integral scientific notation such as 1e6."""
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


def _cmd_interpolate(args) -> int:
    from pathlib import Path

    import numpy as np

    from .errors import InvalidInputError
    from .interpolate import BYTES_PER_SAMPLE, RouteMotion, write_samples
    from .outputs import check_output_path
    from .routefile import load_route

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


# [report functions]
def _cmd_report(args) -> int:
    from .report import build_report

    b = build_report(args.out, fast=args.fast, force=args.force, progress=not args.quiet)
    print(f"report: {len(b.files)} files in {b.out.as_posix()}/ (README.md, index.html, figures/)")
    if b.missing:
        print("not yet computed (module missing): " + ", ".join(b.missing))
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="routesearch",
        description="Shortest smooth routes through uniform lattices of orientations on SO(3). "
        "Quaternions are scalar-first (w, x, y, z).",
    )
    parser.add_argument("--version", action="version", version=f"routesearch {__version__}")
    parser.add_argument("--debug", action="store_true", help="show tracebacks on errors")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True

    p = sub.add_parser("polytopes", help="the five polytopes and their antipode-quotients")
    p.add_argument("--json", action="store_true", help="machine-readable output")
    p.set_defaults(func=_cmd_polytopes)

    p = sub.add_parser(
        "table1",
        help="the paper's Table 1 computed (and verified with --verify)",
        description="Angular distances between the twelve 24-cell orientations in the paper's "
        "numbering λ(1)..λ(12). --verify compares with the printed table cell by cell and exits 1 "
        "on a mismatch.",
    )
    p.add_argument("--format", "-f", choices=("md", "csv", "json"), default="md")
    p.add_argument("--verify", action="store_true", help="compare with the printed Table 1")
    _add_metric(p, default="paper")
    p.set_defaults(func=_cmd_table1)

    # [solve parsers]
    p = sub.add_parser(
        "solve",
        help="the shortest route through every orientation, proved optimal",
        description="Shortest Hamiltonian route through the orientations of a polytope (or "
        "--quaternions FILE) under a metric, solved exactly with CP-SAT on the distance levels. "
        "Prints the route, its steps, length, proved lower bound, status (OPTIMAL only with a "
        "proof) and the proof.",
    )
    _add_route_options(p, closed_help="closed tour back to the start")
    p.add_argument(
        "--max-step", type=_solve_angle_arg, metavar="ANGLE", help="forbid longer steps, e.g. π/3"
    )
    p.add_argument(
        "--time-limit", type=float, default=60.0, metavar="S", help="seconds (default: 60)"
    )
    p.add_argument("--workers", type=int, default=1, help="CP-SAT workers (default: 1)")
    p.add_argument("--seed", type=int, default=0, help="CP-SAT random seed (default: 0)")
    p.add_argument("--json", action="store_true", help="the route file as JSON on stdout")
    p.add_argument("--output", "-o", metavar="FILE", help="write the route file (JSON)")
    p.add_argument("--force", action="store_true", help="overwrite an existing --output")
    p.set_defaults(func=_cmd_solve)

    p = sub.add_parser(
        "validate",
        help="check a route file independently",
        description="Check a route file: schema, every orientation of its polytope (or of "
        "--quaternions FILE, for a custom set) exactly once, length recomputed from the set's "
        "own vertices, and the minimum-step certificate. Exit 0 valid, 1 invalid, "
        "2 unreadable.",
    )
    p.add_argument("route", metavar="ROUTE.json")
    p.add_argument(
        "--quaternions",
        "-q",
        metavar="FILE",
        help="the orientation set of a custom-set route (.csv, .npy or .json)",
    )
    p.add_argument("--json", action="store_true", help="machine-readable output")
    p.set_defaults(func=_cmd_validate)

    # [enumerate parsers]
    def _variant_args(p):
        _add_route_options(p, closed_help="closed tours (listed from --start, default 1)")

    p = sub.add_parser(
        "enumerate",
        help="count exactly, or list, every optimal route",
        description="All optimal routes (minimum total length under the metric) through the "
        "orientations. --count-only: exact count by a subset dynamic programme, with the proof "
        "of the length. Otherwise the routes, in lexicographic order, to --output (jsonl: one "
        "JSON array of labels per line; csv; npy) or to stdout. Directed: a route and its "
        "reverse are two (--unique reversal: once). Closed tours are listed from the start "
        "label, once per direction. Refuses up front what cannot fit (see `estimate`). "
        "Ctrl-C or SIGTERM leaves only complete routes in the file and exits 130.",
    )
    _variant_args(p)
    p.add_argument("--count-only", action="store_true", help="count exactly, list nothing")
    p.add_argument("--output", "-o", metavar="FILE", help="output file (.jsonl, .csv, .npy)")
    p.add_argument("--format", "-f", choices=("jsonl", "csv", "npy"), help="default: suffix")
    p.add_argument("--limit", type=_enum_nonneg_int, metavar="N", help="at most N routes")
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
    p.set_defaults(func=_cmd_enumerate)

    p = sub.add_parser(
        "estimate",
        help="estimate the number of optimal routes where counting cannot reach",
        description="Unbiased estimate (sequential importance sampling with dead-end pruning "
        "and a degree proposal) of the number of directed routes whose every step has the "
        "smallest distance: the optimal routes whenever one exists (a completed probe proves "
        "it). Normal confidence interval from the sample variance; the weights are "
        "heavy-tailed, so read it with the effective sample size.",
    )
    _variant_args(p)
    p.add_argument(
        "--samples",
        "-n",
        type=_enum_pos_int,
        default=10_000,
        metavar="N",
        help="probes (sample budget, default 10000)",
    )
    p.add_argument("--seed", type=int, default=0, help="random seed (default: 0)")
    p.add_argument("--proposal", choices=("degree", "uniform"), default="degree")
    p.add_argument("--beta", type=float, default=1.0, help="degree proposal exponent (default: 1)")
    p.add_argument("--confidence", type=_enum_confidence, default=0.95, metavar="C")
    p.add_argument(
        "--compare-exact", action="store_true", help="also count exactly (small sets only)"
    )
    p.add_argument("--json", action="store_true", help="machine-readable output")
    p.set_defaults(func=_cmd_estimate)

    p = sub.add_parser(
        "audit",
        help="the paper's claims about routes and steps, each with a verdict",
        description="Recompute every numeric claim the paper makes about routes, steps and "
        "vertex counts; verdict holds / does not hold / misprint, with the numbers.",
    )
    p.add_argument("--json", action="store_true", help="machine-readable output")
    p.add_argument(
        "--readings",
        action="store_true",
        help="also every reading searched for the paper's 'twelve shortest'",
    )
    p.set_defaults(func=_cmd_audit)

    # [interpolate parsers]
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
    p.set_defaults(func=_cmd_interpolate)

    # [report parsers]
    p = sub.add_parser(
        "report",
        help="build the study as a report: README.md, index.html, figures, data",
        description="Recompute the whole study and write it into DIR: README.md, a "
        "self-contained index.html, figures/, data/, routes/, report.json, and timings.json "
        "(measured times, the only non-reproducible text file). Files written by a previous "
        "build (listed in DIR/manifest.json) are replaced; any other file in the way needs "
        "--force.",
    )
    p.add_argument("--out", "-o", required=True, metavar="DIR", help="report directory")
    p.add_argument(
        "--fast",
        action="store_true",
        help="skip the 600-cell/120-cell solves, the 120-cell figure and the GIF",
    )
    p.add_argument("--force", action="store_true", help="overwrite files not written by a build")
    p.add_argument("--quiet", action="store_true", help="no progress bar on stderr")
    p.set_defaults(func=_cmd_report)

    return parser


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``routesearch`` command; returns the exit status."""
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except RouteSearchError as exc:
        if args.debug:
            raise
        msg = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        sys.stderr.write(f"routesearch: error: {msg}\n")
        return 2
    except KeyboardInterrupt:
        if args.debug:
            raise
        sys.stderr.write("routesearch: interrupted\n")
        return 130
    except BrokenPipeError:
        return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
