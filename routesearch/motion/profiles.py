"""One-dimensional time-optimal profiles along an angle: between two speeds, under ω, α and jerk.

A profile moves a distance D (radians of body rotation) from speed v_a to speed v_b, with zero
acceleration at both ends, as fast as |v| <= ω_max, |a| <= α_max and (optionally) |jerk| <= J
allow. Its structure is the classic one: a speed change from v_a up to a peak v_p, a cruise at
v_p, a speed change down to v_b. Each speed change by Δv >= 0 with zero end accelerations is
(:func:`speed_change`):

* without a jerk limit, constant acceleration α for Δv/α;
* with one, a jerk ramp, constant α, a jerk ramp when Δv >= α²/J (times α/J, Δv/α - α/J, α/J),
  else two ramps of sqrt(Δv/J) each without reaching α.

The acceleration of a speed change is symmetric in time, so its mean speed is the mean of its
end speeds and it covers (v_0 + v_1)/2 · T_change. The peak speed is ω when the distance allows
a cruise, else the root of distance(v_p) = D, which is increasing in v_p (:func:`peak_speed`):
closed forms without a jerk limit, from rest to rest, and whenever both speed changes reach α
(a quadratic); otherwise, and only then, bisection to the last bit.

Rest to rest (v_a = v_b = 0) these are the trapezoid law (time θ/ω + ω/α, or 2 sqrt(θ/α) below
θ = ω²/α) and the seven-phase jerk-limited law, with closed forms in every case (:func:`rest_time`).

:class:`Profiles` stores many such profiles as phase tables (7 phases and a cruise: jerk,
constant acceleration, jerk, cruise, jerk, constant deceleration, jerk; a trapezoid has the
jerk phases of zero length) and evaluates position, speed, acceleration and jerk vectorised.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from routesearch.errors import InvalidInputError
from routesearch.motion.limits import check_limit

__all__ = ["Limits", "Profiles", "peak_speed", "rest_time", "speed_change"]

#: Bisection rounds for the peak speed where no closed form exists (to the last bit of float64).
BISECTION_ROUNDS = 80


@dataclass(frozen=True)
class Limits:
    """Speed, acceleration and (optional) jerk limits of a motion, validated.

    Parameters
    ----------
    omega_max : float
        |ω| limit, rad/s.
    alpha_max : float
        |α| limit, rad/s².
    jerk_max : float, optional
        |dα/dt| limit, rad/s³; None: unlimited (acceleration may jump).

    Examples
    --------
    >>> Limits(1, 10).alpha_max, Limits(1, 10, 100).jerk_max
    (10.0, 100.0)
    """

    omega_max: float
    alpha_max: float
    jerk_max: float | None = None

    def __post_init__(self):
        object.__setattr__(self, "omega_max", check_limit(self.omega_max, "omega_max"))
        object.__setattr__(self, "alpha_max", check_limit(self.alpha_max, "alpha_max"))
        if self.jerk_max is not None:
            object.__setattr__(self, "jerk_max", check_limit(self.jerk_max, "jerk_max"))

    def bound(self, total_angle: float) -> float:
        """The lower bound on the time to turn through ``total_angle`` from rest to rest (s).

        Σθ/ω_max + ω_max/α_max when the speed limit can be reached, else 2 sqrt(Σθ/α_max): the
        speed |ω| changes no faster than |α| allows, and the motion turns at least Σθ.

        Examples
        --------
        >>> Limits(1, 10).bound(23.0)
        23.1
        """
        w, a = self.omega_max, self.alpha_max
        d = float(total_angle)
        return d / w + w / a if d >= w * w / a else 2.0 * math.sqrt(d / a)

    def floor(self, total_angle: float) -> float:
        """A lower bound that knows the jerk limit too: max(:meth:`bound`, (24 Σθ / J)^(1/3)).

        From rest with α = 0 at both ends, |α(t)| <= J min(t, T - t), so |ω| <= J t²/2 on the
        first half (and symmetrically), and the motion turns at most J T³/24 in time T.
        """
        out = self.bound(total_angle)
        if self.jerk_max is not None:
            out = max(out, (24.0 * float(total_angle) / self.jerk_max) ** (1.0 / 3.0))
        return out


def speed_change(dv, alpha: float, jerk: float | None):
    """(ramp, hold, peak): jerk-ramp time, constant-acceleration time and peak acceleration.

    A speed change by ``dv`` >= 0 (array) with zero acceleration at both ends, time-optimal:
    it takes 2 ramp + hold seconds.

    Examples
    --------
    >>> [float(x) for x in speed_change(1.0, 10.0, 100.0)]  # α reached exactly at ω = 1
    [0.1, 0.0, 10.0]
    """
    dv = np.asarray(dv, dtype=np.float64)
    if jerk is None:
        return np.zeros_like(dv), dv / alpha, np.full_like(dv, alpha)
    reach = dv >= alpha * alpha / jerk
    ramp = np.where(reach, alpha / jerk, np.sqrt(dv / jerk))
    hold = np.where(reach, dv / alpha - alpha / jerk, 0.0)
    return ramp, np.maximum(hold, 0.0), np.where(reach, alpha, jerk * ramp)


def _change_time(dv, alpha, jerk):
    ramp, hold, _ = speed_change(dv, alpha, jerk)
    return 2.0 * ramp + hold


def _distance(vp, va, vb, alpha, jerk, excess=None):
    """Distance of the two speed changes va -> vp -> vb (no cruise).

    With ``excess`` = vp - max(va, vb) given, the speed changes are computed from it, without
    the cancellation of vp - va when vp is barely above va.
    """
    if excess is None:
        da, db = vp - va, vp - vb
    else:
        lo = np.maximum(va, vb)
        da, db = (lo - va) + excess, (lo - vb) + excess
    return 0.5 * (va + vp) * _change_time(da, alpha, jerk) + 0.5 * (vp + vb) * _change_time(
        db, alpha, jerk
    )


def _peak(va, vb, distance, limits: Limits):
    """(lo, excess, cruise): the peak speed is lo + excess, lo = max(va, vb); ``cruise`` where
    it is ω_max with a cruise between the speed changes."""
    w, a, j = limits.omega_max, limits.alpha_max, limits.jerk_max
    va, vb, d = np.broadcast_arrays(*(np.asarray(x, dtype=np.float64) for x in (va, vb, distance)))
    lo = np.maximum(va, vb)
    cruise = _distance(np.full_like(d, w), va, vb, a, j) <= d
    if j is None:
        vp = np.sqrt(a * d + 0.5 * (va * va + vb * vb))
        return lo, np.where(cruise, w, np.clip(vp, lo, w)) - lo, cruise
    # both speed changes reach α: vp²/α + vp α/J = D + (va² + vb²)/(2α) - (va + vb) α/(2J)
    c = d + (va * va + vb * vb) / (2.0 * a) - (va + vb) * a / (2.0 * j)
    quad = 0.5 * a * (-a / j + np.sqrt(a * a / (j * j) + 4.0 * np.maximum(c, 0.0) / a))
    both = quad >= lo + a * a / j
    # from rest, neither reaches α: 2 vp sqrt(vp/J) = D
    rest = (va == 0.0) & (vb == 0.0)
    vrest = np.cbrt(0.5 * d * math.sqrt(j)) ** 2
    closed = np.where(both, quad, vrest)
    known = cruise | both | rest
    excess = np.clip(np.where(cruise, w, closed), lo, w) - lo
    if not known.all():
        u = ~known
        excess[u] = _bisect(va[u], vb[u], d[u], lo[u], w, a, j)
    return lo, excess, cruise


def peak_speed(va, vb, distance, limits: Limits) -> np.ndarray:
    """The peak speed v_p of the time-optimal profile from ``va`` to ``vb`` over ``distance``.

    Arrays broadcast together; the caller ensures the distance is at least that of the speed
    change between va and vb (:meth:`Profiles.min_distance`). ω_max where a cruise fits.

    Examples
    --------
    >>> float(peak_speed(0.0, 0.0, 0.05, Limits(1.0, 10.0)))  # sqrt(α D) = sqrt(0.5)
    0.7071067811865476
    """
    lo, excess, _ = _peak(va, vb, distance, limits)
    return lo + excess


def _bisect(va, vb, d, lo, w, a, j):
    """The excess e of the peak speed over lo where the distance reaches d, to the last bit."""
    e_lo = np.zeros_like(lo)
    e_hi = w - lo
    for _ in range(BISECTION_ROUNDS):
        mid = 0.5 * (e_lo + e_hi)
        over = _distance(lo + mid, va, vb, a, j, excess=mid) > d
        e_hi = np.where(over, mid, e_hi)
        e_lo = np.where(over, e_lo, mid)
    return e_lo


def rest_time(theta, limits: Limits) -> np.ndarray:
    """Time-optimal rest-to-rest time of each step turning the body by ``theta`` (s).

    Trapezoid without ``limits.jerk_max`` (θ/ω + ω/α, or 2 sqrt(θ/α) when θ < ω²/α), the
    seven-phase jerk-limited law with it; closed forms in every case.

    Examples
    --------
    >>> round(float(rest_time([2 * np.pi / 3], Limits(1.0, 10.0))[0]), 6)
    2.194395
    >>> round(float(rest_time([2 * np.pi / 3], Limits(1.0, 10.0, 100.0))[0]), 6)
    2.294395
    """
    theta = np.asarray(theta, dtype=np.float64)
    return Profiles.build(np.zeros_like(theta), np.zeros_like(theta), theta, limits).duration


@dataclass(frozen=True)
class Profiles:
    """Many one-dimensional profiles as phase tables (see the module docstring).

    Attributes
    ----------
    start_speed, end_speed, distance : ndarray, shape (m,)
    durations : ndarray, shape (m, 7)
        Phase durations (s).
    phase_p, phase_v, phase_a, phase_j : ndarray, shape (m, 7)
        Position, speed and acceleration at the start of each phase, and its constant jerk.
    """

    start_speed: np.ndarray
    end_speed: np.ndarray
    distance: np.ndarray
    durations: np.ndarray
    phase_p: np.ndarray
    phase_v: np.ndarray
    phase_a: np.ndarray
    phase_j: np.ndarray

    @staticmethod
    def min_distance(va, vb, limits: Limits) -> np.ndarray:
        """Shortest distance over which the speed can change from ``va`` to ``vb``."""
        va, vb = np.asarray(va, dtype=np.float64), np.asarray(vb, dtype=np.float64)
        return 0.5 * (va + vb) * _change_time(np.abs(vb - va), limits.alpha_max, limits.jerk_max)

    @staticmethod
    def segment_time(va, vb, distance, limits: Limits) -> np.ndarray:
        """Duration of each time-optimal profile (no table built); inf where infeasible."""
        va, vb, d = np.broadcast_arrays(
            *(np.asarray(x, dtype=np.float64) for x in (va, vb, distance))
        )
        ok = (d >= Profiles.min_distance(va, vb, limits) * (1 - 1e-12)) & (d >= 0)
        out = np.full(d.shape, np.inf)
        if ok.any():
            out[ok] = _durations(va[ok], vb[ok], d[ok], limits).sum(axis=-1)
        return out

    @classmethod
    def build(cls, va, vb, distance, limits: Limits) -> Profiles:
        """The time-optimal profiles from speeds ``va`` to ``vb`` over ``distance`` (arrays)."""
        va, vb, d = (np.atleast_1d(np.asarray(x, dtype=np.float64)) for x in (va, vb, distance))
        va, vb, d = np.broadcast_arrays(va, vb, d)
        dur = _durations(va, vb, d, limits)
        lo, excess, _ = _peak(va, vb, d, limits)
        j = 0.0 if limits.jerk_max is None else limits.jerk_max
        _, _, up = speed_change((lo - va) + excess, limits.alpha_max, limits.jerk_max)
        _, _, down = speed_change((lo - vb) + excess, limits.alpha_max, limits.jerk_max)
        zero = np.zeros_like(d)
        acc = np.stack([zero, up, up, zero, zero, -down, -down], axis=-1)
        jerk = np.broadcast_to(np.array([j, 0.0, -j, 0.0, -j, 0.0, j]), acc.shape).copy()
        p = np.zeros_like(acc)
        v = np.zeros_like(acc)
        v[:, 0] = va
        for k in range(6):
            t = dur[:, k]
            v[:, k + 1] = v[:, k] + t * (acc[:, k] + 0.5 * jerk[:, k] * t)
            p[:, k + 1] = p[:, k] + t * (v[:, k] + t * (0.5 * acc[:, k] + jerk[:, k] * t / 6.0))
        return cls(va, vb, d, dur, p, v, acc, jerk)

    @property
    def duration(self) -> np.ndarray:
        """Total time of each profile (s), summed phase by phase in a fixed order."""
        return np.array([math.fsum(row) for row in self.durations.tolist()])

    def evaluate(self, index, tau, scale=None):
        """(position, speed, acceleration, jerk) of profile ``index`` at local time ``tau``.

        ``scale`` (>= 1 per profile) stretches time: the profile is run ``scale`` times slower.
        """
        index = np.asarray(index)
        tau = np.asarray(tau, dtype=np.float64)
        c = None if scale is None else np.asarray(scale, dtype=np.float64)[index]
        if c is not None:
            tau = tau / c
        ends = np.cumsum(self.durations, axis=1)[index]
        phase = np.minimum((tau[:, None] >= ends).sum(axis=1), 6)
        start = np.where(
            phase > 0, np.take_along_axis(ends, np.maximum(phase - 1, 0)[:, None], 1)[:, 0], 0.0
        )
        h = np.minimum(tau - start, self.durations[index, phase])
        p0, v0 = self.phase_p[index, phase], self.phase_v[index, phase]
        a0, j = self.phase_a[index, phase], self.phase_j[index, phase]
        pos = p0 + h * (v0 + h * (0.5 * a0 + j * h / 6.0))
        vel = v0 + h * (a0 + 0.5 * j * h)
        acc = a0 + j * h
        jerk = j.copy()
        if c is not None:
            vel, acc, jerk = vel / c, acc / (c * c), jerk / (c * c * c)
        return pos, vel, acc, jerk


def _durations(va, vb, d, limits: Limits) -> np.ndarray:
    """Phase durations (m, 7) of the time-optimal profiles."""
    a, j = limits.alpha_max, limits.jerk_max
    lo, excess, full = _peak(va, vb, d, limits)
    vp = np.where(full, limits.omega_max, lo + excess)
    r1, h1, _ = speed_change(np.where(full, limits.omega_max - va, (lo - va) + excess), a, j)
    r2, h2, _ = speed_change(np.where(full, limits.omega_max - vb, (lo - vb) + excess), a, j)
    covered = _distance(vp, va, vb, a, j, excess=np.where(full, vp - lo, excess))
    # a zero-length profile has vp = 0: divide only where there is a cruise
    cruise = np.divide(np.maximum(d - covered, 0.0), vp, out=np.zeros_like(d), where=full)
    if not np.all(np.isfinite(cruise)):
        raise InvalidInputError("the motion's duration would not be finite", param="omega_max")
    return np.stack([r1, h1, r1, cruise, r2, h2, r2], axis=-1)
