"""Proofs that no route exists, each in time linear in the graph, before any sampling.

A route with every step at the smallest distance is a Hamiltonian path of the graph of smallest
steps from an allowed first vertex to the required last one (:mod:`.target`). It cannot exist
when

* the graph is disconnected (an orientation with no neighbour at that distance is the common
  case on grids);
* more vertices have a single neighbour than the route has free ends (such a vertex can only
  be an end);
* the graph is bipartite and its sides differ by more than one vertex, or the fixed ends sit on
  sides that a path alternating between them cannot join;
* the necessary conditions of the smc method's pruning (:mod:`.smc.pruning`) keep no first
  move: a vertex left without a neighbour, a block-cut tree that is not a path, ...

Each gives its reason in words; None means none of them applies (not that a route exists).
"""

from __future__ import annotations

import numpy as np

from routesearch.search.estimate.smc.pruning import kept_moves, new_scratch
from routesearch.search.estimate.target import HamiltonTarget

__all__ = ["no_route_proof"]


def _fixed_ends(t: HamiltonTarget) -> set[int]:
    ends = set(t.roots.tolist()) if t.roots.size == 1 else set()
    return ends | ({t.end} if t.end >= 0 else set())


def _components(t: HamiltonTarget) -> str | None:
    if t.connected:
        return None
    alone = int(np.count_nonzero(t.degrees == 0))
    detail = f"; {alone:,} orientations have no neighbour at that distance" if alone else ""
    return f"the graph of smallest steps is disconnected{detail}"


def _single_neighbours(t: HamiltonTarget) -> str | None:
    ends = _fixed_ends(t)
    ones = [v for v in np.flatnonzero(t.degrees == 1).tolist() if v not in ends]
    room = 2 - len(ends)
    if len(ones) <= room:
        return None
    return (
        f"{len(ones):,} orientations have a single neighbour at the smallest distance, so each "
        f"must end the route, and it has {max(room, 0)} end(s) left to give"
    )


def _sides(t: HamiltonTarget) -> np.ndarray | None:
    """The side (0 or 1) of every vertex if the graph is bipartite (and connected), else None."""
    from scipy.sparse import csr_matrix
    from scipy.sparse.csgraph import breadth_first_order

    g = csr_matrix((np.ones(t.indices.size), t.indices, t.indptr), shape=(t.n, t.n))
    order, pred = breadth_first_order(g, 0, directed=False)
    side = np.zeros(t.n, dtype=np.int64)
    for v in order[1:]:  # breadth-first: a vertex's predecessor has its side already
        side[v] = 1 - side[pred[v]]
    rows = np.repeat(np.arange(t.n), np.diff(t.indptr))
    return None if np.any(side[rows] == side[t.indices]) else side


def _parity(t: HamiltonTarget) -> str | None:
    if t.n < 2:
        return None
    side = _sides(t)
    if side is None:
        return None
    big = int(side.sum() * 2 >= t.n)  # the larger side (either, when equal)
    sizes = (t.n - int(side.sum()), int(side.sum()))
    gap = abs(sizes[0] - sizes[1])
    if gap > 1:
        return (
            f"the graph of smallest steps is bipartite with sides of {sizes[0]:,} and "
            f"{sizes[1]:,} orientations, and a route alternates between them"
        )
    ends = sorted(_fixed_ends(t))
    if gap == 1 and any(side[e] != big for e in ends):
        return "the graph of smallest steps is bipartite and a fixed end lies on the smaller side"
    if gap == 0 and len(ends) == 2 and side[ends[0]] == side[ends[1]]:
        return "the graph of smallest steps is bipartite and both fixed ends lie on one side"
    return None


def _pruning(t: HamiltonTarget) -> str | None:
    if t.n < 2:
        return None
    vis = np.zeros(t.n, dtype=np.bool_)
    rd = t.degrees.copy()
    out = np.zeros(t.n, dtype=np.int64)
    graph = (t.indptr, t.indices, t.roots, t.end)
    scratch = new_scratch(t.indptr, t.indices)
    if kept_moves(-1, vis, rd, t.n - 1, graph, scratch, out, True) > 0:
        return None
    return (
        "no first step passes the necessary conditions of a route (a cut orientation inside "
        "the graph of smallest steps, or one whose neighbours cannot all be passed through)"
    )


def no_route_proof(target: HamiltonTarget) -> str | None:
    """Why ``target`` has no Hamiltonian path, proved, or None when no check applies.

    Examples
    --------
    >>> from routesearch.search.estimate.target import hamilton_target
    >>> star = np.zeros((4, 4), dtype=bool); star[0, 1:] = star[1:, 0] = True
    >>> no_route_proof(hamilton_target(star))[:17]
    '3 orientations ha'
    >>> k4 = np.ones((4, 4), dtype=bool) & ~np.eye(4, dtype=bool)
    >>> no_route_proof(hamilton_target(k4)) is None
    True
    """
    for check in (_components, _single_neighbours, _parity, _pruning):
        why = check(target)
        if why is not None:
            return why
    return None
