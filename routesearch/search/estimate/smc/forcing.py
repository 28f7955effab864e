r"""Forced edges: a necessary condition for completing a partial route (compiled with numba).

The rest of a partial route with head ``h`` and unvisited set ``R`` is a Hamiltonian path of
``H = R ∪ {h}`` from ``h`` to an end ``e``: ``h`` and ``e`` have one path edge, every other
vertex two. When ``e`` is known (a fixed end, or with free ends the one vertex of ``R`` that has
a single edge left in ``H``, which can only be the end), the classic propagation of
Hamiltonian-cycle solvers applies:

* a vertex with as many available edges as path edges uses all of them (they are *forced*);
* a vertex with as many forced edges as path edges uses no other (those are *removed*, and its
  neighbours lose an available edge);
* a vertex with more forced edges than path edges, or fewer available than path edges, or a
  forced edge closing a cycle, or forced edges joining ``h`` to ``e`` before every vertex is on
  them, shows that no completion exists.

Every step keeps every Hamiltonian path of ``H`` from ``h`` to ``e`` (each forced edge is in all
of them, each removed edge in none), so a contradiction proves that the route cannot be
completed; the pruning built on it (:mod:`.pruning`) never removes a completable route. Cost:
each edge changes state at most twice, so ``O(|E(H)|)`` per route.
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = [
    "FORCING_ROWS",
    "adjacent",
    "edge_workspace",
    "forced_edges_consistent",
    "forcing_ok",
    "not_overloaded",
    "overload_counts",
]

#: Rows of the vertex workspace this module uses (after the rows of :mod:`.pruning`).
FORCING_ROWS = 6


@njit(cache=True)
def edge_workspace(indptr, indices):
    """``(2, nnz)`` int64: row 0 the CSR slot of the reverse edge, row 1 scratch (edge states)."""
    nnz = indices.size
    es = np.zeros((2, nnz), dtype=np.int64)
    for v in range(indptr.size - 1):
        for p in range(indptr[v], indptr[v + 1]):
            w = indices[p]
            for q in range(indptr[w], indptr[w + 1]):
                if indices[q] == v:
                    es[0, p] = q
                    break
    return es


@njit(cache=True)
def _find(parent, v):
    while parent[v] != v:
        parent[v] = parent[parent[v]]
        v = parent[v]
    return v


@njit(cache=True)
def forced_edges_consistent(h, e, vis, indptr, indices, es, fw):
    """False if the propagation of the module docstring finds a contradiction.

    Parameters
    ----------
    h : int
        Head (visited, >= 0).
    e : int
        The end (unvisited).
    vis : bool (n,)
        Visited vertices (``R`` is the rest).
    indptr, indices : int32 arrays
        The graph.
    es : int64 (2, nnz)
        From :func:`edge_workspace` (row 1 is overwritten).
    fw : int64 (FORCING_ROWS, n + 1)
        Scratch.
    """
    n = vis.size
    qn = n + 1
    avail, forced, parent, size, queue, inq = fw[0], fw[1], fw[2], fw[3], fw[4], fw[5]
    total = 0
    for v in range(n):
        inq[v] = 0
        if vis[v] and v != h:
            continue
        total += 1
        parent[v] = v
        size[v] = 1
        forced[v] = 0
        a = 0
        for p in range(indptr[v], indptr[v + 1]):
            w = indices[p]
            inside = (not vis[w]) or w == h
            es[1, p] = 0 if inside else 2
            a += inside
        avail[v] = a
    head, tail = 0, 0
    for v in range(n):
        if not vis[v] or v == h:
            queue[tail] = v
            tail = (tail + 1) % qn
            inq[v] = 1
    while head != tail:
        v = queue[head]
        head = (head + 1) % qn
        inq[v] = 0
        req = 1 if (v == h or v == e) else 2  # noqa: SIM109 (numba)
        if forced[v] > req or avail[v] < req:
            return False
        if avail[v] == req and forced[v] < req:
            new_state = 1  # force every available edge
        elif forced[v] == req and avail[v] > req:
            new_state = 2  # remove every edge that is not forced
        else:
            continue
        for p in range(indptr[v], indptr[v + 1]):
            if es[1, p] != 0:
                continue
            w = indices[p]
            es[1, p] = new_state
            es[1, es[0, p]] = new_state
            if new_state == 1:
                forced[v] += 1
                forced[w] += 1
                a, b = _find(parent, v), _find(parent, w)
                if a == b:
                    return False  # a cycle of forced edges
                if size[a] < size[b]:
                    a, b = b, a
                parent[b] = a
                size[a] += size[b]
                if size[a] < total and _find(parent, h) == _find(parent, e):
                    return False  # h joined to e by forced edges that miss some vertex
            else:
                avail[v] -= 1
                avail[w] -= 1
            if inq[w] == 0:
                inq[w] = 1
                queue[tail] = w
                tail = (tail + 1) % qn
        if inq[v] == 0:
            inq[v] = 1
            queue[tail] = v
            tail = (tail + 1) % qn
    return True


@njit(cache=True)
def adjacent(a, b, indptr, indices):
    """Whether ``b`` is a neighbour of ``a``."""
    for p in range(indptr[a], indptr[a + 1]):  # noqa: SIM110 (numba)
        if indices[p] == b:
            return True
    return False


@njit(cache=True)
def not_overloaded(u, end, o, indptr, indices, vis, rdeg, ws):
    """The overload test of :mod:`.pruning` for a move to ``u`` (``ws[10]``, ``ws[11]``
    from :func:`overload_counts`; ``o``: vertices left with one edge, which must be the end)."""
    g = ws[10]
    over = ws[11]
    n_over = over[over.size - 1]
    u2 = rdeg[u] == 2
    e2 = end >= 0 and end != u and not vis[end] and rdeg[end] == 2
    x = 0
    for j in range(n_over):
        w = over[j]
        if w == u:
            continue
        gw = g[w]
        if u2 and adjacent(w, u, indptr, indices):
            gw -= 1
        if e2 and adjacent(w, end, indptr, indices):
            gw -= 1
        if end >= 0:
            if gw >= 3:
                return False
        elif gw >= 4:
            return False
        elif gw == 3:
            x += 1
    return x == 0 or (end < 0 and x == 1 and o == 0)


@njit(cache=True)
def overload_counts(vis, rd, indptr, indices, ws):
    """``ws[10, w]``: unvisited neighbours of ``w`` with ``rdeg`` 2; ``ws[11]``: the vertices
    where it is at least 3 (their number in the last cell)."""
    n = vis.size
    g = ws[10]
    over = ws[11]
    for w in range(n):
        g[w] = 0
    for v in range(n):
        if not vis[v] and rd[v] == 2:
            for p in range(indptr[v], indptr[v + 1]):
                w = indices[p]
                if not vis[w]:
                    g[w] += 1
    k = 0
    for w in range(n):
        if not vis[w] and g[w] >= 3 and k < n - 1:
            over[k] = w
            k += 1
    over[n - 1] = k


@njit(cache=True)
def forcing_ok(h, end, vis, rd, indptr, indices, es, fw):
    """:func:`forced_edges_consistent` when the end is known (fixed, or the one
    unvisited vertex with a single edge left); True otherwise."""
    e = end
    if e < 0:
        for v in range(vis.size):
            if not vis[v] and rd[v] + adjacent(v, h, indptr, indices) == 1:
                if e >= 0:
                    return True  # two candidates: left to the degree test
                e = v
        if e < 0:
            return True
    return forced_edges_consistent(h, e, vis, indptr, indices, es, fw)
