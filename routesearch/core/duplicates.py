"""Finding repeated orientations in O(n log n): q and -q, or two rows closer than a tolerance.

A KD-tree (:class:`scipy.spatial.cKDTree`) over the 2n points ±q_i answers, for every row, which
other row is nearest on S^3 under either sign. No dense n x n matrix is built, so 100,000
orientations are checked in well under a second.

Examples
--------
>>> import numpy as np
>>> q = np.array([[1, 0, 0, 0], [0, 1, 0, 0], [-1, 0, 0, 0]], dtype=float)
>>> find_duplicate_orientations(q)
(0, 2, 0.0)
>>> find_duplicate_orientations(q[:2]) is None
True
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "DUPLICATE_ARC_TOL",
    "find_duplicate_orientations",
    "first_appearances",
    "smallest_distance",
]

#: Two orientations whose S^3 arc (minimised over q and -q) is at most this (radians) are the
#: same orientation: 1e-6 rad is 0.2 arc seconds, far below any meaningful orientation grid.
DUPLICATE_ARC_TOL = 1e-6


#: Up to this many rows a dense n x n product is faster than building a KD-tree.
DENSE_MAX = 1024


def _chord_tol(tol: float) -> float:
    """The chord |q_i - q_j| of an arc of ``tol`` radians, with room for float rounding only."""
    return 2.0 * np.sin(tol / 2.0) * (1 + 1e-12) + 1e-15


def _nearest_other(
    q: np.ndarray, signed: bool = False, within: float = np.inf
) -> tuple[np.ndarray, np.ndarray]:
    """For every row i: the nearest row j != i (under either sign unless ``signed``), chord.

    ``within``: only partners within that chord are needed (others may come back with an
    infinite chord): the KD-tree then prunes early, 3x faster on 10^6 rows.
    """
    n = len(q)
    if n <= DENSE_MAX:
        d = q @ q.T
        if not signed:
            d = np.abs(d)
        np.fill_diagonal(d, -np.inf)
        other = np.argmax(d, axis=1)
        # the chord from the coordinates, not sqrt(2 - 2 dot): that loses half the digits
        # (2e-8 rad for an exact repeat) and would disagree with the KD-tree path
        sign = 1.0 if signed else np.sign(np.einsum("ij,ij->i", q, q[other]))[:, None]
        sign = np.where(sign == 0, 1.0, sign)
        return other, np.linalg.norm(q - sign * q[other], axis=1)
    from scipy.spatial import cKDTree

    if signed:
        dist, idx = cKDTree(q).query(q, k=2)
        first = np.argmax(idx != np.arange(n)[:, None], axis=1)
        pick = np.arange(n)
        return idx[pick, first], dist[pick, first]
    tree = cKDTree(np.vstack([q, -q]), balanced_tree=False, compact_nodes=False)
    dist, idx = tree.query(q, k=3, distance_upper_bound=within)
    rows = np.arange(n)[:, None]
    # skip the row itself (an exact duplicate may come first among equal distances), its own
    # antipode, and the misses past ``within`` (index 2 n)
    ok = ((idx % n) != rows) & (idx < 2 * n)
    first = np.argmax(ok, axis=1)
    pick = np.arange(n)
    found = ok[pick, first]  # no partner within ``within``: infinite chord
    return np.where(found, idx[pick, first] % n, 0), np.where(found, dist[pick, first], np.inf)


def find_duplicate_orientations(
    q: np.ndarray, *, tol: float = DUPLICATE_ARC_TOL
) -> tuple[int, int, float] | None:
    """The first pair of rows that are the same orientation, or None.

    Parameters
    ----------
    q : ndarray, shape (n, 4)
        Unit quaternions ``(w, x, y, z)``.
    tol : float
        Largest S^3 arc (radians, minimised over q and -q) between two rows that counts as the
        same orientation.

    Returns
    -------
    (i, j, arc) or None
        0-based rows ``i < j`` (the smallest ``i`` that has a duplicate, and its nearest such
        ``j``) and the arc between them.
    """
    q = np.asarray(q, dtype=np.float64)
    if len(q) < 2:
        return None
    other, chord = _nearest_other(q, within=_chord_tol(tol))
    hits = np.flatnonzero(chord <= _chord_tol(tol))
    if not hits.size:
        return None
    i = int(hits[0])
    j = int(other[i])
    a, b = min(i, j), max(i, j)
    arc = float(2.0 * np.arcsin(min(1.0, chord[i] / 2.0)))
    return a, b, arc


def first_appearances(q: np.ndarray, *, tol: float = DUPLICATE_ARC_TOL) -> np.ndarray:
    """Indices of the rows kept when repeats (q, -q, or within ``tol``) keep their first row.

    O(n log n): pairs within ``tol`` come from the KD-tree; a row is dropped when an earlier
    row is within ``tol`` of it.

    Examples
    --------
    >>> first_appearances(np.array([[1.0, 0, 0, 0], [-1, 0, 0, 0], [0, 0, 1, 0]])).tolist()
    [0, 2]
    """
    q = np.asarray(q, dtype=np.float64)
    n = len(q)
    if n < 2:
        return np.arange(n)
    if n <= DENSE_MAX:
        # the same chord test as the KD-tree path below, on either sign
        diff = q[:, None, :] - q[None, :, :]
        summ = q[:, None, :] + q[None, :, :]
        chord = np.minimum(np.linalg.norm(diff, axis=2), np.linalg.norm(summ, axis=2))
        close = chord <= _chord_tol(tol)
        earlier = np.tril(close, k=-1).any(axis=1)  # some earlier row is the same orientation
        keep = np.ones(n, dtype=bool)
        for i in np.flatnonzero(earlier):  # keep first appearances (chains resolved in order)
            keep[i] = not np.any(close[i, :i] & keep[:i])
        return np.flatnonzero(keep)
    from scipy.spatial import cKDTree

    tree = cKDTree(np.vstack([q, -q]))
    pairs = tree.query_ball_point(q, r=_chord_tol(tol), return_sorted=False)
    keep = np.ones(n, dtype=bool)
    for row, near in enumerate(pairs):
        if keep[row]:
            for j in near:
                if j % n > row:
                    keep[j % n] = False
    return np.flatnonzero(keep)


def smallest_distance(q: np.ndarray, metric: str) -> float:
    """The smallest distance between two different rows of ``q`` under ``metric``, O(n log n).

    ``quotient``: arccos|q_i·q_j| (either sign); ``paper``: arccos(q_i·q_j) as given. The
    nearest neighbours come from a KD-tree; the angle is then computed from the dot product, as
    the step angles of a route are.

    Examples
    --------
    >>> q = np.array([[1.0, 0, 0, 0], [0, 1, 0, 0], [-0.6, 0.8, 0, 0]])
    >>> round(smallest_distance(q, "quotient"), 6), round(smallest_distance(q, "paper"), 6)
    (0.643501, 0.643501)
    """
    q = np.asarray(q, dtype=np.float64)
    other, _ = _nearest_other(q, signed=metric != "quotient")
    dot = np.einsum("ij,ij->i", q, q[other])
    if metric == "quotient":
        dot = np.abs(dot)
    return float(np.arccos(np.clip(dot, -1.0, 1.0)).min())
