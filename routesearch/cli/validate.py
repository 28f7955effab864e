"""``routesearch validate``: check a route file independently."""

from __future__ import annotations

import argparse
import dataclasses

from routesearch.cli.inputs import orientation_file_given, orientation_source, route_symmetry
from routesearch.cli.options import add_grid, add_orientation_files, add_symmetry
from routesearch.cli.output import print_json

__all__ = ["register", "run"]


def run(args: argparse.Namespace) -> int:
    """Run ``routesearch validate``; return the exit status."""
    from routesearch.io.route_validation import validate_route
    from routesearch.io.routefile import read_route_file

    route, claims = read_route_file(args.route)
    _check_symmetry_recorded(args, route)
    route = route_symmetry(args, route)
    given = orientation_file_given(args) or args.grid
    ref = orientation_source(args) if given else None
    v = validate_route(route, ref, claims=claims)
    v = dataclasses.replace(v, path=args.route, reference=given if ref is not None else None)
    if args.json:
        print_json(v.to_dict())
    else:
        print(v.summary())
    return 0 if v.ok else 1


def _check_symmetry_recorded(args, route) -> None:
    """A route file that records no symmetry states plain distances: checked under a group
    they would all be "contradicted", which says nothing about the route. Refused instead."""
    from routesearch.core.point_groups import point_group
    from routesearch.errors import InvalidInputError

    given = getattr(args, "symmetry", None)
    if route.symmetry is None and given is not None and point_group(given).name != "1":
        raise InvalidInputError(
            f"the route file records no symmetry, so its lengths are plain distances, which "
            f"{given} would contradict; validate it without --symmetry, or solve again with "
            f"--symmetry {given} for a route under {given}",
            param="symmetry",
        )


def register(sub) -> None:
    """Add the ``validate`` subcommand to the subparsers ``sub``."""
    p = sub.add_parser(
        "validate",
        help="check a route file independently",
        description="Check a route file: schema, every orientation of its set exactly once (the "
        "polytope or grid the file names, or the set given with --grid SPEC or --quaternions "
        "FILE), length recomputed from the set's own orientations, and the minimum-step "
        "certificate. Exit 0 valid, 1 invalid, 2 unreadable.",
    )
    p.add_argument("route", metavar="ROUTE", help="route file (JSON or .npz)")
    add_grid(p)
    add_orientation_files(p)  # the orientation set of a custom-set route
    add_symmetry(p)
    p.add_argument("--json", action="store_true", help="machine-readable output")
    p.set_defaults(func=run)
