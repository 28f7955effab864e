"""Connected components of a graph given by its edge list, by union-find in compiled code.

The separation rounds of every branch-and-cut node ask for the components of the LP's
support graph several times; scipy's ``connected_components`` needs a sparse matrix built
and validated first, which took most of those calls' time (2-3 ms each at 1,000 nodes).
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["components"]


@njit(cache=True)
def _label(n, a, b):
    parent = np.arange(n)
    for k in range(len(a)):
        u, v = a[k], b[k]
        while parent[u] != u:  # path halving
            parent[u] = parent[parent[u]]
            u = parent[u]
        while parent[v] != v:
            parent[v] = parent[parent[v]]
            v = parent[v]
        if u != v:
            parent[max(u, v)] = min(u, v)
    label = np.full(n, -1, dtype=np.int64)
    count = 0
    for v in range(n):
        r = v
        while parent[r] != r:
            r = parent[r]
        if label[r] < 0:
            label[r] = count
            count += 1
        label[v] = label[r]
    return count, label


def components(n: int, a: np.ndarray, b: np.ndarray) -> tuple[int, np.ndarray]:
    """The number of connected components of the graph on nodes ``0..n-1`` with edges
    ``(a[k], b[k])``, and each node's component, numbered in the order of their smallest nodes
    (as scipy's ``connected_components`` numbers them).

    Examples
    --------
    >>> k, label = components(5, np.array([0, 3]), np.array([2, 4]))
    >>> k, label.tolist()
    (3, [0, 1, 0, 2, 2])
    """
    return _label(n, np.asarray(a, dtype=np.int64), np.asarray(b, dtype=np.int64))
