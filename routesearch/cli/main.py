"""Command line: a thin layer over the Python API, one module per subcommand.

Each subcommand module has ``register(sub)`` (its options) and ``run(args)`` (the work, printing
what the library's results say). Every :class:`~routesearch.errors.RouteSearchError` becomes one
line on stderr and exit status 2; ``--debug`` (before or after the subcommand) shows the
traceback instead.
"""

from __future__ import annotations

import argparse
import sys

from routesearch import __version__
from routesearch.cli import (
    animate,
    audit,
    enumerate,
    estimate,
    interpolate,
    plot,
    polytopes,
    report,
    solve,
    table1,
    validate,
)
from routesearch.cli.common import Parser, in_flags
from routesearch.errors import RouteSearchError

__all__ = ["SUBCOMMANDS", "build_parser", "main"]

#: The subcommand modules, in the order ``--help`` lists them.
SUBCOMMANDS = (
    polytopes,
    table1,
    solve,
    validate,
    enumerate,
    estimate,
    audit,
    interpolate,
    plot,
    animate,
    report,
)


def build_parser() -> argparse.ArgumentParser:
    """The ``routesearch`` parser with every subcommand registered."""
    parser = Parser(
        prog="routesearch",
        description="Shortest smooth routes through uniform lattices of orientations on SO(3). "
        "Quaternions are scalar-first (w, x, y, z).",
    )
    parser.add_argument("--version", action="version", version=f"routesearch {__version__}")
    parser.add_argument("--debug", action="store_true", help="show tracebacks on errors")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=Parser)
    sub.required = True
    for module in SUBCOMMANDS:
        module.register(sub)
    for subparser in sub.choices.values():
        # Accepted after the subcommand too; SUPPRESS keeps a --debug given before it.
        subparser.add_argument(
            "--debug", action="store_true", default=argparse.SUPPRESS, help="show tracebacks"
        )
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
        msg = in_flags(str(exc).splitlines()[0]) if str(exc) else type(exc).__name__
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
