"""The misorientation arcs of given pairs, a block of pairs at a time (numpy).

Off the table (:func:`~routesearch.core.point_groups.misorientation_arcs`, the distances a
problem gives on demand) every pair compares one row with the m equivalents of another: k m
dots, and k m 4 floats of equivalents. Done a block at a time, memory stays within
:data:`PAIR_BLOCK` pairs' worth, whatever k is (2 million pairs under 432 held 2.4 GB at once).

The dots are summed in the order of the table's compiled kernel
(:func:`~routesearch.core.misorientation_kernels.largest_dots`), so that a pair's arc on demand
is the table's, bit for bit.
"""

from __future__ import annotations

import numpy as np

from routesearch.core.quaternions import chord_arcs

__all__ = ["PAIR_BLOCK", "abs_dots", "nearest_chords"]

#: Pairs handled at once: their equivalents (block x m x 4 floats) take 31 MB for the
#: icosahedral group's 60 rotations.
PAIR_BLOCK = 16_384


def abs_dots(p: np.ndarray, e: np.ndarray) -> np.ndarray:
    """``|p[k] . e[k, g]|`` of rows ``p`` (k, 4) and equivalents ``e`` (k, m, 4), shape (k, m),
    summed left to right as the table's kernel sums.

    Examples
    --------
    >>> abs_dots(np.array([[1.0, 0, 0, 0]]), np.array([[[0.6, 0.8, 0, 0], [-1.0, 0, 0, 0]]]))
    array([[0.6, 1. ]])
    """
    w, x, y, z = (p[:, None, c] for c in range(4))
    return np.abs(w * e[..., 0] + x * e[..., 1] + y * e[..., 2] + z * e[..., 3])


def nearest_chords(p: np.ndarray, e: np.ndarray, i: np.ndarray, j: np.ndarray) -> np.ndarray:
    """The chord arc from each ``p[i[k]]`` to its nearest of the equivalents ``e[j[k]]``
    (``e`` of shape (n, m, 4)), computed :data:`PAIR_BLOCK` pairs at a time.

    Examples
    --------
    >>> e = np.array([[[0.0, 1.0, 0, 0], [np.cos(0.1), np.sin(0.1), 0, 0]]])
    >>> nearest_chords(np.array([[1.0, 0, 0, 0]]), e, np.array([0]), np.array([0])).round(12)
    array([0.1])
    """
    out = np.empty(len(i))
    for s in range(0, len(i), PAIR_BLOCK):
        rows, eq = p[i[s : s + PAIR_BLOCK]], e[j[s : s + PAIR_BLOCK]]
        k = np.argmax(abs_dots(rows, eq), axis=1)
        out[s : s + PAIR_BLOCK] = chord_arcs(rows, eq[np.arange(len(k)), k])
    return out
