"""The route problem: one orientation set, its metric and the route's ends, validated once.

:class:`RouteProblem` is the one way into every search: :func:`shortest_route`,
:func:`count_optimal_routes`, :func:`iter_optimal_routes`, :func:`route_orbits`,
:func:`rank_routes`, :func:`least_turning_route`, :func:`write_optimal_routes` and
:func:`estimate_route_count` take it as their first argument. It is built once from any
orientation input (a polytope name, an :class:`~routesearch.core.orientations.OrientationSet`,
an array of unit quaternions ``(w, x, y, z)``, a scipy ``Rotation``), or by
:meth:`RouteProblem.from_angles` from an explicit distance matrix (the paper's printed Table 1),
and it owns everything derived from the set: the distances (a dense table where it fits,
distances on demand at any size) and their levels, each computed once, when first asked for.
The old call forms ``f(orientations, metric, start=..., end=..., closed=...)`` go through
:func:`as_problem`, so a request is accepted by every search or refused by every search with
the same message.

Rules
    * ``start`` and ``end`` are 1-based labels ``1..n`` (an integer, or a string holding one).
    * A closed tour returns to its start: it takes ``start`` (where it is listed from) but no
      ``end``.
    * A route goes through at least 2 orientations
      (:data:`~routesearch.core.orientations.MIN_ROUTE`): a single orientation has no step, and
      no route file, motion or figure of one. Refused with ``param="orientations"``.
    * A closed tour needs at least 3 orientations. With ``n = 2`` the "tour" would take the one
      step there and back, joining the same pair twice, which is not a tour through distinct
      steps (ask for an open route).
    * An open route visits each orientation once, so its ends differ: ``start == end`` is
      refused.

Every violation raises :class:`routesearch.InvalidInputError` naming the parameter (a
malformed request, not a request that was searched and found impossible).
"""

from __future__ import annotations

from functools import cached_property
from typing import TypeAlias, Union

import numpy as np
from numpy.typing import ArrayLike

from routesearch.core.metrics import (
    angle_matrix,
    check_metric,
    check_symmetry,
    distance_levels,
    pair_angles,
)
from routesearch.core.orientations import (
    MIN_ROUTE,
    Label,
    Orientations,
    OrientationSet,
    as_orientation_set,
    builtin_polytope,
    check_distinct_under,
)
from routesearch.core.point_groups import PointGroup
from routesearch.errors import InvalidInputError, TooLargeError
from routesearch.search.route_ends import check_route_ends

__all__ = [
    "MAX_DENSE",
    "ProblemInput",
    "RouteProblem",
    "as_problem",
]

#: Most orientations whose dense n x n distance and level tables a problem builds (16 bytes a
#: pair: 1.6 GB at this size, with temporaries about three times that).
MAX_DENSE = 10_000


