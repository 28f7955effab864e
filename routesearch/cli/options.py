"""The option groups and option types the subcommands share.

The orientation set (``--polytope``, ``--grid`` or your own file), the metric and the route's
ends; integer, seed, worker, resolution and limit types with one-line errors.
"""

from __future__ import annotations

import argparse
import math

from routesearch.cli.parser import in_cli_words
from routesearch.core.metrics import METRICS
from routesearch.core.polytopes import POLYTOPES, polytope_name
from routesearch.core.seeds import MAX_SEED, check_seed
from routesearch.errors import InvalidInputError, RouteSearchError

__all__ = [
    "MAX_COUNT",
    "MAX_DPI",
    "MAX_SEED",
    "MAX_WORKERS",
    "add_grid",
    "add_metric",
    "add_orientation_files",
    "add_polytope",
    "add_route_options",
    "add_source",
    "add_symmetry",
    "step_angle_arg",
    "add_variant_options",
    "confidence_level",
    "dpi_arg",
    "limit_arg",
    "nonneg_int",
    "polytope_arg",
    "positive_int",
    "checked_by",
    "seed_arg",
    "workers_arg",
]


def polytope_arg(value: str) -> str:
    try:
        return polytope_name(value)
    except RouteSearchError as exc:
        raise argparse.ArgumentTypeError(in_cli_words(exc.message)) from None


