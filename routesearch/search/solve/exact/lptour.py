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

from routesearch.search.solve.exact.costs import TourCosts

__all__ = ["greedy_tour"]


class _Fragments:
    """Union-find over nodes with degree counts: paths grown edge by edge."""

    def __init__(self, n: int):
        self.root = np.arange(n)
        self.deg = np.zeros(n, dtype=np.int64)
        self.adj: list[list[int]] = [[] for _ in range(n)]

    def find(self, v: int) -> int:
        while self.root[v] != v:
            self.root[v] = self.root[self.root[v]]
            v = int(self.root[v])
        return v

    def add(self, a: int, b: int) -> bool:
        if a == b or self.deg[a] >= 2 or self.deg[b] >= 2:
            return False
        ra, rb = self.find(a), self.find(b)
        if ra == rb:
            return False
        self.root[ra] = rb
        self.deg[a] += 1
        self.deg[b] += 1
        self.adj[a].append(b)
        self.adj[b].append(a)
        return True


def _join(costs: TourCosts, fr: _Fragments) -> None:
    """Join the paths end to end (cheapest link first) into one Hamiltonian path."""
    n = costs.size
    while True:
        ends = np.nonzero(fr.deg < 2)[0]
        groups = np.array([fr.find(int(v)) for v in ends])
        if len(np.unique(groups)) <= 1:
            return
        a = np.repeat(ends, len(ends))
        b = np.tile(ends, len(ends))
        ok = groups[np.repeat(np.arange(len(ends)), len(ends))] != np.tile(groups, len(ends))
        a, b = a[ok], b[ok]
        c = _pair_costs(costs, a, b, n)
        for k in np.lexsort((b, a, c)).tolist():
            fr.add(int(a[k]), int(b[k]))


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
    for f in costs.forced:
        fr.add(n - 1, int(f))
    ei, ej, x = np.asarray(ei), np.asarray(ej), np.asarray(x)
    use = x > 1e-6
    ei, ej, x = ei[use], ej[use], x[use]
    cost = _pair_costs(costs, ei, ej, n)
    for k in np.lexsort((cost, -x)).tolist():
        fr.add(int(ei[k]), int(ej[k]))
    _join(costs, fr)
    ends = np.nonzero(fr.deg < 2)[0]
    if len(ends) == 2:  # close the path into a cycle
        fr.adj[int(ends[0])].append(int(ends[1]))
        fr.adj[int(ends[1])].append(int(ends[0]))
    tour, prev, node = [n - 1], -1, n - 1
    for _ in range(n - 1):
        nxt = fr.adj[node][0] if fr.adj[node][0] != prev else fr.adj[node][1]
        tour.append(nxt)
        prev, node = node, nxt
    return tour
