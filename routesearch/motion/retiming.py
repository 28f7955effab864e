"""Time-optimal retiming of a path under |ω| <= ω_max and |α| <= α_max (phase-plane reachability).

A path q(s) gives, per unit of its parameter, the angular velocity J(s) = vec(2 q' q*) and
J'(s) = vec(2 q'' q*) (space frame; the body frame has the same norms). Moving along it with
speed ṡ and acceleration s̈, ω = J ṡ and α = J' ṡ² + J s̈. With x = ṡ² and u = s̈ (so dx/ds = 2u):

* |ω| <= ω_max  is  x <= ω_max² / |J|²;
* |α| <= α_max  is  |J' x + J u| <= α_max, a convex quadratic constraint in (x, u), used exactly:
  for a given x, u lies between the roots of |J|² u² + 2 (J·J') x u + |J'|² x² - α_max², real
  while x <= α_max |J| / |J × J'|.

On a grid s_0 < ... < s_N with u constant on each interval (x piecewise linear in s, so s(t) is
piecewise quadratic in t), the reachability method (Pham & Pham 2018, "TOPP-RA") first computes
backwards the largest x_i from which rest at s_N can still be reached, K_i = [0, x̄_i], then
moves forwards from rest taking the largest admissible u at each step. Each backward step is a
two-variable convex problem solved in closed form: with v = x_{i+1} = x_i + 2Δu, the constraint
is an ellipse in (x, v) whose largest x over v ∈ [0, x̄_{i+1}] is the upper root at the clipped
unconstrained maximiser v* = -(p·r) α / sqrt(|p×r|² |r|²), p = J' - J/(2Δ), r = J/(2Δ).

The constraints hold at the left end of every interval; :func:`limit_ratios` measures them on
a finer grid inside the intervals (right ends included), the caller tightens the limits where
they are exceeded and solves again, and finally slows the motion uniformly by any excess left
(time scaling by c divides ω by c and α by c²). All functions are batched over a leading route axis.
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["interval_times", "limit_ratios", "reachable_speeds"]

_TINY = 1e-300


def _dot(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    return np.einsum("...i,...i->...", u, v)


def reachable_speeds(j, dj, ds, omega_max, alpha_max) -> np.ndarray:
    """Time-optimal x = ṡ² on the grid, from rest at s_0 to rest at s_N.

    Parameters
    ----------
    j, dj : ndarray, shape (batch, N + 1, 3)
        J(s_i) and J'(s_i), angular velocity per unit s and its derivative.
    ds : ndarray, shape (batch, N)
        Grid steps s_{i+1} - s_i (> 0).
    omega_max, alpha_max : float or ndarray of shape (batch, N + 1)
        Limits (rad/s, rad/s²), positive; arrays give a limit per grid point.

    Returns
    -------
    ndarray, shape (batch, N + 1)
        x_i >= 0, zero at both ends.
    """
    bb, ab = _dot(j, j), _dot(dj, j)
    cross2 = np.maximum(_dot(dj, dj) * bb - ab * ab, 0.0)  # |J' x J|^2
    nb, n1 = bb.shape
    w = np.broadcast_to(np.asarray(omega_max, dtype=np.float64), (nb, n1))
    al = np.broadcast_to(np.asarray(alpha_max, dtype=np.float64), (nb, n1))
    a2 = al * al
    bb = np.maximum(bb, _TINY)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        x_alpha = np.where(cross2 > _TINY, al * np.sqrt(bb / np.maximum(cross2, _TINY)), np.inf)
        xmax = np.minimum(w * w / bb, x_alpha)
        # backward step on interval i, with v = x_{i+1} = x_i + 2Δu (module docstring)
        inv = 0.5 / ds
        rr = bb[:, :-1] * inv * inv
        pr = ab[:, :-1] * inv - rr
        pp = np.maximum(_dot(dj, dj)[:, :-1] - 2.0 * ab[:, :-1] * inv + rr, _TINY)
        c = cross2[:, :-1] * inv * inv
        sq = np.sqrt(c * rr)
        vfree = np.where(sq > _TINY, -pr * al[:, :-1] / sq, np.where(pr > 0, -np.inf, np.inf))
    hi = _backward(vfree, pp * a2[:, :-1], c, pr, 1.0 / pp, np.ascontiguousarray(xmax))
    return _forward(bb * a2, cross2, -ab, 1.0 / bb, 2.0 * ds, hi)


@njit(cache=True, error_model="numpy")
def _backward(vf, ppa2, cc, prr, ipp, xm):
    """Largest x_i from which rest at the end stays reachable (the backward pass), (batch, N+1)."""
    nb, n1 = xm.shape
    hi = np.zeros((nb, n1))
    for b in range(nb):
        for i in range(n1 - 2, -1, -1):
            v = min(max(vf[b, i], 0.0), hi[b, i + 1])
            reach = (np.sqrt(max(ppa2[b, i] - cc[b, i] * v * v, 0.0)) - prr[b, i] * v) * ipp[b, i]
            hi[b, i] = min(xm[b, i], reach)
    return hi


@njit(cache=True, error_model="numpy")
def _forward(bba2, cr2, mab, ibb, step, hi):
    """From rest, the largest admissible acceleration at each step (the forward pass)."""
    nb, n1 = hi.shape
    x = np.zeros((nb, n1))
    for b in range(nb):
        for i in range(n1 - 1):
            xi = x[b, i]
            umax = (mab[b, i] * xi + np.sqrt(max(bba2[b, i] - cr2[b, i] * xi * xi, 0.0))) * ibb[
                b, i
            ]
            x[b, i + 1] = max(min(xi + step[b, i] * umax, hi[b, i + 1]), 0.0)
        x[b, n1 - 1] = 0.0
    return x


def interval_times(x: np.ndarray, ds: np.ndarray) -> np.ndarray:
    """Duration of each grid interval at constant s̈: 2Δs / (ṡ_i + ṡ_{i+1}), shape (batch, N)."""
    v = np.sqrt(x)
    return 2.0 * ds / (v[:, :-1] + v[:, 1:])


def _peaks(y: np.ndarray) -> np.ndarray:
    """Largest value along the last axis, refined between samples by parabolic interpolation.

    Where a sample is a local maximum the parabola through it and its neighbours peaks at
    y_k + (y_{k+1} - y_{k-1})² / (8 (2 y_k - y_{k-1} - y_{k+1})), which is closer to the true
    peak between samples than y_k is (error third order in the sample spacing).
    """
    lo, mid, hi = y[..., :-2], y[..., 1:-1], y[..., 2:]
    curv = 2.0 * mid - lo - hi
    top = (mid >= lo) & (mid >= hi) & (curv > 0)
    with np.errstate(divide="ignore", invalid="ignore"):
        refined = np.where(top, mid + (hi - lo) ** 2 / (8.0 * curv), mid)
    return np.maximum(y.max(axis=-1), refined.max(axis=-1))


def limit_ratios(j, dj, x_lo, x_hi, ds, fractions, omega_max, alpha_max):
    """|ω|/ω_max and |α|/α_max at their peaks inside each interval, two arrays (batch, N).

    ``j``, ``dj`` have shape (batch, N, F, 3): J and J' at s_i + f Δ_i for the F equally spaced
    ``fractions`` f (0 and 1 included: the ends of every interval); ``x_lo``, ``x_hi`` (batch, N)
    are x at the two ends of each interval, with u constant in between. Peaks between the
    samples are estimated by parabolic interpolation.
    """
    u = (x_hi - x_lo) / (2.0 * ds)
    xs = np.maximum(x_lo[..., None] + 2.0 * u[..., None] * (ds[..., None] * fractions), 0.0)
    w = np.sqrt(np.einsum("...i,...i->...", j, j) * xs)
    acc = dj * xs[..., None] + j * u[..., None, None]
    a = np.sqrt(np.einsum("...i,...i->...", acc, acc))
    return _peaks(w) / omega_max, _peaks(a) / alpha_max
