"""What the subcommands share: the argument parser class, option groups, output helpers."""

from __future__ import annotations

import argparse
import json
import math
import re
import sys

from routesearch.core.metrics import METRICS
from routesearch.core.polytopes import POLYTOPES, polytope_name
from routesearch.errors import InvalidInputError, RouteSearchError

__all__ = [
    "FLAGS",
    "Parser",
    "in_flags",
    "add_metric",
    "add_orientation_files",
    "add_polytope",
    "add_route_options",
    "add_source",
    "add_variant_options",
    "confidence_level",
    "dpi_arg",
    "describe_variant",
    "limit_arg",
    "NOTES",
    "note",
    "nonneg_int",
    "orientation_file_given",
    "orientation_source",
    "polytope_arg",
    "positive_int",
    "seed_arg",
    "workers_arg",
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


def add_orientation_files(p: argparse.ArgumentParser) -> None:
    """Your own orientations in the forms users hold them (issue 12 item 3)."""
    g = p.add_argument_group("your own orientations (instead of --polytope)")
    g.add_argument(
        "--quaternions",
        "-q",
        metavar="FILE",
        help="unit quaternions: .csv with columns named w,x,y,z or x,y,z,w (any order; "
        "q_w,q_x,q_y,q_z; other columns ignored) or headerless w,x,y,z; .npy (n, 4); .json",
    )
    g.add_argument(
        "--matrices",
        metavar="FILE",
        help="rotation matrices: .npy (n, 3, 3) or (n, 9), or .csv of 9 row-major columns",
    )
    g.add_argument(
        "--euler",
        nargs=2,
        metavar=("SEQ", "FILE"),
        help="Euler angles, scipy sequence SEQ (ZYZ intrinsic, xyz extrinsic, ...): .csv or .npy",
    )
    g.add_argument("--scalar-last", action="store_true", help="headerless quaternions are x,y,z,w")
    g.add_argument("--degrees", action="store_true", help="--euler angles are in degrees")
    g.add_argument(
        "--normalize",
        action="store_true",
        help="accept quaternions off unit norm by more than 1e-6 (or matrices off orthonormal) "
        "and normalise them, reporting the worst deviation",
    )


def add_source(p: argparse.ArgumentParser, *, default: str | None = "24-cell") -> None:
    """--polytope NAME, --grid SPEC, or your own orientations (--quaternions, --matrices,
    --euler)."""
    add_polytope(p, default=None)
    p.set_defaults(default_polytope=default)
    p.add_argument(
        "--grid",
        metavar="SPEC",
        help="a built-in orientation set instead of a polytope: hopf:R (Yershova et al.'s "
        "Hopf-fibration grid, 72*8^R orientations), random:N:SEED (Haar-random) or group:T|O|I",
    )
    add_orientation_files(p)


def add_route_options(p: argparse.ArgumentParser, *, closed_help: str) -> None:
    """The orientation set, the metric and the route variant: --start, --end, --closed."""
    add_source(p)
    add_metric(p)
    p.add_argument("--start", metavar="LABEL", help="first orientation (1-based label)")
    p.add_argument("--end", metavar="LABEL", help="last orientation (open routes only)")
    p.add_argument("--closed", action="store_true", help=closed_help)


def _orientation_file(args) -> tuple[str, str | None, str] | None:
    """(form, Euler sequence, path) of the orientation file option given, if any."""
    given = [
        (form, value)
        for form, value in (
            ("quaternions", getattr(args, "quaternions", None)),
            ("matrices", getattr(args, "matrices", None)),
            ("euler", getattr(args, "euler", None)),
        )
        if value is not None
    ]
    if len(given) > 1:
        raise InvalidInputError("give one of --quaternions, --matrices and --euler, not several")
    if not given:
        for flag in ("scalar_last", "degrees", "normalize"):
            if getattr(args, flag, False):
                raise InvalidInputError(
                    f"--{flag.replace('_', '-')} applies to an orientation file "
                    "(--quaternions, --matrices or --euler); none was given"
                )
        return None
    form, value = given[0]
    seq, path = (value[0], value[1]) if form == "euler" else (None, value)
    wrong = {"scalar_last": form != "quaternions", "degrees": form != "euler"}
    wrong["normalize"] = form == "euler"
    for flag, bad in wrong.items():
        if bad and getattr(args, flag, False):
            raise InvalidInputError(f"--{flag.replace('_', '-')} does not apply to --{form}")
    return form, seq, path


#: Notes for stderr (``--normalize``'s worst deviation, long-way steps), printed by ``main``
#: once the command has done its work: a failure after them prints its one line only.
NOTES: list[str] = []


def note(text: str) -> None:
    """Say ``text`` on stderr when the command succeeds (see :data:`NOTES`)."""
    NOTES.append(text)


def orientation_source(args):
    """The OrientationSet of the orientation file given, else of --polytope (or its default)."""
    from routesearch.core.orientations import orientation_set

    chosen = _orientation_file(args)
    grid = getattr(args, "grid", None)
    if grid is not None:
        if chosen is not None or getattr(args, "polytope", None):
            raise InvalidInputError(
                "--grid and --polytope or an orientation file both given; choose one"
            )
        from routesearch.core.grids import grid_set

        try:
            return grid_set(grid)
        except InvalidInputError as exc:
            if repr(grid) in str(exc):  # the message names the spec already
                raise
            raise InvalidInputError(f"--grid {grid}: {exc}") from exc
    if chosen is None:
        name = getattr(args, "polytope", None) or getattr(args, "default_polytope", "24-cell")
        return orientation_set(name)
    if getattr(args, "polytope", None):
        raise InvalidInputError(
            "--polytope and an orientation file both given; choose one (the file's orientations "
            "replace the polytope)"
        )
    from routesearch.io.orientation_files import load_orientation_set

    form, seq, path = chosen
    s = load_orientation_set(
        path,
        form=form,
        seq=seq,
        degrees=args.degrees,
        scalar_last=args.scalar_last,
        normalize=args.normalize,
    )
    if args.normalize:
        note(f"routesearch: note: {s.source}")
    return s


def orientation_file_given(args) -> str | None:
    """The path of the orientation file option given (for messages), else None."""
    chosen = _orientation_file(args)
    return None if chosen is None else chosen[2]


def _strict_json(obj):
    """``obj`` with NaN and infinities as null: they are not JSON (RFC 8259), jq refuses them."""
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if isinstance(obj, dict):
        return {k: _strict_json(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_strict_json(v) for v in obj]
    return obj


#: Seconds of a ``--time-limit`` kept back for printing the result and leaving the process (the
#: interpreter's teardown alone took 0.2 s after a 2,000-orientation solve).
EXIT_RESERVE = 0.3


def time_left(args, limit: float) -> float:
    """What is left of ``limit`` seconds counted from ``args.started`` (the process's start,
    set by :func:`routesearch.cli.main.main`), less :data:`EXIT_RESERVE`; at least a sliver."""
    import time

    started = getattr(args, "started", None)
    spent = 0.0 if started is None else time.perf_counter() - started
    return max(limit - spent - EXIT_RESERVE, min(limit, 0.05))


def process_age() -> float:
    """Seconds since this process started (interpreter start-up and imports included), or 0.

    Read from ``/proc`` (Linux, 10 ms resolution); 0 where that is not available. The command
    line counts ``--time-limit`` from here, because that is when the user's clock started.
    """
    import os

    try:
        with open("/proc/self/stat", encoding="ascii") as fh:
            fields = fh.read().rsplit(")", 1)[1].split()
        with open("/proc/uptime", encoding="ascii") as fh:
            uptime = float(fh.read().split()[0])
        return max(uptime - int(fields[19]) / os.sysconf("SC_CLK_TCK"), 0.0)
    except (OSError, ValueError, IndexError, AttributeError):
        return 0.0


def print_json(obj) -> None:
    """``obj`` as strict JSON on stdout (a value that is not a number, NaN or inf, is null).

    Examples
    --------
    >>> print_json({"length": float("nan"), "gap": [0.5, float("inf")]})
    {
      "length": null,
      "gap": [
        0.5,
        null
      ]
    }
    """
    text = json.dumps(_strict_json(obj), indent=2, ensure_ascii=False, allow_nan=False)
    sys.stdout.write(text + "\n")


#: Largest integer any count option accepts (a 64-bit count).
MAX_COUNT = 2**63 - 1
#: Largest random seed (CP-SAT and numpy both take 32-bit seeds).
MAX_SEED = 2**31 - 1
#: Most CP-SAT workers accepted.
MAX_WORKERS = 256


def _bounded_int(text: str, lo: int, hi: int, what: str) -> int:
    try:
        v = int(text) if len(text) <= 30 else None
    except ValueError:
        v = None
    if v is None or not lo <= v <= hi:
        raise argparse.ArgumentTypeError(
            f"{what} must be an integer in {lo}..{hi:,}, got {text[:30]!r}"
        )
    return v


def nonneg_int(text: str) -> int:
    """An integer in 0..2^63-1 (``--limit``)."""
    return _bounded_int(text, 0, MAX_COUNT, "expected a non-negative integer:")


def seed_arg(text: str) -> int:
    """A random seed in 0..2^31-1."""
    return _bounded_int(text, 0, MAX_SEED, "the seed")


def workers_arg(text: str) -> int:
    """A number of solver workers in 1..256."""
    return _bounded_int(text, 1, MAX_WORKERS, "workers")


#: Highest figure resolution accepted: a 13-inch figure at 600 dpi is 7,800 pixels wide and
#: takes about 350 MB to draw (at 1,000 dpi about 800 MB, and 100,000 dpi runs out of memory).
MAX_DPI = 600


def dpi_arg(text: str) -> int:
    """A figure resolution in 1..600 dots per inch."""
    return _bounded_int(text, 1, MAX_DPI, "the resolution (dots per inch)")


def positive_int(text: str) -> int:
    """An integer in 1..2^63-1; integral scientific notation (1e6) is accepted."""
    try:
        v = int(float(text)) if "e" in text.lower() else int(text[:40])
        if "e" in text.lower() and float(text) != v:
            v = 0
    except (ValueError, OverflowError):
        v = 0
    if not 1 <= v <= MAX_COUNT or len(text) > 40:
        raise argparse.ArgumentTypeError(
            f"expected a positive integer (at most {MAX_COUNT:,}), got {text[:40]!r}"
        )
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
        except InvalidInputError as exc:  # argparse names the flag itself
            raise argparse.ArgumentTypeError(exc.message) from None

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
    "normalize=True": "--normalize",
    "scalar_last=True": "--scalar-last",
    "closed=True": "--closed",
    "start=": "--start",
    "end=": "--end",
    "limit=": "--limit",
    "unique=": "--unique",
    "time_limit=": "--time-limit",
    "scheduler=": "--scheduler",
    "count them with count_optimal_routes()": "use --count-only",
}

#: ``name=`` or ``name='value'`` of a parameter in :data:`FLAGS`, not inside a longer name.
_PARAMETER = re.compile(
    r"(?<![\w-])("
    + "|".join(re.escape(k[:-1]) for k in FLAGS if k.endswith("="))
    + r")=(?:'([^']*)'|\"([^\"]*)\"|([^\s'\",;)]+))?"
)


#: Parameters that open a library message (``time_limit must be ...``) and their flags.
LEADING_FLAGS = {
    name: "--" + name.replace("_", "-")
    # not time_limit yet: tests/test_solve.py (issue 12's) matches "time_limit must be"
    for name in (
        "max_step",
        "gap",
        "beta",
        "samples",
        "population",
        "duration",
        "omega_max",
        "alpha_max",
        "speed",
    )
}
_LEADING = re.compile(r"^(" + "|".join(LEADING_FLAGS) + r")(?= must | [-+.\d])")


def _flag(match: re.Match) -> str:
    value = next((g for g in match.groups()[1:] if g is not None), None)
    flag = FLAGS[match.group(1) + "="]
    return flag if value is None else f"{flag} {value}"


def in_flags(message: str) -> str:
    """``message`` with library parameter names replaced by the CLI's flags.

    A parameter with a value (``unique='symmetry'``) becomes the flag and the value as typed on
    the command line (``--unique symmetry``).

    Examples
    --------
    >>> in_flags("give start= only, not end=, with closed=True")
    'give --start only, not --end, with --closed'
    >>> in_flags("use jsonl or csv with unique='symmetry'; append= stays")
    'use jsonl or csv with --unique symmetry; append= stays'
    >>> in_flags("duration must be a positive finite number of seconds, got nan")
    '--duration must be a positive finite number of seconds, got nan'
    """
    for word, flag in FLAGS.items():
        if not word.endswith("="):
            message = message.replace(word, flag)
    message = _LEADING.sub(lambda m: LEADING_FLAGS[m.group(1)], message)
    return _PARAMETER.sub(_flag, message)
