"""The Held-Karp 1-tree bound without an n x n table: Kruskal below a threshold, by radius queries.

For penalties ``pi``, edge ``ij`` costs ``w_ij = c_ij + pi_i + pi_j`` in the 1-tree. Pick a
threshold ``tau``. Every edge with ``w_ij < tau`` has ``c_ij < tau - pi_i - pi_j <= tau - pi_i -
min(pi)``, so a k-d tree radius query around each orientation (radius ``tau - pi_i - min(pi)``)
finds all of them without looking at every pair (Concorde prices its edges on coordinates the
same way). Kruskal's algorithm on those edges gives the forest ``F`` the minimum spanning tree
of the complete graph has below ``tau``; each of the ``k - 1`` tree edges still missing joins two
of its ``k`` components and weighs at least ``tau``. Hence

    MST >= w(F) + (k - 1) tau,

with equality when ``tau`` exceeds the tree's largest edge (then ``k = 1``). ``tau`` starts at
the largest edge of the minimum spanning tree of the candidate graph (which is then exact) and
is lowered only when the query would return too many pairs (clustered sets joined by a few long
edges): the bound stays valid, a little lower. The special node's two edges are the two
cheapest (O(n)). The rounding margin is the dense bound's (:func:`.onetree.bound_margin`).
"""

from __future__ import annotations

import math

import numpy as np

from routesearch.core.neighbours import OrientationTree
from routesearch.search.solve.exact.costs import TourCosts, nearest_neighbours
from routesearch.search.solve.exact.onetree import bound_margin, special_pair

__all__ = ["MAX_PAIRS_PER_NODE", "MIN_PAIRS", "SparseBound", "degree_bound", "sparse_bound"]

#: Most pairs per orientation the radius query may return (else the threshold is lowered),
#: and at least this many pairs in all (small sets: always the exact tree).
MAX_PAIRS_PER_NODE = 60
MIN_PAIRS = 2_000_000
#: Nearest neighbours per orientation in the graph whose spanning tree sets the first ``tau``
#: (the same lists as the local search's, :data:`.ils.NEIGHBOURS`).
NEIGHBOURS_FOR_TAU = 10


class SparseBound:
    """A 1-tree bound proved without an n x n table."""

    def __init__(self, value: float, bound: float, components: int, tau: float, pairs: int):
        self.value = value  # w(F) + (k - 1) tau + special edges - 2 sum(pi), before the margin
        self.bound = bound  # proved in real arithmetic
        self.components = components  # k: 1 when the forest is the whole minimum 1-tree
        self.tau = tau
        self.pairs = pairs  # edges the radius query returned

    @property
    def exact(self) -> bool:
        """Whether the forest is the minimum spanning tree of the complete graph."""
        return self.components == 1


