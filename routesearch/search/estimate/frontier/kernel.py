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
:mod:`.frontier_guide`; 1 without one), each state is kept with probability
``p_i = min(1, w_i g_i / c)`` and its weight becomes ``w_i / p_i``, where ``c`` makes the
expected number kept equal ``B`` (Fearnhead & Clifford 2003, *JRSS B* 65, optimal resampling;
systematic draws among the states with ``p_i < 1``). Every step of the exact count is linear
in the weights and the thinning keeps each weight in expectation, so the final sum of weights
is an unbiased estimate of the count, for any guide and any budget; with a budget above the
number of states it *is* the exact count (tested against brute force). No state is ever lost to
a dead end the way a growing route dies: a state carries every partial route that reaches it.

The count is of undirected paths; free ends give directed routes ×2, a fixed start (or both
ends fixed) counts each path once, as :mod:`.target` defines.
"""

from __future__ import annotations

import math
import time

import numpy as np
from numba import njit

from routesearch.search.estimate.frontier.plan import FrontierPlan
from routesearch.search.estimate.smc.population import PopulationResult
from routesearch.search.estimate.target import HamiltonTarget

__all__ = ["defensive", "run_frontier", "thin"]

#: Slot codes (values >= 0 are the slot of the fragment's other end).
UNUSED, DEG0, INNER, OUT = -1, -2, -3, -4
#: Categories of a used slot for the guide: degree 0, degree 1 (other end on the frontier),
#: degree 1 (other end a route end already fixed), degree 2.
CATEGORIES = 4
#: Share of the unguided keep probabilities in the guided ones (:func:`defensive`).
DEFENSIVE = 0.05
#: Weights stay unscaled integers (so that an unthinned run is an exact count) below this.
INTEGER_WEIGHTS = 2.0**52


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
def edge_pass(codes, ends, w, src, a, b, ra, rb, final, done_by):
    """Decide the edge between slots ``a`` and ``b`` in every state: skip it, or take it.

    Taking it needs both ends below degree 2 (a required end below 1) and must not close a
    cycle; a fragment whose two ends are both fixed route ends is a finished route, counted
    (into the returned sum and ``done_by[src]``) only at the last step with nothing else open.
    """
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
def depart_pass(codes, ends, w, src, x, rx, final, done_by):
    """Slot ``x``'s vertex leaves the frontier: degree 0 is a dead state, degree 1 a route end."""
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


