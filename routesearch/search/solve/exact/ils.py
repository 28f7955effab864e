"""Iterated local search for the first tour when LKH-3 is not installed (own code, MIT-clean).

Sequential 2-opt and 3-opt moves (Lin-Kernighan's move to depth 3, :mod:`.lk`) and Or-opt
(segments of 1-3 nodes, either way round) over nearest-neighbour lists with a queue of nodes to
look at (don't-look bits), restarted from local double-bridge kicks (two adjacent segments
within :data:`KICK_SPAN` positions swap places); a kicked tour is kept only when it is shorter
(or, on sets with tied distances, no longer: :func:`tied`), else undone from a journal of what
the kick changed. Memory is O(N K): the costs come from the
stored matrix when the set is small enough to keep one, else from the quaternions on the fly,
and the neighbour lists from a k-d tree, so sets of thousands of orientations need no
``N x N`` table. Moves and kicks are local (a segment moves by shifting the shorter side; a
reversal takes the shorter side).

The number of kicks is fixed by the caller, so the same seed gives the same tour; the deadline
is only a safety stop. Lengths inside are float64 sums of the real arcs, tracked by the gains of
the moves; the caller re-evaluates the final tour with a correctly rounded sum.
"""

from __future__ import annotations

import time

import numpy as np
from numba import njit

from routesearch.search.solve.exact.costs import TourCosts, nearest_neighbours
from routesearch.search.solve.exact.lk import arc, keep_changes, place, three_opt_at, undo

__all__ = [
    "compiled_loaded",
    "cost_arrays",
    "guided_neighbours",
    "ils_tour",
    "neighbour_lists",
    "tied",
]

#: Neighbours per node in the move lists.
NEIGHBOURS = 10
#: Kicks over the whole tour (every other one) up to this many nodes: each costs O(N).
WIDE_MAX = 5000
#: Every this many kicks, one spans the whole tour (sets up to WIDE_MAX). From the same start
#: and 30 s (15 s on 1,000) of kicks, every 8th against every 2nd: hopf:2 583.5725 / 583.5851
#: rad, 40 clusters of 100 42.54 / 43.33, 20 clusters of 50 17.57 / 17.75, random 1000 153.14 /
#: 153.06 (random sets above WIDE_MAX have none).
WIDE_EVERY = 8
#: Kicks that leave the length unchanged (within :data:`EPS`) are kept, not undone, on sets
#: where at least this share of the orientations have two of their nearest others at the same
#: distance (the Hopf grids: all of them; random and clustered sets: none). On such plateaus
#: the search must move sideways: hopf:2 from nearest neighbour, 30 s of kicks, 583.5725 ->
#: 583.5471 rad (the Held-Karp bound 583.5396); on clustered sets keeping them cost 0.5 %.
TIED_SHARE = 0.5
#: Largest position span of the two segments of a kick.
KICK_SPAN = 50
#: Most passes of the first descent over every node.
DESCENTS = 20
#: Nodes the first descent looks at between two looks at the clock.
LOOKS = 2000
#: Smallest gain of a move (radians): below it, rounding.
EPS = 1e-12


def tied(costs: TourCosts) -> bool:
    """Whether at least :data:`TIED_SHARE` of the orientations have two of their
    :data:`NEIGHBOURS` nearest others at the same distance (within :data:`EPS`).

    Examples
    --------
    >>> from routesearch.core.grids import hopf_grid, random_orientations
    >>> from routesearch.search.solve.exact.costs import tour_costs
    >>> def costs(q):
    ...     return tour_costs(n=len(q), closed=True, start=None, end=None, q=q)
    >>> tied(costs(hopf_grid(1))), tied(costs(random_orientations(500, 1)))
    (True, False)
    """
    m = costs.size - 1
    if m < 3:
        return False
    near = nearest_neighbours(costs, NEIGHBOURS)
    d = costs.edge_cost(np.repeat(np.arange(m), near.shape[1]), near.ravel()).reshape(near.shape)
    return bool(np.mean(np.any(np.diff(d, axis=1) <= EPS, axis=1)) >= TIED_SHARE)


