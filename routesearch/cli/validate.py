"""``routesearch validate``: check a route file independently."""

from __future__ import annotations

import argparse

from routesearch.cli.common import (
    add_orientation_files,
    orientation_file_given,
    orientation_source,
    print_json,
)
from routesearch.core.angles import format_angle

__all__ = ["register", "run"]


def run(args: argparse.Namespace) -> int:
    """Run ``routesearch validate``; return the exit status."""
    from routesearch.io.routefile import read_route_file, validate_route

    route, claims = read_route_file(args.route)
    given = orientation_file_given(args)
    ref = orientation_source(args) if given else None
    v = validate_route(route, ref, claims=claims)
    if args.json:
        print_json({**v, "path": args.route, "claimed_status": route.status})
        return 0 if v["ok"] else 1
    state = "valid" if v["ok"] else "INVALID"
    name = route.polytope or (f"custom-set ({given})" if ref else "custom-set")
    of = f"of {v['orientations']} " if v["orientations"] is not None else ""
    print(
        f"{args.route}: {state} {name} route, metric {route.metric}, {v['visited']} {of}"
        f"orientations, recomputed length {format_angle(v['length'])}"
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


def register(sub) -> None:
    """Add the ``validate`` subcommand to the subparsers ``sub``."""
    p = sub.add_parser(
        "validate",
        help="check a route file independently",
        description="Check a route file: schema, every orientation of its polytope (or of "
        "--quaternions FILE, for a custom set) exactly once, length recomputed from the set's "
        "own vertices, and the minimum-step certificate. Exit 0 valid, 1 invalid, "
        "2 unreadable.",
    )
    p.add_argument("route", metavar="ROUTE.json")
    add_orientation_files(p)  # the orientation set of a custom-set route
    p.add_argument("--json", action="store_true", help="machine-readable output")
    p.set_defaults(func=run)
