"""The non-stop plan: which blend at each node and how fast, by dynamic programming over the route.

The motion along a route is a chain of pieces: on step k's great arc a one-dimensional
time-optimal profile (:mod:`routesearch.motion.profiles`) from the speed of node k's blend to
that of node k+1's, over the arc left between the blends; through each blend a constant
parameter speed. Node k's *state* is one of: stop (radius 0, speed 0: the path has a corner
and the motion comes to rest there, as a rest-to-rest law would) or a blend of radius r_i
flown at a speed v <= v_max(r_i) (a fraction of the fastest the limits allow on it). The total
time is a sum of terms each depending on two neighbouring states, so the Viterbi recursion
finds the best assignment exactly, in O(n S²) for S states per node, linear in the route.

Because *stop everywhere* is one of the assignments and its time is exactly the time-optimal
rest-to-rest time (the same closed forms), the plan is never slower than stopping at every
node, and stops at a node only where that is faster.

The segment times here are scalar numba code with the same formulas as
:meth:`~routesearch.motion.profiles.Profiles.segment_time` (which the tests compare); where no
closed form exists, a bracketed Newton iteration.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = ["best_plan", "reachable_speeds", "segment_time"]


@njit(cache=True, error_model="numpy")
def _change(dv, a, j):
    """Time of a speed change by dv >= 0 with zero end accelerations (j = 0: no jerk limit)."""
    if j == 0.0:
        return dv / a
    if dv >= a * a / j:
        return dv / a + a / j
    return 2.0 * math.sqrt(dv / j)


@njit(cache=True, error_model="numpy")
def _change_slope(dv, a, j):
    if j == 0.0:
        return 1.0 / a
    if dv >= a * a / j:
        return 1.0 / a
    return 1.0 / math.sqrt(max(dv, 1e-300) * j)


@njit(cache=True, error_model="numpy")
def _dist(e, lo, va, vb, a, j):
    """Distance of va -> lo + e -> vb, the speed changes taken from the excess e (no
    cancellation when the peak is barely above an end speed)."""
    vp = lo + e
    da, db = (lo - va) + e, (lo - vb) + e
    return 0.5 * (va + vp) * _change(da, a, j) + 0.5 * (vp + vb) * _change(db, a, j)


@njit(cache=True, error_model="numpy")
def _dist_slope(e, lo, va, vb, a, j):
    da, db = (lo - va) + e, (lo - vb) + e
    vp = lo + e
    s = 0.5 * _change(da, a, j) + 0.5 * (va + vp) * _change_slope(da, a, j)
    return s + 0.5 * _change(db, a, j) + 0.5 * (vp + vb) * _change_slope(db, a, j)


@njit(cache=True, error_model="numpy")
def segment_time(va, vb, d, w, a, j):
    """Time-optimal time from speed ``va`` to ``vb`` over ``d`` (inf if infeasible); j = 0: no
    jerk limit."""
    lo = max(va, vb)
    dmin = 0.5 * (va + vb) * _change(abs(vb - va), a, j)
    if d < dmin * (1.0 - 1e-12) or d < 0.0:
        return np.inf
    full = _dist(w - lo, lo, va, vb, a, j)
    if full <= d:
        return _change(w - va, a, j) + _change(w - vb, a, j) + (d - full) / w
    if j == 0.0:
        e = min(max(math.sqrt(a * d + 0.5 * (va * va + vb * vb)), lo), w) - lo
    else:
        c = d + (va * va + vb * vb) / (2.0 * a) - (va + vb) * a / (2.0 * j)
        vp = 0.5 * a * (-a / j + math.sqrt(a * a / (j * j) + 4.0 * max(c, 0.0) / a))
        if vp >= lo + a * a / j:
            e = min(max(vp, lo), w) - lo
        elif va == 0.0 and vb == 0.0:
            e = min(np.cbrt(0.5 * d * math.sqrt(j)) ** 2, w)
        else:
            # without the jerk limit the same distance needs a lower peak: start from below
            free = math.sqrt(a * d + 0.5 * (va * va + vb * vb))
            e = _newton(va, vb, d, lo, w - lo, min(max(free - lo, 0.0), w - lo), a, j)
    return _change((lo - va) + e, a, j) + _change((lo - vb) + e, a, j)


@njit(cache=True, error_model="numpy")
def _newton(va, vb, d, base, hi, start, a, j):
    """The excess e in [0, hi] of the peak speed over ``base`` = max(va, vb) where the
    distance is d: Newton steps from ``start`` kept inside a shrinking bracket."""
    lo = 0.0
    x = start
    for _ in range(60):
        f = _dist(x, base, va, vb, a, j) - d
        if f == 0.0:
            return x
        if f > 0:
            hi = x
        else:
            lo = x
        nxt = x - f / _dist_slope(x, base, va, vb, a, j)
        if not (lo < nxt < hi):
            nxt = 0.5 * (lo + hi)
        if abs(nxt - x) <= 4e-16 * max(x, 1e-300) or hi - lo <= 4e-16 * hi:
            return nxt
        x = nxt
    return x


@njit(cache=True, error_model="numpy")
def best_plan(arcs, radius, speed, w, a, j):
    """Viterbi over node states; returns (state index per node, total time, and per node the
    best time to reach it at rest: at a forced stop, the time of everything before it).

    ``radius``, ``speed`` (n + 1, S): each node's states (state 0 is the stop; a speed <= 0
    marks an unusable state); ``arcs`` (n,) the steps' body angles.
    """
    n1, s = radius.shape
    best = np.full(s, np.inf)
    best[0] = 0.0
    back = np.zeros((n1, s), dtype=np.int64)
    at_rest = np.zeros(n1)
    for k in range(n1 - 1):
        nxt = np.full(s, np.inf)
        for jj in range(s):
            vj = speed[k + 1, jj]
            if jj > 0 and vj <= 0.0:
                continue
            half_in = radius[k + 1, jj] / vj if jj > 0 else 0.0
            for ii in range(s):
                if best[ii] == np.inf:
                    continue
                vi = speed[k, ii]
                half_out = radius[k, ii] / vi if ii > 0 else 0.0
                d = arcs[k] - radius[k, ii] - radius[k + 1, jj]
                if best[ii] + half_out + half_in + d / w >= nxt[jj]:
                    continue  # cannot beat the best so far even at full speed throughout
                t = best[ii] + half_out + segment_time(vi, vj, d, w, a, j) + half_in
                if t < nxt[jj]:
                    nxt[jj] = t
                    back[k + 1, jj] = ii
        best = nxt
        at_rest[k + 1] = best[0]
    states = np.zeros(n1, dtype=np.int64)
    states[n1 - 1] = 0
    for k in range(n1 - 1, 0, -1):
        states[k - 1] = back[k, states[k]]
    return states, best[0], at_rest


@njit(cache=True, error_model="numpy")
def _reachable(v0, d, w, a, j):
    """Fastest speed <= w reachable from v0 over d (speed change only, zero end accelerations)."""
    lo, hi = v0, w
    if 0.5 * (v0 + w) * _change(w - v0, a, j) <= d:
        return w
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if 0.5 * (v0 + mid) * _change(mid - v0, a, j) <= d:
            lo = mid
        else:
            hi = mid
    return lo


@njit(cache=True, error_model="numpy")
def reachable_speeds(arcs, w, a, j, forced):
    """Per node, the fastest speed a motion at rest at the ``forced`` stops (boolean, n + 1;
    the two ends among them) can have there along the arcs (forward and backward passes)."""
    n = len(arcs)
    fwd = np.zeros(n + 1)
    bwd = np.zeros(n + 1)
    for k in range(n):
        fwd[k + 1] = 0.0 if forced[k + 1] else _reachable(fwd[k], arcs[k], w, a, j)
    for k in range(n - 1, -1, -1):
        bwd[k] = 0.0 if forced[k] else _reachable(bwd[k + 1], arcs[k], w, a, j)
    return np.minimum(fwd, bwd)
