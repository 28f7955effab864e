"""A Hamiltonian order of a large orientation set for motion timing: greedy nearest neighbour.

Motion benchmarks need a route through tens of thousands of orientations; any order serves to
time the motion, and a nearest-neighbour walk (k-d tree on the quotient's ±q points) gives
one with short steps in O(n log n).
"""

from __future__ import annotations

import numpy as np

__all__ = ["nearest_neighbour_order"]


def nearest_neighbour_order(q: np.ndarray, k: int = 16) -> np.ndarray:
    """Visit order of the rows of ``q`` (n, 4): from row 0 always to the nearest unvisited one.

    Neighbours come from a k-d tree on ±q (q and -q are one orientation); when all ``k``
    nearest are visited the query widens, and as a last resort scans the unvisited rows.
    """
    from scipy.spatial import cKDTree

    n = len(q)
    pts = np.vstack([q, -q])
    tree = cKDTree(pts)
    seen = np.zeros(n, dtype=bool)
    order = np.empty(n, dtype=np.int64)
    cur = 0
    for step in range(n):
        order[step] = cur
        seen[cur] = True
        if step == n - 1:
            break
        nxt = -1
        kk = k
        while nxt < 0 and kk <= 4 * k:
            _, idx = tree.query(q[cur], k=min(kk, 2 * n))
            for i in np.atleast_1d(idx) % n:
                if not seen[i]:
                    nxt = int(i)
                    break
            kk *= 2
        if nxt < 0:
            rest = np.flatnonzero(~seen)
            nxt = int(rest[np.argmax(np.abs(q[rest] @ q[cur]))])
        cur = nxt
    return order