def _special_costs(costs: TourCosts) -> np.ndarray:
    """The special node's costs, a surcharge larger than any route on a missing or non-forced
    end edge (so that the search keeps fixed ends)."""
    sp = np.where(np.isfinite(costs.special), costs.special, 0.0)
    if costs.forced:
        other = np.ones(len(sp), dtype=bool)
        other[list(costs.forced)] = False
        sp[other] = 4.0 * costs.max_arc * costs.size + 1.0
    return sp


def cost_arrays(costs: TourCosts) -> tuple:
    """``(dense, q, special, quotient, group)`` for the compiled cost (:func:`.lk.arc`): the
    ``N x N`` node matrix when the costs are stored (else an empty one), the quaternions (else
    an empty array), the special node's costs (:func:`_special_costs`), the symmetry group the
    arcs from the quaternions are misorientations under (else an empty array).

    Examples
    --------
    >>> from routesearch.core.grids import random_orientations
    >>> from routesearch.search.solve.exact.costs import tour_costs
    >>> c = tour_costs(n=5, closed=False, start=None, end=None, q=random_orientations(5, 1))
    >>> [a.shape for a in cost_arrays(c)[:3]]
    [(6, 6), (0, 4), (5,)]
    """
    m = costs.size - 1
    sp = _special_costs(costs)
    if costs.dense is not None:
        dense = np.empty((m + 1, m + 1))
        dense[:m, :m] = costs.dense
        dense[m, :m] = dense[:m, m] = sp
        dense[m, m] = 0.0
        q = np.zeros((0, 4))
    else:
        dense, q = np.zeros((0, 0)), np.ascontiguousarray(costs.quaternions()[:m], dtype=float)
    group = np.zeros((0, 4)) if costs.group is None else costs.group
    return dense, q, sp, costs.metric == "quotient", group


def neighbour_lists(costs: TourCosts, k: int = NEIGHBOURS) -> np.ndarray:
    """``(N, k + 1)`` neighbour lists of the tour nodes, nearest first, ``-1`` padded.

    Orientations get their ``k`` nearest orientations with the special node merged in at its
    cost (the dummy of a route costs 0 to any allowed end, so it comes first); the special node
    gets its ``k`` cheapest edges.
    """
    sp = _special_costs(costs)
    m = costs.size - 1
    k = max(1, min(k, m - 1))
    near = nearest_neighbours(costs, k)  # (m, k), by cost
    near_cost = costs.edge_cost(np.repeat(np.arange(m), k), near.ravel()).reshape(m, k)
    out = np.full((m + 1, k + 1), -1, dtype=np.int64)
    at = (near_cost <= sp[:, None]).sum(axis=1)  # where the special node goes in each list
    for v in range(m):
        a = int(at[v])
        out[v, :a] = near[v, :a]
        if a < k or sp[v] <= near_cost[v, -1]:
            out[v, a] = m
            out[v, a + 1 :] = near[v, a:]
        else:
            out[v, a:k] = near[v, a:]
    out[m, :k] = np.argsort(sp, kind="stable")[:k]
    return out


