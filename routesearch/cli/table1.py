"""``routesearch table1``: the paper's Table 1 computed and verified."""

from __future__ import annotations

import argparse

from routesearch.cli.options import add_metric
from routesearch.cli.output import print_json
from routesearch.core.angles import symbolic_angle
from routesearch.core.metrics import angle_matrix
from routesearch.errors import InvalidInputError

__all__ = ["register", "run"]


def run(args: argparse.Namespace) -> int:
    """Run ``routesearch table1``; return the exit status."""
    from routesearch.study.paper import paper_vertices, verify_table1
    from routesearch.study.tables import metric_disagreements, table1_markdown

    vertices = paper_vertices(corrected=True)
    if args.verify and (args.metric is not None or args.format == "csv"):
        given = "--metric" if args.metric is not None else "--format csv"
        raise InvalidInputError(
            f"--verify compares the printed table (paper metric) and reports the quotient "
            f"metric's disagreements, as text (md) or json; {given} does not apply, drop it"
        )
    if args.verify:
        v = verify_table1()
        if args.format == "json":
            print_json(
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
    metric = args.metric or "paper"
    a = angle_matrix(vertices, metric)
    symbols = [[symbolic_angle(x) for x in row] for row in a]
    if args.format == "json":
        print_json(
            {
                "metric": metric,
                "labels": list(range(1, 13)),
                "vertices": vertices.tolist(),
                "angles": a.tolist(),
                "symbols": symbols,
            }
        )
    elif args.format == "csv":
        print("," + ",".join(f"λ({j})" for j in range(1, 13)))
        for i, row in enumerate(symbols, 1):
            print(f"λ({i})," + ",".join(c or "" for c in row))
    else:
        print(table1_markdown(symbols))
    return 0


def register(sub) -> None:
    """Add the ``table1`` subcommand to the subparsers ``sub``."""
    p = sub.add_parser(
        "table1",
        help="the paper's Table 1 computed (and verified with --verify)",
        description="Angular distances between the twelve 24-cell orientations in the paper's "
        "numbering λ(1)..λ(12). --verify compares with the printed table cell by cell and exits 1 "
        "on a mismatch.",
    )
    p.add_argument("--format", "-f", choices=("md", "csv", "json"), default="md")
    p.add_argument("--verify", action="store_true", help="compare with the printed Table 1")
    add_metric(p, default="paper")
    p.set_defaults(func=run, metric=None)  # None: not given (--verify refuses it); paper
