"""The graph of smallest steps of a route problem, as neighbour lists.

Its vertices are the orientations and its edges the pairs at the smallest distance of the set
(level 0 of :func:`~routesearch.core.metrics.distance_levels`): the routes the estimator counts
are its Hamiltonian paths. Taken from the problem's level table, row block by row block, so
nothing n x n is made here beyond what the problem holds.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from routesearch.search.problem import RouteProblem

__all__ = ["SmallestSteps", "smallest_steps"]

#: Rows of the level table compared at a time (bounds the boolean temporary to this x n).
ROW_BLOCK = 1024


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


def smallest_steps(problem: RouteProblem) -> SmallestSteps:
    """The graph of smallest steps of ``problem``.

    Examples
    --------
    >>> g = smallest_steps(RouteProblem("16-cell"))  # 4 orientations, every two pi/2 apart
    >>> round(g.value / np.pi, 6), g.degrees.tolist()
    (0.5, [3, 3, 3, 3])
    """
    values = problem.level_values
    rows, cols = [np.zeros(0, dtype=np.int64)], [np.zeros(0, dtype=np.int64)]
    for r in range(0, problem.n, ROW_BLOCK):
        i, j = np.nonzero(problem.levels[r : r + ROW_BLOCK] == 0)
        rows.append(i + r)
        cols.append(j)
    value = float(values[0]) if len(values) else 0.0
    return SmallestSteps(value, np.concatenate(rows), np.concatenate(cols), problem.n)
