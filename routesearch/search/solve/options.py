"""Input checks shared by the solvers: time limit, workers, ``max_step``, built-in polytopes.

Library errors name the parameter (``time_limit=``, ``max_step=``); the CLI maps them to its
flags.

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

from routesearch.core.orientations import OrientationSet, orientation_set
from routesearch.core.polytopes import POLYTOPES
from routesearch.errors import InvalidInputError

__all__ = ["MAX_STEP_TOL", "builtin_polytope", "check_max_step", "check_solve_options"]

#: Distances within this of ``max_step`` count as at most ``max_step`` (float noise).
MAX_STEP_TOL = 1e-9


def builtin_polytope(oset: OrientationSet) -> str | None:
    """The polytope name if ``oset`` is exactly a built-in set (not a file named like one)."""
    if oset.name not in POLYTOPES:
        return None
    ref = orientation_set(oset.name).quaternions
    same = ref.shape == oset.quaternions.shape and np.allclose(ref, oset.quaternions, atol=1e-12)
    return oset.name if same else None


def check_solve_options(time_limit, workers) -> tuple[float, int]:
    """``(time_limit, workers)`` as a positive finite float and a positive int, else refused."""
    try:
        tl = float(time_limit)
    except (TypeError, ValueError):
        raise InvalidInputError(f"time_limit {time_limit!r} is not a number of seconds") from None
    if not math.isfinite(tl) or tl <= 0:
        raise InvalidInputError(f"time_limit must be a positive number of seconds, got {tl!r}")
    if isinstance(workers, bool) or not isinstance(workers, (int, np.integer)) or workers < 1:
        raise InvalidInputError(f"workers must be a positive integer, got {workers!r}")
    return tl, int(workers)


def check_max_step(max_step) -> float | None:
    """``max_step`` as a float angle in radians (None stays None); NaN and non-numbers refused."""
    if max_step is None:
        return None
    try:
        value = float(max_step)
    except (TypeError, ValueError):
        raise InvalidInputError(f"max_step {max_step!r} is not an angle in radians") from None
    if math.isnan(value):
        raise InvalidInputError("max_step is NaN; give an angle in radians")
    return value
