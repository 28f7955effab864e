"""Automorphisms of a symmetric route problem, for orbital branching.

A misorientation is unchanged when both orientations are turned by the same rotation on the
other side (for a symmetry of the body, ``d(h q_i, h q_j) = d(q_i, q_j)`` for every rotation
``h``). When turning by ``h`` maps the set onto itself (each ``h q_i`` is one of the
orientations again, up to the group), ``h`` permutes the orientations and every route has a
twin of the same length. Samples of a fundamental zone are such sets under their own group:
orix's 10-degree cubic sample is mapped onto itself by all 24 rotations of 432. The
branch-and-cut's LP then has as many optimal solutions as twins, and branching on an edge
moves the LP to a twin without raising its bound.

*Orbital branching* (Ostrowski, Linderoth, Rossi & Smriglio 2011) uses the permutations
that keep a node's branching decisions: for an edge ``e`` and its orbit ``O`` under them, every
route of the node uses ``e``, or no edge of ``O``, or an edge ``pi(e)`` of ``O``, and in the
last case its twin under ``pi^-1`` uses ``e`` and keeps the decisions. So the children
``x_e = 1`` and ``x_f = 0`` for every ``f`` in ``O`` hold a shortest route of the node.

Twins have the same length only up to rounding: :attr:`EdgeSymmetry.eps` is the largest change
of an edge's cost under a permutation, computed on the costs the search uses, and a route's
twin is at most ``N * eps`` longer (``N`` edges). The branch-and-cut subtracts that once for
every orbital branching on a path from the root, so its bound holds for the costs as they are.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["CHORD_TOL", "EdgeSymmetry", "edge_symmetry", "node_permutations"]

#: An image ``h q_i`` is the orientation ``q_j`` when their chord on S^3 (over the signed
#: equivalents) is below this: a grid's points are 1e-16 apart from their images, distinct
#: orientations at least about 1e-3.
CHORD_TOL = 1e-9


def node_permutations(q: np.ndarray, group: np.ndarray, tree=None) -> np.ndarray:
    """The permutations ``h q_i = q_perm[i]`` (up to the group, and q ~ -q) of the elements
    ``h`` of ``group`` (unit quaternions ``(m, 4)`` acting on the body side) that map the set
    onto itself, the identity left out: shape ``(k, n)``. ``tree``, when the caller has built
    it, is the :class:`~routesearch.core.neighbours.OrientationTree` of ``q`` under the group
    (its points are the signed equivalents that the images are looked up among).

    Examples
    --------
    >>> from routesearch.core.point_groups import point_group
    >>> from routesearch.core.quaternions import quaternion_multiply
    >>> g = point_group("222").quaternions
    >>> b = np.array([0.9, 0.3, 0.2, 0.1]) / np.linalg.norm([0.9, 0.3, 0.2, 0.1])
    >>> orbit = quaternion_multiply(g, b)  # g b for the 4 elements: mapped onto itself by each
    >>> node_permutations(orbit, g).shape
    (3, 4)
    """
    from routesearch.core.neighbours import OrientationTree
    from routesearch.core.quaternions import quaternion_multiply

    q = np.asarray(q, dtype=float)
    g = np.asarray(group, dtype=float)
    n = len(q)
    if tree is None:
        tree = OrientationTree(q, "quotient", g)
    found = []
    for h in g:
        image = quaternion_multiply(np.broadcast_to(h, q.shape), q)
        dist, idx = tree.tree.query(image, k=1)
        if np.any(dist > CHORD_TOL):
            continue
        perm = idx % n  # the tree's row c n + j is an equivalent of orientation j
        if len(np.unique(perm)) == n and np.any(perm != np.arange(n)):
            found.append(perm)
    return np.array(found, dtype=np.int64).reshape(len(found), n)


@dataclass(frozen=True)
class EdgeSymmetry:
    """Permutations of a branch-and-cut's edges ``(ei, ej)`` induced by node permutations.

    ``perms[p, e]`` is the index of the image of edge ``e`` under permutation ``p``, or -1
    when the image is not one of the edges; ``eps`` the largest change of an edge's cost under
    any of them (the images outside the edges included).
    """

    perms: np.ndarray
    eps: float

    @property
    def count(self) -> int:
        """Number of permutations (the identity not counted)."""
        return len(self.perms)

    def stabilizer(self, ones: np.ndarray, zeros: np.ndarray) -> np.ndarray:
        """The permutations mapping the edge sets ``ones`` and ``zeros`` each onto itself."""
        keep = []
        for p, pe in enumerate(self.perms):
            if all(
                np.all(pe[s] >= 0) and np.array_equal(np.sort(pe[s]), np.sort(s))
                for s in (ones, zeros)
            ):
                keep.append(p)
        return np.array(keep, dtype=np.int64)

    def orbit(self, e: int, members: np.ndarray) -> np.ndarray:
        """Edge ``e`` and its images under the permutations ``members`` (among the edges)."""
        images = self.perms[members, e] if len(members) else np.empty(0, dtype=np.int64)
        return np.unique(np.concatenate([[e], images[images >= 0]]))


def edge_symmetry(costs, ei: np.ndarray, ej: np.ndarray, cost: np.ndarray) -> EdgeSymmetry | None:
    """The automorphisms of the tour problem ``costs`` as permutations of the edges
    ``(ei, ej)`` with costs ``cost``, or None when there is none to use.

    The permutations are the costs' :attr:`~.costs.TourCosts.automorphisms`; a route with a
    fixed end has none to use (the end would have to be kept too). They act on the dummy node
    of an open route as the identity (its edges all cost 0).
    """
    nodes = costs.automorphisms
    if nodes is None or not len(nodes) or costs.forced:
        return None
    n = costs.n
    size = costs.size
    if size > n:  # the dummy node of an open route stays where it is
        nodes = np.hstack([nodes, np.full((len(nodes), 1), n)])
    ei, ej = np.asarray(ei, dtype=np.int64), np.asarray(ej, dtype=np.int64)
    key = np.minimum(ei, ej) * size + np.maximum(ei, ej)
    order = np.argsort(key, kind="stable")
    perms = np.full((len(nodes), len(ei)), -1, dtype=np.int64)
    eps = 0.0
    for p, perm in enumerate(nodes):
        a, b = perm[ei], perm[ej]
        eps = max(eps, float(np.max(np.abs(costs.edge_cost(a, b) - cost), initial=0.0)))
        image = np.minimum(a, b) * size + np.maximum(a, b)
        pos = np.clip(np.searchsorted(key, image, sorter=order), 0, len(key) - 1)
        hit = key[order[pos]] == image
        perms[p, hit] = order[pos[hit]]
    return EdgeSymmetry(perms, eps)
