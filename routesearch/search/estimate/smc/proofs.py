"""Proofs that a partial route cannot be completed, by exhaustive search (compiled with numba).

:func:`completable` is a depth-first search over the kept moves of :mod:`.pruning`. It is the
diagnostic that showed where populations on the 120-cell die: before the overload and
forced-edge tests, nearly every route of a population with 120 of 300 vertices left was proved
doomed within a few hundred nodes, long before the population's particles ran out of moves.
Running it inside the estimator (as pruning with a node budget) was measured too: it costs
about forty times the sampling and did not make the batch estimates agree, so the estimator
uses the cheap tests only.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from routesearch.search.estimate.smc.pruning import kept_moves, new_scratch, visit

__all__ = ["completable"]


@njit(cache=True)
def completable(h, vis, rd, m, graph, budget):
    """Whether the route with head ``h`` (``m`` unvisited vertices) can be completed.

    Depth-first search over the kept moves (the conditions above at every node), the move to
    the vertex with the fewest unvisited neighbours first. Returns 1 (a completion was found),
    0 (the search was exhausted: none exists, a proof) or -1 (more than ``budget`` nodes: not
    known). ``graph`` is ``(indptr, indices, roots, end)`` as for :func:`.pruning.kept_moves`;
    ``vis`` and ``rd`` are restored before it returns.
    """
    if m == 0:
        return 1
    indptr, indices, roots, _ = graph
    n = vis.size
    scratch = new_scratch(indptr, indices)
    width = 0
    for v in range(n):
        width = max(width, indptr[v + 1] - indptr[v])
    width = max(width, roots.size)
    opts = np.zeros((m + 1, width), dtype=np.int64)
    nopt = np.zeros(m + 1, dtype=np.int64)
    pos = np.zeros(m + 1, dtype=np.int64)
    path = np.zeros(m + 1, dtype=np.int64)
    buf = np.zeros(n, dtype=np.int64)
    depth = 0
    head = h
    nodes = 0
    result = 0
    while True:
        # list and order the kept moves of the current node (fewest unvisited neighbours first)
        kk = kept_moves(head, vis, rd, m - depth - 1, graph, scratch, buf, True)
        for a in range(kk):
            best = a
            for b in range(a + 1, kk):
                if rd[buf[b]] < rd[buf[best]]:
                    best = b
            buf[a], buf[best] = buf[best], buf[a]
            opts[depth, a] = buf[a]
        nopt[depth] = kk
        pos[depth] = 0
        nodes += 1
        # advance to the next untried move, backtracking as needed
        while depth >= 0 and pos[depth] >= nopt[depth]:
            depth -= 1
            if depth >= 0:
                visit(path[depth], vis, rd, indptr, indices, 1)
        if depth < 0:
            result = 0
            break
        if nodes > budget:
            result = -1
            for d in range(depth - 1, -1, -1):
                visit(path[d], vis, rd, indptr, indices, 1)
            break
        u = opts[depth, pos[depth]]
        pos[depth] += 1
        visit(u, vis, rd, indptr, indices, -1)
        path[depth] = u
        head = u
        depth += 1
        if depth == m:
            result = 1
            for d in range(depth - 1, -1, -1):
                visit(path[d], vis, rd, indptr, indices, 1)
            break
    return result
