"""``routesearch audit``: the paper's claims, each with a verdict."""

from __future__ import annotations

import argparse

from routesearch.cli.output import print_json

__all__ = ["register", "run"]


def run(args: argparse.Namespace) -> int:
    """Run ``routesearch audit``; return the exit status."""
    from routesearch.study.audit import audit_claims, audit_text
    from routesearch.study.readings import twelve_readings

    claims = audit_claims()
    if args.json:
        obj = {"claims": [c.to_dict() for c in claims]}
        if args.readings:
            obj["twelve_readings"] = twelve_readings()
        print_json(obj)
        return 0
    print(audit_text(claims))
    if args.readings:
        from routesearch.study.tables import markdown_table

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


def register(sub) -> None:
    """Add the ``audit`` subcommand to the subparsers ``sub``."""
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
    p.set_defaults(func=run)
