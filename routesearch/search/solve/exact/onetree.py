"""Held-Karp 1-tree lower bounds with penalties, proved in real arithmetic.

For any penalties ``pi`` (one per non-special node, the special node's is 0), every tour has
length at least ``w(pi) = min over 1-trees T of sum_{ij in T} (c_ij + pi_i + pi_j) - 2 sum pi``:
a tour is a 1-tree (a spanning tree of the non-special nodes plus two edges at the special
node) in which every node has degree 2. Prim's algorithm on the floating-point modified costs
finds the minimum for those floats; each float differs from the real modified cost by at most
``2 u (|c| + 2 max|pi|)`` (u = 2**-53), so subtracting ``N`` times that, plus the error of the
correctly rounded sums (``math.fsum``) and a per-step allowance for the arc evaluation itself,
gives a bound that holds in real arithmetic (:func:`bound_margin`).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from routesearch.search.solve.exact.costs import TourCosts

__all__ = [
    "HeldKarp",
    "alpha_nearest",
    "OneTree",
    "bound_margin",
    "dense_proof",
    "held_karp",
    "one_tree",
    "sparse_one_tree",
    "special_pair",
]

UNIT_ROUNDOFF = 2.0**-53
#: Allowance per step for the arc itself being evaluated by another formula (BLAS vs ours).
ARC_ALLOWANCE = 1e-14


@dataclass
class OneTree:
    """A minimum 1-tree for penalties ``pi`` (floating-point weights)."""

    value: float  # w(pi) in floating point, before the margin
    parent: np.ndarray  # (N-1,) Prim parent of each non-special node, -1 at the root
    order: np.ndarray  # (N-1,) Prim order of the non-special nodes
    weight: np.ndarray  # (N-1,) modified cost of the edge to the parent (0 at the root)
    special_edges: tuple[int, int]  # the two neighbours of the special node
    degree: np.ndarray  # (N-1,) degree of each non-special node

    def edges(self) -> list[tuple[int, int]]:
        """Tree edges as (i, j) with the special node as ``N - 1``."""
        sp = len(self.parent)
        out = [(int(v), int(self.parent[v])) for v in self.order[1:]]
        return out + [(sp, j) for j in self.special_edges]


def special_pair(costs: TourCosts, pi: np.ndarray) -> tuple[tuple[int, int], np.ndarray]:
    """The two special edges of a minimum 1-tree: the forced ends, then the cheapest others."""
    f = costs.special + pi
    chosen = list(costs.forced)
    if len(chosen) < 2:
        g = f.copy()
        g[chosen] = math.inf
        chosen += [int(x) for x in np.argsort(g, kind="stable")[: 2 - len(chosen)]]
    return (int(chosen[0]), int(chosen[1])), f


def one_tree(costs: TourCosts, pi: np.ndarray) -> OneTree:
    """Minimum 1-tree for penalties ``pi`` by Prim's algorithm on the complete graph.

    Memory O(N) beyond the cost matrix (rows are computed on the fly for large sets).
    """
    m = costs.size - 1
    key = np.full(m, math.inf)
    parent = np.full(m, -1, dtype=np.int64)
    free = np.ones(m, dtype=bool)
    order = np.empty(m, dtype=np.int64)
    weight = np.zeros(m)
    v = 0
    for step in range(m):
        order[step] = v
        free[v] = False
        weight[v] = key[v] if step else 0.0
        if step == m - 1:
            break
        row = costs.rows(v)[0] + pi + pi[v]
        better = free & (row < key)
        key[better] = row[better]
        parent[better] = v
        v = int(np.argmin(np.where(free, key, math.inf)))
    pair, f = special_pair(costs, pi)
    degree = np.bincount(parent[parent >= 0], minlength=m) + (parent >= 0)
    degree[list(pair)] += 1
    value = math.fsum(weight.tolist() + [f[pair[0]], f[pair[1]]]) - 2.0 * math.fsum(pi.tolist())
    return OneTree(value, parent, order, weight, pair, degree)


def alpha_nearest(costs: TourCosts, tree: OneTree, pi: np.ndarray, k: int):
    """The ``k`` alpha-nearest others of each non-special node, as index arrays ``(i, j)``.

    Helsgaun's alpha-nearness (LKH, 2000): with the modified costs ``c' = c + pi_i + pi_j``,
    ``alpha(i, j) = c'_ij - beta(i, j)``, ``beta`` the largest modified cost on the path from
    ``i`` to ``j`` in the minimum spanning tree ``tree`` (the 1-tree for ``pi`` without its
    special node): how much the tree must grow to contain ``ij``. Edges that join clusters
    are alpha-near although no cluster member has them among its nearest, which is what the
    local search's move lists lack on clustered sets. Stored matrices only: O(N^2) time and
    memory.

    Examples
    --------
    >>> from routesearch.search.solve.exact.costs import tour_costs
    >>> from routesearch.core.grids import random_orientations
    >>> c = tour_costs(n=30, closed=True, start=None, end=None, q=random_orientations(30, 1))
    >>> pi = np.zeros(29)
    >>> i, j = alpha_nearest(c, one_tree(c, pi), pi, 3)
    >>> len(i), bool(np.all(i != j))
    (87, True)
    """
    if costs.dense is None:
        raise ValueError("alpha_nearest needs the stored cost matrix")
    m = costs.size - 1
    alpha = costs.dense + pi[:, None] + pi[None, :]
    # Kruskal's order on the tree's edges: the edge that joins two groups is the largest on
    # the tree path of every pair across them, so it is their beta
    child = np.nonzero(tree.parent >= 0)[0]
    members = [[v] for v in range(m)]
    group = np.arange(m)
    for v in child[np.argsort(tree.weight[child], kind="stable")]:
        a, b = int(group[v]), int(group[tree.parent[v]])
        if len(members[a]) < len(members[b]):
            a, b = b, a
        big, small = members[a], members[b]
        w = tree.weight[v]
        alpha[np.ix_(big, small)] -= w
        alpha[np.ix_(small, big)] -= w
        big.extend(small)
        group[small] = a
        members[b] = []
    np.fill_diagonal(alpha, math.inf)
    k = max(1, min(k, m - 1))
    near = np.argpartition(alpha, k - 1, axis=1)[:, :k]
    return np.repeat(np.arange(m), k), near.ravel()


def bound_margin(costs: TourCosts, pi: np.ndarray, value: float) -> float:
    """What to subtract from a float 1-tree value so that it bounds the real minimum.

    Each of the ``N`` modified costs carries at most ``2u(|c| + 2 max|pi|)``; the two
    ``fsum`` results and their difference at most ``u`` relative each; each arc may differ
    from another evaluation of it by :data:`ARC_ALLOWANCE`.
    """
    big = costs.max_arc + 2.0 * float(np.max(np.abs(pi), initial=0.0))
    n = costs.size
    sums = 4.0 * UNIT_ROUNDOFF * (abs(value) + 2.0 * float(np.sum(np.abs(pi))) + n * big)
    return n * (2.0 * UNIT_ROUNDOFF * big + ARC_ALLOWANCE) + sums


@dataclass
class HeldKarp:
    """Outcome of the subgradient ascent."""

    bound: float  # proved lower bound (real arithmetic) on every tour
    pi: np.ndarray
    tree: OneTree | None  # minimum 1-tree of the complete graph for pi (None: sparse proof)
    iterations: int
    is_tour: bool  # the best 1-tree is a tour (then it is optimal)


def sparse_one_tree(costs: TourCosts, pi: np.ndarray, cand: tuple) -> tuple[float, np.ndarray]:
    """Value and degrees of the minimum 1-tree restricted to candidate edges (a heuristic guide:
    its value is at least the complete graph's)."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import minimum_spanning_tree

    i, j, c = cand
    m = costs.size - 1
    w = c + pi[i] + pi[j]
    shift = 1.0 - float(w.min())  # scipy drops zero weights: make every weight positive
    tree = minimum_spanning_tree(coo_matrix((w + shift, (i, j)), shape=(m, m)).tocsr()).tocoo()
    degree = np.bincount(tree.row, minlength=m) + np.bincount(tree.col, minlength=m)
    pair, f = special_pair(costs, pi)
    degree[list(pair)] += 1
    value = float(tree.data.sum()) - shift * len(tree.data) + f[pair[0]] + f[pair[1]]
    return value - 2.0 * float(pi.sum()), degree


def dense_proof(costs: TourCosts, pi: np.ndarray) -> tuple[float, OneTree]:
    """The bound proved for ``pi`` by the minimum 1-tree of the complete graph, and the tree."""
    tree = one_tree(costs, pi)
    return tree.value - bound_margin(costs, pi, tree.value), tree


def _ascent(costs, tree_fn, pi, upper, deadline, max_iter, on_progress=None, prove=None, **kw):
    """Polyak-step subgradient ascent; returns (best value, best pi, iterations).

    ``on_progress(bound)`` gets, every ``every`` seconds (keyword, default 10), the bound
    proved on the complete graph for the best penalties so far (the ascent's own values may
    come from candidates), unless less than ``prove_seconds`` (keyword) are left before the
    deadline: a proof takes that long, and the deadline holds.
    """
    every, prove_seconds = kw.get("every", 10.0), kw.get("prove_seconds", 0.0)
    m = costs.size - 1
    last = time.perf_counter()
    best, best_pi = -math.inf, pi.copy()
    lam, stall, g_prev = 1.0, 0, np.zeros(m)
    patience = max(20, min(50, m // 4))
    it = 0
    for it in range(1, max_iter + 1):
        value, degree = tree_fn(pi)
        if value > best + 1e-13:
            best, best_pi, stall = value, pi.copy(), 0
        else:
            stall += 1
        g = degree - 2.0
        if not g.any():
            return value, pi.copy(), it
        if stall >= patience:
            lam, stall = lam / 2.0, 0
        if lam < 1e-4 or upper - best <= 1e-10 or time.perf_counter() > deadline:
            break
        now = time.perf_counter()
        if on_progress is not None and now - last > every and deadline - now > prove_seconds:
            on_progress((prove or dense_proof)(costs, best_pi)[0])
            last = time.perf_counter()
        direction = 0.7 * g + 0.3 * g_prev
        step = lam * max(upper - value, 1e-9) / max(float(direction @ direction), 1e-12)
        pi = pi + step * direction
        g_prev = g
    return best, best_pi, it


def held_karp(
    costs: TourCosts,
    upper: float,
    *,
    deadline: float,
    candidates: tuple | None = None,
    max_iter: int | None = None,
    pi0: np.ndarray | None = None,
    on_progress=None,
    prove=None,
    prove_seconds: float = 0.0,
) -> HeldKarp:
    """Subgradient ascent on ``w(pi)`` (Held & Karp 1971, Polyak steps towards ``upper``).

    The ascent runs on the candidate edges ``(i, j, cost)`` when given (fast, sparse); the
    penalties it finds are then evaluated on the complete graph by :func:`one_tree`, which is
    what the returned bound rests on, so candidates never make the bound invalid. ``prove``,
    when given, replaces that evaluation: ``prove(costs, pi) -> (bound, tree or None)`` (the
    sparse bound of :mod:`.sparsebound` for sets without a stored matrix). ``prove_seconds``:
    how long such a proof takes; progress reports (``on_progress(bound)``, each a proof) are
    skipped when less is left before ``deadline``.

    Examples
    --------
    >>> from routesearch.search.solve.exact.costs import tour_costs
    >>> q = np.eye(4)[[0, 1, 2, 3]]  # four mutually orthogonal quaternions
    >>> c = tour_costs(n=4, closed=True, start=None, end=None, q=q)
    >>> hk = held_karp(c, 4 * np.pi / 2, deadline=time.perf_counter() + 5)
    >>> bool(abs(hk.bound - 2 * np.pi) < 1e-9)  # every tour: 4 steps of pi/2
    True
    """
    m = costs.size - 1
    pi = np.zeros(m) if pi0 is None else pi0.copy()
    max_iter = max_iter or max(200, min(1000, 2 * m))

    def dense(p):
        t = one_tree(costs, p)
        return t.value, t.degree

    def sparse(p):
        return sparse_one_tree(costs, p, candidates)

    fn = sparse if candidates else dense
    _, pi, it = _ascent(
        costs, fn, pi, upper, deadline, max_iter, on_progress, prove, prove_seconds=prove_seconds
    )
    proved, tree = (prove or dense_proof)(costs, pi)
    return HeldKarp(proved, pi, tree, it, tree is not None and bool(np.all(tree.degree == 2)))
