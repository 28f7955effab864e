"""Iterated local search for the first tour when LKH-3 is not installed (own code, MIT-clean).

2-opt and Or-opt (segments of 1-3 nodes, either way round) over ``K`` nearest-neighbour lists
with don't-look bits, restarted from local double-bridge kicks; a kicked tour is kept only when
it is shorter. The number of kicks is fixed by the caller, so the same seed gives the same
tour; the deadline is only a safety stop on a slow machine. Lengths inside are float64 sums
of the real arcs; the caller re-evaluates the final tour with a correctly rounded sum.
"""

from __future__ import annotations

import time

import numpy as np
from numba import njit

from routesearch.search.solve.exact.costs import TourCosts

__all__ = ["ils_tour", "node_matrix"]

#: Neighbours per node in the move lists.
NEIGHBOURS = 10
#: Largest position span of the three cuts of a double-bridge kick.
KICK_SPAN = 50


def node_matrix(costs: TourCosts) -> np.ndarray:
    """Dense ``N x N`` costs with the special node last; a missing or non-forced end edge of a
    route with fixed ends costs a surcharge larger than any route (kept out by the search)."""
    m = costs.size - 1
    d = np.empty((costs.size, costs.size))
    d[:m, :m] = costs.rows(np.arange(m))
    sp = costs.special.copy()
    if costs.forced:
        other = np.ones(m, dtype=bool)
        other[list(costs.forced)] = False
        sp[other] = 4.0 * costs.max_arc * costs.size + 1.0
    d[m, :m] = sp
    d[:m, m] = sp
    np.fill_diagonal(d, 0.0)
    return d


