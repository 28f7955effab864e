"""Nearest neighbours and radius queries on orientations, from a k-d tree: memory O(n k).

Orientations are unit quaternions; their distance is the arc on S^3 (``arccos(q_i . q_j)``,
the ``"paper"`` metric) or, between orientations, the smaller arc to ``q_j`` or ``-q_j``
(``arccos|q_i . q_j|``, the ``"quotient"`` metric): the tree then holds both signs of every
quaternion. With a symmetry group the tree holds every equivalent ``q_j g`` (both signs) and a
neighbour's distance is the smallest over its equivalents. The chord ``|p - q|`` of two unit
vectors is ``2 sin(arc / 2)``, increasing in the arc, so the k nearest by chord are the k nearest
by arc; distances returned are arcs, from the dot product (the same formula as
:func:`~routesearch.core.metrics.pair_angles`).
"""

from __future__ import annotations

import math

import numpy as np

from routesearch.core.metrics import check_metric
from routesearch.core.quaternions import quaternion_multiply

__all__ = ["OrientationTree", "chord", "nearest_neighbours"]


def chord(arc: np.ndarray | float) -> np.ndarray:
    """The chord length ``2 sin(arc / 2)`` of an arc on the unit sphere (radians)."""
    return 2.0 * np.sin(np.minimum(np.asarray(arc, dtype=float), math.pi) / 2.0)


def _first_distinct(idx: np.ndarray, k: int) -> np.ndarray:
    """Per row ``r``, the first ``k`` distinct entries other than ``r`` (each orientation's
    copies count once; a row with fewer repeats its last entry)."""
    n = len(idx)
    rows = np.arange(n)[:, None]
    other = idx != rows
    first = np.argsort(~other, axis=1, kind="stable")[:, :k]
    out = np.take_along_axis(idx, first, axis=1)
    s = np.sort(out, axis=1)
    bad = np.nonzero(
        np.any(s[:, 1:] == s[:, :-1], axis=1) | ~np.take_along_axis(other, first, 1).all(1)
    )[0]
    for r in bad.tolist():  # copies among the nearest (tiny sets, symmetry groups): by hand
        seen = list(dict.fromkeys(x for x in idx[r].tolist() if x != r))[:k]
        out[r, : len(seen)] = seen
        out[r, len(seen) :] = seen[-1]
    return out


class OrientationTree:
    """A k-d tree over the representatives of ``n`` orientations (see the module note).

    Parameters
    ----------
    quaternions : ndarray, shape (n, 4)
        Unit quaternions ``(w, x, y, z)``.
    metric : {"quotient", "paper"}
    group : ndarray, shape (g, 4), optional
        Unit quaternions of a symmetry group: ``q`` and ``q g`` (``side="body"``) or ``g q``
        (``side="world"``) are the same orientation.

    Examples
    --------
    >>> q = np.array([[1.0, 0, 0, 0], [0, 1.0, 0, 0], [-0.99, 0.141, 0, 0]])
    >>> t = OrientationTree(q / np.linalg.norm(q, axis=1, keepdims=True))
    >>> idx, arc = t.query(1)
    >>> idx[:, 0].tolist(), [round(float(a), 2) for a in arc[:, 0]]
    ([2, 2, 0], [0.14, 1.43, 0.14])
    """

    def __init__(
        self, quaternions: np.ndarray, metric: str = "quotient", group=None, side: str = "body"
    ):
        from scipy.spatial import cKDTree

        check_metric(metric)
        q = np.ascontiguousarray(quaternions, dtype=float)
        self.q, self.metric, self.n = q, metric, len(q)
        if group is None:
            reps = [q]
        elif side == "world":
            reps = [quaternion_multiply(g, q) for g in np.asarray(group)]
        else:
            reps = [quaternion_multiply(q, g) for g in np.asarray(group)]
        if metric == "quotient":
            reps += [-r for r in reps]
        self.copies = len(reps)
        self.points = np.vstack(reps)
        self.tree = cKDTree(self.points)

    def arcs(self, i: np.ndarray, j: np.ndarray) -> np.ndarray:
        """Distances between orientations ``i`` and ``j`` (the smallest over equivalents)."""
        best = np.full(np.broadcast(i, j).shape, -1.0)
        for c in range(self.copies):
            d = np.einsum("...k,...k->...", self.q[i], self.points[c * self.n + np.asarray(j)])
            best = np.maximum(best, d)
        return np.where(np.asarray(i) == np.asarray(j), 0.0, np.arccos(np.clip(best, -1.0, 1.0)))

    def query(self, k: int) -> tuple[np.ndarray, np.ndarray]:
        """Each orientation's ``k`` nearest others: indices and arcs, shape (n, k), nearest
        first (ties by index). Fewer than ``k`` others: the list repeats its last entry."""
        k = max(1, min(int(k), self.n - 1))
        want = min(self.copies * (k + 1) + 1, len(self.points))
        _, idx = self.tree.query(self.q, k=want)
        idx = np.asarray(idx).reshape(self.n, -1) % self.n
        out = _first_distinct(idx, k)
        arc = self.arcs(np.arange(self.n)[:, None], out)
        order = np.lexsort((out, arc), axis=1)
        return np.take_along_axis(out, order, axis=1), np.take_along_axis(arc, order, axis=1)

    def count_within(self, radius: np.ndarray) -> int:
        """How many (point, representative) hits the query of :meth:`within` makes: about
        twice the pairs it returns (each pair is found from both ends)."""
        r = np.broadcast_to(np.asarray(radius, dtype=float), (self.n,))
        got = self.tree.query_ball_point(self.q, chord(r) * (1 + 1e-12) + 1e-12, return_length=True)
        return int(np.sum(got)) - self.n

    def within(self, radius: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Pairs ``i < j`` whose distance is at most ``radius[i]`` or ``radius[j]`` (radians;
        the arcs are compared through chords, with a small allowance for rounding, so every
        such pair is returned; a few slightly farther ones may be too)."""
        r = np.broadcast_to(np.asarray(radius, dtype=float), (self.n,))
        hits = self.tree.query_ball_point(self.q, chord(r) * (1 + 1e-12) + 1e-12)
        counts = np.fromiter((len(h) for h in hits), dtype=np.int64, count=self.n)
        i = np.repeat(np.arange(self.n), counts)
        j = np.concatenate([np.asarray(h, dtype=np.int64) for h in hits]) % self.n if len(i) else i
        keep = i != j
        lo, hi = np.minimum(i[keep], j[keep]), np.maximum(i[keep], j[keep])
        if not len(lo):
            return lo, hi
        # one int64 key per pair: np.unique on rows sorts records, several times slower
        key = np.unique(lo * self.n + hi)
        return key // self.n, key % self.n


def nearest_neighbours(
    quaternions: np.ndarray, k: int, metric: str = "quotient", group=None, side: str = "body"
) -> tuple[np.ndarray, np.ndarray]:
    """Each orientation's ``k`` nearest others, ``(indices, arcs)`` of shape (n, k).

    Examples
    --------
    >>> from routesearch.core.grids import hopf_grid
    >>> idx, arc = nearest_neighbours(hopf_grid(0), 4)
    >>> idx.shape, bool(np.all(np.diff(arc, axis=1) >= 0))
    ((72, 4), True)
    """
    return OrientationTree(quaternions, metric, group, side).query(k)
