"""The paper's quintic time law f(s) = 6s⁵ - 15s⁴ + 10s³ and its peaks.

f(0) = 0, f(1) = 1 and f', f'' vanish at both ends, so a step timed by it starts and ends at
rest with zero acceleration. Peaks on [0, 1] (derived here, checked numerically in the tests):

* f'(s) = 30 s²(1 - s)² is largest at s = 1/2: f'(1/2) = 30/16 = **15/8**;
* f''(s) = 60 s(1 - s)(1 - 2s) has f‴(s) = 60(1 - 6s + 6s²) = 0 at s = (3 ∓ √3)/6, where
  s(1 - s) = 1/6 and |1 - 2s| = 1/√3, so |f''| peaks at 60 · (1/6) · (1/√3) = **10/√3**.
"""

from __future__ import annotations

import math

import numpy as np

from routesearch.errors import InvalidInputError, shown

__all__ = ["QUINTIC_PEAK_ACCELERATION", "QUINTIC_PEAK_RATE", "time_law"]

#: max f'(s) of the quintic law on [0, 1] (at s = 1/2).
QUINTIC_PEAK_RATE = 15.0 / 8.0
#: max |f''(s)| of the quintic law on [0, 1] (at s = (3 ∓ √3)/6).
QUINTIC_PEAK_ACCELERATION = 10.0 / math.sqrt(3.0)


def time_law(s, derivative: int = 0) -> np.ndarray:
    """The paper's time law f(s) = 6s⁵ - 15s⁴ + 10s³ on s ∈ [0, 1], or a derivative (1 to 3).

    f(0) = 0, f(1) = 1 and f', f'' vanish at both ends: f'(s) = 30 s²(1 - s)²,
    f''(s) = 60 s (1 - s)(1 - 2s), f'''(s) = 60 (1 - 6s + 6s²).

    Examples
    --------
    >>> [float(time_law(s)) for s in (0.0, 0.5, 1.0)]
    [0.0, 0.5, 1.0]
    >>> float(time_law(0.5, derivative=1))
    1.875
    """
    s = np.asarray(s, dtype=np.float64)
    if derivative == 0:
        return s * s * s * (10.0 + s * (-15.0 + 6.0 * s))
    if derivative == 1:
        u = s * (1.0 - s)
        return 30.0 * u * u
    if derivative == 2:
        return 60.0 * s * (1.0 - s) * (1.0 - 2.0 * s)
    if derivative == 3:
        return 60.0 * (1.0 - 6.0 * s * (1.0 - s))
    raise InvalidInputError(f"must be 0, 1, 2 or 3, got {shown(derivative)}", param="derivative")
