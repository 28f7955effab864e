"""Compiled misorientation kernels (numba): the table in one pass over the pairs, arcs on demand.

A numpy formulation of the table (one matrix product of the rows with all n m equivalents, then
a maximum over the group) holds n² m numbers and ran 10x slower on 791 cubic orientations;
:func:`largest_dots` keeps one running maximum per pair and visits each unordered pair once.

Above the table's size the exact solver asks for arcs of pairs and rows as it goes
(:func:`pair_arcs`, :func:`row_arcs`, and :func:`symmetric_arc` inside its compiled local
search): one quaternion product per pair and ``m`` four-term dots, memory O(1) per pair.
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["FAR_DOT", "largest_dots", "pair_arcs", "row_arcs", "symmetric_arc"]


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


#: Below this largest ``|dot|`` the arc is ``arccos`` of it: there arccos magnifies the dot's
#: rounding (a few units, through ``r``) at most 5 times, a few 1e-15 rad; above, the chord.
FAR_DOT = 0.98


@njit(cache=True, inline="always")
def symmetric_arc(q: np.ndarray, g: np.ndarray, a: int, b: int) -> float:  # pragma: no cover
    """The misorientation arc of rows ``a`` and ``b`` of ``q`` under the body-side group ``g``
    (m, 4): ``min over g and ± of arc(q_a, q_b g)``, the same float in either order.

    ``q_a . (q_b g)`` is the scalar part of ``r g`` with ``r = conj(q_a) q_b``, that is
    ``r . conj(g)``; the group holds every inverse (up to sign), so one product and ``m`` dots
    of four terms replace ``m`` products. Near pairs (largest ``|dot|`` above
    :data:`FAR_DOT`) take the chord's arc ``2 atan2(|r - s g|, |r + s g|)`` to the nearest
    element ``s g``, well conditioned where arccos is not.
    """
    if a > b:  # one order for both: the same float whichever way the pair is asked for
        a, b = b, a
    aw, ax, ay, az = q[a, 0], q[a, 1], q[a, 2], q[a, 3]
    bw, bx, by, bz = q[b, 0], q[b, 1], q[b, 2], q[b, 3]
    rw = aw * bw + ax * bx + ay * by + az * bz
    rx = aw * bx - bw * ax - (ay * bz - az * by)
    ry = aw * by - bw * ay - (az * bx - ax * bz)
    rz = aw * bz - bw * az - (ax * by - ay * bx)
    best = 0.0
    for k in range(g.shape[0]):  # a plain maximum first: twice as fast as tracking its place
        best = max(best, abs(rw * g[k, 0] + rx * g[k, 1] + ry * g[k, 2] + rz * g[k, 3]))
    if best < FAR_DOT:
        return np.arccos(best)
    for k in range(g.shape[0]):
        d = rw * g[k, 0] + rx * g[k, 1] + ry * g[k, 2] + rz * g[k, 3]
        if abs(d) == best:
            s = 1.0 if d >= 0.0 else -1.0
            sw, sx, sy, sz = s * g[k, 0], s * g[k, 1], s * g[k, 2], s * g[k, 3]
            diff = np.sqrt((rw - sw) ** 2 + (rx - sx) ** 2 + (ry - sy) ** 2 + (rz - sz) ** 2)
            total = np.sqrt((rw + sw) ** 2 + (rx + sx) ** 2 + (ry + sy) ** 2 + (rz + sz) ** 2)
            return 2.0 * np.arctan2(diff, total)
    return 0.0  # not reached: the second pass meets the maximum of the first


@njit(cache=True)
def pair_arcs(q: np.ndarray, g: np.ndarray, i: np.ndarray, j: np.ndarray) -> np.ndarray:
    """``symmetric_arc`` of the pairs ``(i[k], j[k])`` (0 from a row to itself), shape (k,).

    Examples
    --------
    >>> q = np.array([[1.0, 0, 0, 0], [np.cos(0.5), 0, 0, np.sin(0.5)]])
    >>> z4 = np.array([[1.0, 0, 0, 0], [np.sqrt(0.5), 0, 0, np.sqrt(0.5)],
    ...                [0, 0, 0, 1.0], [np.sqrt(0.5), 0, 0, -np.sqrt(0.5)]])
    >>> pair_arcs(q, z4, np.array([0, 1]), np.array([1, 1])).round(6).tolist()
    [0.285398, 0.0]
    """
    out = np.empty(len(i))
    for t in range(len(i)):
        out[t] = 0.0 if i[t] == j[t] else symmetric_arc(q, g, i[t], j[t])
    return out


@njit(cache=True)
def row_arcs(q: np.ndarray, g: np.ndarray, rows: np.ndarray) -> np.ndarray:
    """``symmetric_arc`` from each of ``rows`` to every row of ``q``, shape (len(rows), n)."""
    n = q.shape[0]
    out = np.empty((len(rows), n))
    for t in range(len(rows)):
        for j in range(n):
            out[t, j] = 0.0 if rows[t] == j else symmetric_arc(q, g, rows[t], j)
    return out
