r"""Frontier dynamic programming with unbiased thinning: a path count where particles die.

The exact frontier-based count of Hamiltonian paths (Knuth's SIMPATH, the transfer-matrix
method) processes the vertices in an order ``v_1 .. v_n`` and, after each, keeps the *frontier
states* of all partial edge choices with their multiplicities: for every processed vertex that
still has unprocessed neighbours (a *slot*), its degree in the chosen edges (0, 1 or 2) and, at
degree 1, the other end of its path fragment (a slot, or ``OUT`` when that end has already left
the frontier as an end of the route), plus the number of route ends already fixed. Equal states
are merged, which is what makes the method exact and fast where a search would list every
route. On the 600-cell and 120-cell the number of states is out of reach (frontiers of 32 and 61
vertices; ``bench/study_frontier_width.py``).

Here the state set is *thinned* whenever it exceeds a budget ``B``: with weights ``w_i``
(multiplicities) and a guide ``g_i > 0`` (a guess of each state's number of completions,
:mod:`.guide`; 1 without one), each state is kept with probability
``p_i = min(1, w_i g_i / c)`` and its weight becomes ``w_i / p_i``, where ``c`` makes the
expected number kept equal ``B`` (Fearnhead & Clifford 2003, *JRSS B* 65, optimal resampling;
systematic draws among the states with ``p_i < 1``). Every step of the exact count is linear
in the weights and the thinning keeps each weight in expectation, so the final sum of weights
is an unbiased estimate of the count, for any guide and any budget; with a budget above the
number of states it *is* the exact count (tested against brute force). No state is ever lost to
a dead end the way a growing route dies: a state carries every partial route that reaches it.

The count is of undirected paths; free ends give directed routes ×2, a fixed start (or both
ends fixed) counts each path once, as :mod:`..target` defines. The steps run in :mod:`.run`.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = [
    "CATEGORIES",
    "DEG0",
    "INNER",
    "OUT",
    "UNUSED",
    "defensive",
    "depart_pass",
    "edge_pass",
    "log_guide",
    "merge",
    "prune",
    "state_hash",
    "thin",
]

#: Slot codes (values >= 0 are the slot of the fragment's other end).
UNUSED, DEG0, INNER, OUT = -1, -2, -3, -4
#: Categories of a used slot for the guide: degree 0, degree 1 (other end on the frontier),
#: degree 1 (other end a route end already fixed), degree 2.
CATEGORIES = 4
#: Share of the unguided keep probabilities in the guided ones (:func:`defensive`).
DEFENSIVE = 0.05


@njit(cache=True)
def _degree(c):
    if c == DEG0:
        return 0
    if c == INNER:
        return 2
    return 1


@njit(cache=True)
def _closed_path(row):
    """A fragment with both ends fixed is the whole route only if nothing else is open."""
    for c in row:  # noqa: SIM110 - a plain loop compiles under numba
        if c != UNUSED and c != INNER:
            return False
    return True


@njit(cache=True)
def edge_pass(states, a, b, ra, rb, final, done_by):
    """Decide the edge between slots ``a`` and ``b`` in every state: skip it, or take it.

    ``states``: ``(codes, ends, w, src)``, the slot codes, route ends fixed, weights and the
    index of each state's parent; returned with the sum of the routes finished.

    Taking it needs both ends below degree 2 (a required end below 1) and must not close a
    cycle; a fragment whose two ends are both fixed route ends is a finished route, counted
    (into the returned sum and ``done_by[src]``) only at the last step with nothing else open.
    """
    codes, ends, w, src = states
    n, width = codes.shape
    oc = np.empty((2 * n, width), np.int16)
    oe = np.empty(2 * n, np.int8)
    ow = np.empty(2 * n)
    osrc = np.empty(2 * n, np.int64)
    k = 0
    done = 0.0
    for i in range(n):
        oc[k] = codes[i]
        oe[k] = ends[i]
        ow[k] = w[i]
        osrc[k] = src[i]
        k += 1
        ca = codes[i, a]
        cb = codes[i, b]
        da = _degree(ca)
        db = _degree(cb)
        if da == 2 or db == 2 or (ra and da == 1) or (rb and db == 1) or ca == b:
            continue
        ea = a if da == 0 else ca  # the fragment end on a's side after the join
        eb = b if db == 0 else cb
        row = oc[k]
        row[:] = codes[i]
        if da == 1:
            row[a] = INNER
        if db == 1:
            row[b] = INNER
        if ea >= 0:
            row[ea] = eb
        if eb >= 0:
            row[eb] = ea
        if ea == OUT and eb == OUT:
            if final and _closed_path(row):
                done += w[i]
                done_by[src[i]] += 1
            continue
        oe[k] = ends[i]
        ow[k] = w[i]
        osrc[k] = src[i]
        k += 1
    return oc[:k], oe[:k], ow[:k], osrc[:k], done


@njit(cache=True)
def depart_pass(states, x, rx, final, done_by):
    """Slot ``x``'s vertex leaves the frontier: degree 0 is a dead state, degree 1 a route end.

    ``states`` as for :func:`edge_pass` (its codes and ends are updated in place); returns the
    states kept and the sum of the routes finished."""
    codes, ends, w, src = states
    n = codes.shape[0]
    keep = np.ones(n, np.bool_)
    done = 0.0
    for i in range(n):
        c = codes[i, x]
        d = _degree(c)
        if d == 0 or (d == 2 and rx):
            keep[i] = False
            continue
        codes[i, x] = UNUSED
        if d == 1:
            ends[i] += 1
            if ends[i] > 2:
                keep[i] = False
            elif c >= 0:
                codes[i, c] = OUT
            else:  # the other end left before: this fragment is a finished route
                keep[i] = False
                if final and _closed_path(codes[i]):
                    done += w[i]
                    done_by[src[i]] += 1
    return keep, done


@njit(cache=True)
def prune(codes, ends, remaining, required, required_later):
    """States that can still become a route: at most two ends, every vertex reachable.

    A frontier vertex with degree + undecided edges <= 1 must be a route end (0: dead), as must
    every required end; with the ends already fixed that is at most 2.
    """
    n, width = codes.shape
    keep = np.ones(n, np.bool_)
    for i in range(n):
        forced = ends[i] + required_later
        for s in range(width):
            c = codes[i, s]
            if c == UNUSED:
                continue
            room = _degree(c) + remaining[s]
            if room == 0:
                forced = 3
                break
            if required[s] or room == 1:
                forced += 1
        keep[i] = forced <= 2
    return keep


@njit(cache=True)
def state_hash(codes, ends):
    """64-bit FNV-style hash of every state (equal states, equal hashes)."""
    n, width = codes.shape
    h = np.empty(n, np.uint64)
    for i in range(n):
        x = np.uint64(1469598103934665603) ^ np.uint64(ends[i] + 7)
        for s in range(width):
            x = (x ^ np.uint64(codes[i, s] + 8)) * np.uint64(1099511628211)
        h[i] = x ^ (x >> np.uint64(29))
    return h


@njit(cache=True)
def merge(codes, ends, w, h, order):
    """Merge equal states (visited in hash order), summing weights; ``where``: input -> output."""
    n, width = codes.shape
    oc = np.empty((n, width), np.int16)
    oe = np.empty(n, np.int8)
    ow = np.empty(n)
    oh = np.empty(n, np.uint64)
    where = np.empty(n, np.int64)
    k = 0
    run = 0
    for t in range(n):
        i = order[t]
        if k > 0 and oh[k - 1] == h[i]:
            found = -1
            for j in range(run, k):  # full comparison: a hash collision never merges
                if oe[j] == ends[i]:
                    same = True
                    for s in range(width):
                        if oc[j, s] != codes[i, s]:
                            same = False
                            break
                    if same:
                        found = j
                        break
            if found >= 0:
                ow[found] += w[i]
                where[i] = found
                continue
        else:
            run = k
        oc[k] = codes[i]
        oe[k] = ends[i]
        ow[k] = w[i]
        oh[k] = h[i]
        where[i] = k
        k += 1
    return oc[:k], oe[:k], ow[:k], where


@njit(cache=True)
def log_guide(codes, ends, table, by_ends, by_pair, buckets):
    """``log g`` of every state: ``Σ_slots table[slot, category] + by_ends[ends]`` plus
    ``by_pair[bucket]`` for every fragment with both ends on the frontier."""
    n, width = codes.shape
    out = np.empty(n)
    for i in range(n):
        s = by_ends[ends[i]]
        for j in range(width):
            c = codes[i, j]
            if c == UNUSED:
                continue
            cat = 0 if c == DEG0 else (3 if c == INNER else (2 if c == OUT else 1))
            s += table[j, cat]
            if c > j:
                s += by_pair[buckets[j, c]]
        out[i] = s
    return out


def defensive(g: np.ndarray, w: np.ndarray) -> np.ndarray:
    """The guide mixed with a share :data:`DEFENSIVE` of no guide (a defensive mixture).

    A state the guide undervalues is still kept at least ``DEFENSIVE`` times as often as without
    a guide, so a poor fit cannot make a state's weight, or the spread, explode (and no guide
    value underflows to a keep probability of 0). Any positive guide keeps the estimate unbiased.

    Examples
    --------
    >>> defensive(np.array([1.0, 0.0]), np.array([1.0, 1.0])).round(3).tolist()
    [1.95, 0.05]
    """
    mean = float(w @ g) / float(w.sum())
    return (1 - DEFENSIVE) * g / mean + DEFENSIVE


def thin(w: np.ndarray, budget: int, rng: np.random.Generator, g: np.ndarray | None = None):
    """Keep about ``budget`` states, each weight kept in expectation (Fearnhead-Clifford).

    Parameters
    ----------
    w : ndarray
        Positive weights.
    budget : int
        Expected number of states kept.
    rng : numpy.random.Generator
    g : ndarray, optional
        Positive guide: a state is kept with probability ``min(1, w g / c)``.

    Returns
    -------
    (indices, new_weights)

    Examples
    --------
    >>> w = np.array([5.0, 1.0, 1.0, 1.0])
    >>> idx, nw = thin(w, 2, np.random.default_rng(0))
    >>> int(idx[0]), nw.tolist()  # the heavy state is kept as is; one of the rest carries 3
    (0, [5.0, 3.0])
    """
    n = w.size
    if n <= budget:
        return np.arange(n), w
    v = w if g is None else w * g
    srt = np.sort(v)[::-1]
    tail = np.cumsum(srt[::-1])[::-1]  # tail[k]: sum of all but the k largest
    ks = np.arange(budget)
    c = tail[ks] / (budget - ks)
    below = srt[ks] < c
    kept = int(np.argmax(below))  # the k largest are kept as they are
    big = v >= c[kept] if kept > 0 else np.zeros(n, dtype=bool)
    small = np.flatnonzero(~big)
    cval = v[small].sum() / (budget - int(big.sum()))
    cum = np.cumsum(v[small]) / cval
    u = rng.random()
    points = u + np.arange(int(math.floor(cum[-1] - u)) + 1)
    picks = np.searchsorted(cum, points, side="right")
    picks = picks[picks < small.size]
    idx = np.concatenate([np.flatnonzero(big), small[picks]])
    # a thinned state carries w / p with p = v / cval
    nw = np.concatenate([w[big], w[small[picks]] * (cval / v[small[picks]])])
    return idx, nw