def guided_neighbours(costs: TourCosts, nbr: np.ndarray, ei, ej) -> np.ndarray:
    """The lists ``nbr`` (see :func:`neighbour_lists`) with the partners ``ej[k]`` of nodes
    ``ei[k]`` merged in, each list sorted by cost again (the moves stop at the first neighbour
    dearer than the edge they would remove) and ``-1`` padded."""
    n = costs.size
    rows = np.repeat(np.arange(n), nbr.shape[1])
    a = np.concatenate([rows, np.asarray(ei, dtype=np.int64)])
    b = np.concatenate([nbr.ravel(), np.asarray(ej, dtype=np.int64)])
    ok = (b >= 0) & (a != b)
    pairs = np.unique(np.stack([a[ok], b[ok]], axis=1), axis=0)
    a, b = pairs[:, 0], pairs[:, 1]
    sp = _special_costs(costs)
    on_sp = (a == n - 1) | (b == n - 1)
    c = np.empty(len(a))
    c[on_sp] = sp[np.where(a == n - 1, b, a)[on_sp]]
    c[~on_sp] = costs.edge_cost(a[~on_sp], b[~on_sp])
    order = np.lexsort((b, c, a))
    a, b = a[order], b[order]
    start = np.searchsorted(a, np.arange(n))
    rank = np.arange(len(a)) - start[a]
    out = np.full((n, int(rank.max()) + 1), -1, dtype=np.int64)
    out[a, rank] = b
    return out


@njit(cache=True)
def _move_segment(tr, buf, s1, length, x, rev):
    """Move the segment of ``length`` nodes from ``s1`` to between ``x`` and its successor,
    shifting whichever side between them is shorter."""
    tour, pos = tr[0], tr[1]
    n = len(tour)
    ps = pos[s1]
    for t in range(length):
        buf[t] = tour[(ps + (length - 1 - t if rev else t)) % n]
    px = pos[x]
    forward = (px - (ps + length - 1)) % n  # nodes after the segment up to x
    backward = (ps - px - 1) % n  # nodes after x up to the segment
    if forward <= backward:
        for t in range(forward):  # they move back by ``length``
            p = (ps + length + t) % n
            place(tr, (p - length) % n, tour[p])
        start = (px - length + 1) % n
    else:
        for t in range(backward):  # they move on by ``length``
            p = (ps - 1 - t) % n
            place(tr, (p + length) % n, tour[p])
        start = (px + 1) % n
    for t in range(length):
        place(tr, (start + t) % n, buf[t])


@njit(cache=True, inline="always")
def _push(queue, inq, state, v):
    if not inq[v]:
        n = len(queue)
        queue[state[1] % n] = v
        state[1] += 1
        inq[v] = True


@njit(cache=True)
def _or_opt_at(cm, nbr, tr, buf, ends, a, eps):
    """An improving Or-opt move of a segment starting or ending at ``a``; its gain (0: none)."""
    tour, pos = tr[0], tr[1]
    n = len(tour)
    for length in range(1, 4):
        if length + 3 > n:
            break
        for shift in (0, length - 1):
            s1 = tour[(pos[a] - shift) % n]
            s2 = tour[(pos[s1] + length - 1) % n]
            p = tour[(pos[s1] - 1) % n]
            nx = tour[(pos[s2] + 1) % n]
            removed = arc(cm, p, s1) + arc(cm, s2, nx) - arc(cm, p, nx)
            for end in (s1, s2):
                for c in nbr[end]:
                    if c < 0 or arc(cm, end, c) >= removed - eps:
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
                        gain = removed + arc(cm, x, y) - arc(cm, x, first) - arc(cm, last, y)
                        if gain > eps:
                            _move_segment(tr, buf, s1, length, x, rev)
                            ends[0], ends[1], ends[2], ends[3] = p, nx, x, y
                            ends[4], ends[5] = s1, s2
                            return gain
    return 0.0


@njit(cache=True)
def _local_search(cm, nbr, tr, ws, depth, eps, looks):
    """Sequential 2-opt (and 3-opt when ``depth`` is 3) and Or-opt until no queued node
    improves or ``looks`` nodes were looked at (the queue kept for the next call); returns the
    total gain. ``ws`` is the work space ``(buf, queue, inq, state, ends)``: a segment's copy,
    the queue of nodes to look at, and a move's nodes."""
    buf, queue, inq, state, ends = ws
    n = len(queue)
    total = 0.0
    stop = state[0] + looks
    while state[0] < state[1] and state[0] < stop:
        a = queue[state[0] % n]
        state[0] += 1
        inq[a] = False
        g = three_opt_at(cm, nbr, tr, ends, a, depth, eps)
        if g <= 0.0:
            g = _or_opt_at(cm, nbr, tr, buf, ends, a, eps)
        if g > 0.0:
            total += g
            for t in range(6):
                _push(queue, inq, state, ends[t])
    return total


