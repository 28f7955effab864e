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
  stage. It runs when some unvisited vertex has at most :data:`BLOCK_DEGREE` unvisited
  neighbours or at most :data:`BLOCK_SIZE` vertices are left (a dense remainder is rarely cut;
  skipping a necessary test only keeps more moves, so it never biases).

Every route that can be completed passes these tests (``tests/test_estimate_smc.py`` checks it
against brute force), so pruning never removes a route: the estimator stays unbiased; it only
stops probes earlier that would have died later.

The proposal score of a kept move is ``rdeg[u] ** -beta`` (Warnsdorff's rule made random: a
vertex with few unvisited neighbours left is visited before it is cut off); with
``lookahead`` it is multiplied by the number of kept moves after ``u`` (and ``u`` is dropped if
there is none).
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["BLOCK_DEGREE", "BLOCK_SIZE", "advance", "children"]

#: The block test runs when some unvisited vertex has at most this many unvisited neighbours ...
BLOCK_DEGREE = 3
#: ... or when at most this many vertices are left (dense graphs are rarely cut before that).
BLOCK_SIZE = 24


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
    """The conditions of the module docstring for a move to ``u`` leaving ``m`` vertices."""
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
    return True


@njit(cache=True)
def _moves(h, vis, rd, roots, m, end, indptr, indices, ws, old1, out):
    """Kept moves of one state (head ``h``, -1 for the empty route) into ``out``; their number."""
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
    if low <= BLOCK_DEGREE or m <= BLOCK_SIZE:
        nb, ok = _blocks(indptr, indices, vis, ws)
    end_block = -1
    if end >= 0 and m >= 1:
        end_block = _end_block(end, nb, ws)
        ok = ok and end_block != -2
    if not ok:
        return 0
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
def _move(u, vis, rd, indptr, indices, step):
    """Visit ``u`` (``step = -1``) or undo that visit (``step = +1``)."""
    vis[u] = step < 0
    for p in range(indptr[u], indptr[u + 1]):
        rd[indices[p]] += step


@njit(cache=True)
def children(
    indptr, indices, visited, rdeg, heads, roots, m, end, beta, lookahead, cand, score, k, total
):
    """Kept moves and their proposal scores for every particle.

    Parameters
    ----------
    indptr, indices : int32 arrays
        The graph in CSR form.
    visited : bool (P, n); rdeg : int32 (P, n); heads : int64 (P,)
        Particle states (a head of -1 is the empty route: its moves are ``roots``).
    roots : int64 array
        First vertices allowed for the empty route.
    m : int
        Unvisited vertices left after the move.
    end : int
        Required last vertex, or -1.
    beta : float
        Exponent of the degree score.
    lookahead : bool
        Also list the kept moves after each move: a move with none is dropped, and the score is
        multiplied by their number.
    cand, score : (P, w) arrays, filled; k, total : (P,) arrays, filled
        Kept moves, their scores, their number and the sum of their scores.
    """
    n_part, n = visited.shape
    ws = np.zeros((10, n), dtype=np.int64)
    old1 = np.zeros(n, dtype=np.int64)
    first = np.zeros(n, dtype=np.int64)
    second = np.zeros(n, dtype=np.int64)
    for i in range(n_part):
        vis = visited[i]
        rd = rdeg[i]
        kk = _moves(heads[i], vis, rd, roots, m, end, indptr, indices, ws, old1, first)
        kept = 0
        tot = 0.0
        for j in range(kk):
            u = first[j]
            s = 1.0 if beta == 0.0 else max(rd[u], 1) ** -beta
            if lookahead and m >= 1:
                _move(u, vis, rd, indptr, indices, -1)
                k2 = _moves(u, vis, rd, roots, m - 1, end, indptr, indices, ws, old1, second)
                _move(u, vis, rd, indptr, indices, 1)
                if k2 == 0:
                    continue
                s *= k2
            cand[i, kept] = u
            score[i, kept] = s
            kept += 1
            tot += s
        k[i] = kept
        total[i] = tot


@njit(cache=True)
def advance(indptr, indices, visited, rdeg, heads, cand, score, k, total, uniforms, gprev):
    """Move every particle to one kept move drawn with probability ``score / total``.

    ``gprev[i]`` receives the score of the move made (the next stage divides by it); particles
    without a kept move (``k[i] == 0``) stay where they are.
    """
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
        _move(u, visited[i], rdeg[i], indptr, indices, -1)
