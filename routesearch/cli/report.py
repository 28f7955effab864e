"""``routesearch report``: build the study as a report."""

from __future__ import annotations

import argparse

from routesearch.cli.options import dpi_arg
from routesearch.errors import shown

__all__ = ["register", "run"]


def run(args: argparse.Namespace) -> int:
    """Run ``routesearch report``; return the exit status."""
    from routesearch.errors import InvalidInputError
    from routesearch.study.report.build import build_report

    if not args.out.strip():  # "" would build into the working directory
        raise InvalidInputError(f"--out needs a directory name, got {shown(args.out)}")
    b = build_report(
        args.out,
        fast=args.fast,
        force=args.force,
        progress=not args.quiet,
        figure_format=args.figure_format,
        dpi=args.dpi,
    )
    print(b.summary())
    return 0


def register(sub) -> None:
    """Add the ``report`` subcommand to the subparsers ``sub``."""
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
    p.add_argument(
        "--figure-format",
        choices=("svg", "png"),
        default="svg",
        help="format of the still figures (default: svg, sharp at any zoom)",
    )
    p.add_argument(
        "--dpi",
        type=dpi_arg,
        default=200,
        help="resolution of PNG figures, at most 600 (default: 200, twice the usual 100)",
    )
    p.add_argument("--force", action="store_true", help="overwrite files not written by a build")
    p.add_argument("--quiet", action="store_true", help="no progress bar on stderr")
    p.set_defaults(func=run)
