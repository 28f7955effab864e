"""Validation of a motion's inputs: node quaternions, node times, durations, sample times.

Each function returns the validated value as a float array or float, or raises
:class:`~routesearch.errors.InvalidInputError`.
"""

from __future__ import annotations

import math

import numpy as np

from routesearch.core.quaternions import UNIT_TOL
from routesearch.errors import InvalidInputError

__all__ = [
    "ANTIPODAL_TOL",
    "MAX_DURATION",
    "MIN_STEP",
    "check_duration",
    "check_node_times",
    "check_nodes",
    "check_sample_times",
]

#: Nodes with chord |q_k + q_{k+1}| below this are antipodal: the same rotation reached the long
#: way, through a full turn about an axis the data does not determine.
ANTIPODAL_TOL = 1e-9
#: Longest accepted time span t_n - t_0 in seconds (about 32 years): longer is a units mistake.
MAX_DURATION = 1e9
#: Shortest accepted time between two nodes in seconds; below this the angular rates (~θ/Δt) and
#: accelerations (~θ/Δt²) are physically absurd and approach overflow.
MIN_STEP = 1e-9


def check_nodes(quaternions, name: str = "quaternions") -> np.ndarray:
    try:
        arr = np.array(quaternions, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise InvalidInputError(f"Expected {name} as numbers of shape (n, 4): {exc}") from None
    if arr.ndim != 2 or arr.shape[1] != 4:
        raise InvalidInputError(f"Expected {name} of shape (n, 4), got {arr.shape}")
    if len(arr) < 2:
        raise InvalidInputError(
            f"a motion needs at least two nodes; got {len(arr)} {name[:-1] if len(arr) else name}"
        )
    if not np.all(np.isfinite(arr)):
        bad = int(np.argwhere(~np.isfinite(arr))[0, 0])
        raise InvalidInputError(f"{name}[{bad}] is not finite: {arr[bad].tolist()}")
    with np.errstate(over="ignore"):
        norms = np.linalg.norm(arr, axis=1)
    off = np.abs(norms - 1.0)
    if np.any(~(off <= UNIT_TOL)):
        bad = int(np.argmax(np.where(np.isfinite(off), off, np.inf)))
        raise InvalidInputError(
            f"{name}[{bad}] has norm {norms[bad]:.9g}; unit quaternions (w, x, y, z) are "
            f"required (tolerance {UNIT_TOL:g})"
        )
    return arr / norms[:, None]


def check_duration(duration) -> float:
    try:
        d = float(duration)
    except (TypeError, ValueError):
        raise InvalidInputError(f"duration must be a number of seconds, got {duration!r}") from None
    if not math.isfinite(d) or d <= 0:
        raise InvalidInputError(f"duration must be a positive finite number of seconds, got {d!r}")
    if d > MAX_DURATION:
        raise InvalidInputError(
            f"duration {d:g} s exceeds the accepted maximum {MAX_DURATION:g} s (~32 years)"
        )
    return d


def check_node_times(times, count: int) -> np.ndarray:
    try:
        t = np.array(times, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise InvalidInputError(f"node times must be numbers: {exc}") from None
    if t.ndim != 1 or len(t) != count:
        raise InvalidInputError(f"expected {count} node times (one per node), got shape {t.shape}")
    if not np.all(np.isfinite(t)):
        raise InvalidInputError("node times must be finite numbers of seconds")
    steps = np.diff(t)
    if np.any(steps <= 0):
        k = int(np.argmax(steps <= 0))
        raise InvalidInputError(
            f"node times must be strictly increasing; t[{k}] = {float(t[k])!r} >= t[{k + 1}] = "
            f"{float(t[k + 1])!r}"
        )
    if t[-1] - t[0] > MAX_DURATION:
        raise InvalidInputError(
            f"node times span {t[-1] - t[0]:g} s, more than the accepted {MAX_DURATION:g} s"
        )
    if np.any(steps < MIN_STEP):
        k = int(np.argmin(steps))
        raise InvalidInputError(
            f"node times {k} and {k + 1} are {steps[k]:g} s apart; at least {MIN_STEP:g} s required"
        )
    return t


def check_sample_times(t, t0: float, t1: float) -> np.ndarray:
    try:
        arr = np.asarray(t, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise InvalidInputError(f"sample times must be numbers: {exc}") from None
    if arr.size == 0:
        return arr
    lo, hi = float(np.min(arr)), float(np.max(arr))
    if not (math.isfinite(lo) and math.isfinite(hi)):  # NaN propagates through min/max
        raise InvalidInputError("sample times must be finite (got NaN or inf)")
    if lo < t0 or hi > t1:
        raise InvalidInputError(
            f"sample times must lie in [t_0, t_n] = [{float(t0)!r}, {float(t1)!r}]; got "
            f"[{lo!r}, {hi!r}]"
        )
    return arr
