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

from routesearch.search.estimate.target import HamiltonTarget

__all__ = ["MAX_PAIR_VERTICES", "PAIR_BUCKETS", "FrontierPlan", "frontier_plan", "greedy_order"]

#: Graph distances between the two frontier ends of a fragment, bucketed 1, 2, .., PAIR_BUCKETS
#: (and more) for the guide: how far apart the ends are that must not be joined directly.
PAIR_BUCKETS = 6
#: Above this many vertices the guide does without the distance buckets (an n x n table).
MAX_PAIR_VERTICES = 5000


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
    distance : ndarray of int8, shape (n, n)
        Graph distances capped at :data:`PAIR_BUCKETS` (zeros above
        :data:`MAX_PAIR_VERTICES` vertices).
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
    distance: np.ndarray

    def pair_buckets(self, slot_vertex: np.ndarray) -> np.ndarray:
        """Bucket (0 .. PAIR_BUCKETS - 1) of the distance between the vertices of two slots."""
        sv = np.maximum(slot_vertex, 0)
        return np.maximum(self.distance[np.ix_(sv, sv)].astype(np.int64) - 1, 0)


def _capped_distances(target: HamiltonTarget) -> np.ndarray:
    n = target.n
    if n > MAX_PAIR_VERTICES:
        return np.zeros((1, 1), dtype=np.int8)
    from scipy.sparse import csr_matrix
    from scipy.sparse.csgraph import shortest_path

    g = csr_matrix((np.ones(target.indices.size), target.indices, target.indptr), shape=(n, n))
    d = shortest_path(g, unweighted=True, directed=False)
    return np.minimum(np.where(np.isfinite(d), d, PAIR_BUCKETS), PAIR_BUCKETS).astype(np.int8)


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
    free_ends = target.roots.size == n and target.end < 0
    if not free_ends:
        required[target.roots] = True
        if target.end >= 0:
            required[target.end] = True
    return FrontierPlan(
        order, width, slot, tuple(back), tuple(leaving), remaining, occupant, required,
        free_ends, _capped_distances(target),
    )  # fmt: skip