def add_polytope(p: argparse.ArgumentParser, *, default: str | None = "24-cell") -> None:
    p.add_argument(
        "--polytope",
        "-p",
        type=polytope_arg,
        default=default,
        metavar="NAME",
        help=f"one of {', '.join(POLYTOPES)}"
        + (f" (default: {default})" if default else "; or give --grid or a file"),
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
    """Your own orientations in the forms users hold them, and their conventions."""
    g = p.add_argument_group("your own orientations (instead of --polytope)")
    g.add_argument(
        "--quaternions",
        "-q",
        metavar="FILE",
        help="unit quaternions: .csv with named columns (w,x,y,z or x,y,z,w in any order; "
        "q_w,...; qw,...; a,b,c,d as orix and MTEX, with --passive; ROS *.orientation.x|y|z|w "
        "(or rotation., quaternion.); TUM timestamp tx ty tz qx qy qz qw; other columns "
        "ignored) or headerless; .tum; .npy (n, 4); .json",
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
        help="Euler angles, scipy sequence SEQ (ZYZ intrinsic, xyz extrinsic, ...) or bunge "
        "(passive ZXZ in degrees: phi1, Phi, phi2): .csv (columns by position, or named "
        "phi1,Phi,phi2 / alpha,beta,gamma / euler1..3 with others ignored) or .npy",
    )
    g.add_argument(
        "--ebsd",
        metavar="FILE",
        help="an EBSD map (.ang, .ctf) read through orix ([texture] extra); its phase's point "
        "group becomes the default --symmetry",
    )
    g.add_argument(
        "--select",
        metavar="SPEC",
        help="pixels of an --ebsd map to keep: phase:NAME|ID, every:K, first:N, random:N:SEED "
        "(comma-separated, in order); not-indexed pixels are always dropped",
    )
    g.add_argument("--scalar-first", action="store_true", help="headerless quaternions are w,x,y,z")
    g.add_argument(
        "--scalar-last",
        action="store_true",
        help="headerless quaternions are x,y,z,w (scipy's as_quat() order)",
    )
    g.add_argument("--degrees", action="store_true", help="--euler angles are in degrees")
    g.add_argument(
        "--passive",
        action="store_true",
        help="the file's rotations map world (sample) to body (crystal) coordinates, as orix, "
        "MTEX and Bunge angles do (inverted on reading; outputs are written passive too)",
    )
    g.add_argument(
        "--normalize",
        action="store_true",
        help="accept quaternions off unit norm by more than 1e-6 (or matrices off orthonormal) "
        "and normalise them, reporting the worst deviation",
    )


#: Units a rotation angle may carry on the command line, and their size in radians.
ANGLE_UNITS = {"deg": math.pi / 180.0, "°": math.pi / 180.0, "rad": 1.0}


def step_angle_arg(text: str) -> float:
    """A step bound as an S³ arc (``π/3``, ``0.5``) or, with a unit, as the rotation angle the
    body makes (``25deg``, ``25°``, ``0.4rad``; the arc is half of it). Returns the arc; a bare
    number is said to be an arc in a note.

    Examples
    --------
    >>> round(step_angle_arg("25deg"), 6), round(step_angle_arg("π/3"), 6)
    (0.218166, 1.047198)
    >>> step_angle_arg("0.4rad")
    0.2
    """
    from routesearch.core.angles import parse_angle_symbol

    raw = str(text).strip()
    unit = next((u for u in ANGLE_UNITS if raw.lower().endswith(u)), None)
    try:
        if unit is not None:
            value = float(raw[: -len(unit)].strip())
            arc = value * ANGLE_UNITS[unit] / 2.0
        else:
            arc = parse_angle_symbol(raw)
    except (ValueError, RouteSearchError):
        arc = float("nan")
    if not (math.isfinite(arc) and 0 < arc <= math.pi):
        raise argparse.ArgumentTypeError(
            f"cannot read angle {raw[:30]!r}; expected a positive step bound: an S³ arc such as "
            "π/3 or 0.5, or a rotation angle with its unit such as 25deg, 25° or 0.4rad (at most "
            "360°)"
        )
    if unit is None:  # 0.5 and 0.5rad differ by a factor two: say which a bare number is
        from routesearch.cli.output import note

        note(
            f"routesearch: note: --max-step {raw[:30]} is an S³ arc (half the rotation angle): "
            f"steps of at most a {math.degrees(2 * arc):.2f}° rotation; give a unit (25deg, "
            "0.4rad) for a rotation angle"
        )
    return float(arc)


def add_symmetry(p: argparse.ArgumentParser) -> None:
    """--symmetry GROUP and --symmetry-side body|world."""
    p.add_argument(
        "--symmetry",
        metavar="GROUP",
        help="a point group under which equivalent orientations are one: 1, 2, 222, 4, 422, 3, "
        "32, 6, 622, 23, 432, 532 or their Schoenflies names (C1 ... O, I), or a Laue or full "
        "point group (m-3m, 6/mmm, ...: its rotations); distances become misorientations",
    )
    p.add_argument(
        "--symmetry-side",
        choices=("body", "world"),
        default=None,
        help="body: a symmetry of the body or crystal (equivalents q g); world: of the "
        "surroundings (g q) (default: body; with --symmetry, or a route file's or EBSD phase's "
        "group)",
    )


def add_source(p: argparse.ArgumentParser, *, default: str | None = "24-cell") -> None:
    """--polytope NAME, --grid SPEC, or your own orientations (--quaternions, --matrices,
    --euler)."""
    add_polytope(p, default=None)
    p.set_defaults(default_polytope=default)
    add_grid(p)
    add_orientation_files(p)
    add_symmetry(p)


def add_grid(p: argparse.ArgumentParser) -> None:
    """--grid SPEC: a built-in grid (core.grids)."""
    p.add_argument(
        "--grid",
        metavar="SPEC",
        help="a built-in orientation set instead of a polytope: hopf:R (Yershova et al.'s "
        "Hopf-fibration grid, 72*8^R orientations), random:N:SEED (Haar-random) or group:T|O|I",
    )


def add_route_options(p: argparse.ArgumentParser, *, closed_help: str) -> None:
    """The orientation set, the metric and the route variant: --start, --end, --closed."""
    add_source(p)
    add_metric(p)
    p.add_argument("--start", metavar="LABEL", help="first orientation (1-based label)")
    p.add_argument("--end", metavar="LABEL", help="last orientation (open routes only)")
    p.add_argument("--closed", action="store_true", help=closed_help)


def add_variant_options(p: argparse.ArgumentParser) -> None:
    """The route options of enumerate and estimate (closed tours listed from --start)."""
    add_route_options(p, closed_help="closed tours (listed from --start, default 1)")


#: Largest integer any count option accepts (a 64-bit count).
MAX_COUNT = 2**63 - 1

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


def _number(text: str) -> int | float | str:
    """``text`` as the number it spells (an int if integral), else the text itself, for a
    library check to refuse in its own words."""
    if len(text) > 40:
        return text[:40] + "..."
    for kind in (int, float):
        try:
            return kind(text)
        except ValueError:
            pass
    return text


def checked_by(check, name: str):
    """An argparse type that parses a number and leaves its validation to the library's
    ``check`` (one check per option: the CLI says what the library says)."""

    def parse(text: str):
        try:
            return check(_number(text))
        except InvalidInputError as exc:
            raise argparse.ArgumentTypeError(in_cli_words(exc.message)) from None

    parse.__name__ = name
    return parse


#: A random seed in 0..2^31-1, checked by :func:`routesearch.core.seeds.check_seed`.
seed_arg = checked_by(check_seed, "seed")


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
    """An argparse type for a positive finite limit (``omega_max``, ``alpha_max``, ``speed``),
    checked by :func:`routesearch.motion.limits.check_limit`."""

    def check(value):
        from routesearch.motion.limits import check_limit

        return check_limit(value, name)

    return checked_by(check, name)
