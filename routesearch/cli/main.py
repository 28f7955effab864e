"""Command line: a thin layer over the Python API, one module per subcommand.

Each subcommand module has ``register(sub)`` (its options) and ``run(args)`` (the work, printing
what the library's results say). :func:`main` is the one top-level guard: every failure becomes
one line on stderr and an exit status of :data:`~routesearch.cli.guard.EXIT` (bad input 2,
internal error 3, operating-system error 4, interrupted 130/143); ``--debug`` shows the
traceback instead.
"""

from __future__ import annotations

import sys
import time
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # pragma: no cover
    import argparse

__all__ = ["SUBCOMMANDS", "build_parser", "main"]

#: The subcommand modules (``routesearch.cli.<name>``), in the order ``--help`` lists them.
#: They are imported by :func:`build_parser`, inside the guard of :func:`main`: their imports
#: (numpy, scipy) take most of the start-up, and a Ctrl-C there is then told in one line, not
#: a traceback from the import machinery.
SUBCOMMANDS = (
    "polytopes",
    "table1",
    "solve",
    "validate",
    "enumerate",
    "estimate",
    "audit",
    "interpolate",
    "plot",
    "animate",
    "report",
)


def build_parser() -> argparse.ArgumentParser:
    """The ``routesearch`` parser with every subcommand registered."""
    import argparse
    import importlib

    from routesearch import __version__
    from routesearch.cli.parser import Parser

    parser = Parser(
        prog="routesearch",
        description="Shortest smooth routes through sets of orientations on SO(3): the five "
        "polytopes, built-in grids (--grid) or your own (--quaternions, --matrices, --euler). "
        "Quaternions are scalar-first (w, x, y, z).",
    )
    parser.add_argument("--version", action="version", version=f"routesearch {__version__}")
    parser.add_argument("--debug", action="store_true", help="show tracebacks on errors")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=Parser)
    sub.required = True
    for name in SUBCOMMANDS:
        importlib.import_module(f"routesearch.cli.{name}").register(sub)
    for subparser in sub.choices.values():
        # Accepted after the subcommand too; SUPPRESS keeps a --debug given before it.
        subparser.add_argument(
            "--debug", action="store_true", default=argparse.SUPPRESS, help="show tracebacks"
        )
    return parser


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``routesearch`` command; returns the exit status
    (:data:`routesearch.cli.guard.EXIT`).

    The one top-level guard (:func:`routesearch.cli.guard.run_guarded`): whatever happens
    below, the command ends with one line on stderr and a documented exit status, never a
    traceback (``--debug`` shows it) and never status 1 for a crash (1 is the verdict
    "invalid" of ``validate`` and ``table1 --verify``). This module imports nothing that takes
    time, so that even a Ctrl-C while the guard itself is being imported ends in one line.
    """
    called = time.perf_counter()
    try:
        from routesearch.cli.guard import run_guarded
    except KeyboardInterrupt:
        sys.stderr.write("routesearch: interrupted (SIGINT) while starting; nothing was done\n")
        return 130
    rc = run_guarded(argv, called, build_parser)
    if argv is None:
        leave(rc)
    return rc


def leave(rc: int) -> None:
    """End a command-line process now, with status ``rc``, its output flushed and its unfinished
    temporary files removed, but without the interpreter's teardown: collecting every object
    of a large solve took 0.4-0.6 s after the result was printed (2,000 orientations under
    432), which a ``--time-limit`` counted from the process's start would not cover."""
    import contextlib
    import os

    from routesearch.io.outputs import remove_live_temporaries

    remove_live_temporaries()
    for stream in (sys.stdout, sys.stderr):
        with contextlib.suppress(OSError, ValueError, AttributeError):  # closed, or None
            stream.flush()
    os._exit(rc)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
