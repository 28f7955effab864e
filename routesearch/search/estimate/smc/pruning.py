r"""Which one-step extensions of a partial route can still be completed (compiled with numba).

A partial route is a path ``x_0 .. x_t`` (its *head* ``x_t``) in the graph of smallest steps;
``R`` is the set of unvisited vertices, and ``rdeg[w] = |N(w) ∩ R|`` for every vertex. Moving to
an unvisited neighbour ``u`` of the head means that the rest of the route is a Hamiltonian path
of ``R`` starting at ``u`` (ending at ``end`` if it is fixed). A move is kept only if these
necessary conditions hold (``m = |R| - 1`` vertices are left after it):

* ``m = 0``: ``u`` is the required end (or no end is required);
* ``u`` is not the required end while ``m > 0``, and ``u`` has an unvisited neighbour;
* no vertex of ``R`` has ``rdeg = 0`` (it could only be the very last one), and no neighbour
  of ``u`` is left without a neighbour in ``R \ {u}`` (when ``m >= 2``);
* the vertices of degree 1 in ``R \ {u}`` are ends of the remaining path: with a fixed end,
  every one other than the end must be adjacent to ``u`` (the first vertex), at most one; with a
  free end, at most two, and at most one of them not adjacent to ``u``;
* the block-cut tree of ``R`` (its biconnected components, Tarjan's algorithm) is a path, and
  if ``R`` has more than one block, ``u`` is a non-cut vertex of an end block and ``end`` a
  non-cut vertex of the other one. This implies that ``R \ {u}`` is connected, and it is the
  same test for every move of a state, so it costs one depth-first search per particle and
  stage. On sparse graphs it runs when some unvisited vertex has at most :data:`BLOCK_DEGREE`
  unvisited neighbours or at most :data:`BLOCK_SIZE` vertices are left, on dense ones when at
  most :data:`DENSE_BLOCK_SIZE` are left (a dense remainder is rarely cut; skipping a
  necessary test only keeps more moves, so it never biases).
* *overload*: after the move, a vertex ``v`` of ``R' = R \\ {u}`` with ``rdeg[v] = 2`` (counted
  before the move: its edges into ``R'`` plus one to ``u`` if adjacent) uses both its edges unless
  it is the last vertex, so no vertex may have three such neighbours other than the end: with a
  fixed end, none (the end itself excepted); with a free end, none with four, at most one with
  three, and then no vertex of ``R'`` may be left with a single edge (it would be a second end).
* *forced edges* (:mod:`.forcing`): when the end is known, the propagation of forced and
  removed edges finds no contradiction.

The last two are void unless some unvisited vertex has at most 2 unvisited neighbours, and they
run only then. Every test is necessary, so any of them may be skipped without bias; together
they are what lets populations on sparse graphs such as the 120-cell (degree 4) finish: without
them, at 120 vertices left, the depth-first search of :func:`completable` proves nearly every
route of a population doomed within a few hundred nodes.

Every route that can be completed passes these tests (``tests/search/estimate/test_smc.py``
checks it against brute force), so pruning never removes a route: the estimator stays unbiased;
it only stops probes earlier that would have died later.

The proposal score of a kept move is ``rdeg[u] ** -beta`` (Warnsdorff's rule made random: a
vertex with few unvisited neighbours left is visited before it is cut off); with
``lookahead`` it is multiplied by the number of kept moves after ``u`` (and ``u`` is dropped if
there is none).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from routesearch.search.estimate.smc.forcing import (
    FORCING_ROWS,
    edge_workspace,
    forcing_ok,
    not_overloaded,
    overload_counts,
)

__all__ = [
    "BLOCK_DEGREE",
    "BLOCK_SIZE",
    "DENSE_BLOCK_SIZE",
    "SPARSE_DEGREE",
    "advance",
    "children",
    "kept_moves",
    "new_scratch",
    "visit",
]

#: On graphs of degree at most :data:`SPARSE_DEGREE` the block test runs when some unvisited
#: vertex has at most this many unvisited neighbours ...
BLOCK_DEGREE = 3
#: ... or when at most this many vertices are left.
BLOCK_SIZE = 24
#: On denser graphs it runs only when at most this many vertices are left: on the 600-cell
#: (degree 12) running it from 24 left, or wherever a vertex had 3 unvisited neighbours, took
#: 44 % of the sampling time without narrowing the spread (relative variance of a batch of
#: 1,000 over 100 batches: 0.0022 +- 0.0003 with it, 0.0023 +- 0.0003 from 12 left).
DENSE_BLOCK_SIZE = 12
#: The overload and forced-edge tests run on graphs of at most this degree: on the 120-cell
#: (degree 4) they are what lets populations finish; on the 600-cell (degree 12) they pruned
#: nothing that changed the spread and cost 30 % of the time (measured).
SPARSE_DEGREE = 6


@njit(cache=True)
def _blocks(indptr, indices, vis, ws):
    """Blocks (biconnected components) of the unvisited set ``R``, iterative Tarjan.

    Fills ``ws`` (rows: disc, low, it, stk, vstk, parent, below, block_of, bcut, btop) and returns
    ``(nblocks, ok)``: ``ok`` is False when the block-cut tree of ``R`` is not a path (a cut vertex
    in three blocks, a block with three cut vertices) or ``R`` is disconnected; then no
    Hamiltonian path of ``R`` exists. Afterwards ``ws[7, v]`` is the block of a vertex that is not
    a cut vertex, ``ws[6, v] >= 1`` marks cut vertices (the root's own test is ``>= 2``), and
    ``ws[8, b] <= 1`` marks the leaf blocks.
    """
    n = vis.size
    disc, low, it, stk, vstk, parent, below, block_of, bcut, btop = (
        ws[0],
        ws[1],
        ws[2],
        ws[3],
        ws[4],
        ws[5],
        ws[6],
        ws[7],
        ws[8],
        ws[9],
    )
    root = -1
    size = 0
    for v in range(n):
        disc[v] = -1
        below[v] = 0
        block_of[v] = -1
        if not vis[v]:
            size += 1
            if root < 0:
                root = v
    if size <= 1:
        return 0, True
    disc[root] = 0
    low[root] = 0
    clock = 1
    sp = 0
    stk[0] = root
    it[root] = indptr[root]
    parent[root] = -1
    vstk[0] = root
    vsp = 1
    nb = 0
    while sp >= 0:
        v = stk[sp]
        if it[v] < indptr[v + 1]:
            w = indices[it[v]]
            it[v] += 1
            if vis[w]:
                continue
            if disc[w] < 0:
                parent[w] = v
                disc[w] = clock
                low[w] = clock
                clock += 1
                it[w] = indptr[w]
                sp += 1
                stk[sp] = w
                vstk[vsp] = w
                vsp += 1
            elif w != parent[v] and disc[w] < low[v]:
                low[v] = disc[w]
            continue
        sp -= 1
        if sp < 0:
            break
        p = stk[sp]
        if low[v] < low[p]:
            low[p] = low[v]
        if low[v] >= disc[p]:
            below[p] += 1
            cuts = 0
            while True:
                vsp -= 1
                w = vstk[vsp]
                block_of[w] = nb
                if below[w] >= 1:
                    cuts += 1
                    if below[w] > 1:
                        return nb + 1, False  # w lies in three or more blocks
                if w == v:
                    break
            bcut[nb] = cuts
            btop[nb] = p
            nb += 1
    if clock < size or below[root] > 2:
        return nb, False
    for b in range(nb):
        if btop[b] != root or below[root] >= 2:
            bcut[b] += 1
        if bcut[b] > 2:
            return nb, False
        if btop[b] == root and below[root] == 1:
            block_of[root] = b
    if below[root] == 1:
        below[root] = 0  # a root in one block is not a cut vertex
    return nb, True


@njit(cache=True)
def _end_block(v, nb, ws):
    """Block of ``v`` if ``v`` may be an end of a Hamiltonian path of ``R`` (else -2; -1: any)."""
    if nb <= 1:
        return -1
    if ws[6, v] >= 1 or ws[8, ws[7, v]] > 1:
        return -2  # a cut vertex, or inside the chain of blocks: never an end
    return ws[7, v]


@njit(cache=True)
def _feasible(u, m, end, indptr, indices, vis, rdeg, old1, n_old1, nb, end_block, ws):
    """The conditions of the module docstring for a move to ``u`` leaving ``m`` vertices.

    ``old1[:n_old1]``: the vertices of ``R`` with one unvisited neighbour; ``nb``,
    ``end_block``: from the block test. Flat arguments, as in :func:`_kept`."""
    if m == 0:
        return end < 0 or u == end
    if u == end or rdeg[u] == 0:
        return False
    bu = _end_block(u, nb, ws)
    if bu == -2 or (bu >= 0 and bu == end_block):
        return False
    if m == 1:
        return True
    # degree-1 vertices of R other than u stay (not adjacent to u, else they drop to 0)
    o = 0
    for j in range(n_old1):
        w = old1[j]
        if w != u and w != end:
            o += 1
    new = 0
    for p in range(indptr[u], indptr[u + 1]):
        w = indices[p]
        if vis[w]:
            continue
        d = rdeg[w]
        if d == 1:
            return False  # w would have no neighbour left in R'
        if d == 2 and w != end:
            new += 1
    if end >= 0:
        if o > 0 or new > 1:
            return False
    elif o > 1 or o + new > 2:
        return False
    if ws[11, ws.shape[1] - 1] == 0:  # no overloaded vertex (always so off sparse graphs):
        return True  # skip the call, which costs ~15 % of the sampling time on the 600-cell
    return not_overloaded(u, end, o, indptr, indices, vis, rdeg, ws)


@njit(cache=True)
def new_scratch(indptr, indices):
    """Scratch arrays ``(ws, old1, es, fw)`` for :func:`kept_moves` on this graph."""
    n = indptr.size - 1
    ws = np.zeros((12, n), dtype=np.int64)
    es = edge_workspace(indptr, indices)
    fw = np.zeros((FORCING_ROWS, n + 1), dtype=np.int64)
    return ws, np.zeros(n, dtype=np.int64), es, fw


@njit(cache=True)
def kept_moves(h, vis, rd, m, graph, scratch, out, sparse_tests):
    """Kept moves of one state (head ``h``, -1 for the empty route) into ``out``; their number.

    ``m``: unvisited vertices left after the move; ``graph``: ``(indptr, indices, roots,
    end)``, the CSR graph, the first vertices allowed and the required last one (-1: any);
    ``scratch`` from :func:`new_scratch`; ``out`` int64 of size ``n``; ``sparse_tests``: run
    the overload and forced-edge tests (see :data:`SPARSE_DEGREE`)."""
    indptr, indices, roots, end = graph
    ws, old1, es, fw = scratch
    return _kept(h, vis, rd, roots, m, end, indptr, indices, ws, old1, out, es, fw, sparse_tests)


@njit(cache=True)
def _kept(h, vis, rd, roots, m, end, indptr, indices, ws, old1, out, es, fw, sparse_tests):
    """:func:`kept_moves` with its tuples unpacked: the hot path, where passing the tuples of
    arrays down cost a fifth of the sampling time on the 600-cell (measured)."""
    n = vis.size
    n_old1 = 0
    zeros = 0
    low = n
    for w in range(n):
        if not vis[w]:
            d = rd[w]
            if d == 1:
                old1[n_old1] = w
                n_old1 += 1
            elif d == 0:
                zeros += 1
            low = min(low, d)
    # a vertex of R with no unvisited neighbour can only be the very last one
    if m >= 1 and zeros > 0:
        return 0
    nb, ok = 1, True
    if m <= DENSE_BLOCK_SIZE or (sparse_tests and (low <= BLOCK_DEGREE or m <= BLOCK_SIZE)):
        nb, ok = _blocks(indptr, indices, vis, ws)
    end_block = -1
    if end >= 0 and m >= 1:
        end_block = _end_block(end, nb, ws)
        ok = ok and end_block != -2
    if not ok:
        return 0
    # both tests below are void unless some unvisited vertex has at most 2 unvisited neighbours
    sparse = sparse_tests and low <= 2
    if sparse and h >= 0 and m >= 2 and not forcing_ok(h, end, vis, rd, indptr, indices, es, fw):
        return 0
    ws[11, n - 1] = 0
    if sparse:
        overload_counts(vis, rd, indptr, indices, ws)
    kk = 0
    n_opts = roots.size if h < 0 else indptr[h + 1] - indptr[h]
    for j in range(n_opts):
        u = roots[j] if h < 0 else indices[indptr[h] + j]
        if vis[u]:
            continue
        if _feasible(u, m, end, indptr, indices, vis, rd, old1, n_old1, nb, end_block, ws):
            out[kk] = u
            kk += 1
    return kk


@njit(cache=True)
def visit(u, vis, rd, indptr, indices, step):
    """Visit ``u`` (``step = -1``) or undo that visit (``step = +1``)."""
    vis[u] = step < 0
    for p in range(indptr[u], indptr[u + 1]):
        rd[indices[p]] += step


@njit(cache=True)
def children(graph, particles, m, rule, moves):
    """Kept moves and their proposal scores for every particle.

    Parameters
    ----------
    graph : tuple
        ``(indptr, indices, roots, end)``: the graph in CSR form (int32 arrays), the first
        vertices allowed for the empty route (int64) and the required last vertex (-1: any).
    particles : tuple
        ``(visited, rdeg, heads)``: bool ``(P, n)``, int32 ``(P, n)`` and int64 ``(P,)``; a head
        of -1 is the empty route (its moves are ``roots``).
    m : int
        Unvisited vertices left after the move.
    rule : tuple
        ``(beta, lookahead, sparse_tests)``: the score of a move is ``rdeg[u] ** -beta``;
        with ``lookahead`` it is multiplied by the number of kept moves after it (a move with
        none is dropped); ``sparse_tests`` runs the overload and forced-edge tests
        (:data:`SPARSE_DEGREE`).
    moves : tuple
        ``(cand, score, k, total)``, filled: the kept moves ``(P, w)``, their scores ``(P, w)``,
        their number ``(P,)`` and the sum of the scores ``(P,)``.
    """
    indptr, indices, roots, end = graph
    visited, rdeg, heads = particles
    beta, lookahead, sparse_tests = rule
    cand, score, k, total = moves
    ws, old1, es, fw = new_scratch(indptr, indices)
    n = visited.shape[1]
    first = np.zeros(n, dtype=np.int64)
    second = np.zeros(n, dtype=np.int64)
    for i in range(visited.shape[0]):
        vis = visited[i]
        rd = rdeg[i]
        kk = _kept(
            heads[i], vis, rd, roots, m, end, indptr, indices, ws, old1, first, es, fw, sparse_tests
        )
        kept = 0
        tot = 0.0
        for j in range(kk):
            u = first[j]
            s = 1.0 if beta == 0.0 else max(rd[u], 1) ** -beta
            if lookahead and m >= 1:
                visit(u, vis, rd, indptr, indices, -1)
                k2 = _kept(
                    u, vis, rd, roots, m - 1, end, indptr, indices, ws, old1, second, es, fw,
                    sparse_tests,
                )  # fmt: skip
                visit(u, vis, rd, indptr, indices, 1)
                if k2 == 0:
                    continue
                s *= k2
            cand[i, kept] = u
            score[i, kept] = s
            tot += s
            kept += 1
        k[i] = kept
        total[i] = tot


@njit(cache=True)
def advance(graph, particles, moves, uniforms, gprev):
    """Move every particle to one kept move drawn with probability ``score / total``.

    ``gprev[i]`` receives the score of the move made (the next stage divides by it); particles
    without a kept move (``k[i] == 0``) stay where they are.
    """
    indptr, indices = graph[0], graph[1]
    visited, rdeg, heads = particles
    cand, score, k, total = moves
    for i in range(visited.shape[0]):
        if k[i] == 0:
            continue  # a dead particle (weight 0) waits for the next resampling
        r = uniforms[i] * total[i]
        j = 0
        acc = score[i, 0]
        while acc <= r and j < k[i] - 1:
            j += 1
            acc += score[i, j]
        u = cand[i, j]
        gprev[i] = score[i, j]
        heads[i] = u
        visit(u, visited[i], rdeg[i], indptr, indices, -1)
