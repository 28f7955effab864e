"""Minimum cuts of small weighted graphs, compiled: Gusfield's cut tree by augmenting paths.

The exact blossom separation (:mod:`.blossoms`) needs a Gomory-Hu cut tree of each fractional
component of an LP solution: ``k - 1`` maximum flows on a graph of ``k`` nodes (tens to a few
hundred). One scipy ``maximum_flow`` call costs about a millisecond there, nearly all of it in
building sparse matrices; here every flow runs on one set of compiled arrays (shortest
augmenting paths, Edmonds & Karp), on the real weights.

The cuts are only candidates: every inequality built from them is checked on the LP solution
itself, so a residual capacity below :data:`EPS` counted as saturated costs nothing in rigour.
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["EPS", "gusfield"]

#: Residual capacities at most this are saturated.
EPS = 1e-12


def _arcs(k: int, a: np.ndarray, b: np.ndarray, w: np.ndarray):
    """Both arcs of every edge grouped by tail: ``(start, head, cap, rev)`` where ``rev`` is the
    index of each arc's reverse."""
    tail = np.concatenate([a, b]).astype(np.int64)
    head = np.concatenate([b, a]).astype(np.int64)
    cap = np.concatenate([w, w]).astype(float)
    m = len(a)
    twin = np.concatenate([np.arange(m, 2 * m), np.arange(m)])
    order = np.argsort(tail, kind="stable")
    where = np.empty(2 * m, dtype=np.int64)
    where[order] = np.arange(2 * m)
    start = np.searchsorted(tail[order], np.arange(k + 1)).astype(np.int64)
    return start, head[order], cap[order], where[twin[order]]


@njit(cache=True)
def _source_side(start, head, cap, rev, s, t, res, parent, arc, queue):
    """Maximum ``s``-``t`` flow by shortest augmenting paths on ``res`` (reset to ``cap``);
    returns the nodes reachable from ``s`` in the final residual graph."""
    k = len(start) - 1
    res[:] = cap
    while True:
        parent[:] = -1
        parent[s] = s
        head_q, tail_q = 0, 1
        queue[0] = s
        while head_q < tail_q and parent[t] == -1:
            u = queue[head_q]
            head_q += 1
            for e in range(start[u], start[u + 1]):
                v = head[e]
                if parent[v] == -1 and res[e] > EPS:
                    parent[v] = u
                    arc[v] = e
                    queue[tail_q] = v
                    tail_q += 1
        if parent[t] == -1:
            break
        f, v = np.inf, t
        while v != s:
            f = min(f, res[arc[v]])
            v = parent[v]
        v = t
        while v != s:
            res[arc[v]] -= f
            res[rev[arc[v]]] += f
            v = parent[v]
    side = np.zeros(k, dtype=np.bool_)
    for v in range(k):
        side[v] = parent[v] != -1
    return side


@njit(cache=True)
def _gusfield(start, head, cap, rev):
    k = len(start) - 1
    parent = np.zeros(k, dtype=np.int64)
    sides = np.zeros((max(k - 1, 0), k), dtype=np.bool_)
    sinks = np.zeros(max(k - 1, 0), dtype=np.int64)
    res = np.empty(len(cap))
    par = np.empty(k, dtype=np.int64)
    arc = np.empty(k, dtype=np.int64)
    queue = np.empty(k, dtype=np.int64)
    for s in range(1, k):
        t = parent[s]
        side = _source_side(start, head, cap, rev, s, t, res, par, arc, queue)
        sides[s - 1] = side
        sinks[s - 1] = t
        for v in range(k):
            if v != s and side[v] and parent[v] == t:
                parent[v] = s
        if side[parent[t]]:
            parent[s] = parent[t]
            parent[t] = s
    return sides, sinks, parent


def gusfield(k: int, a, b, w) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Gusfield's cut tree of the graph on nodes ``0..k-1`` with edges ``(a, b)`` of weights
    ``w`` (parallel edges add up): ``sides[s - 1]`` is the source side of a minimum cut
    between node ``s`` and ``sinks[s - 1]`` (its tree parent when it was cut), ``parent`` the
    final tree (node 0 its root, its own parent).

    Examples
    --------
    >>> # a path 0 - 1 - 2 with weights 2 and 1: {1, 2} is cut from 0 by 2, {2} from 1 by 1
    >>> sides, sinks, parent = gusfield(3, np.array([0, 1]), np.array([1, 2]), np.array([2.0, 1]))
    >>> sides.astype(int).tolist(), sinks.tolist()
    ([[0, 1, 1], [0, 0, 1]], [0, 1])
    """
    start, head, cap, rev = _arcs(k, np.asarray(a), np.asarray(b), np.asarray(w, dtype=float))
    return _gusfield(start, head, cap, rev)
