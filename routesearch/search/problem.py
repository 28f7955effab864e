"""The route problem: an orientation set, a metric and the route's ends, validated once.

:class:`RouteProblem` is what the solver, the counter, the lister and the estimator work on: built
by :meth:`RouteProblem.build` from any orientation input (a polytope name, an
:class:`~routesearch.core.orientations.OrientationSet`, an array of unit quaternions
``(w, x, y, z)``), or by :meth:`RouteProblem.from_angles` from an explicit distance matrix (the
paper's printed Table 1). Every function that takes ``orientations, metric, start, end, closed``
builds one here, so a request is accepted by every command or refused by every command with the
same message.

Rules
    * ``start`` and ``end`` are 1-based labels ``1..n`` (an integer, or a string holding one).
    * A closed tour returns to its start: it takes ``start`` (where it is listed from) but no
      ``end``.
    * A closed tour needs at least 3 orientations. With ``n = 2`` the "tour" would take the one
      step there and back, joining the same pair twice, which is not a tour through distinct
      steps; with ``n = 1`` it has no step at all. Both are refused (ask for an open route).
    * An open route through ``n > 1`` orientations visits each once, so its ends differ:
      ``start == end`` is refused. With ``n = 1`` the single orientation is both ends.

Every violation raises :class:`routesearch.InvalidInputError` (a malformed request, not a
request that was searched and found impossible).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from routesearch.core.metrics import angle_matrix, check_metric, distance_levels
from routesearch.core.orientations import Label, Orientations, as_orientation_set
from routesearch.errors import InvalidInputError, TooLargeError

__all__ = ["MAX_ORIENTATIONS", "MIN_CLOSED", "RouteProblem", "check_route_ends"]

#: Fewest orientations a closed tour may have (see the module rules).
MIN_CLOSED = 3

#: Most orientations a route problem accepts: it holds dense n x n distance and level tables
#: (16 bytes a pair: 1.6 GB at this size, with temporaries about three times that).
MAX_ORIENTATIONS = 10_000


def _shown(label) -> str:
    """``label`` as an error message shows it: its repr, cut to 30 characters."""
    text = repr(label)
    return text if len(text) <= 30 else text[:27] + "..."


def _label_index(label, n: int, name: str) -> int:
    accepted = f"{name} has labels 1..{n}"
    try:
        k = int(str(label).strip()) if isinstance(label, str) else int(label)
    except (TypeError, ValueError, OverflowError):
        raise InvalidInputError(f"label {_shown(label)} is not an integer; {accepted}") from None
    if isinstance(label, bool) or (isinstance(label, float) and label != k):
        raise InvalidInputError(f"label {_shown(label)} is not an integer; {accepted}")
    if not 1 <= k <= n:
        raise InvalidInputError(f"label {_shown(label)} out of range; {accepted}")
    return k - 1


def check_route_ends(
    n: int, start: Label | None, end: Label | None, closed: bool, *, name: str = "the set"
) -> tuple[int | None, int | None]:
    """Check ``start``, ``end`` and ``closed`` for a set of ``n`` orientations.

    Parameters
    ----------
    n : int
        Number of orientations.
    start, end : int or str, optional
        1-based labels of the first and last orientation.
    closed : bool
        A closed tour (returns to its start) instead of an open route.
    name : str
        The set's name, used in error messages ("24-cell has labels 1..12").

    Returns
    -------
    start_index, end_index : int or None
        0-based indices (None where not given).

    Raises
    ------
    InvalidInputError
        A label that is not an integer in ``1..n``; ``end`` with ``closed``; ``closed`` with
        fewer than 3 orientations; ``start == end`` on an open route through ``n > 1``.

    Examples
    --------
    >>> check_route_ends(12, 1, "4", False)
    (0, 3)
    >>> check_route_ends(12, None, None, True)
    (None, None)
    >>> check_route_ends(1, 1, 1, False)
    (0, 0)
    >>> try:
    ...     check_route_ends(12, 2, 2, False)
    ... except InvalidInputError as err:
    ...     print(str(err)[:29])
    start equals end (label 2); a
    """
    n = int(n)
    s = None if start is None else _label_index(start, n, name)
    e = None if end is None else _label_index(end, n, name)
    if closed:
        if e is not None:
            raise InvalidInputError(
                "a closed tour returns to its start and has no separate end; give start= only, "
                "not end=, with closed=True"
            )
        if n < MIN_CLOSED:
            raise InvalidInputError(
                f"a closed tour needs at least {MIN_CLOSED} orientations, got {n} (with 2 it "
                "would join the same pair twice); ask for an open route instead"
            )
    elif s is not None and s == e and n > 1:
        raise InvalidInputError(
            f"start equals end (label {s + 1}); an open route through {n} orientations visits "
            "each once, so its ends differ (for a tour that returns: closed=True)"
        )
    return s, e


@dataclass(frozen=True)
class RouteProblem:
    """A validated route request: distances, their levels and the 0-based ends.

    Attributes
    ----------
    name : str
        The set's name (a polytope name, or the user's).
    metric : str
        ``"quotient"`` or ``"paper"`` (see :mod:`routesearch.core.metrics`).
    angles : ndarray, shape (n, n)
        Pairwise distances in radians under ``metric`` (S^3 arcs), zero diagonal.
    levels : ndarray of int, shape (n, n)
        Each pair's distance level (:func:`~routesearch.core.metrics.distance_levels`), -1 on
        the diagonal.
    level_values : ndarray, shape (L,)
        The smallest distance of each level, increasing.
    start, end : int or None
        0-based first and last orientation, or None for a free end.
    closed : bool
        A tour back to its start.
    quaternions : ndarray, shape (n, 4), or None
        The orientations ``(w, x, y, z)``; None for a problem given by its distances alone.

    Examples
    --------
    >>> p = RouteProblem.build("24-cell", "paper", start=1)
    >>> p.n, p.start, p.steps, p.label(p.start)
    (12, 0, 11, 1)
    """

    name: str
    metric: str
    angles: np.ndarray
    levels: np.ndarray
    level_values: np.ndarray
    start: int | None
    end: int | None
    closed: bool
    quaternions: np.ndarray | None = None

    @classmethod
    def build(
        cls,
        orientations: Orientations,
        metric: str = "quotient",
        *,
        start: Label | None = None,
        end: Label | None = None,
        closed: bool = False,
    ) -> RouteProblem:
        """Validate ``orientations`` (any accepted form), ``metric`` and the 1-based ends."""
        s = as_orientation_set(orientations)
        check_metric(metric)
        if len(s) > MAX_ORIENTATIONS:
            raise TooLargeError(
                f"{s.name}: {len(s):,} orientations; a route search holds dense n x n distance "
                f"tables ({16 * len(s) ** 2 / 1e9:.3g} GB), so at most {MAX_ORIENTATIONS:,} "
                "orientations are accepted"
            )
        i0, i1 = check_route_ends(len(s), start, end, closed, name=s.name)
        a = angle_matrix(s.quaternions, metric)
        values, level = distance_levels(a)
        return cls(s.name, metric, a, level, values, i0, i1, bool(closed), s.quaternions)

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
        """A problem on an explicit symmetric distance matrix (radians), 1-based ends."""
        a = np.asarray(angles, dtype=np.float64)
        if a.ndim != 2 or a.shape[0] != a.shape[1] or not np.all(np.isfinite(a)):
            raise InvalidInputError(f"angles must be a finite square matrix, got shape {a.shape}")
        i0, i1 = check_route_ends(len(a), start, end, closed, name=name)
        values, level = distance_levels(a)
        return cls(name, metric, a, level, values, i0, i1, bool(closed))

    @property
    def n(self) -> int:
        """Number of orientations."""
        return len(self.angles)

    @property
    def steps(self) -> int:
        """Steps of a route: n - 1 for an open route, n for a closed tour."""
        return self.n if self.closed else self.n - 1

    @property
    def first(self) -> int | None:
        """The 0-based orientation routes are listed from: ``start``, or 0 for a closed tour
        without one (a tour is the same from any of its orientations)."""
        return 0 if self.closed and self.start is None else self.start

    def label(self, i: int | None) -> int | None:
        """The 1-based label of 0-based index ``i`` (None stays None)."""
        return None if i is None else i + 1
