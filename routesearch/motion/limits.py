"""Speed and acceleration limits, and the rest-to-rest quintic law's minimum step times under them.

The paper's law moves each step along a great arc with the body's rotation angle
φ(t) = θ f(t / T) (:mod:`routesearch.motion.timelaw`), where θ is the step's rotation angle on
SO(3) (twice its S³ arc) and T the step's duration. On a great arc the angular velocity keeps its
axis, so |ω| = θ f'(s) / T and |α| = θ |f''(s)| / T², with peaks 15/8 · θ/T and 10/√3 · θ/T².
Hence a step obeys |ω| <= ω_max and |α| <= α_max exactly when
T >= max(15θ / (8 ω_max), sqrt(10θ / (√3 α_max))): :func:`quintic_step_times`.
"""

from __future__ import annotations

import math

import numpy as np

from routesearch.errors import InvalidInputError
from routesearch.motion.timelaw import QUINTIC_PEAK_ACCELERATION, QUINTIC_PEAK_RATE

__all__ = ["MAX_LIMIT", "check_limit", "quintic_step_times"]

#: Largest accepted limit; above this a rate or acceleration is a units mistake.
MAX_LIMIT = 1e12


def check_limit(value, name: str) -> float:
    """A positive finite limit as a float, or :class:`InvalidInputError` naming ``name``.

    Examples
    --------
    >>> check_limit(2, "omega_max")
    2.0
    """
    if isinstance(value, bool):
        raise InvalidInputError(f"must be a positive finite number, got {value!r}", param=name)
    try:
        x = float(value)
    except (TypeError, ValueError):
        shown = value if isinstance(value, str) else type(value).__name__
        raise InvalidInputError(
            f"must be a positive finite number, got {shown!r}", param=name
        ) from None
    if not math.isfinite(x) or x <= 0 or x > MAX_LIMIT:
        raise InvalidInputError(
            f"must be a positive finite number (at most {MAX_LIMIT:g}), got {x:g}", param=name
        )
    return x


def quintic_step_times(rotation_angles, omega_max: float, alpha_max: float) -> np.ndarray:
    """Shortest duration of each rest-to-rest quintic step under |ω| <= ω_max, |α| <= α_max.

    Parameters
    ----------
    rotation_angles : array_like, shape (n,)
        SO(3) rotation angle θ of each step (radians, twice the S³ arc).
    omega_max, alpha_max : float
        Limits in rad/s and rad/s².

    Returns
    -------
    ndarray, shape (n,)
        max(15θ/(8 ω_max), sqrt(10θ/(√3 α_max))) in seconds.

    Examples
    --------
    >>> float(quintic_step_times([2 * np.pi / 3], 1.0, 10.0)[0])  # ω-limited: 15/8 · 2π/3
    3.926990816987241
    """
    w = check_limit(omega_max, "omega_max")
    a = check_limit(alpha_max, "alpha_max")
    theta = np.asarray(rotation_angles, dtype=np.float64)
    if theta.ndim != 1 or not np.all(np.isfinite(theta)) or np.any(theta < 0):
        raise InvalidInputError("rotation_angles must be a 1-d array of finite angles >= 0")
    return np.maximum(QUINTIC_PEAK_RATE * theta / w, np.sqrt(QUINTIC_PEAK_ACCELERATION * theta / a))