@njit(cache=True)
def _reverse(tour, pos, i, j):
    """Reverse tour positions i..j (circular); the shorter side is reversed (same cycle)."""
    n = len(tour)
    length = (j - i) % n + 1
    if 2 * length > n:
        i, j = (j + 1) % n, (i - 1) % n
        length = n - length
    for _ in range(length // 2):
        a, b = tour[i], tour[j]
        tour[i], tour[j] = b, a
        pos[b], pos[a] = i, j
        i = (i + 1) % n
        j = (j - 1) % n


@njit(cache=True)
def _move_segment(tour, pos, buf, s1, length, c, rev):
    """Move the segment of ``length`` nodes from ``s1`` to between ``c`` and its successor."""
    n = len(tour)
    p0 = pos[s1]
    k = 0
    q = (p0 + length) % n
    for _ in range(n - length):  # the rest, from the node after the segment to its predecessor
        node = tour[q]
        buf[k] = node
        k += 1
        if node == c:
            for t in range(length):
                idx = p0 + (length - 1 - t if rev else t)
                buf[k] = tour[idx % n]
                k += 1
        q = (q + 1) % n
    for t in range(n):
        tour[t] = buf[t]
        pos[buf[t]] = t


@njit(cache=True)
def _push(queue, inq, head_tail, v):
    if not inq[v]:
        n = len(queue)
        queue[head_tail[1] % n] = v
        head_tail[1] += 1
        inq[v] = True


@njit(cache=True)
def _two_opt_at(d, nbr, tour, pos, a, eps):
    """An improving 2-opt move at ``a``; returns the four end nodes (or -1)."""
    n = len(tour)
    for direction in (1, -1):
        b = tour[(pos[a] + direction) % n]
        dab = d[a, b]
        for c in nbr[a]:
            g1 = dab - d[a, c]
            if g1 <= eps:
                break
            e = tour[(pos[c] + direction) % n]
            if c == b or e == a:
                continue
            if g1 + d[c, e] - d[b, e] > eps:
                if direction == 1:
                    _reverse(tour, pos, pos[b], pos[c])
                else:
                    _reverse(tour, pos, pos[a], pos[e])
                return a, b, c, e
    return -1, -1, -1, -1


@njit(cache=True)
def _or_opt_at(d, nbr, tour, pos, buf, a, eps):
    """An improving Or-opt move of a segment starting or ending at ``a``."""
    n = len(tour)
    for length in range(1, 4):
        if length + 3 > n:
            break
        for shift in (0, length - 1):
            s1 = tour[(pos[a] - shift) % n]
            s2 = tour[(pos[s1] + length - 1) % n]
            p = tour[(pos[s1] - 1) % n]
            nx = tour[(pos[s2] + 1) % n]
            removed = d[p, s1] + d[s2, nx] - d[p, nx]
            for end in (s1, s2):
                for c in nbr[end]:
                    if d[end, c] >= removed - eps:
                        break
                    if (pos[c] - pos[s1]) % n < length:
                        continue  # c inside the segment
                    for side in (0, 1):  # insert after c, or before it
                        x = c if side == 0 else tour[(pos[c] - 1) % n]
                        y = tour[(pos[x] + 1) % n]
                        if x == s2 or y == s1:
                            continue
                        # orientation: ``end`` next to c
                        rev = (end == s1) != (side == 0)
                        first, last = (s2, s1) if rev else (s1, s2)
                        gain = removed + d[x, y] - d[x, first] - d[last, y]
                        if gain > eps:
                            _move_segment(tour, pos, buf, s1, length, x, rev)
                            return p, nx, x, y, s1, s2
    return -1, -1, -1, -1, -1, -1


@njit(cache=True)
def _local_search(d, nbr, tour, pos, buf, queue, inq, head_tail, eps):
    """2-opt + Or-opt until no queued node improves."""
    n = len(tour)
    while head_tail[0] < head_tail[1]:
        a = queue[head_tail[0] % n]
        head_tail[0] += 1
        inq[a] = False
        r = _two_opt_at(d, nbr, tour, pos, a, eps)
        if r[0] >= 0:
            for v in r:
                _push(queue, inq, head_tail, v)
            continue
        s = _or_opt_at(d, nbr, tour, pos, buf, a, eps)
        if s[0] >= 0:
            for v in s:
                _push(queue, inq, head_tail, v)


@njit(cache=True)
def _length(d, tour):
    total = 0.0
    n = len(tour)
    for i in range(n):
        total += d[tour[i], tour[(i + 1) % n]]
    return total


@njit(cache=True)
def _seed(seed):
    np.random.seed(seed)  # noqa: NPY002 - numba's own generator, seeded: deterministic


@njit(cache=True)
def _descend(d, nbr, tour, pos, buf, queue, inq, head_tail, eps):
    """Local search from ``tour`` with every node queued."""
    n = len(tour)
    for i in range(n):
        pos[tour[i]] = i
    for v in range(n):
        _push(queue, inq, head_tail, v)
    _local_search(d, nbr, tour, pos, buf, queue, inq, head_tail, eps)


@njit(cache=True)
def _kicks(d, nbr, tour, best, pos, buf, queue, inq, head_tail, kicks, best_len, eps):
    """``kicks`` double-bridge kicks from ``best`` (== ``tour``); returns the best length."""
    n = len(tour)
    span = min(KICK_SPAN, n - 2)
    for _ in range(kicks):
        # rotate by a random offset, then cut at 0 < i < j < k <= span: A B C D -> A C B D
        off = np.random.randint(n)  # noqa: NPY002
        i = 1 + np.random.randint(span - 2)  # noqa: NPY002
        j = i + 1 + np.random.randint(span - i - 1)  # noqa: NPY002
        k = j + 1 + np.random.randint(span - j)  # noqa: NPY002
        for t in range(n):
            buf[t] = tour[(off + t) % n]
        w = 0
        for a, b in ((0, i), (j, k), (i, j), (k, n)):
            for t in range(a, b):
                tour[w] = buf[t]
                w += 1
        for t in range(n):
            pos[tour[t]] = t
        for t in (0, i - 1, i, j - 1, j, k - 1, k % n, n - 1):
            _push(queue, inq, head_tail, buf[t])
        _local_search(d, nbr, tour, pos, buf, queue, inq, head_tail, eps)
        length = _length(d, tour)
        if length < best_len - eps:
            best_len = length
            best[:] = tour
        else:
            tour[:] = best
            for t in range(n):
                pos[tour[t]] = t
    return best_len


#: Kicks between two looks at the clock (and chances for a signal to stop the search).
CHUNK = 256


def ils_tour(
    costs: TourCosts,
    start: list[int],
    *,
    kicks: int,
    deadline: float,
    seed: int = 0,
    keep: dict | None = None,
) -> tuple[list[int], int]:
    """Improve ``start`` (a tour over the ``N`` nodes) by iterated 2-opt/Or-opt.

    Returns the best tour and the number of kicks made (``kicks`` unless the deadline came
    first). Needs the dense costs (``costs.dense`` or the quaternions of a set that fits).
    ``keep["tour"]``, when given, is the best tour so far at every moment (a live array), so
    that a caller stopped by a signal still has it.

    Examples
    --------
    >>> from routesearch.core.grids import random_orientations
    >>> from routesearch.search.solve.exact.costs import tour_costs
    >>> c = tour_costs(n=30, closed=True, start=None, end=None, q=random_orientations(30, 1))
    >>> t, k = ils_tour(c, list(range(30)), kicks=100, deadline=time.perf_counter() + 30)
    >>> sorted(t) == list(range(30)), c.tour_length(t) < c.tour_length(list(range(30)))
    (True, True)
    """
    d = node_matrix(costs)
    n = len(d)
    nbr = np.argsort(d + np.diag(np.full(n, np.inf)), axis=1, kind="stable")[
        :, : min(NEIGHBOURS, n - 1)
    ]
    nbr = np.ascontiguousarray(nbr, dtype=np.int64)
    tour = np.asarray(start, dtype=np.int64).copy()
    pos, buf, queue = (np.empty(n, np.int64) for _ in range(3))
    inq, head_tail = np.zeros(n, np.bool_), np.zeros(2, np.int64)
    _descend(d, nbr, tour, pos, buf, queue, inq, head_tail, 1e-12)
    best = tour.copy()
    if keep is not None:
        keep["tour"] = best
    best_len, done = _length(d, tour), 0
    _seed(int(seed))
    while n >= 8 and done < kicks and time.perf_counter() < deadline:
        step = min(CHUNK, kicks - done)
        best_len = _kicks(
            d, nbr, tour, best, pos, buf, queue, inq, head_tail, step, best_len, 1e-12
        )
        done += step
    return best.tolist(), int(done)
