"""Input checks shared by the solvers: time limit, workers, ``max_step``.

Errors carry the parameter at fault (``err.param``); the CLI names its flag from that.

Examples
--------
>>> check_solve_options(30, 1)
(30.0, 1)
>>> check_max_step(None) is None, check_max_step("0.5")
(True, 0.5)
"""

from __future__ import annotations

import math

import numpy as np

from routesearch.errors import InvalidInputError, shown

__all__ = ["MAX_STEP_TOL", "check_max_step", "check_solve_options"]

#: Distances within this of ``max_step`` count as at most ``max_step`` (float noise).
MAX_STEP_TOL = 1e-9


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