def _forest(m: int, i, j, w) -> tuple[int, np.ndarray, np.ndarray]:
    """Kruskal forest of the edges ``(i, j)`` weighing ``w`` on ``m`` nodes: its number of
    components and its edges."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components, minimum_spanning_tree

    if not len(i):
        return m, i, j
    shift = 1.0 - float(w.min())  # scipy drops zero weights: make every weight positive
    g = coo_matrix((w + shift, (i, j)), shape=(m, m)).tocsr()
    t = minimum_spanning_tree(g).tocoo()
    k, _ = connected_components(t, directed=False)
    return int(k), t.row.astype(np.int64), t.col.astype(np.int64)


def _radius(tree: OrientationTree, pi: np.ndarray, tau: float, m: int) -> np.ndarray:
    """Query radius of each orientation for threshold ``tau`` (0 for the special one)."""
    out = np.zeros(tree.n)
    out[:m] = np.maximum(tau - pi - float(pi.min()), 0.0)
    return out


def _threshold(tree: OrientationTree, pi: np.ndarray, tau: float, m: int) -> float:
    """``tau`` lowered towards ``2 min(pi)`` (where every radius is 0) until the radius query
    returns at most :data:`MAX_PAIRS_PER_NODE` pairs per orientation."""
    floor = 2.0 * float(pi.min())
    for _ in range(16):
        cap = 2 * max(MAX_PAIRS_PER_NODE * m, MIN_PAIRS)
        if tree.count_within(_radius(tree, pi, tau, m)) <= cap:
            break
        tau = floor + 0.7 * (tau - floor)
    return tau


def sparse_bound(
    costs: TourCosts, pi: np.ndarray, tree: OrientationTree, tau: float | None = None
) -> SparseBound:
    """The 1-tree bound for penalties ``pi`` (one per non-special node), proved without an
    ``n x n`` table; ``tau`` defaults to a value that makes it exact (see the module note).

    Examples
    --------
    >>> from routesearch.core.grids import random_orientations
    >>> from routesearch.search.solve.exact.costs import tour_costs
    >>> from routesearch.search.solve.exact.onetree import one_tree
    >>> q = random_orientations(200, seed=2)
    >>> c = tour_costs(n=200, closed=True, start=None, end=None, q=q)
    >>> pi = np.zeros(199)
    >>> b = sparse_bound(c, pi, OrientationTree(q))
    >>> b.exact, bool(abs(b.value - one_tree(c, pi).value) < 1e-9)
    (True, True)
    """
    m = costs.size - 1
    pi = np.asarray(pi, dtype=float)
    if tau is None:
        # any connected candidate graph gives a tau above the tree's largest edge; the costs'
        # neighbour lists are kept from the search's set-up, so this costs no k-d tree pass
        idx = nearest_neighbours(costs, NEIGHBOURS_FOR_TAU)
        i = np.repeat(np.arange(m), idx.shape[1])
        j = idx.ravel()
        w = costs.edge_cost(i, j) + pi[i] + pi[j]
        k, ti, tj = _forest(m, i, j, w)
        tw = costs.edge_cost(ti, tj) + pi[ti] + pi[tj]
        top = math.pi + 2.0 * float(pi.max())  # above every edge
        tau = float(tw.max()) + 1e-12 * (1.0 + abs(float(tw.max()))) if k == 1 else top
    tau = _threshold(tree, pi, tau, m)
    i, j = tree.within(_radius(tree, pi, tau, m))
    keep = (i < m) & (j < m)
    i, j = i[keep], j[keep]
    w = costs.edge_cost(i, j) + pi[i] + pi[j]
    below = w < tau
    i, j, w = i[below], j[below], w[below]
    k, ti, tj = _forest(m, i, j, w)
    tw = costs.edge_cost(ti, tj) + pi[ti] + pi[tj]
    pair, f = special_pair(costs, pi)
    value = math.fsum(tw.tolist() + [f[pair[0]], f[pair[1]], (k - 1) * tau])
    value -= 2.0 * math.fsum(pi.tolist())
    bound = value - bound_margin(costs, pi, value) - 4.0 * 2.0**-53 * (k - 1) * abs(tau)
    return SparseBound(value, bound, k, tau, len(i))


def degree_bound(costs: TourCosts, tree: OrientationTree) -> float:
    """The degree bound from each orientation's two nearest others: in a closed tour every
    orientation has two steps, so twice the length is at least the sum of everyone's two
    shortest steps; an open route's two ends have one step each (less the two largest second
    steps). O(n log n), proved as the 1-tree bound is (a margin per step).

    Examples
    --------
    >>> from routesearch.core.grids import random_orientations
    >>> from routesearch.search.solve.exact.costs import tour_costs
    >>> q = random_orientations(50, seed=1)
    >>> c = tour_costs(n=50, closed=True, start=None, end=None, q=q)
    >>> t = OrientationTree(q)
    >>> degree_bound(c, t) <= sparse_bound(c, np.zeros(49), t).value
    True
    """
    _, arc = tree.query(2)
    d1, d2 = arc[:, 0], arc[:, -1]
    total = math.fsum(d1.tolist()) + math.fsum(d2.tolist())
    if not costs.closed:
        total -= float(np.sum(np.sort(d2)[-2:]))
    value = 0.5 * total
    n = len(d1)
    return value - n * (8.0 * 2.0**-53 * math.pi + 1e-14) - 4.0 * 2.0**-53 * abs(value)
