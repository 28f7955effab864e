"""``routesearch polytopes``: the five polytopes and their antipode-quotients."""

from __future__ import annotations

import argparse

from routesearch.cli.output import print_json

__all__ = ["register", "run"]


def run(args: argparse.Namespace) -> int:
    """Run ``routesearch polytopes``; return the exit status."""
    from routesearch.study.tables import polytope_summary

    rows = polytope_summary()
    if args.json:
        print_json(rows)
        return 0
    from routesearch.study.tables import markdown_table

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


def register(sub) -> None:
    """Add the ``polytopes`` subcommand to the subparsers ``sub``."""
    p = sub.add_parser("polytopes", help="the five polytopes and their antipode-quotients")
    p.add_argument("--json", action="store_true", help="machine-readable output")
    p.set_defaults(func=run)