class RouteProblem:
    """A validated route request: the orientation set, its metric and the route's ends.

    Built once; every search takes it. The distances are derived from the set when first asked
    for and kept: :attr:`angles` (a dense table, for sets of at most :data:`MAX_DENSE`
    orientations), :attr:`levels` and :attr:`level_values`, and :meth:`distance` at any size.

    Parameters
    ----------
    orientations : str, OrientationSet, array_like of shape (n, 4) or scipy Rotation
        A polytope name, an orientation set, or unit quaternions ``(w, x, y, z)`` (labels 1..n
        in row order; each orientation once, q and -q being one).
    metric : {"quotient", "paper"}
        ``arccos|q_i.q_j|`` (the distance between orientations, half the rotation angle between
        them) or ``arccos(q_i.q_j)`` on the given representatives, as in the paper's Table 1.
    start, end : int or str, optional
        1-based labels of the first and last orientation (``end`` only for open routes).
    closed : bool
        A tour back to its start instead of an open route.
    symmetry : str or PointGroup, optional
        A proper point group (``"432"``, ``"O"``, ``"m-3m"``, ...; see
        :mod:`routesearch.core.point_groups`): orientations related by it are one, and every
        distance is the misorientation (quotient metric only). Each orientation must then be
        given once up to the group.
    symmetry_side : {"body", "world"}
        Where the symmetry acts on the active quaternions q (body -> world): ``"body"`` for the
        body's (crystal's) own symmetry, equivalents ``q g``; ``"world"`` for the
        surroundings', ``g q``.

    Attributes
    ----------
    orientations : OrientationSet or None
        The validated set (None for a problem given by its distances alone).
    name, metric : str
    start, end : int or None
        0-based first and last orientation, or None for a free end.
    closed : bool
    symmetry : PointGroup or None
        The point group of the distances (None: none beyond q ~ -q, also for ``"1"``).
    symmetry_side : str

    Examples
    --------
    >>> p = RouteProblem("24-cell", metric="paper", start=1)
    >>> p.n, p.start, p.steps, p.label(p.start), p.polytope
    (12, 0, 11, 1, '24-cell')
    >>> round(float(p.distance(0, 4) / np.pi), 6), round(float(p.angles[0, 4] / np.pi), 6)
    (0.333333, 0.333333)
    >>> c = RouteProblem([[1, 0, 0, 0], [0.6, 0.8, 0, 0]], symmetry="m-3m")
    >>> c.symmetry.name, c.symmetry_side
    ('432', 'body')
    """

    symmetry: PointGroup | None
    symmetry_side: str

    def __init__(
        self,
        orientations: Orientations,
        *,
        metric: str = "quotient",
        start: Label | None = None,
        end: Label | None = None,
        closed: bool = False,
        symmetry: str | PointGroup | None = None,
        symmetry_side: str = "body",
    ):
        oset = as_orientation_set(orientations)
        self._init(oset, oset.name, len(oset), metric, start, end, closed)
        self._given: np.ndarray | None = None
        self.symmetry = check_symmetry(metric, symmetry, symmetry_side)
        self.symmetry_side = symmetry_side
        if self.symmetry is not None:
            # through the problem's tree of the equivalents, which the solver and the result's
            # neighbours use too: built once (seconds at 10^5 orientations)
            check_distinct_under(oset, self.symmetry, symmetry_side, tree=self.tree)

    def _init(self, oset, name, n, metric, start, end, closed) -> None:
        if n < MIN_ROUTE:
            raise InvalidInputError(
                f"a route goes through at least {MIN_ROUTE} orientations (one step); {name} has "
                f"{n}",
                param="orientations",
            )
        try:
            check_metric(metric)
        except InvalidInputError as exc:
            raise InvalidInputError(exc.message, param="metric") from None
        self.symmetry = None
        self.symmetry_side = "body"
        self.orientations: OrientationSet | None = oset
        self.name: str = name
        self.metric: str = metric
        self.start, self.end = check_route_ends(n, start, end, closed, name=name)
        self.closed: bool = bool(closed)
        self._n = int(n)

    @classmethod
    def from_angles(
        cls,
        angles: ArrayLike,
        name: str,
        metric: str = "paper",
        *,
        start: Label | None = None,
        end: Label | None = None,
        closed: bool = False,
    ) -> RouteProblem:
        """A problem on an explicit symmetric distance matrix (radians), 1-based ends.

        Examples
        --------
        >>> p = RouteProblem.from_angles([[0, 1, 2], [1, 0, 1], [2, 1, 0]], "line", start=1)
        >>> p.n, p.start, p.quaternions is None, p.level_values.tolist()
        (3, 0, True, [1.0, 2.0])
        """
        a = np.asarray(angles, dtype=np.float64)
        if a.ndim != 2 or a.shape[0] != a.shape[1] or not np.all(np.isfinite(a)):
            raise InvalidInputError(
                f"must be a finite square matrix, got shape {a.shape}", param="angles"
            )
        self = cls.__new__(cls)
        self._init(None, name, len(a), metric, start, end, closed)
        self._given = a
        return self

    # -- the set ---------------------------------------------------------------------------

    @property
    def n(self) -> int:
        """Number of orientations."""
        return self._n

    @property
    def quaternions(self) -> np.ndarray | None:
        """The orientations ``(w, x, y, z)``, shape (n, 4); None for distances alone."""
        return None if self.orientations is None else self.orientations.quaternions

    @cached_property
    def polytope(self) -> str | None:
        """The polytope's name if the set is exactly a built-in polytope's, else None."""
        return None if self.orientations is None else builtin_polytope(self.orientations)

    @cached_property
    def grid(self) -> str | None:
        """The grid's spec (``"hopf:1"``) if the set is exactly a built-in grid's, else None:
        the source its route files record, so that their coverage can be checked."""
        from routesearch.core.grids import builtin_grid

        return None if self.orientations is None else builtin_grid(self.orientations)

    @property
    def steps(self) -> int:
        """Steps of a route: n - 1 for an open route, n for a closed tour."""
        return self.n if self.closed else self.n - 1

    @property
    def first(self) -> int | None:
        """The 0-based orientation routes are listed from: ``start``, or 0 for a closed tour
        without one (a tour is the same from any of its orientations)."""
        return 0 if self.closed and self.start is None else self.start

    @property
    def kind(self) -> str:
        """``"closed tour"`` or ``"route"``, as messages name the request."""
        return "closed tour" if self.closed else "route"

    def label(self, i: int | None) -> int | None:
        """The 1-based label of 0-based index ``i`` (None stays None)."""
        return None if i is None else i + 1

    # -- distances -------------------------------------------------------------------------

    @property
    def dense(self) -> bool:
        """Whether the dense n x n tables (:attr:`angles`, :attr:`levels`) may be built."""
        return self._given is not None or self.n <= MAX_DENSE

    def check_dense(self, what: str = "this search") -> None:
        """Refuse (:class:`TooLargeError`) before any work if the dense tables do not fit."""
        if not self.dense:
            raise TooLargeError(
                f"{self.name}: {self.n:,} orientations; {what} holds dense n x n distance "
                f"tables ({16 * self.n**2 / 1e9:.3g} GB), so at most {MAX_DENSE:,} "
                "orientations are accepted"
            )

    @cached_property
    def angles(self) -> np.ndarray:
        """Pairwise distances under :attr:`metric`, radians (S^3 arcs), shape (n, n), zero
        diagonal. Built on first use; refused above :data:`MAX_DENSE` orientations."""
        if self._given is not None:
            return self._given
        self.check_dense()
        assert self.orientations is not None  # a problem has orientations or given angles
        # the validated set itself: its quaternions are not checked again
        return angle_matrix(
            self.orientations,
            self.metric,
            symmetry=self.symmetry,
            symmetry_side=self.symmetry_side,
        )

    @cached_property
    def _level_table(self) -> tuple[np.ndarray, np.ndarray]:
        return distance_levels(self.angles)

    @property
    def levels_built(self) -> bool:
        """Whether the dense level table (:attr:`levels`) has been built."""
        return "_level_table" in self.__dict__

    @property
    def level_values(self) -> np.ndarray:
        """The smallest distance of each distance level, increasing (radians)."""
        return self._level_table[0]

    @property
    def levels(self) -> np.ndarray:
        """Each pair's distance level (:func:`~routesearch.core.metrics.distance_levels`),
        shape (n, n), -1 on the diagonal."""
        return self._level_table[1]

    def distance(self, i: ArrayLike, j: ArrayLike) -> np.ndarray:
        """Distances between orientations ``i`` and ``j`` (0-based indices, broadcast), radians.

        The same values as :attr:`angles` without building the table: for sets of any size.
        """
        if self._given is not None or "angles" in self.__dict__:
            return self.angles[np.asarray(i), np.asarray(j)]
        assert self.quaternions is not None  # a problem has quaternions or given angles
        return pair_angles(
            self.quaternions,
            i,
            j,
            self.metric,
            symmetry=self.symmetry,
            symmetry_side=self.symmetry_side,
        )

    @cached_property
    def tree(self):
        """The :class:`~routesearch.core.neighbours.OrientationTree` of the set (k-d tree over
        both signs of each quaternion under the quotient metric, and over every equivalent under
        a symmetry), built on first use."""
        from routesearch.core.neighbours import OrientationTree

        if self.quaternions is None:
            raise InvalidInputError("a problem given by distances has no k-d tree", param="problem")
        if self.symmetry is None:
            return OrientationTree(self.quaternions, self.metric)
        return OrientationTree(
            self.quaternions, self.metric, self.symmetry.quaternions, self.symmetry_side
        )

    def neighbours(self, k: int) -> tuple[np.ndarray, np.ndarray]:
        """Each orientation's ``k`` nearest others, ``(indices, distances)`` of shape (n, k),
        nearest first (ties by index); memory O(n k), computed once per ``k``.

        Examples
        --------
        >>> idx, d = RouteProblem("24-cell").neighbours(2)
        >>> idx.shape, round(float(d[0, 0] / np.pi), 6)
        ((12, 2), 0.333333)
        """
        cache = self.__dict__.setdefault("_neighbours", {})
        if k not in cache:
            if self._given is not None:
                a = self._given + np.diag(np.full(self.n, np.inf))
                idx = np.argsort(a, axis=1, kind="stable")[:, :k]
                cache[k] = idx, np.take_along_axis(a, idx, axis=1)
            else:
                cache[k] = self.tree.query(k)
        return cache[k]

    def __repr__(self) -> str:
        ends = f"start={self.label(self.start)}, end={self.label(self.end)}"
        sym = (
            ""
            if self.symmetry is None
            else f", symmetry={self.symmetry.name!r}, symmetry_side={self.symmetry_side!r}"
        )
        return (
            f"RouteProblem({self.name!r}, n={self.n}, metric={self.metric!r}, {ends}, "
            f"closed={self.closed}{sym})"
        )


