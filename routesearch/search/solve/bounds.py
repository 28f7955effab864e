"""Cheap bounds and routes for the level method: route length, nearest-neighbour route,
necessary conditions for a route on a subgraph, and the degree bounds.

Every bound here is a proof from the real distances ``a`` (a symmetric ``(n, n)`` array of
angles): no route meeting the ends is shorter.

Examples
--------
>>> import numpy as np
>>> a = np.array([[0, 1, 2], [1, 0, 1], [2, 1, 0]], dtype=float)
>>> route_length([0, 1, 2], a, closed=False), route_length([0, 1, 2], a, closed=True)
(2.0, 4.0)
>>> greedy_route(a, None, None, False)
[0, 1, 2]
"""

from __future__ import annotations

import numpy as np

from routesearch.core.angles import symbolic_angle

__all__ = [
    "DEGREE_WHY",
    "admits_route",
    "degree_bound",
    "degree_edge_bounds",
    "format_value",
    "greedy_route",
    "route_length",
]


def route_length(order, a, closed) -> float:
    """Length of the route ``order`` (closing step included if ``closed``)."""
    o = np.asarray(order)
    nxt = np.roll(o, -1) if closed else o[1:]
    cur = o if closed else o[:-1]
    return float(a[cur, nxt].sum())


def greedy_route(a, start, end, closed) -> list[int]:
    """Nearest-neighbour route (an upper bound and the fallback answer)."""
    n = a.shape[0]
    node = start if start is not None else (1 if end == 0 else 0)
    free = np.ones(n, dtype=bool)
    free[node] = False
    if end is not None and n > 1:
        free[end] = False
    order = [node]
    for _ in range(int(free.sum())):
        d = np.where(free, a[node], np.inf)
        node = int(np.argmin(d))
        free[node] = False
        order.append(node)
    if end is not None and n > 1:
        order.append(end)
    return order


def admits_route(allowed, start, end, closed) -> bool:
    """Cheap necessary conditions for a Hamiltonian route on the arcs ``allowed`` (a boolean
    matrix, dense or scipy sparse)."""
    deg = np.asarray(allowed.sum(axis=1)).ravel()
    if closed:
        if np.any(deg < 2):
            return False
    else:
        ends = set(np.flatnonzero(deg <= 1).tolist())
        if np.any(deg == 0) or len(ends) > 2:
            return False
        fixed = {x for x in (start, end) if x is not None}
        if len(ends - fixed) > 2 - len(fixed):
            return False
    # scipy's C connected components (networkx took seconds on dense n = 1000 masks)
    from scipy.sparse import csr_matrix
    from scipy.sparse.csgraph import connected_components

    return connected_components(csr_matrix(allowed), directed=False)[0] == 1


def format_value(x: float) -> str:
    """An angle as ``"π/3 = 1.047197551"`` when it is a simple multiple of π, else 9 decimals."""
    s = symbolic_angle(x, max_denominator=60)
    return f"{s} = {x:.9f}" if s else f"{x:.9f}"


DEGREE_WHY = (
    "degree bound: an orientation inside a route has two steps and an end has one, so twice the "
    "length is at least the sum over orientations of their shortest one or two steps"
)


def _two_smallest(a: np.ndarray):
    d = a.astype(np.float64, copy=True)
    np.fill_diagonal(d, np.inf)
    idx = np.argsort(d, axis=1, kind="stable")[:, :2]
    rows = np.arange(len(d))
    return d[rows, idx[:, 0]], d[rows, idx[:, 1]], idx[:, 0]


def _end_slots(s, e, closed) -> tuple[list[int], int]:
    """Orientations that must be ends, and how many more ends the route has."""
    if closed:
        return [], 0
    fixed = [x for x in (s, e) if x is not None]
    return fixed, 2 - len(fixed)


def degree_bound(a: np.ndarray, s, e, closed) -> float:
    """Lower bound on every route: half the sum of each orientation's one or two shortest steps.

    Examples
    --------
    >>> a = np.array([[0, 1, 2], [1, 0, 1], [2, 1, 0]], dtype=float)
    >>> float(degree_bound(a, None, None, False)), float(degree_bound(a, None, None, True))
    (2.0, 4.0)
    """
    m1, m2, _ = _two_smallest(a)
    total = float((m1 + m2).sum())
    fixed, need = _end_slots(s, e, closed)
    if not closed:
        pool = np.ones(len(a), dtype=bool)
        pool[fixed] = False
        # an end keeps only its shortest step: it saves at most its second-shortest
        total -= float(m2[fixed].sum() + np.sort(m2[pool])[::-1][:need].sum())
    return 0.5 * total


def degree_edge_bounds(a: np.ndarray, s, e, closed) -> np.ndarray:
    """``b[u, v]``: the degree bound for routes that take the step u - v (shape (n, n)).

    The step counts at both of its orientations; each of them has at most one other step, of
    at least its shortest step to any third orientation.
    """
    n = len(a)
    m1, m2, arg1 = _two_smallest(a)
    base = m1 + m2
    idx = np.arange(n)
    other = np.where(arg1[:, None] == idx[None, :], m2[:, None], m1[:, None])  # [u, v]: u's
    other_t = other.T  # [u, v]: v's shortest step to an orientation other than u
    g = base.sum() - base[:, None] - base[None, :] + 2.0 * a + other + other_t
    fixed, need = _end_slots(s, e, closed)
    if closed:
        return 0.5 * g
    u, v = idx[:, None], idx[None, :]
    red = np.zeros((n, n))
    for f in fixed:
        red += np.where(u == f, other, np.where(v == f, other_t, m2[f]))
    if need:
        pool = np.ones(n, dtype=bool)
        pool[fixed] = False
        pidx = np.flatnonzero(pool)
        top = pidx[np.argsort(-m2[pidx], kind="stable")][: need + 2]
        cand = [np.where((u == i) | (v == i), -np.inf, m2[i]) for i in top]
        cand.append(np.where(pool[:, None], other, -np.inf))
        cand.append(np.where(pool[None, :], other_t, -np.inf))
        c = np.sort(np.stack(np.broadcast_arrays(*cand), axis=-1), axis=-1)[..., ::-1]
        red += c[..., :need].sum(axis=-1)
    return 0.5 * (g - red)


# ----------------------------------------------------------------------------- main solver
