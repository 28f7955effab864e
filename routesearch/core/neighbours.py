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

from routesearch.core.metric_names import check_metric
from routesearch.core.quaternions import quaternion_conjugate, quaternion_multiply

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
    group : ndarray, shape (m, 4), optional
        Unit quaternions of a symmetry group (quotient metric): ``q`` and ``q g``
        (``side="body"``) or ``g q`` (``side="world"``) are the same orientation.
    side : {"body", "world"}

    Notes
    -----
    Under a group the tree holds all ``2 m n`` signed equivalents, 4 float64 each, and the
    tree's index (8 bytes a point): about ``80 m n`` bytes, 190 MB for 100,000 orientations
    under 432 (m = 24), 480 MB under 532 (m = 60). The other layout, a tree of the ``2 n``
    originals queried with every equivalent of each orientation, holds ``m`` times less but
    makes ``m`` times more queries: measured at 20,000 orientations under 432, building and
    querying the 10 nearest took 0.7 + 0.2 s here against 0.01 + 2.1 s there, and a radius
    query 0.36 against 1.3 s (the solver queries many times per tree). A tree of one sign
    of each equivalent queried from both signs of each orientation halves the memory, but a
    query from the empty hemisphere searches far: 2.2 s, and 21 s at 50,000.
    The world side is the body side of the conjugates (``|p . g q| = |p* . q* g*|``, and ``g*``
    runs over the group), so one layout serves both.

    Examples
    --------
    >>> q = np.array([[1.0, 0, 0, 0], [0, 1.0, 0, 0], [-0.99, 0.141, 0, 0]])
    >>> t = OrientationTree(q / np.linalg.norm(q, axis=1, keepdims=True))
    >>> idx, arc = t.query(1)
    >>> idx[:, 0].tolist(), [round(float(a), 2) for a in arc[:, 0]]
    ([2, 2, 0], [0.14, 1.43, 0.14])
    >>> from routesearch.core.point_groups import point_group
    >>> t = OrientationTree(q / np.linalg.norm(q, axis=1, keepdims=True),
    ...                     group=point_group("211").quaternions)  # 180° about x: 1 ~ 2
    >>> idx, arc = t.query(1)
    >>> idx[:, 0].tolist(), [round(float(a), 2) for a in arc[:, 0]]
    ([1, 0, 0], [0.0, 0.0, 0.14])
    """

    def __init__(
        self, quaternions: np.ndarray, metric: str = "quotient", group=None, side: str = "body"
    ):
        from scipy.spatial import cKDTree

        check_metric(metric)
        q = np.ascontiguousarray(quaternions, dtype=float)
        self.metric, self.n = metric, len(q)
        self.group = None if group is None else np.ascontiguousarray(group, dtype=float)
        if self.group is not None and side == "world":
            q = quaternion_conjugate(q)
        self.q = q
        if self.group is None:
            points = np.vstack([q, -q]) if metric == "quotient" else q
        else:
            points = _equivalents(q, self.group, metric)
        self.copies = len(points) // max(self.n, 1)
        # the tree keeps ``points`` (float64, contiguous: not copied) as its ``data``
        self.tree = cKDTree(points)

    @property
    def points(self) -> np.ndarray:
        """The tree's points: row ``c n + j`` is a representative of orientation ``j``."""
        return self.tree.data

    def arcs(self, i: np.ndarray, j: np.ndarray) -> np.ndarray:
        """Distances between orientations ``i`` and ``j`` (the smallest over equivalents)."""
        i, j = np.broadcast_arrays(np.asarray(i, dtype=np.int64), np.asarray(j, dtype=np.int64))
        if self.group is not None:
            from routesearch.core.misorientation_kernels import pair_arcs

            flat = pair_arcs(self.q, self.group, i.ravel(), j.ravel())
            return flat.reshape(i.shape)
        best = np.full(i.shape, -1.0)
        for c in range(self.copies):
            d = np.einsum("...k,...k->...", self.q[i], self.points[c * self.n + j])
            best = np.maximum(best, d)
        return np.where(i == j, 0.0, np.arccos(np.clip(best, -1.0, 1.0)))

    def query(self, k: int) -> tuple[np.ndarray, np.ndarray]:
        """Each orientation's ``k`` nearest others: indices and arcs, shape (n, k), nearest
        first (ties by index). Fewer than ``k`` others: the list repeats its last entry.

        Under a group the first ``k + 1`` tree points of most orientations are already
        ``k`` distinct others (equivalents of one orientation lie a group rotation apart);
        the rows where they are not are asked again for twice as many, until they are or
        every point was asked for: exact, with no ``m (k + 1)`` points per orientation."""
        k = max(1, min(int(k), self.n - 1))
        if self.group is None:
            want = min(self.copies * (k + 1) + 1, len(self.points))
            _, idx = self.tree.query(self.q, k=want)
            out = _first_distinct(np.asarray(idx).reshape(self.n, -1) % self.n, k)
        else:
            out = self._distinct_nearest(k)
        arc = self.arcs(np.arange(self.n)[:, None], out)
        order = np.lexsort((out, arc), axis=1)
        return np.take_along_axis(out, order, axis=1), np.take_along_axis(arc, order, axis=1)

    def _distinct_nearest(self, k: int) -> np.ndarray:
        """The ``k`` nearest distinct others of each orientation (see :meth:`query`), in the
        tree's order of their nearest equivalents."""
        out = np.empty((self.n, k), dtype=np.int64)
        rows = np.arange(self.n)
        want = k + 2
        while len(rows):
            want = min(want, len(self.points))
            _, idx = self.tree.query(self.q[rows], k=want)
            owner = np.asarray(idx).reshape(len(rows), -1) % self.n
            got, ok = _distinct_prefix(owner, rows, k)
            out[rows[ok]] = got[ok, :k]
            if want == len(self.points):  # every point asked for: what there is
                out[rows[~ok]] = _first_distinct_rows(owner[~ok], rows[~ok], k)
                break
            rows, want = rows[~ok], 2 * want
        return out

    def count_within(self, radius: np.ndarray) -> int:
        """How many (point, representative) hits the query of :meth:`within` makes: about
        twice the pairs it returns (each pair is found from both ends)."""
        r = np.broadcast_to(np.asarray(radius, dtype=float), (self.n,))
        got = self.tree.query_ball_point(self.q, chord(r) * (1 + 1e-12) + 1e-12, return_length=True)
        return int(np.sum(got)) - self.n

    def within(self, radius: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Pairs ``i < j`` whose distance is at most ``radius[i]`` or ``radius[j]`` (radians;
        the arcs are compared through chords, with a small allowance for rounding, so every
        such pair is returned; a few slightly farther ones may be too). Under a group the
        nearest equivalent of ``j`` is a tree point within the chord of ``q_i``, so the pair
        is found from ``i``."""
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


def _equivalents(q: np.ndarray, group: np.ndarray, metric: str) -> np.ndarray:
    """Every ``q g`` (and its antipode, quotient metric), row ``c n + j`` from orientation
    ``j``, written into one array (no list of copies to stack)."""
    n, m = len(q), len(group)
    signs = 2 if metric == "quotient" else 1
    points = np.empty((signs * m * n, 4))
    for c, g in enumerate(group):
        points[c * n : (c + 1) * n] = quaternion_multiply(q, g)
    if signs == 2:
        np.negative(points[: m * n], out=points[m * n :])
    return points


def _distinct_prefix(owner: np.ndarray, rows: np.ndarray, k: int):
    """Per row, the first ``k`` distinct owners other than the row's own orientation, in
    order, and whether there were ``k`` of them (rows without are asked again by the caller).

    A position is kept where its owner is not the row's and did not occur before in the row:
    after a stable sort of the row by owner, the first of each run."""
    w = owner.shape[1]
    order = np.argsort(owner, axis=1, kind="stable")
    s = np.take_along_axis(owner, order, axis=1)
    first = np.ones(s.shape, dtype=bool)
    first[:, 1:] = s[:, 1:] != s[:, :-1]
    keep = np.zeros(s.shape, dtype=bool)
    np.put_along_axis(keep, order, first & (s != rows[:, None]), axis=1)
    ok = keep.sum(axis=1) >= k
    place = np.argsort(~keep, axis=1, kind="stable")[:, : min(k, w)]
    got = np.take_along_axis(owner, place, axis=1)
    return got, ok


def _first_distinct_rows(owner: np.ndarray, rows: np.ndarray, k: int) -> np.ndarray:
    """The first ``k`` distinct owners of each row other than ``rows[r]``, in order; a row with
    fewer repeats its last (sets of fewer than ``k + 1`` orientations only)."""
    out = np.empty((len(rows), k), dtype=np.int64)
    for r, (line, own) in enumerate(zip(owner.tolist(), rows.tolist(), strict=True)):
        seen = list(dict.fromkeys(x for x in line if x != own))[:k]
        out[r, : len(seen)] = seen
        out[r, len(seen) :] = seen[-1]
    return out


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
