"""The option groups and option types the subcommands share.

The orientation set (``--polytope``, ``--grid`` or your own file), the metric and the route's
ends; integer, seed, worker, resolution and limit types with one-line errors.
"""

from __future__ import annotations

import argparse

from routesearch.core.metrics import METRICS
from routesearch.core.polytopes import POLYTOPES, polytope_name
from routesearch.errors import InvalidInputError, RouteSearchError

__all__ = [
    "MAX_COUNT",
    "MAX_DPI",
    "MAX_SEED",
    "MAX_WORKERS",
    "add_metric",
    "add_orientation_files",
    "add_polytope",
    "add_route_options",
    "add_source",
    "add_variant_options",
    "confidence_level",
    "dpi_arg",
    "limit_arg",
    "nonneg_int",
    "polytope_arg",
    "positive_int",
    "seed_arg",
    "workers_arg",
]


def polytope_arg(value: str) -> str:
    try:
        return polytope_name(value)
    except RouteSearchError as exc:
        raise argparse.ArgumentTypeError(exc.message) from None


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


def add_variant_options(p: argparse.ArgumentParser) -> None:
    """The route options of enumerate and estimate (closed tours listed from --start)."""
    add_route_options(p, closed_help="closed tours (listed from --start, default 1)")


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
        from routesearch.motion.limits import check_limit

        value: float | str
        try:
            value = float(text)
        except ValueError:
            value = text
        try:
            return check_limit(value, name)
        except InvalidInputError as exc:
            raise argparse.ArgumentTypeError(exc.message) from None

    parse.__name__ = name
    return parse
