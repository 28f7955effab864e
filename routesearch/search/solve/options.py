"""Input checks shared by the solvers: time limit, workers, ``max_step``, the first route.

Errors carry the parameter at fault (``err.param``); the CLI names its flag from that.

Examples
--------
>>> check_solve_options(30, 1)
(30.0, 1)
>>> check_max_step(None) is None, check_max_step("0.5")
(True, 0.5)
>>> check_first_route("local-search")
'local-search'
"""

from __future__ import annotations

import math

import numpy as np

from routesearch.core.angles import significant
from routesearch.errors import InvalidInputError, shown

__all__ = [
    "FIRST_ROUTES",
    "MAX_STEP_TOL",
    "check_first_route",
    "check_max_step",
    "check_solve_options",
    "step_text",
]

#: Distances within this of ``max_step`` count as at most ``max_step`` (float noise).
MAX_STEP_TOL = 1e-9

#: ``first_route=`` values of the exact solver: LKH-3 where the optional ``elkai`` is installed
#: and the set fits it, else the built-in local search (``auto``); LKH-3 or a refusal
#: (``lkh``); the built-in iterated 2-opt/3-opt/Or-opt alone (``local-search``).
FIRST_ROUTES = ("auto", "lkh", "local-search")


def check_solve_options(time_limit, workers) -> tuple[float, int]:
    """``(time_limit, workers)`` as a positive finite float and a positive int, else refused."""
    try:
        tl = float(time_limit)
    except (TypeError, ValueError):
        raise InvalidInputError(
            f"{shown(time_limit)} is not a number of seconds", param="time_limit"
        ) from None
    if not math.isfinite(tl) or tl <= 0:
        raise InvalidInputError(
            f"must be a positive number of seconds, got {shown(tl)}", param="time_limit"
        )
    if isinstance(workers, bool) or not isinstance(workers, (int, np.integer)) or workers < 1:
        raise InvalidInputError(
            f"must be a positive integer, got {shown(workers)}", param="workers"
        )
    return tl, int(workers)


def check_max_step(max_step) -> float | None:
    """``max_step`` as a float angle in radians (None stays None); NaN and non-numbers refused."""
    if max_step is None:
        return None
    try:
        value = float(max_step)
    except (TypeError, ValueError):
        raise InvalidInputError(
            f"{shown(max_step)} is not an angle in radians", param="max_step"
        ) from None
    if math.isnan(value):
        raise InvalidInputError("is NaN; give an angle in radians", param="max_step")
    return value


def step_text(arc: float) -> str:
    """A step's S³ arc for a message, with the rotation angle it is half of (the unit
    ``--max-step 25deg`` is given in).

    Examples
    --------
    >>> step_text(math.radians(12.5))
    '0.218166 rad (S³ arc, a 25.00° rotation)'
    """
    return (
        f"{significant(arc, 6)} rad (S³ arc, a {significant(math.degrees(2 * arc), 2)}° rotation)"
    )


def check_first_route(first_route, n: int | None = None) -> str:
    """``first_route`` if it is one of :data:`FIRST_ROUTES`, else refused; ``"lkh"`` is refused
    too when ``elkai`` (LKH-3) cannot be imported, saying how to get it, and for a set of ``n``
    orientations too large for the full matrix LKH-3 reads."""
    if not isinstance(first_route, str) or first_route not in FIRST_ROUTES:
        raise InvalidInputError(
            f"{shown(first_route)} is not known; accepted: {', '.join(FIRST_ROUTES)}",
            param="first_route",
        )
    if first_route != "lkh":
        return first_route
    from routesearch.search.solve.exact.primal import LKH_MAX, lkh_available

    if not lkh_available():
        raise InvalidInputError(
            "'lkh' needs LKH-3 from the optional package elkai, which is not installed: "
            "pip install elkai, or choose auto or local-search",
            param="first_route",
        )
    if n is not None and n + 1 > LKH_MAX:
        raise InvalidInputError(
            f"'lkh' takes at most {LKH_MAX - 1:,} orientations (LKH-3 reads a full matrix), "
            f"got {n:,}; choose auto or local-search",
            param="first_route",
        )
    return first_route
