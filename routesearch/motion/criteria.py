"""The non-stop motion's criteria for ranking routes: peak acceleration at a speed, minimum time.

:func:`motion_criterion` returns an object that :func:`routesearch.search.ranking.rank_routes`
accepts as its ``criterion``: ``values(quaternions, *, shortest, closed)`` maps a (batch, n, 4)
block of routes' quaternions to one value per route, batched through the spline and the
retiming (:mod:`routesearch.motion.nonstop`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from routesearch.errors import InvalidInputError
from routesearch.motion.limits import check_limit
from routesearch.motion.nonstop_planning import check_resolution, nonstop_times
from routesearch.motion.spline_criteria import nonstop_peak_acceleration

__all__ = ["MOTION_CRITERIA", "MotionCriterion", "motion_criterion"]

MOTION_CRITERIA = ("peak-acceleration", "time")
#: Relative tie tolerance: the values come from a grid computation whose rounding differs
#: between symmetric routes by ~1e-13; distinct routes differ by far more (report section).
RELATIVE_TOL = 1e-7


@dataclass(frozen=True)
class MotionCriterion:
    """A ranking criterion computed from the non-stop motion (see :func:`motion_criterion`)."""

    name: str
    unit: str
    parameters: dict = field(default_factory=dict)
    tolerance: float = RELATIVE_TOL
    tolerance_kind: str = "relative"

    def values(self, quaternions, *, shortest: bool, closed: bool = False) -> np.ndarray:
        """One value per route of a (batch, n, 4) block of route quaternions."""
        p = self.parameters
        if self.name == "time":
            return nonstop_times(
                quaternions,
                shortest=shortest,
                closed=closed,
                omega_max=p["omega_max"],
                alpha_max=p["alpha_max"],
                resolution=p["resolution"],
            )
        return nonstop_peak_acceleration(
            quaternions,
            shortest=shortest,
            closed=closed,
            speed=p["speed"],
            resolution=p["resolution"],
        )


def motion_criterion(
    name: str, *, omega_max=None, alpha_max=None, speed=None, resolution: int = 16
) -> MotionCriterion:
    """The criterion ``"time"`` (needs ``omega_max``, ``alpha_max``) or ``"peak-acceleration"``.

    ``time`` is the minimum traversal time (s) of the non-stop motion under |ω| <= omega_max and
    |α| <= alpha_max; ``peak-acceleration`` the peak |α| (rad/s²) of the non-stop path traversed
    at constant angular speed ``speed`` (default ``omega_max``). ``resolution``: grid intervals
    per step (coarse and fast; the time is then slightly longer, still admissible).

    Examples
    --------
    >>> motion_criterion("time", omega_max=1, alpha_max=10).parameters["alpha_max"]
    10.0
    """
    resolution = check_resolution(resolution)
    if name == "time":
        if omega_max is None or alpha_max is None:
            raise InvalidInputError("criterion 'time' needs omega_max and alpha_max")
        params = {
            "omega_max": check_limit(omega_max, "omega_max"),
            "alpha_max": check_limit(alpha_max, "alpha_max"),
            "resolution": int(resolution),
        }
        return MotionCriterion("time", "s", params)
    if name == "peak-acceleration":
        v = speed if speed is not None else omega_max
        if v is None:
            raise InvalidInputError("criterion 'peak-acceleration' needs a speed (or omega_max)")
        params = {"speed": check_limit(v, "speed"), "resolution": int(resolution)}
        return MotionCriterion("peak-acceleration", "rad/s^2", params)
    raise InvalidInputError(
        f"criterion {name!r} is not one of turning, {', '.join(MOTION_CRITERIA)}"
    )