@njit(cache=True)
def _seed(seed):
    np.random.seed(seed)  # noqa: NPY002 - numba's own generator, seeded: deterministic


@njit(cache=True)
def _queue_all(tr, ws):
    """Every node's position, and every node queued."""
    tour, pos = tr[0], tr[1]
    for i in range(len(tour)):
        pos[tour[i]] = i
        _push(ws[1], ws[2], ws[3], tour[i])


def _descend(cm, nbr, tr, ws, deadline: float) -> None:
    """Local search from the tour with every node queued, again while a pass gains (a node
    looked at before its neighbourhood changed is not looked at again within a pass), until
    the deadline: the clock is read every :data:`LOOKS` nodes (a descent from the greedy route
    of 10^5 nodes takes seconds)."""
    state = ws[3]
    for _ in range(DESCENTS):
        _queue_all(tr, ws)
        gained = 0.0
        while state[0] < state[1] and time.perf_counter() < deadline:
            gained += _local_search(cm, nbr, tr, ws, DEPTH, EPS, LOOKS)
            _LOADED[0] = True
        if gained <= EPS or time.perf_counter() >= deadline:
            break
    tr[4][0] = 0  # the journal starts here


@njit(cache=True)
def _kick(cm, tr, ws, span):
    """Swap two adjacent segments within ``span`` positions; returns the length added."""
    tour = tr[0]
    buf, queue, inq, state = ws[0], ws[1], ws[2], ws[3]
    n = len(tour)
    off = np.random.randint(n)  # noqa: NPY002
    i = 1 + np.random.randint(span - 2)  # noqa: NPY002
    j = i + 1 + np.random.randint(span - i - 1)  # noqa: NPY002
    k = j + 1 + np.random.randint(span - j)  # noqa: NPY002
    # A = ..off+i-1 | B = off+i..off+j-1 | C = off+j..off+k-1 | D = off+k..  ->  A C B D
    a0, b0, b1 = tour[(off + i - 1) % n], tour[(off + i) % n], tour[(off + j - 1) % n]
    c0, c1, d0 = tour[(off + j) % n], tour[(off + k - 1) % n], tour[(off + k) % n]
    added = arc(cm, a0, c0) + arc(cm, c1, b0) + arc(cm, b1, d0)
    added -= arc(cm, a0, b0) + arc(cm, b1, c0) + arc(cm, c1, d0)
    for t in range(k - i):
        buf[t] = tour[(off + i + t) % n]
    w = 0
    for t in range(j - i, k - i):
        place(tr, (off + i + w) % n, buf[t])
        w += 1
    for t in range(j - i):
        place(tr, (off + i + w) % n, buf[t])
        w += 1
    for v in (a0, b0, b1, c0, c1, d0):
        _push(queue, inq, state, v)
    return added


@njit(cache=True)
def _kicks(cm, nbr, tr, best, ws, kicks, depth, eps):
    """Kicks ``first .. first + count - 1`` (``kicks = (first, count, wide_every, span,
    plateau)``: every ``wide_every``-th kick spans the whole tour, the others ``span``
    positions; ``plateau``: keep kicks that leave the length unchanged) from ``best`` (== the
    tour); returns the total shortening. A kick that does not pay is undone from the journal
    (what it changed), else kept in ``best``."""
    tour, pos = tr[0], tr[1]
    n = len(tour)
    first, count, wide_every, span0, plateau = kicks
    span = min(span0, n - 2)
    gained = 0.0
    for t in range(first, first + count):
        # every WIDE_EVERY-th kick spans the whole tour (sets up to WIDE_MAX): on clustered sets the
        # order of whole clusters changes only by such moves
        wide = n <= WIDE_MAX and wide_every > 0 and t % wide_every == wide_every - 1
        added = _kick(cm, tr, ws, n - 2 if wide else span)
        g = _local_search(cm, nbr, tr, ws, depth, eps, 1 << 62)  # to the end
        if g - added > eps or (plateau and g - added >= -eps):
            gained += g - added
            keep_changes(tr, best)
        elif not undo(tr):  # the journal overflowed: back to the copy
            tour[:] = best
            for p in range(n):
                pos[tour[p]] = p
    return gained