def run_frontier(
    target: HamiltonTarget,
    plan: FrontierPlan,
    budget: int,
    rng: np.random.Generator,
    *,
    guide=None,
    recorder=None,
    deadline: float | None = None,
    initial: tuple | None = None,
    exact_only: bool = False,
) -> PopulationResult | None:
    """One unbiased estimate of the number of directed Hamiltonian paths of ``target``.

    Parameters
    ----------
    target : HamiltonTarget
    plan : FrontierPlan
        From :func:`.frontier_plan.frontier_plan`.
    budget : int
        States kept per step (in expectation) once there are more.
    rng : numpy.random.Generator
    guide : sequence of (table, by_ends, by_pair), optional
        Per step, the log-linear guide of :func:`log_guide` (:mod:`.frontier_guide`).
    recorder : list, optional
        Receives per step ``(kept codes, kept ends, parent, where, states, ends, done_by,
        buckets)`` for fitting the guide.
    deadline : float, optional
        ``time.time()`` after which the run stops and returns None.
    exact_only : bool
        Return None as soon as a step would have to thin (a cheap test of whether the budget
        gives the exact count).
    initial : (step, codes, ends), optional
        Start from these states (weight 1 each) as they are after ``step`` instead of from
        the empty route: the estimate is then of their completions (for studying the guide).

    Returns
    -------
    PopulationResult or None
        ``min_ess_fraction``: the smallest ``(Σ w g)² / Σ (w g)²`` over the thinned steps,
        over the budget; ``resamplings``: steps thinned; ``completed``: 1 if a route was found.

    Examples
    --------
    >>> from routesearch.search.estimate.frontier.plan import frontier_plan
    >>> from routesearch.search.estimate.target import hamilton_target
    >>> k5 = np.ones((5, 5), dtype=bool) & ~np.eye(5, dtype=bool)
    >>> t = hamilton_target(k5)
    >>> r = run_frontier(t, frontier_plan(t), 100, np.random.default_rng(0))
    >>> round(r.estimate)  # 5! directed paths, exact: 100 states are never thinned here
    120
    """
    n = target.n
    if budget < 1:
        raise ValueError(f"budget must be at least 1 state, got {budget}")
    if not target.connected:
        return PopulationResult(-math.inf, 0.0, 0.0, 0, 0, 0)
    if n == 1:
        return PopulationResult(0.0, 1.0, 1.0, 0, 1, 1, 1)
    width = plan.slots
    codes = np.full((1, width), UNUSED, dtype=np.int16)
    ends = np.zeros(1, dtype=np.int8)
    w = np.ones(1)
    log_scale, log_done = 0.0, -math.inf
    min_ess, thinned = 1.0, 0
    required = plan.required
    required_later = int(required.sum())
    slot_vertex = np.full(width, -1, dtype=np.int64)
    stages = 0
    done_total = 0.0
    first = 0
    if initial is not None:
        first = initial[0] + 1
        codes, ends = initial[1].copy(), initial[2].copy()
        w = np.ones(len(codes))
        slot_vertex = plan.occupant[initial[0]].copy()
        required_later -= int(required[plan.order[:first]].sum())
    for i in range(first, n):
        v = plan.order[i]
        if deadline is not None and time.time() >= deadline:
            return None
        stages = i + 1
        final = i == n - 1
        s = plan.slot[v]
        codes[:, s] = DEG0
        slot_vertex[s] = v
        required_later -= int(required[v])
        src = np.arange(len(w))
        done_by = np.zeros(len(w), dtype=np.int64)
        done = 0.0
        for a in plan.back[i]:
            u = slot_vertex[a]
            codes, ends, w, src, d = edge_pass(
                codes, ends, w, src, a, s, required[u], required[v], final, done_by
            )
            done += d
        for x in plan.leaving[i]:
            keep, d = depart_pass(codes, ends, w, src, plan.slot[x], required[x], final, done_by)
            done += d
            codes, ends, w, src = codes[keep], ends[keep], w[keep], src[keep]
            slot_vertex[plan.slot[x]] = -1
        if done > 0:
            log_done = float(np.logaddexp(log_done, math.log(done) + log_scale))
            done_total += done
        if len(w):
            req_slots = np.zeros(width, dtype=np.bool_)
            live = slot_vertex >= 0
            req_slots[live] = required[slot_vertex[live]]
            keep = prune(codes, ends, plan.remaining[i], req_slots, required_later)
            codes, ends, w, src = codes[keep], ends[keep], w[keep], src[keep]
        if len(w) == 0:
            if recorder is not None:
                empty = np.zeros((0, width), dtype=np.int16)
                none = np.zeros(0, dtype=np.int64)
                recorder.append(
                    (empty, none.astype(np.int8), src, none, empty, none, done_by, None)
                )
            break
        h = state_hash(codes, ends)
        codes, ends, w, where = merge(codes, ends, w, h, np.argsort(h, kind="stable"))
        g = None
        states = len(w)
        if exact_only and states > budget:
            return None
        buckets = None
        if recorder is not None or (guide is not None and states > budget):
            buckets = plan.pair_buckets(slot_vertex)
        if guide is not None and states > budget:
            table, by_ends, by_pair = guide[i]
            lg = log_guide(codes, ends, table, by_ends, by_pair, buckets)
            g = defensive(np.exp(np.maximum(lg - lg.max(), -700.0)), w)
        idx, w = thin(w, budget, rng, g)
        if recorder is not None:
            recorder.append((codes[idx], ends[idx], src, where, codes, ends, done_by, buckets))
        codes, ends = codes[idx], ends[idx]
        if states > budget:
            thinned += 1
            v_ = w if g is None else w * g[idx]
            min_ess = min(min_ess, float(v_.sum() ** 2 / (v_ @ v_)) / budget)
        top = float(w.max())
        if thinned or top > INTEGER_WEIGHTS:  # else keep integer weights: an exact count
            w = w / top
            log_scale += math.log(top)
    factor = 2 if plan.free_ends else 1
    exact = thinned == 0 and log_scale == 0.0 and done_total < INTEGER_WEIGHTS
    if log_done > -math.inf:
        log_done += math.log(factor)
    return PopulationResult(
        log_done, min_ess, 1.0, thinned, int(log_done > -math.inf), stages,
        factor * round(done_total) if exact else None,
    )  # fmt: skip