#: What the search functions accept as their first argument: a :class:`RouteProblem`, or (the
#: old call form) any orientation input, with ``metric``, ``start``, ``end`` and ``closed``
#: given beside it.
ProblemInput: TypeAlias = Union[RouteProblem, Orientations]  # noqa: UP007 - a runtime alias


def as_problem(
    problem: ProblemInput,
    metric: str | None = None,
    *,
    start: Label | None = None,
    end: Label | None = None,
    closed: bool | None = None,
) -> RouteProblem:
    """``problem`` itself, or the :class:`RouteProblem` of an orientation input and its ends.

    The one boundary of the old call forms: a search function called as
    ``f(orientations, metric, start=..., end=..., closed=...)`` builds its problem here. Given a
    problem, the request's parameters belong to it and are refused beside it (they would be
    silently ignored otherwise).

    Examples
    --------
    >>> p = as_problem("16-cell", start=2)
    >>> as_problem(p) is p, p.start
    (True, 1)
    >>> try:
    ...     as_problem(p, start=3)
    ... except InvalidInputError as err:
    ...     print(err.param)
    start
    """
    if isinstance(problem, RouteProblem):
        given = {"metric": metric, "start": start, "end": end, "closed": closed}
        for param, value in given.items():
            if value is not None:
                raise InvalidInputError(
                    f"given beside a RouteProblem, which has its own ({param} belongs to the "
                    "problem: give it when building RouteProblem(...))",
                    param=param,
                )
        return problem
    return RouteProblem(
        problem,
        metric="quotient" if metric is None else metric,
        start=start,
        end=end,
        closed=bool(closed),
    )