#: Most kicks between two looks at the clock (and chances for a signal to stop the search).
CHUNK = 1024
#: Seconds a chunk of kicks should take: the deadline is kept to about this (a kick at 10^5
#: nodes takes about a millisecond).
CHUNK_SECONDS = 0.02
#: Depth of the sequential moves: 3 (3-opt, :func:`.lk.three_opt_at`) or 2 (2-opt only).
DEPTH = 3


def ils_tour(
    costs: TourCosts,
    start: list[int],
    *,
    kicks: int,
    deadline: float,
    seed: int = 0,
    keep: dict | None = None,
    nbr: np.ndarray | None = None,
) -> tuple[list[int], int]:
    """Improve ``start`` (a tour over the ``N`` nodes) by iterated 3-opt/Or-opt.

    Returns the best tour and the number of kicks made (``kicks`` unless the deadline came
    first). Works on the stored costs or, for large sets, on the quaternions (memory O(N)).
    ``keep["tour"]``, when given, is the best tour so far at every moment (a live array), so
    that a caller stopped by a signal still has it. ``nbr`` reuses :func:`neighbour_lists`.

    Examples
    --------
    >>> from routesearch.core.grids import random_orientations
    >>> from routesearch.search.solve.exact.costs import tour_costs
    >>> c = tour_costs(n=30, closed=True, start=None, end=None, q=random_orientations(30, 1))
    >>> t, k = ils_tour(c, list(range(30)), kicks=100, deadline=time.perf_counter() + 30)
    >>> sorted(t) == list(range(30)), c.tour_length(t) < c.tour_length(list(range(30)))
    (True, True)
    """
    cm = cost_arrays(costs)
    n = costs.size
    nbr = neighbour_lists(costs) if nbr is None else nbr
    tour = np.asarray(start, dtype=np.int64).copy()
    pos, buf, queue, jpos, jold = (np.empty(n, np.int64) for _ in range(5))
    tr = (tour, pos, jpos, jold, np.zeros(1, np.int64))
    ws = (buf, queue, np.zeros(n, np.bool_), np.zeros(2, np.int64), np.zeros(6, np.int64))
    _descend(cm, nbr, tr, ws, deadline)
    plateau = tied(costs)
    best = tour.copy()
    if keep is not None:
        keep["tour"] = best
    done, step = 0, 16
    _seed(int(seed))
    while n >= 8 and done < kicks and (now := time.perf_counter()) < deadline:
        step = min(step, kicks - done)
        _kicks(cm, nbr, tr, best, ws, (done, step, WIDE_EVERY, KICK_SPAN, plateau), DEPTH, EPS)
        done += step
        # the next chunk sized to take about CHUNK_SECONDS, and no more than the time left
        rate = step / max(time.perf_counter() - now, 1e-6)
        left = min(CHUNK_SECONDS, deadline - time.perf_counter())
        step = int(min(CHUNK, max(1.0, rate * left)))
    return best.tolist(), int(done)


#: Whether this process has run the compiled search (see :func:`compiled_loaded`).
_LOADED = [False]


def compiled_loaded() -> bool:
    """Whether the compiled local search has run in this process (a call of :func:`ils_tour`
    whose deadline came before its first move does not count): its first run loads the
    compiled functions (0.25-0.7 s on the 2-core machine, seconds when it is loaded), which no
    deadline can interrupt; later runs start at once."""
    return _LOADED[0]
