"""The equivalents a motion along a route passes under a point group: each step the shortest.

Under a symmetry a route's steps are misorientations; a motion realising them must pass, at
each node, the equivalent nearest the previous one (:func:`route_equivalents`). The route file
records them (:mod:`routesearch.io.route_symmetry`) and the motions move through them.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from routesearch.core.point_groups import PointGroup, check_side, point_group
from routesearch.core.quaternions import quaternion_multiply

__all__ = ["TIE_DOT", "route_equivalents"]

#: Dots this close count as one: equally near equivalents, chosen by their index.
TIE_DOT = 1e-12


def route_equivalents(
    q: ArrayLike, group: str | PointGroup, side: str = "body", *, closed: bool = False
) -> tuple[np.ndarray, np.ndarray]:
    """The equivalents a motion along a route uses: each step the shortest, chosen in order.

    The first node keeps its quaternion; each next node takes its equivalent nearest the
    previous node's choice (and the sign of a non-negative dot). Every step then has the
    misorientation arc: ``arc(q_k g_k, q_{k+1} g) = arc(q_k, q_{k+1} g g_k^-1)`` runs over the
    whole group as ``g`` does. A closed tour appends the equivalent of the first node nearest
    the last choice (it may be another equivalent of the start: the same orientation).

    The choice needs no quaternion product in a loop over the nodes: the element ``h`` nearest
    the relative rotation ``r = q_k* q_{k+1}`` (``q_{k+1} q_k*`` on the world side) depends on
    the two nodes alone, and the next element is ``h^-1 g_k`` (``g_k h^-1``), a running product
    in the group's table (the lowest-numbered element where several are equally near, within
    :data:`TIE_DOT`); the signs are a running product too. O(n m) time and memory.

    Returns
    -------
    quaternions : ndarray, shape (n, 4), or (n + 1, 4) when ``closed``
    index : ndarray of int
        The group element of each node (into ``point_group(group).quaternions``).

    Examples
    --------
    >>> q = [[1.0, 0, 0, 0], [0, 0, 0, 1.0], [0, 1.0, 0, 0]]
    >>> e, k = route_equivalents(q, "2")
    >>> e.round(6).tolist(), k.tolist()
    ([[1.0, 0.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0]], [0, 1, 0])
    """
    a = np.asarray(q, dtype=np.float64).reshape(-1, 4)
    pg = point_group(group)
    body = check_side(side) == "body"
    nodes = np.vstack([a, a[:1]]) if closed else a
    g = pg.quaternions
    conj = nodes * np.array([1.0, -1.0, -1.0, -1.0])
    if body:
        r = quaternion_multiply(conj[:-1], nodes[1:])
    else:
        r = quaternion_multiply(nodes[1:], conj[:-1])
    d = np.abs(r @ g.T)
    near = d >= d.max(axis=1, keepdims=True) - TIE_DOT  # equally near elements: ties
    table, inverse = _group_table(pg)
    index = np.zeros(len(nodes), dtype=np.int64)
    h = np.argmax(d, axis=1).tolist()
    tied = set(np.flatnonzero(near.sum(axis=1) > 1).tolist())
    for k in range(1, len(nodes)):  # ints only: 10^5 nodes in 0.1 s
        prev = index[k - 1]
        if k - 1 in tied:  # the lowest-numbered of the equally near equivalents
            steps = inverse[np.flatnonzero(near[k - 1])]
            index[k] = min(table[steps, prev]) if body else min(table[prev, steps])
        else:
            step = inverse[h[k - 1]]
            index[k] = table[step, prev] if body else table[prev, step]
    e = quaternion_multiply(nodes, g[index]) if body else quaternion_multiply(g[index], nodes)
    signs = _chained_signs(np.einsum("kd,kd->k", e[:-1], e[1:]))
    return e * signs[:, None] + 0.0, index  # + 0.0: no -0.0 in files


def _chained_signs(dots: np.ndarray) -> np.ndarray:
    """The sign of each node that makes every step's dot non-negative, the first node's +1:
    a running product of the steps' signs, restarted at +1 after a step of dot 0 (a quarter
    turn on S^3, where either sign is as short)."""
    k = np.arange(len(dots) + 1)
    flips = np.concatenate([[0], np.cumsum(dots < 0)])
    restart = np.maximum.accumulate(np.where(np.concatenate([[True], dots == 0]), k, 0))
    return np.where((flips - flips[restart]) % 2 == 1, -1.0, 1.0)


def _group_table(pg: PointGroup) -> tuple[np.ndarray, np.ndarray]:
    """The group's multiplication table (``table[a, b]`` the element ``± g_a g_b``) and each
    element's inverse, as indices into its quaternions."""
    g = pg.quaternions
    prod = quaternion_multiply(g[:, None, :], g[None, :, :])
    table = np.argmax(np.abs(prod @ g.T), axis=2)
    inverse = np.argmax(table == 0, axis=1)  # the identity is element 0
    return table, inverse
