"""Rest-to-rest time laws of a step, and the node times they give under limits.

Every law moves each step along its great arc (slerp) and stops at every node:

* ``quintic``: the paper's f(s) = 6s⁵ - 15s⁴ + 10s³ (:mod:`routesearch.motion.timelaw`); under
  limits each step takes its shortest quintic time
  (:func:`~routesearch.motion.limits.quintic_step_times`);
* ``trapezoid``: time-optimal under |ω| <= ω_max, |α| <= α_max (acceleration jumps);
* ``scurve``: the seven-phase law, time-optimal under ω_max, α_max and |jerk| <= J.

On a great arc the angular velocity keeps its axis, so |ω|, |α| and |jerk| are the first three
derivatives of the body's rotation angle: the one-dimensional profiles of
:mod:`routesearch.motion.profiles` hold the limits exactly. Given limits and no law, the
time-optimal law is used (``scurve`` with a jerk limit, else ``trapezoid``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from routesearch.errors import InvalidInputError, mention, shown
from routesearch.motion.checks import MAX_DURATION
from routesearch.motion.limits import quintic_step_times
from routesearch.motion.profiles import Limits, Profiles

__all__ = [
    "LAWS",
    "RestTiming",
    "check_total_time",
    "choose_law",
    "limits_from",
    "motion_report",
    "rest_timing",
]

LAWS = ("quintic", "trapezoid", "scurve")


def limits_from(omega_max=None, alpha_max=None, jerk_max=None) -> Limits | None:
    """:class:`Limits` from the three keyword values, None when none is given.

    Examples
    --------
    >>> limits_from() is None, limits_from(1, 2).omega_max
    (True, 1.0)
    """
    if omega_max is None and alpha_max is None and jerk_max is None:
        return None
    if omega_max is None or alpha_max is None:
        missing = "omega_max" if omega_max is None else "alpha_max"
        raise InvalidInputError(
            f"the limits need both {mention('omega_max', None)} and "
            f"{mention('alpha_max', None)} ({mention('jerk_max', None)} is optional)",
            param=missing,
        )
    return Limits(omega_max, alpha_max, jerk_max)


def choose_law(law: str | None, limits: Limits | None) -> str:
    """The law to use: ``law`` checked against the limits, or the time-optimal one.

    Examples
    --------
    >>> choose_law(None, None), choose_law(None, Limits(1, 1)), choose_law(None, Limits(1, 1, 5))
    ('quintic', 'trapezoid', 'scurve')
    """
    if law is None:
        if limits is None:
            return "quintic"
        return "trapezoid" if limits.jerk_max is None else "scurve"
    if law not in LAWS:
        raise InvalidInputError(f"must be one of {', '.join(LAWS)}, got {shown(law)}", param="law")
    if law != "quintic" and limits is None:
        raise InvalidInputError(
            f"the {law} law is defined by its limits: give {mention('omega_max', None)} and "
            f"{mention('alpha_max', None)}",
            param="law",
        )
    if law == "trapezoid" and limits is not None and limits.jerk_max is not None:
        raise InvalidInputError(
            "the trapezoid law's acceleration jumps (unbounded jerk); with "
            f"{mention('jerk_max', None)} use scurve",
            param="law",
        )
    if law == "scurve" and limits is not None and limits.jerk_max is None:
        raise InvalidInputError("the scurve law needs a jerk limit", param="jerk_max")
    if law == "quintic" and limits is not None and limits.jerk_max is not None:
        raise InvalidInputError(
            f"the quintic law's step times follow from {mention('omega_max', None)} and "
            f"{mention('alpha_max', None)} only; use scurve",
            param="jerk_max",
        )
    return law


def check_total_time(seconds: float, limits: Limits, rotation_angles) -> None:
    """Refuse a motion whose duration is not finite or over MAX_DURATION, naming the limit
    that makes it so (the speed limit when cruising dominates, else the acceleration or jerk
    limit)."""
    if math.isfinite(seconds) and seconds <= MAX_DURATION:
        return
    total = math.fsum(np.asarray(rotation_angles, dtype=np.float64).tolist())
    cruise = total / limits.omega_max
    if (
        limits.jerk_max is not None
        and Limits(limits.omega_max, limits.alpha_max).bound(total) <= MAX_DURATION / 2
    ):
        culprit = "jerk_max"
    else:
        culprit = "omega_max" if cruise >= 0.5 * min(seconds, 1e308) else "alpha_max"
    raise InvalidInputError(
        f"is too small: the motion would take {seconds:.3g} s, more than the "
        f"{MAX_DURATION:g} s accepted",
        param=culprit,
    )


@dataclass(frozen=True)
class RestTiming:
    """Node times of a rest-to-rest motion and, for trapezoid and scurve, its step profiles.

    ``scale[k]`` >= 1 is how many times slower than its time-optimal profile step k runs
    (a longer ``duration`` or given ``times``).
    """

    law: str
    times: np.ndarray
    profiles: Profiles | None
    scale: np.ndarray | None
    limits: Limits | None
    minimum_duration: float | None


def rest_timing(
    rotation_angles, law: str, limits: Limits | None, *, times=None, duration=None
) -> RestTiming:
    """Node times for ``law`` from the limits (each step its own minimum), or as given.

    With limits, ``duration`` stretches every step by the same factor (it must be at least the
    minimum) and ``times`` must leave each step at least its minimum. Without limits (quintic
    only) the times are returned as None for the caller's own spacing.
    """
    theta = np.asarray(rotation_angles, dtype=np.float64)
    if limits is None:
        return RestTiming(law, None, None, None, None, None)  # type: ignore[arg-type]
    # refused before any work when even the lower bound is too long
    check_total_time(limits.floor(math.fsum(theta.tolist())), limits, theta)
    if law == "quintic":
        profiles = None
        steps = quintic_step_times(theta, limits.omega_max, limits.alpha_max)
    else:
        profiles = Profiles.build(np.zeros_like(theta), np.zeros_like(theta), theta, limits)
        steps = profiles.duration
    minimum = math.fsum(steps.tolist())
    check_total_time(minimum, limits, theta)
    if times is not None:
        if duration is not None:
            raise InvalidInputError(
                f"give node times or {mention('duration', None)}, not both, with limits",
                param="times",
            )
        t = np.asarray(times, dtype=np.float64)
        if t.shape != (len(theta) + 1,):
            raise InvalidInputError(
                f"expected {len(theta) + 1} node times (one per node), got shape {t.shape}",
                param="times",
            )
        given = np.diff(t)
        short = given < steps * (1 - 1e-12)
        if short.any():
            k = int(np.argmax(short))
            raise InvalidInputError(
                f"step {k} takes {given[k]:.6g} s, less than the {float(steps[k]):.6g} s the "
                f"limits allow the {law} law",
                param="times",
            )
        scale = np.where(steps > 0, given / np.where(steps > 0, steps, 1.0), 1.0)
        return RestTiming(law, t, profiles, scale, limits, minimum)
    scale = np.ones_like(steps)
    if duration is not None:
        d = float(duration)
        if d < minimum * (1 - 1e-12):
            raise InvalidInputError(
                f"{d:g} s is shorter than the {minimum:.6g} s the limits allow the {law} law",
                param="duration",
            )
        scale = scale * (d / minimum)
        steps = steps * (d / minimum)
    return RestTiming(
        law, np.concatenate([[0.0], np.cumsum(steps)]), profiles, scale, limits, minimum
    )


def motion_report(law: str, limits: Limits | None, duration: float, rotation_angles) -> dict:
    """Law, limits, duration, and under limits the lower bound and the ratio to it.

    ``rotation_angles`` are the motion's steps (in [0, 2π): quaternions taken as given may turn
    the long way); ``total_rotation_rad`` is their sum. The bound is that of any motion through
    the same orientations, which may turn each step the short way, min(θ, 2π - θ).

    Examples
    --------
    >>> r = motion_report("trapezoid", Limits(1, 10), 2.2, [2.0])
    >>> r["lower_bound_s"], round(r["ratio_to_bound"], 6)
    (2.1, 1.047619)
    """
    out: dict = {"law": law, "duration_s": float(duration)}
    if limits is None:
        return out
    theta = np.asarray(rotation_angles, dtype=np.float64)
    total = math.fsum(theta.tolist())
    bound = limits.bound(math.fsum(np.minimum(theta, 2.0 * math.pi - theta).tolist()))
    out.update(
        omega_max=limits.omega_max,
        alpha_max=limits.alpha_max,
        total_rotation_rad=total,
        lower_bound_s=bound,
    )
    if bound > 0:
        out["ratio_to_bound"] = float(duration) / bound
    if limits.jerk_max is not None:
        out["jerk_max"] = limits.jerk_max
    return out
