"""Routes from LP solutions: greedy on the LP's values, fragments joined, then local search.

On clustered sets the LP of the subtour/2-matching relaxation is nearly integral where the
local search is weakest: which clusters follow which, and where a route enters and leaves each.
A route built from the LP's values keeps those links: edges are taken by decreasing value
(then increasing cost) while every node has at most two and no cycle closes; the paths that
remain are joined end to end, cheapest link first; iterated local search (:mod:`.ils`) then
polishes it. Routes here are only ever upper bounds.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from routesearch.search.solve.exact.costs import TourCosts

__all__ = ["greedy_tour", "tour_from_edges"]


@njit(cache=True)
def _roots(root, vs):
    """The union-find root of each node ``vs[t]`` (paths halved on the way)."""
    out = np.empty(len(vs), dtype=np.int64)
    for t in range(len(vs)):
        v = vs[t]
        while root[v] != v:
            root[v] = root[root[v]]
            v = root[v]
        out[t] = v
    return out


@njit(cache=True)
def _add_all(root, deg, adj, a, b):
    """Add the edges ``(a[t], b[t])`` in order, each only if both ends have degree < 2 and it
    closes no cycle."""
    for t in range(len(a)):
        u, v = a[t], b[t]
        if u == v or deg[u] >= 2 or deg[v] >= 2:
            continue
        r = _roots(root, np.array([u, v]))
        ru, rv = r[0], r[1]
        if ru == rv:
            continue
        root[ru] = rv
        adj[u, deg[u]] = v
        adj[v, deg[v]] = u
        deg[u] += 1
        deg[v] += 1


class _Fragments:
    """Union-find over nodes with degree counts: paths grown edge by edge (compiled)."""

    def __init__(self, n: int):
        self.root = np.arange(n, dtype=np.int64)
        self.deg = np.zeros(n, dtype=np.int64)
        self.adj = np.full((n, 2), -1, dtype=np.int64)

    def add_all(self, a, b) -> None:
        _add_all(self.root, self.deg, self.adj, np.asarray(a, np.int64), np.asarray(b, np.int64))

    def groups(self, v: np.ndarray) -> np.ndarray:
        return _roots(self.root, np.asarray(v, dtype=np.int64))


#: Up to this many free path ends the paths are joined by comparing every pair of ends (a
#: million pairs at most; the 2,131 ends of the greedy route on random 32,000 took 2.7 s by all
#: pairs, 0.1 s by the k-d tree, whose route was no longer).
ALL_PAIRS_MAX = 1000


def _free_ends(fr: _Fragments) -> tuple[np.ndarray, np.ndarray]:
    ends = np.nonzero(fr.deg < 2)[0]
    return ends, fr.groups(ends)


def _link(fr: _Fragments, a, b, c) -> None:
    order = np.lexsort((b, a, c))
    fr.add_all(a[order], b[order])


def _join(costs: TourCosts, fr: _Fragments) -> None:
    """Join the paths end to end (cheapest link first) into one Hamiltonian path: by every pair
    of free ends when they are few, else by each end's nearest free ends (a k-d tree over the
    ends' quaternions, more neighbours each round), so memory stays O(ends)."""
    n = costs.size
    k = 8
    while True:
        ends, groups = _free_ends(fr)
        if len(np.unique(groups)) <= 1:
            return
        if len(ends) <= ALL_PAIRS_MAX or costs.q is None:
            a, b = np.repeat(ends, len(ends)), np.tile(ends, len(ends))
        else:
            a, b = _near_ends(costs, ends, k)
            k *= 2
        ga, gb = groups[np.searchsorted(ends, a)], groups[np.searchsorted(ends, b)]
        a, b = a[ga != gb], b[ga != gb]
        _link(fr, a, b, _pair_costs(costs, a, b, n))


def _near_ends(costs: TourCosts, ends: np.ndarray, k: int) -> tuple[np.ndarray, np.ndarray]:
    """Pairs (end, one of its ``k`` nearest free ends); the special node pairs with every end."""
    from routesearch.core.neighbours import OrientationTree

    sp = costs.size - 1
    pts = ends[ends < costs.n]  # orientations (the dummy of an open route has no quaternion)
    tree = OrientationTree(costs.quaternions()[pts], costs.metric, costs.group)
    idx, _ = tree.query(min(k, len(pts) - 1))
    a = np.repeat(pts, idx.shape[1])
    b = pts[idx.ravel()]
    if not costs.closed and sp in ends:  # the dummy of an open route: an edge to every end
        a = np.concatenate([a, np.full(len(pts), sp)])
        b = np.concatenate([b, pts])
    return a, b


def _pair_costs(costs: TourCosts, a, b, n) -> np.ndarray:
    """Edge costs with an impossible edge (no end edge of the dummy) made dearest."""
    c = costs.edge_cost(a, b)
    big = 4.0 * costs.max_arc * n + 1.0
    return np.where(np.isfinite(c), c, big)


def greedy_tour(costs: TourCosts, ei, ej, x) -> list[int]:
    """A tour over the ``N`` nodes from LP values ``x`` on edges ``(ei, ej)``.

    Forced end edges are taken first; then edges by decreasing ``x`` (increasing cost among
    equals); the resulting paths are joined into one cycle.

    Examples
    --------
    >>> from routesearch.core.grids import random_orientations
    >>> from routesearch.search.solve.exact.costs import tour_costs
    >>> c = tour_costs(n=6, closed=True, start=None, end=None, q=random_orientations(6, 1))
    >>> sorted(greedy_tour(c, np.array([0, 1]), np.array([1, 2]), np.array([1.0, 0.5])))
    [0, 1, 2, 3, 4, 5]
    """
    n = costs.size
    fr = _Fragments(n)
    forced = np.asarray(costs.forced, dtype=np.int64)
    fr.add_all(np.full(len(forced), n - 1), forced)
    ei, ej, x = np.asarray(ei), np.asarray(ej), np.asarray(x)
    use = (x > 1e-6) & (ei != ej)
    ei, ej, x = ei[use], ej[use], x[use]
    order = np.lexsort((_pair_costs(costs, ei, ej, n), -x))
    fr.add_all(ei[order], ej[order])
    _join(costs, fr)
    ends = np.nonzero(fr.deg < 2)[0]
    if len(ends) == 2:  # close the path into a cycle
        fr.adj[ends[0], 1] = ends[1]
        fr.adj[ends[1], 1] = ends[0]
    return _walk(fr.adj, n).tolist()


@njit(cache=True)
def _walk(adj, n):
    tour = np.empty(n, dtype=np.int64)
    tour[0], prev, node = n - 1, -1, n - 1
    for t in range(1, n):
        nxt = adj[node, 0] if adj[node, 0] != prev else adj[node, 1]
        tour[t] = nxt
        prev, node = node, nxt
    return tour


def tour_from_edges(size: int, edges: list[tuple[int, int]]) -> list[int]:
    """The tour (from the special node ``size - 1``) of a Hamiltonian cycle's edges."""
    nbr: dict[int, list[int]] = {v: [] for v in range(size)}
    for a, b in edges:
        nbr[a].append(b)
        nbr[b].append(a)
    tour, prev, node = [size - 1], None, size - 1
    for _ in range(size - 1):
        nxt = nbr[node][0] if nbr[node][0] != prev else nbr[node][1]
        tour.append(nxt)
        prev, node = node, nxt
    return tour
