"""What the subcommands share: the argument parser class, option groups, output helpers."""

from __future__ import annotations

import argparse
import json
import sys

from routesearch.core.metrics import METRICS
from routesearch.core.polytopes import POLYTOPES, polytope_name
from routesearch.errors import RouteSearchError

__all__ = [
    "FLAGS",
    "Parser",
    "in_flags",
    "add_metric",
    "add_polytope",
    "add_route_options",
    "add_source",
    "add_variant_options",
    "confidence_level",
    "describe_variant",
    "limit_arg",
    "nonneg_int",
    "orientation_source",
    "polytope_arg",
    "positive_int",
    "print_json",
    "route_variant",
]


class Parser(argparse.ArgumentParser):
    """argparse with one-line errors (exit status 2) instead of usage dumps."""

    def error(self, message: str):  # noqa: D401 - argparse API
        self.exit(2, f"{self.prog}: error: {message} (see --help)\n")


def polytope_arg(value: str) -> str:
    try:
        return polytope_name(value)
    except RouteSearchError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def add_polytope(p: argparse.ArgumentParser, *, default: str | None = "24-cell") -> None:
    p.add_argument(
        "--polytope",
        "-p",
        type=polytope_arg,
        default=default,
        metavar="NAME",
        help=f"one of {', '.join(POLYTOPES)} (default: {default})",
    )


def add_metric(p: argparse.ArgumentParser, default: str = "quotient") -> None:
    p.add_argument(
        "--metric",
        "-m",
        choices=METRICS,
        default=default,
        help="quotient: arccos|q_i.q_j| (true distance between orientations); "
        f"paper: arccos(q_i.q_j) on the representatives, as in Table 1 (default: {default})",
    )


def add_source(p: argparse.ArgumentParser, *, default: str | None = "24-cell") -> None:
    """--polytope NAME, or --quaternions FILE for a user's own orientation set."""
    add_polytope(p, default=default)
    p.add_argument(
        "--quaternions",
        "-q",
        metavar="FILE",
        help="your own orientations instead of a polytope: .csv (w,x,y,z), .npy (n, 4) or .json",
    )


def add_route_options(p: argparse.ArgumentParser, *, closed_help: str) -> None:
    """The orientation set, the metric and the route variant: --start, --end, --closed."""
    add_source(p)
    add_metric(p)
    p.add_argument("--start", metavar="LABEL", help="first orientation (1-based label)")
    p.add_argument("--end", metavar="LABEL", help="last orientation (open routes only)")
    p.add_argument("--closed", action="store_true", help=closed_help)


def orientation_source(args):
    """The OrientationSet chosen by --quaternions FILE, else by --polytope."""
    from routesearch.core.orientations import orientation_set

    if getattr(args, "quaternions", None):
        from routesearch.io.orientation_files import load_orientation_set

        return load_orientation_set(args.quaternions)
    return orientation_set(args.polytope)


def print_json(obj) -> None:
    sys.stdout.write(json.dumps(obj, indent=2, ensure_ascii=False) + "\n")


def nonneg_int(text: str) -> int:
    try:
        v = int(text)
    except ValueError:
        v = -1
    if v < 0:
        raise argparse.ArgumentTypeError(f"expected a non-negative integer, got {text!r}")
    return v


def positive_int(text: str) -> int:
    try:
        v = int(float(text)) if "e" in text.lower() else int(text)
        if "e" in text.lower() and float(text) != v:
            v = 0
    except ValueError:
        v = 0
    if v < 1:
        raise argparse.ArgumentTypeError(f"expected a positive integer, got {text!r}")
    return v


def confidence_level(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        v = float("nan")
    if not 0 < v < 1:
        raise argparse.ArgumentTypeError(f"confidence must be in (0, 1), e.g. 0.95; got {text!r}")
    return v


def limit_arg(name: str):
    """An argparse type for a positive finite limit (``omega_max``, ``alpha_max``, ``speed``)."""

    def parse(text: str) -> float:
        from routesearch.errors import InvalidInputError
        from routesearch.motion.limits import check_limit

        value: float | str
        try:
            value = float(text)
        except ValueError:
            value = text
        try:
            return check_limit(value, name)
        except InvalidInputError as exc:
            raise argparse.ArgumentTypeError(str(exc)) from None

    parse.__name__ = name
    return parse


def route_variant(args) -> dict:
    return {"start": args.start, "end": args.end, "closed": bool(args.closed)}


def describe_variant(kw: dict) -> str:
    if kw["closed"]:
        return f"closed tours from label {kw['start'] or 1}"
    if kw["start"] and kw["end"]:
        return f"from label {kw['start']} to label {kw['end']}"
    if kw["start"]:
        return f"from label {kw['start']}"
    if kw["end"]:
        return f"ending at label {kw['end']}"
    return "free ends"


def add_variant_options(p: argparse.ArgumentParser) -> None:
    """The route options of enumerate and estimate (closed tours listed from --start)."""
    add_route_options(p, closed_help="closed tours (listed from --start, default 1)")


#: Library parameters as the command line spells them: library errors speak of parameters
#: (``start=``, ``force=True``), the CLI's one-line messages of flags.
FLAGS = {
    "force=True": "--force",
    "closed=True": "--closed",
    "start=": "--start",
    "end=": "--end",
    "limit=": "--limit",
    "unique=": "--unique",
    "time_limit=": "--time-limit",
    "scheduler=": "--scheduler",
    "count them with count_optimal_routes()": "use --count-only",
}


def in_flags(message: str) -> str:
    """``message`` with library parameter names replaced by the CLI's flags.

    Examples
    --------
    >>> in_flags("give start= only, not end=, with closed=True")
    'give --start only, not --end, with --closed'
    """
    for word, flag in FLAGS.items():
        message = message.replace(word, flag)
    return message
