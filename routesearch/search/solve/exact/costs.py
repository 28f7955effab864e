"""The symmetric TSP behind a route problem: node costs, the dummy node of open routes, candidates.

A route problem on ``n`` orientations becomes a symmetric travelling-salesman tour on ``N``
nodes, the last of which is the *special node* of the 1-tree bound:

* closed tour: ``N = n``; node ``n - 1`` is special;
* open route: ``N = n + 1``; node ``n`` is a dummy whose two tour edges are the route's ends.
  It has cost 0 to each orientation allowed as an end (all of them, or the fixed ``start`` /
  ``end``) and no edge to the others.

Costs between orientations are the metric's arcs ``a_ij`` (radians), made exactly symmetric by
taking ``min(a_ij, a_ji)`` (a smaller cost only lowers a lower bound). For large sets the arcs
are computed row by row and never stored as an ``n x n`` matrix; under a symmetry group they
are the misorientations, computed as asked for by the compiled kernels of
:mod:`routesearch.core.misorientation_kernels` (the quaternions kept on the body side: a
world-side group acts on the body side of the conjugates).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from routesearch.core.misorientation_kernels import pair_arcs, row_arcs
from routesearch.core.quaternions import ARCCOS_DOT, chord_arcs

__all__ = ["TourCosts", "arc_rows", "candidate_edges", "nearest_neighbours", "tour_costs"]

#: Above this many orientations the arcs are computed row by row (memory O(n) per row).
DENSE_LIMIT = 2500


def arc_rows(q: np.ndarray, rows: np.ndarray, metric: str) -> np.ndarray:
    """Arcs from orientations ``rows`` to all orientations, one fixed formula per pair.

    The dot product is summed component by component in a fixed order (no BLAS), so that the
    arc of ``(i, j)`` and of ``(j, i)`` are the same floating-point number.

    Examples
    --------
    >>> q = np.array([[1.0, 0, 0, 0], [0, 1.0, 0, 0]])
    >>> [round(float(x), 6) for x in arc_rows(q, np.array([0]), "quotient")[0]]
    [0.0, 1.570796]
    """
    a = q[rows]
    dot = a[:, None, 0] * q[None, :, 0]
    for c in (1, 2, 3):
        dot = dot + a[:, None, c] * q[None, :, c]
    out = np.arccos(np.clip(np.abs(dot) if metric == "quotient" else dot, -1.0, 1.0))
    _near_from_chords(out, a, q, dot, metric)
    return out


def _near_from_chords(out, a, b, dot, metric) -> None:
    """Replace the arcs of pairs with ``|dot| > ARCCOS_DOT`` (few) by the chord formula,
    well conditioned where arccos is not (the distances of :func:`.core.metrics.angle_matrix`);
    ``out`` and ``dot`` of shape (len(a), len(b)), or (k,) for the pairs ``(a[i], b[i])``."""
    near = np.abs(dot) > ARCCOS_DOT
    if not near.any():
        return
    if out.ndim == 1:
        out[near] = chord_arcs(a[near], b[near], either_sign=metric == "quotient")
        return
    i, j = np.nonzero(near)
    out[i, j] = chord_arcs(a[i], b[j], either_sign=metric == "quotient")


@dataclass
class TourCosts:
    """Costs of the tour problem on ``N`` nodes; node ``N - 1`` is the special node.

    Attributes
    ----------
    n : int
        Number of orientations.
    closed : bool
        Closed tour (special node = orientation ``n - 1``) or open route (special = dummy).
    special : ndarray, shape (N - 1,)
        Cost from the special node to each other node (``inf``: no edge).
    dense : ndarray or None, shape (N - 1, N - 1)
        Costs among the other nodes when stored; None for large sets (rows on the fly).
    forced : tuple of int
        Neighbours of the special node that every tour must use (the fixed ends of an open
        route).
    group : ndarray, shape (m, 4), or None
        A symmetry group acting on the body side of ``q``: the arcs computed from ``q`` are
        then misorientations.
    """

    n: int
    closed: bool
    special: np.ndarray
    dense: np.ndarray | None
    q: np.ndarray | None
    metric: str
    max_arc: float
    forced: tuple[int, ...] = ()
    start: int | None = None
    end: int | None = None
    group: np.ndarray | None = None
    #: Permutations ``(k, n)`` of the orientations that keep every cost (the rotations mapping
    #: the set onto itself, :mod:`.symmetries`), for orbital branching; None: none known.
    automorphisms: np.ndarray | None = None
    #: :func:`nearest_neighbours` by ``k``, kept: the move lists and the ascent's candidates
    #: ask for the same ones, and above ``DENSE_LIMIT`` each query is a k-d tree pass (0.8 s at
    #: 32,000 orientations).
    near: dict = field(default_factory=dict, init=False, repr=False, compare=False)
    #: :meth:`tree`, built once (under a group its 2 m n points are the largest structure).
    kd: list = field(default_factory=list, init=False, repr=False, compare=False)

    @property
    def size(self) -> int:
        """Number of tour nodes ``N``."""
        return len(self.special) + 1

    @property
    def steps(self) -> int:
        """Steps of a route between orientations: ``n`` closed, ``n - 1`` open."""
        return self.n if self.closed else self.n - 1

    def quaternions(self) -> np.ndarray:
        """The quaternions the arcs come from (costs built from an arc matrix have none)."""
        if self.q is None:
            raise ValueError("these costs were built from an arc matrix, without quaternions")
        return self.q

    def tree(self):
        """The :class:`~routesearch.core.neighbours.OrientationTree` of all ``n`` orientations
        (over their equivalents under :attr:`group`), built on first use and kept."""
        if not self.kd:
            from routesearch.core.neighbours import OrientationTree

            self.kd.append(OrientationTree(self.quaternions(), self.metric, self.group))
        return self.kd[0]

    def rows(self, idx) -> np.ndarray:
        """Costs from the non-special nodes ``idx`` to all ``N - 1`` non-special nodes."""
        idx = np.atleast_1d(np.asarray(idx, dtype=np.int64))
        if self.dense is not None:
            return self.dense[idx]
        m = self.size - 1
        if self.group is not None:
            return row_arcs(self.quaternions()[:m], self.group, idx)
        return arc_rows(self.quaternions()[:m], idx, self.metric)

    def edge_cost(self, i: np.ndarray, j: np.ndarray) -> np.ndarray:
        """Costs of tour edges ``(i[k], j[k])`` (either may be the special node)."""
        i = np.asarray(i, dtype=np.int64)
        j = np.asarray(j, dtype=np.int64)
        sp = self.size - 1
        out = np.empty(len(i))
        on_sp = (i == sp) | (j == sp)
        other = np.where(i == sp, j, i)
        out[on_sp] = self.special[other[on_sp]]
        rest = ~on_sp
        if self.dense is not None:
            out[rest] = self.dense[i[rest], j[rest]]
        elif self.group is not None:
            out[rest] = pair_arcs(self.quaternions(), self.group, i[rest], j[rest])
        else:
            q = self.quaternions()
            a, b = q[i[rest]], q[j[rest]]
            dot = a[:, 0] * b[:, 0]
            for c in (1, 2, 3):
                dot = dot + a[:, c] * b[:, c]
            arcs = np.arccos(np.clip(np.abs(dot) if self.metric == "quotient" else dot, -1, 1))
            _near_from_chords(arcs, a, b, dot, self.metric)
            out[rest] = arcs
        return out

    def tour_length(self, tour) -> float:
        """Length of a tour through all ``N`` nodes (correctly rounded sum)."""
        t = np.asarray(tour, dtype=np.int64)
        return math.fsum(self.edge_cost(t, np.roll(t, -1)).tolist())


def tour_costs(
    *,
    n: int,
    closed: bool,
    start: int | None,
    end: int | None,
    angles: np.ndarray | None = None,
    q: np.ndarray | None = None,
    metric: str = "quotient",
    group: np.ndarray | None = None,
    tree=None,
) -> TourCosts:
    """Build the tour problem from a dense arc matrix ``angles`` or from quaternions ``q``
    (under ``group``, a symmetry acting on their body side, the misorientations; quaternions
    alone, never a table: the caller passes the misorientation table as ``angles`` where it
    keeps one). ``tree``: the caller's :class:`~routesearch.core.neighbours.OrientationTree`
    of ``q`` under ``group``, taken as :meth:`TourCosts.tree` (built once: under a group it is
    the largest structure, seconds at 10^5 orientations).

    Examples
    --------
    >>> from routesearch.core.grids import random_orientations
    >>> from routesearch.core.point_groups import misorientation_matrix, point_group
    >>> q = random_orientations(5, seed=1)
    >>> g = point_group("432").quaternions
    >>> c = tour_costs(n=5, closed=True, start=None, end=None, q=q, group=g)
    >>> table = misorientation_matrix(q, "432")
    >>> c.dense is None, bool(np.allclose(c.rows([0])[0, :4], table[0, :4]))
    (True, True)
    """
    if angles is None and q is None:
        raise ValueError("give angles= or q=")
    if group is not None:
        c = _symmetric_costs(n, closed, start, end, np.ascontiguousarray(q, dtype=float), group)
        c.kd.extend([] if tree is None else [tree])
        return c
    if angles is not None:
        a = np.asarray(angles, dtype=float)
        a = np.minimum(a, a.T)
        np.fill_diagonal(a, 0.0)
    elif n <= DENSE_LIMIT:
        a = arc_rows(np.asarray(q), np.arange(n), metric)
        np.fill_diagonal(a, 0.0)
    else:
        a = None
    special, forced = _special_edges(n, closed, start, end)
    dense = a
    if closed:
        if a is not None:
            special, dense = a[n - 1, : n - 1].copy(), a[: n - 1, : n - 1].copy()
        else:
            special = arc_rows(np.asarray(q), np.array([n - 1]), metric)[0, : n - 1]
    max_arc = float(np.max(a)) if a is not None else math.pi
    return TourCosts(n, closed, special, dense, q, metric, max_arc, forced, start, end)


def _symmetric_costs(n, closed, start, end, q, group) -> TourCosts:
    """The costs of :func:`tour_costs` under a symmetry group, from the quaternions alone."""
    g = np.ascontiguousarray(group, dtype=float)
    special, forced = _special_edges(n, closed, start, end)
    if closed:
        special = row_arcs(q, g, np.array([n - 1]))[0, : n - 1]
    # a misorientation is at most pi / 2 (q ~ -q), all the bound margins need to know
    return TourCosts(n, closed, special, None, q, "quotient", math.pi / 2, forced, start, end, g)


def _special_edges(n, closed, start, end) -> tuple[np.ndarray, tuple[int, ...]]:
    """The special node's costs of an open route and its forced neighbours; a closed tour's
    are filled by the caller (an empty array here). The dummy's two tour edges are the route's
    ends: cost 0 to every orientation allowed as an end; a fixed end is an edge every tour
    must use."""
    if closed:
        return np.empty(0), ()
    ends = tuple(x for x in (start, end) if x is not None)
    special = np.zeros(n)
    if len(ends) == 2:
        special[:] = math.inf
        special[list(ends)] = 0.0
    return special, ends


def nearest_neighbours(costs: TourCosts, k: int) -> np.ndarray:
    """``(N - 1, k)`` indices of each non-special node's ``k`` nearest non-special nodes,
    nearest first (both signs of each quaternion for the quotient metric; a k-d tree when the
    costs are not stored, so memory stays O(N k))."""
    m = costs.size - 1
    k = min(k, m - 1)
    if k in costs.near:
        return costs.near[k]
    if costs.dense is not None:
        d = costs.dense.copy()
        np.fill_diagonal(d, math.inf)
        nbr = np.argpartition(d, k - 1, axis=1)[:, :k]
    elif costs.group is not None or m == costs.n:
        nbr = _tree_neighbours(costs, k)
    else:
        from routesearch.core.neighbours import OrientationTree

        nbr, _ = OrientationTree(costs.quaternions()[:m], costs.metric).query(k)
    c = costs.edge_cost(np.repeat(np.arange(m), k), nbr.ravel()).reshape(m, k)
    order = np.lexsort((nbr, c), axis=1)  # by cost, ties by index: deterministic
    out = np.take_along_axis(nbr, order, axis=1).astype(np.int64)
    out.flags.writeable = False  # shared by every caller
    costs.near[k] = out
    return out


def _tree_neighbours(costs: TourCosts, k: int) -> np.ndarray:
    """The ``k`` nearest non-special orientations of each non-special one from the costs' own
    tree (:meth:`TourCosts.tree`, over all ``n``): for a closed tour ``k + 1`` asked for and
    the special orientation dropped, so that no second tree is built."""
    m = costs.size - 1
    if m == costs.n:
        return costs.tree().query(k)[0]
    idx = costs.tree().query(k + 1)[0][:m]
    place = np.argsort(idx >= m, axis=1, kind="stable")[:, :k]
    return np.take_along_axis(idx, place, axis=1)


def candidate_edges(
    costs: TourCosts, k: int, extra=()
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The ``k`` nearest neighbours of each non-special node (:func:`nearest_neighbours`),
    plus the edges ``extra``, as arrays ``(i, j, cost)``, ``i < j``."""
    m = costs.size - 1
    nbr = nearest_neighbours(costs, k)
    i = np.repeat(np.arange(m), nbr.shape[1])
    j = nbr.ravel()
    ex = [(a, b) for a, b in extra if a < m and b < m]
    if ex:
        e = np.array(ex, dtype=np.int64)
        i, j = np.concatenate([i, e[:, 0]]), np.concatenate([j, e[:, 1]])
    lo, hi = np.minimum(i, j), np.maximum(i, j)
    key = np.unique((lo * m + hi)[lo != hi])  # one int64 key per pair (rows sort slowly)
    lo, hi = key // m, key % m
    return lo, hi, costs.edge_cost(lo, hi)
