"""Compiled kernels of the misorientation table (numba): one pass over the pairs, no n² m array.

A numpy formulation (one matrix product of the rows with all n m equivalents, then a maximum
over the group) holds n² m numbers and ran 10x slower on 791 cubic orientations; this loop keeps
one running maximum per pair and visits each unordered pair once.
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["largest_dots"]


@njit(cache=True)
def largest_dots(q: np.ndarray, e: np.ndarray) -> np.ndarray:  # pragma: no cover - compiled
    """``out[i, j] = max_k |q_i . e[j, k]|`` for ``i != j``, mirrored; 1 on the diagonal.

    ``q`` is (n, 4) and ``e`` (n, m, 4): every equivalent of every row.
    """
    n, m = e.shape[0], e.shape[1]
    out = np.empty((n, n))
    for i in range(n):
        a0, a1, a2, a3 = q[i, 0], q[i, 1], q[i, 2], q[i, 3]
        out[i, i] = 1.0
        for j in range(i + 1, n):
            b = 0.0
            for k in range(m):
                d = abs(a0 * e[j, k, 0] + a1 * e[j, k, 1] + a2 * e[j, k, 2] + a3 * e[j, k, 3])
                b = max(b, d)
            out[i, j] = b
            out[j, i] = b
    return out
