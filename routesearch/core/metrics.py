"""Angular metrics between orientations and their distance levels.

Two metrics are offered, both on unit quaternions ``(w, x, y, z)``:

``quotient`` (default)
    ``arccos |q_i . q_j|``: the arc on S^3 between the *orientations*, minimised over the signs of
    q and -q. This is the true distance on SO(3) = S^3 / {±1}, half the rotation angle.
``paper``
    ``arccos (q_i . q_j)`` on the chosen representatives, as in the paper's Table 1. It depends on
    which of q, -q represents an orientation, and can exceed π/2.

The SO(3) rotation angle of the relative rotation between two orientations is
``2 arccos |q_i . q_j|`` under either metric.

A *symmetry* (a proper point group, :mod:`routesearch.core.point_groups`) makes the quotient
metric the misorientation: ``min over g of arccos |q_i . (q_j g)|`` for a symmetry of the body
(``g q_j`` for one of the world). The paper metric, which depends on the representatives, takes
no symmetry.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from routesearch.core.metric_names import METRICS, check_metric
from routesearch.core.orientations import Orientations, orientation_quaternions
from routesearch.core.point_groups import (
    PointGroup,
    check_side,
    misorientation_arcs,
    misorientation_matrix,
    point_group,
)
from routesearch.core.quaternions import ARCCOS_DOT, TOL, chord_arcs
from routesearch.errors import InvalidInputError

__all__ = [
    "LENGTH_TOL",
    "METRICS",
    "angle_matrix",
    "check_metric",
    "check_symmetry",
    "distance_levels",
    "level_starts",
    "pair_angles",
    "rotation_angle_matrix",
]

#: Two route lengths (radians) closer than this are the same length, everywhere in routesearch:
#: "optimal" means no route is shorter by more than this.
LENGTH_TOL = 1e-9


def check_symmetry(
    metric: str, symmetry: str | PointGroup | None, side: str = "body"
) -> PointGroup | None:
    """The point group a distance uses, or None for none beyond q ~ -q.

    ``symmetry`` is a group name or :class:`~routesearch.core.point_groups.PointGroup` (None, or
    the trivial group ``"1"``, gives None); ``side`` is ``"body"`` or ``"world"``.

    Raises
    ------
    InvalidInputError
        An unknown group or side, or a non-trivial group with the paper metric (it measures the
        given representatives, so an equivalent would change the distance's meaning).

    Examples
    --------
    >>> check_symmetry("quotient", "m-3m").name
    '432'
    >>> check_symmetry("quotient", "1") is None
    True
    """
    check_metric(metric)
    check_side(side)
    if symmetry is None:
        return None
    group = point_group(symmetry)
    if group.trivial:
        return None
    if metric != "quotient":
        raise InvalidInputError(
            f"the paper metric measures the given representatives and takes no symmetry; "
            f"symmetry {group.name} needs the quotient metric",
            param="metric",
        )
    return group


def _dots(q: np.ndarray) -> np.ndarray:
    return np.clip(q @ q.T, -1.0, 1.0)


def angle_matrix(
    orientations: Orientations,
    metric: str = "quotient",
    *,
    symmetry: str | PointGroup | None = None,
    symmetry_side: str = "body",
) -> np.ndarray:
    """Pairwise angular distances in radians (S^3 arcs; the rotation angle is twice the arc).

    Parameters
    ----------
    orientations : str, OrientationSet or array_like of shape (n, 4)
        A polytope name, an orientation set, or unit quaternions ``(w, x, y, z)``.
    metric : {"quotient", "paper"}
    symmetry : str or PointGroup, optional
        A point group (see :func:`check_symmetry`): the distances become misorientations.
    symmetry_side : {"body", "world"}
        Where the symmetry acts: equivalents ``q g`` (body) or ``g q`` (world).

    Returns
    -------
    ndarray, shape (n, n)
        Symmetric, zero diagonal.

    Examples
    --------
    >>> a = angle_matrix([[1, 0, 0, 0], [-0.5, 0.5, 0.5, 0.5]], metric="paper")
    >>> round(float(a[0, 1] / np.pi), 6)
    0.666667
    >>> round(float(angle_matrix([[1, 0, 0, 0], [-0.5, 0.5, 0.5, 0.5]])[0, 1] / np.pi), 6)
    0.333333
    """
    group = check_symmetry(metric, symmetry, symmetry_side)
    if group is not None:
        return misorientation_matrix(orientation_quaternions(orientations), group, symmetry_side)
    q = orientation_quaternions(orientations)
    d = _dots(q)
    a = np.arccos(np.abs(d) if metric == "quotient" else d)
    # arccos is ill-conditioned near |dot| = 1: those pairs (few) from the chord instead
    i, j = np.nonzero(np.abs(d) > ARCCOS_DOT)
    off = i != j
    a[i[off], j[off]] = chord_arcs(q[i[off]], q[j[off]], either_sign=metric == "quotient")
    np.fill_diagonal(a, 0.0)
    return a


def pair_angles(
    quaternions: np.ndarray,
    i: ArrayLike,
    j: ArrayLike,
    metric: str = "quotient",
    *,
    symmetry: str | PointGroup | None = None,
    symmetry_side: str = "body",
) -> np.ndarray:
    """Distances between rows ``i`` and ``j`` of ``quaternions`` (index arrays, broadcast).

    The entries of :func:`angle_matrix` without the n x n table: for sets of any size; under a
    ``symmetry`` the misorientations (see :func:`check_symmetry`).

    Examples
    --------
    >>> q = np.array([[1, 0, 0, 0], [-0.5, 0.5, 0.5, 0.5], [0, 1, 0, 0]])
    >>> np.round(pair_angles(q, [0, 0], [1, 2]) / np.pi, 6).tolist()
    [0.333333, 0.5]
    >>> bool(np.allclose(pair_angles(q, [0], [1], "paper"), angle_matrix(q, "paper")[0, 1]))
    True
    >>> pair_angles(q, [0, 0], [1, 2], symmetry="23").tolist()  # both are rotations of T
    [0.0, 0.0]
    """
    group = check_symmetry(metric, symmetry, symmetry_side)
    i, j = np.broadcast_arrays(np.asarray(i, dtype=np.intp), np.asarray(j, dtype=np.intp))
    if group is not None:
        # each pair from its lower index, as the table computes it: one arc in either order
        q = np.asarray(quaternions, dtype=np.float64)
        lo, hi = np.minimum(i, j).ravel(), np.maximum(i, j).ravel()
        arcs = misorientation_arcs(q[lo], q[hi], group, symmetry_side)
        return np.where(i == j, 0.0, arcs.reshape(i.shape))
    d = np.clip(np.einsum("...k,...k->...", quaternions[i], quaternions[j]), -1.0, 1.0)
    a = np.atleast_1d(np.arccos(np.abs(d) if metric == "quotient" else d))
    # as angle_matrix: the chord where arccos is ill-conditioned, 0 from a point to itself
    near = np.atleast_1d(np.abs(d) > ARCCOS_DOT)
    i1, j1 = np.atleast_1d(i)[near], np.atleast_1d(j)[near]
    a[near] = chord_arcs(quaternions[i1], quaternions[j1], either_sign=metric == "quotient")
    return np.where(i == j, 0.0, a.reshape(i.shape))


def rotation_angle_matrix(orientations: Orientations) -> np.ndarray:
    """SO(3) rotation angle (radians, in [0, π]) of the relative rotation between orientations.

    Examples
    --------
    >>> r = rotation_angle_matrix([[1, 0, 0, 0], [0.5, 0.5, 0.5, 0.5]])
    >>> round(float(r[0, 1] / np.pi), 6)
    0.666667
    """
    return 2.0 * angle_matrix(orientations, "quotient")


def distance_levels(angles: ArrayLike, *, tol: float = TOL) -> tuple[np.ndarray, np.ndarray]:
    """Distinct off-diagonal distances and each pair's rank among them.

    Levels are formed without chaining: a level starts at its smallest distance and holds every
    distance at most ``tol`` above it, so no level is wider than ``tol`` however densely a user's
    set fills an interval. The comparison is independent of any integer scaling a solver uses.
    Level 0 is the smallest distance between distinct orientations.

    Returns
    -------
    values : ndarray, shape (L,)
        The smallest distance of each level, increasing: a valid lower bound for every pair of
        the level (each lies in ``[values[l], values[l] + tol]``).
    level : ndarray of int, shape (n, n)
        ``level[i, j]`` indexes ``values``; -1 on the diagonal.

    Examples
    --------
    >>> v, lev = distance_levels(np.array([[0, 1, 2], [1, 0, 1], [2, 1, 0]], dtype=float))
    >>> v.tolist(), lev[0].tolist()
    ([1.0, 2.0], [-1, 0, 1])
    """
    a = np.asarray(angles, dtype=np.float64)
    n = a.shape[0]
    if n < 2:
        return np.empty(0), np.full((n, n), -1, dtype=np.int64)
    # Each unordered pair through the upper triangle, plus the lower cells that differ from their
    # mirror (none in the tables routesearch builds; a table given by hand or computed by other
    # code may differ in a few cells by rounding): every level through the distinct values
    # (np.unique's inverse), not a search over all n^2 cells, 5x slower at n = 2,000.
    iu = np.triu_indices(n, 1)
    pairs = len(iu[0])
    cells = a[iu]
    odd = np.flatnonzero(cells != a.T[iu])
    if len(odd):
        cells = np.concatenate([cells, a[iu[1][odd], iu[0][odd]]])
    distinct, inverse = np.unique(cells, return_inverse=True)
    del cells
    values = level_starts(distinct, tol)
    of_cell = (np.searchsorted(values, distinct, side="right") - 1)[inverse]
    del inverse  # the level table is the largest array here: no n^2 / 2 temporary beside it
    level = np.full((n, n), -1, dtype=np.int64)
    level[iu] = of_cell[:pairs]
    level[iu[1], iu[0]] = of_cell[:pairs]
    level[iu[1][odd], iu[0][odd]] = of_cell[pairs:]
    return values, level


def level_starts(distinct: np.ndarray, tol: float) -> np.ndarray:
    """The greedy level starts of sorted distinct values: each start is the first value more
    than ``tol`` above the previous start.

    A gap wider than ``tol`` always starts a level, so only the runs of values closer than that
    (rare, and short) need the sequential sweep; a random set's n(n-1)/2 distinct distances are
    handled in a few vectorised passes instead of a Python loop over all of them.
    """
    gap = np.diff(distinct) > tol
    # runs of consecutive values joined by gaps <= tol; each run starts a level at its head
    heads = np.concatenate([[0], np.flatnonzero(gap) + 1])
    tails = np.concatenate([heads[1:], [len(distinct)]])
    starts = [distinct[heads]]
    for h, t in zip(heads[tails - heads > 1], tails[tails - heads > 1], strict=True):
        run = distinct[h:t]
        s0 = run[0]
        extra = []
        for x in run[1:]:  # inside one tight run: the greedy sweep, no chaining
            if x - s0 > tol:
                extra.append(x)
                s0 = x
        starts.append(np.array(extra))
    return np.unique(np.concatenate(starts))
