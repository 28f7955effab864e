"""The vertex order of the frontier method and what happens at each of its steps.

:func:`frontier_plan` fixes, once per graph, everything :func:`.frontier.run_frontier` does the
same in every batch: a greedy vertex order that keeps the frontier small, the slot each vertex
occupies while on the frontier, the edges decided at each step, the vertices that leave, the
undecided edges left at each frontier vertex (for pruning) and the capped graph distances the
guide buckets fragment spans by.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit

from routesearch.search.estimate.target import HamiltonTarget

__all__ = ["PAIR_BUCKETS", "FrontierPlan", "PairDistances", "frontier_plan", "greedy_order"]

#: Graph distances between the two frontier ends of a fragment, bucketed 1, 2, .., PAIR_BUCKETS
#: (and more) for the guide: how far apart the ends are that must not be joined directly.
PAIR_BUCKETS = 6


@dataclass(frozen=True)
class FrontierPlan:
    """The vertex order and what happens at each step (the same for every batch).

    Attributes
    ----------
    order : ndarray of int64
        Vertices in processing order.
    slots : int
        Frontier slots needed (the largest frontier plus the new vertex).
    slot : ndarray of int64
        Slot of every vertex while it is on the frontier.
    back : tuple of ndarray
        Per step, the slots of the new vertex's processed neighbours (edges decided then).
    leaving : tuple of ndarray
        Per step, the vertices leaving the frontier (all their edges decided).
    remaining : ndarray, shape (n, slots)
        Undecided edges of the vertex in each slot after each step (for pruning).
    occupant : ndarray, shape (n, slots)
        The vertex in each slot after each step (-1: a free slot).
    required : ndarray of bool
        Vertices that must be route ends (a fixed start or end).
    free_ends : bool
        No end is fixed (directed routes are twice the paths).
    entry : ndarray of int8, shape (n, slots)
        Per step, the graph distance (capped at :data:`PAIR_BUCKETS`) from the vertex that
        enters the frontier to the vertex in each slot: the only distances the guide reads, so
        no n x n table is held (:class:`PairDistances`).
    """

    order: np.ndarray
    slots: int
    slot: np.ndarray
    back: tuple
    leaving: tuple
    remaining: np.ndarray
    occupant: np.ndarray
    required: np.ndarray
    free_ends: bool
    entry: np.ndarray


class PairDistances:
    """The capped graph distances between the vertices of every two slots, kept step by step.

    Step ``i`` sets the row and column of the slot its vertex enters from
    :attr:`FrontierPlan.entry`; every other pair of occupied slots is as before. Free slots
    hold stale values, which nothing reads (a fragment's ends are both on the frontier).
    """

    def __init__(self, plan: FrontierPlan, upto: int = -1):
        self.plan = plan
        self.table = np.zeros((plan.slots, plan.slots), dtype=np.int8)
        for i in range(upto + 1):
            self.enter(i)

    def enter(self, i: int) -> None:
        """The vertex of step ``i`` takes its slot."""
        s = self.plan.slot[self.plan.order[i]]
        self.table[s, :] = self.plan.entry[i]
        self.table[:, s] = self.plan.entry[i]

    def buckets(self) -> np.ndarray:
        """Bucket (0 .. PAIR_BUCKETS - 1) of the distance between the vertices of two slots."""
        return np.maximum(self.table.astype(np.int64) - 1, 0)


@njit(cache=True)
def _entry_distances(indptr, indices, order, occupant, cap):
    """Per step, the distance (breadth-first, capped at ``cap``) from the entering vertex to the
    vertex of each slot; O(vertices within ``cap`` steps) per step, no n x n table."""
    n, width = occupant.shape
    dist = np.full(indptr.size - 1, -1, dtype=np.int64)
    queue = np.empty(indptr.size - 1, dtype=np.int64)
    out = np.zeros((n, width), dtype=np.int8)
    for i in range(n):
        queue[0] = order[i]
        dist[order[i]] = 0
        head, tail = 0, 1
        while head < tail:
            x = queue[head]
            head += 1
            if dist[x] >= cap:
                continue
            for p in range(indptr[x], indptr[x + 1]):
                y = indices[p]
                if dist[y] < 0:
                    dist[y] = dist[x] + 1
                    queue[tail] = y
                    tail += 1
        for s in range(width):
            u = occupant[i, s]
            if u >= 0:
                out[i, s] = dist[u] if dist[u] >= 0 else cap
        for k in range(tail):
            dist[queue[k]] = -1
    return out


def greedy_order(indptr: np.ndarray, indices: np.ndarray, first: int = 0) -> np.ndarray:
    """A vertex order keeping the frontier small: each next vertex the one that leaves it smallest.

    Ties go to the vertex with more processed neighbours, then the smaller index (so the order
    is deterministic). Examples: 61 frontier vertices on the 120-cell's smallest-step graph
    (treewidth <= 70), 32 on the 600-cell's.

    Examples
    --------
    >>> ip = np.array([0, 1, 3, 5, 6]); ix = np.array([1, 0, 2, 1, 3, 2])  # the path 0-1-2-3
    >>> greedy_order(ip, ix).tolist()
    [0, 1, 2, 3]
    """
    n = indptr.size - 1
    done = np.zeros(n, dtype=bool)
    unprocessed = np.diff(indptr).astype(np.int64)
    on_frontier = np.zeros(n, dtype=bool)
    size = 0
    order: list[int] = []
    cand = {first}
    while len(order) < n:
        if not cand:
            cand = {int(np.flatnonzero(~done)[0])}
        best, best_key = -1, (0, 0, 0)
        for v in cand:
            nb = indices[indptr[v] : indptr[v + 1]]
            drop = int(np.count_nonzero(on_frontier[nb] & (unprocessed[nb] == 1)))
            key = (size - drop + int(unprocessed[v] > 0), -int(done[nb].sum()), v)
            if best < 0 or key < best_key:
                best, best_key = v, key
        v = best
        cand.discard(v)
        done[v] = True
        order.append(v)
        for x in indices[indptr[v] : indptr[v + 1]]:
            unprocessed[x] -= 1
            if on_frontier[x] and unprocessed[x] == 0:
                on_frontier[x] = False
                size -= 1
            if not done[x]:
                cand.add(int(x))
        if unprocessed[v] > 0:
            on_frontier[v] = True
            size += 1
    return np.array(order, dtype=np.int64)


def frontier_plan(target: HamiltonTarget) -> FrontierPlan:
    """The order and per-step bookkeeping of :func:`run_frontier` for ``target``.

    Examples
    --------
    >>> from routesearch.search.estimate.target import hamilton_target
    >>> k4 = np.ones((4, 4), dtype=bool) & ~np.eye(4, dtype=bool)
    >>> frontier_plan(hamilton_target(k4)).slots
    4
    """
    indptr, indices, n = target.indptr, target.indices, target.n
    order = greedy_order(indptr, indices)
    pos = np.empty(n, dtype=np.int64)
    pos[order] = np.arange(n)
    last = pos.copy()
    for v in range(n):
        nb = indices[indptr[v] : indptr[v + 1]]
        if nb.size:
            last[v] = max(last[v], int(pos[nb].max()))
    leaving_at: list[list[int]] = [[] for _ in range(n)]
    for v in range(n):
        leaving_at[last[v]].append(v)
    free: list[int] = []
    slots = 0
    slot = np.full(n, -1, dtype=np.int64)
    back, leaving = [], []
    undecided = np.diff(indptr).astype(np.int64)
    live: set[int] = set()
    rows = []  # per step: the frontier vertices and their undecided edges
    for i, v in enumerate(order):
        if free:
            s = free.pop()
        else:
            s, slots = slots, slots + 1
        slot[v] = s
        nb = indices[indptr[v] : indptr[v + 1]]
        earlier = nb[pos[nb] < i]
        back.append(slot[earlier].copy())
        undecided[earlier] -= 1
        undecided[v] -= earlier.size
        out = np.array(sorted(leaving_at[i], key=lambda x: pos[x]), dtype=np.int64)
        leaving.append(out)
        live.add(int(v))
        live.difference_update(out.tolist())
        on = np.array(sorted(live), dtype=np.int64)
        rows.append((on, undecided[on]))
        free.extend(int(slot[x]) for x in out)
        free.sort(reverse=True)  # reuse the smallest free slot first (deterministic)
    width = max(slots, 1)
    occupant = np.full((n, width), -1, dtype=np.int64)
    remaining = np.zeros((n, width), dtype=np.int64)
    for i, (on, und) in enumerate(rows):
        occupant[i, slot[on]] = on
        remaining[i, slot[on]] = und
    required = np.zeros(n, dtype=bool)
    free_ends = target.free_ends
    if not free_ends:
        required[target.roots] = True
        if target.end >= 0:
            required[target.end] = True
    entry = _entry_distances(target.indptr, target.indices, order, occupant, PAIR_BUCKETS)
    return FrontierPlan(
        order, width, slot, tuple(back), tuple(leaving), remaining, occupant, required,
        free_ends, entry,
    )  # fmt: skip
