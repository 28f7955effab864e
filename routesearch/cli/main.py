"""Command line: a thin layer over the Python API, one module per subcommand.

Each subcommand module has ``register(sub)`` (its options) and ``run(args)`` (the work, printing
what the library's results say). :func:`main` is the one top-level guard: every failure becomes
one line on stderr and an exit status of :data:`~routesearch.cli.guard.EXIT` (bad input 2,
internal error 3, operating-system error 4, interrupted 130/143); ``--debug`` shows the
traceback instead.
"""

from __future__ import annotations

import argparse
import contextlib
import signal
import sys
import time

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
from routesearch.cli.guard import EXIT, describe_failure, prepare_streams, silence_stdout
from routesearch.cli.output import NOTES, process_age
from routesearch.cli.parser import Parser, error_line
from routesearch.errors import RouteSearchError
from routesearch.io.outputs import terminate_as_exception

__all__ = ["EXIT", "SUBCOMMANDS", "build_parser", "main"]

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
        description="Shortest smooth routes through sets of orientations on SO(3): the five "
        "polytopes, built-in grids (--grid) or your own (--quaternions, --matrices, --euler). "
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
    """Entry point of the ``routesearch`` command; returns the exit status (see :data:`EXIT`).

    The one top-level guard: whatever happens below, the command ends with one line on stderr
    and a documented exit status, never a traceback (``--debug`` shows it) and never status 1
    for a crash (1 is the verdict "invalid" of ``validate`` and ``table1 --verify``).
    """
    called = time.perf_counter()
    problem = prepare_streams()
    if problem:
        sys.stderr.write(f"routesearch: error: {problem}\n")
        return EXIT["os"]
    previous = terminate_as_exception()
    debug = "--debug" in (sys.argv[1:] if argv is None else argv)
    NOTES.clear()
    try:
        # when the user's clock started: the process's start for a real command line (so
        # --time-limit covers start-up and imports), this call's start when called in-process
        args = build_parser().parse_args(argv)
        args.started = called - (process_age() if argv is None else 0.0)
        rc = int(args.func(args) or 0)
        if rc in (0, 1):  # done (1: a verdict); an interrupted run said its one line already
            sys.stderr.write("".join(f"{line}\n" for line in NOTES))
        sys.stdout.flush()
        return rc
    except SystemExit:  # argparse: usage errors (2, one line) and --help/--version (0)
        raise
    except BaseException as exc:
        if debug and not isinstance(exc, BrokenPipeError):
            raise
        status, message = describe_failure(exc)
        if isinstance(exc, RouteSearchError):
            message = "error: " + error_line(exc)
        if not isinstance(exc, OSError):
            with contextlib.suppress(BaseException):
                sys.stdout.flush()  # what was printed before an interrupt still goes out
        if argv is None:  # the program itself (not a call from Python): nothing may fail at exit
            silence_stdout()
        if message:  # a broken pipe (the reader stopped early) has none
            sys.stderr.write(f"routesearch: {message}\n")
        return status
    finally:
        if previous is not None:
            signal.signal(signal.SIGTERM, previous)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
