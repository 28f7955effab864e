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

# [enumerate functions]

# [interpolate functions]

# [report functions]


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

    # [enumerate parsers]

    # [interpolate parsers]

    # [report parsers]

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
