"""The graph of smallest steps of a route problem, as neighbour lists.

Its vertices are the orientations and its edges the pairs at the smallest distance of the set
(level 0 of :func:`~routesearch.core.metrics.distance_levels`: within ``TOL`` of the smallest
distance): the routes the estimator counts are its Hamiltonian paths. Nothing n x n is made for
it: on sets of at most :data:`DENSE_STEPS` orientations it is read from the problem's level table
(row block by row block), on larger ones found by a k-d tree over the quaternions (and their
antipodes and symmetry equivalents, which the distance identifies), each candidate pair measured
by the problem's own :meth:`~routesearch.search.problem.RouteProblem.distance`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from routesearch.core.point_groups import equivalents
from routesearch.core.quaternions import TOL
from routesearch.search.problem import RouteProblem

__all__ = ["DENSE_STEPS", "SmallestSteps", "smallest_steps"]

#: Largest set whose graph of smallest steps is read from the dense level table (the problem
#: may hold it anyway); above, neighbour search keeps memory O(n).
DENSE_STEPS = 2000
#: Rows of the level table compared at a time (bounds the boolean temporary to this x n), and
#: orientations whose neighbourhoods are searched at a time.
ROW_BLOCK = 1024
#: Chord slack of the radius search: candidates are measured exactly afterwards.
CHORD_SLACK = 1e-7


@dataclass(frozen=True)
class SmallestSteps:
    """The smallest distance of a set and the directed edges ``rows[k] -> cols[k]`` at it.

    Attributes
    ----------
    value : float
        The smallest distance between two orientations (radians; 0.0 for one orientation).
    rows, cols : ndarray of int64
        Both directions of every edge, sorted by row then column.
    n : int
        Orientations.
    """

    value: float
    rows: np.ndarray
    cols: np.ndarray
    n: int

    @property
    def degrees(self) -> np.ndarray:
        """Neighbours at the smallest distance, per orientation."""
        return np.bincount(self.rows, minlength=self.n)


def smallest_steps(problem: RouteProblem, *, dense: bool | None = None) -> SmallestSteps:
    """The graph of smallest steps of ``problem``.

    ``dense``: read it from the level table (True) or search neighbours (False); by default
    the table up to :data:`DENSE_STEPS` orientations (and for a problem given by its distances).

    Examples
    --------
    >>> g = smallest_steps(RouteProblem("16-cell"))  # 4 orientations, every two pi/2 apart
    >>> round(g.value / np.pi, 6), g.degrees.tolist()
    (0.5, [3, 3, 3, 3])
    >>> h = smallest_steps(RouteProblem("16-cell"), dense=False)
    >>> h.value == g.value, h.rows.tolist() == g.rows.tolist(), h.cols.tolist() == g.cols.tolist()
    (True, True, True)
    """
    if dense is None:
        dense = problem.quaternions is None or problem.n <= DENSE_STEPS
    return _from_levels(problem) if dense else _from_neighbours(problem)


def _from_levels(problem: RouteProblem) -> SmallestSteps:
    values = problem.level_values
    rows, cols = [np.zeros(0, dtype=np.int64)], [np.zeros(0, dtype=np.int64)]
    for r in range(0, problem.n, ROW_BLOCK):
        i, j = np.nonzero(problem.levels[r : r + ROW_BLOCK] == 0)
        rows.append(i + r)
        cols.append(j)
    value = float(values[0]) if len(values) else 0.0
    return SmallestSteps(value, np.concatenate(rows), np.concatenate(cols), problem.n)


def _points(problem: RouteProblem) -> tuple[np.ndarray, np.ndarray]:
    """Every representative the distance compares (equivalents, antipodes) and its owner."""
    q = np.asarray(problem.quaternions, dtype=np.float64)
    reps = q[:, None, :]
    if problem.symmetry is not None:
        reps = equivalents(q, problem.symmetry, problem.symmetry_side)
    if problem.metric == "quotient":
        reps = np.concatenate([reps, -reps], axis=1)
    owner = np.repeat(np.arange(problem.n), reps.shape[1])
    return reps.reshape(-1, 4), owner


def _nearest(problem: RouteProblem, tree, owner: np.ndarray, per: int) -> float:
    """The smallest distance: each orientation's nearest representative of another one."""
    q = np.asarray(problem.quaternions, dtype=np.float64)
    best = math.inf
    k = min(per + 1, len(owner))
    for r in range(0, problem.n, ROW_BLOCK):
        rows = np.arange(r, min(r + ROW_BLOCK, problem.n))
        _, idx = tree.query(q[rows], k=k)
        other = owner[idx.reshape(len(rows), k)]
        first = np.argmax(other != rows[:, None], axis=1)  # the nearest of another owner
        j = other[np.arange(len(rows)), first]
        best = min(best, float(problem.distance(rows, j).min()))
    return best


def _from_neighbours(problem: RouteProblem) -> SmallestSteps:
    from scipy.spatial import cKDTree

    if problem.n < 2:
        return SmallestSteps(0.0, np.zeros(0, np.int64), np.zeros(0, np.int64), problem.n)
    points, owner = _points(problem)
    tree = cKDTree(points)
    value = _nearest(problem, tree, owner, points.shape[0] // problem.n)
    radius = 2 * math.sin((value + TOL) / 2) + CHORD_SLACK
    q = np.asarray(problem.quaternions, dtype=np.float64)
    pairs = []
    for r in range(0, problem.n, ROW_BLOCK):
        near = tree.query_ball_point(q[r : r + ROW_BLOCK], radius)
        i = np.repeat(np.arange(r, r + len(near)), [len(x) for x in near])
        j = owner[np.concatenate([np.asarray(x, dtype=np.int64) for x in near])]
        keep = i != j
        pairs.append(np.stack([i[keep], j[keep]], axis=1))
    cand = np.unique(np.concatenate(pairs), axis=0)
    at = problem.distance(cand[:, 0], cand[:, 1]) <= value + TOL
    edges = cand[at]
    both = np.unique(np.concatenate([edges, edges[:, ::-1]]), axis=0)  # sorted by row, column
    return SmallestSteps(value, both[:, 0].astype(np.int64), both[:, 1].astype(np.int64), problem.n)
