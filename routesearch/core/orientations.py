"""Orientation sets: one unit quaternion ``(w, x, y, z)`` per orientation, labelled 1..n.

q and -q are the same rotation, so each antipodal pair is one orientation. The
*antipode-quotient* keeps one representative per pair: the one whose first non-zero coordinate is
positive (the paper's choice for the 24-cell).

Labels are 1-based. For the 24-cell they are the paper's own numbering λ(1)..λ(12), with the
printed misprint corrected (:data:`PAPER_24CELL_NUMBERING`; :mod:`routesearch.study.paper`
derives the same correction from the printed Table 1, and a test checks the two agree). For the
other polytopes the representatives are sorted in descending lexicographic order of
(w, x, y, z), so label 1 is the identity whenever it is a vertex. A user's set keeps the order of
first appearance.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TypeAlias

import numpy as np
from numpy.typing import ArrayLike

from routesearch.core.duplicates import find_duplicate_orientations, first_appearances
from routesearch.core.point_groups import PointGroup, equivalent_pair, point_group
from routesearch.core.polytopes import POLYTOPES, polytope_name, polytope_vertices
from routesearch.core.quaternions import TOL, canonical_sign, check_quaternions
from routesearch.errors import InvalidInputError, shown

__all__ = [
    "MIN_ROUTE",
    "PAPER_24CELL_NUMBERING",
    "Label",
    "Orientations",
    "OrientationSet",
    "antipode_quotient",
    "as_orientation_set",
    "builtin_polytope",
    "check_distinct_under",
    "orientation_quaternions",
    "orientation_set",
]

#: Fewest orientations a route goes through: one step. The one rule for every way a set comes in
#: (a problem, an orientation file, a grid spec) and for route files (their schema's
#: ``minItems``), so whatever the tool accepts it can also write, read back, validate and move
#: along; a single orientation has no route.
MIN_ROUTE = 2

#: A 1-based label: an integer, or a string holding one (as typed on a command line).
Label: TypeAlias = "int | str"

_H = 0.5
#: The paper's numbering λ(1)..λ(12) of the 24-cell's orientations (section 1), scalar-first,
#: with the misprint corrected: λ(3) is printed (0, 0, 0, 1), a repeat of λ(4); the orientation
#: missing from the list, (0, 0, 1, 0), is λ(3) as the printed Table 1 implies.
PAPER_24CELL_NUMBERING = np.array(
    [
        [1, 0, 0, 0],
        [0, 1, 0, 0],
        [0, 0, 1, 0],
        [0, 0, 0, 1],
        [_H, _H, _H, _H],
        [_H, -_H, _H, _H],
        [_H, _H, -_H, _H],
        [_H, _H, _H, -_H],
        [_H, -_H, -_H, _H],
        [_H, _H, -_H, -_H],
        [_H, -_H, _H, -_H],
        [_H, -_H, -_H, -_H],
    ],
    dtype=np.float64,
)


def antipode_quotient(q: ArrayLike, *, tol: float = TOL) -> np.ndarray:
    """One representative per orientation: drop repeats of q and of -q, keep first appearance.

    Parameters
    ----------
    q : array_like, shape (n, 4)
        Unit quaternions ``(w, x, y, z)``.

    Returns
    -------
    ndarray, shape (m, 4)
        Representatives with the first non-zero coordinate positive, in order of first
        appearance in ``q``.

    Examples
    --------
    >>> antipode_quotient([[1, 0, 0, 0], [-1, 0, 0, 0], [0, 0, 1, 0]]).tolist()
    [[1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0]]
    """
    reps = canonical_sign(check_quaternions(q))
    # |q_i . q_j| > 1 - tol means the same orientation (q or -q); O(n log n)
    return reps[first_appearances(reps, tol=float(np.arccos(1.0 - tol)))]


@dataclass(frozen=True)
class OrientationSet:
    """A finite set of orientations: one unit quaternion ``(w, x, y, z)`` per 1-based label.

    Attributes
    ----------
    name : str
        Polytope name, or a user-chosen name for a custom set.
    quaternions : ndarray, shape (m, 4)
        Representative of label ``k`` in row ``k - 1``.
    source : str
        Where the set and its numbering come from.
    """

    name: str
    quaternions: np.ndarray
    source: str

    @property
    def labels(self) -> list[int]:
        return list(range(1, len(self.quaternions) + 1))

    def __len__(self) -> int:
        return len(self.quaternions)

    def quaternion(self, label: int) -> np.ndarray:
        """The representative quaternion of ``label``, checking the label's range."""
        return self.quaternions[self.index(label)]

    def index(self, label: Label) -> int:
        """0-based row of a 1-based ``label``; raise a clear error when out of range."""
        accepted = f"{self.name} has labels 1..{len(self)}"
        try:
            k = int(str(label).strip()) if isinstance(label, str) else int(label)
        except (TypeError, ValueError, OverflowError):
            raise InvalidInputError(
                f"label {shown(label)} is not an integer; {accepted}", param="label"
            ) from None
        if isinstance(label, float) and label != k or isinstance(label, bool):
            raise InvalidInputError(
                f"label {shown(label)} is not an integer; {accepted}", param="label"
            )
        if not 1 <= k <= len(self):
            raise InvalidInputError(f"label {shown(label)} out of range; {accepted}", param="label")
        return k - 1


def orientation_set(name: str) -> OrientationSet:
    """The antipode-quotient of a built-in polytope, with its documented labels.

    Examples
    --------
    >>> s = orientation_set("24-cell")
    >>> len(s), s.quaternion(1).tolist()
    (12, [1.0, 0.0, 0.0, 0.0])
    >>> len(orientation_set("120-cell"))
    300
    """
    key = polytope_name(name)
    if key == "24-cell":
        return OrientationSet(
            key,
            PAPER_24CELL_NUMBERING.copy(),
            "paper numbering λ(1)..λ(12), data/paper_24cell_vertices.csv, misprint λ(3) corrected",
        )
    reps = antipode_quotient(polytope_vertices(key))
    order = np.lexsort(tuple(-np.round(reps[:, c], 9) for c in (3, 2, 1, 0)))
    return OrientationSet(
        key, reps[order], "closed-form vertices; representatives sorted descending in (w, x, y, z)"
    )


def builtin_polytope(oset: OrientationSet) -> str | None:
    """The polytope's name if ``oset`` is exactly a built-in set (not a file named like one).

    Examples
    --------
    >>> builtin_polytope(orientation_set("24-cell"))
    '24-cell'
    >>> s = orientation_set("24-cell")
    >>> builtin_polytope(OrientationSet("24-cell", s.quaternions[::-1], "reordered")) is None
    True
    """
    if oset.name not in POLYTOPES:
        return None
    ref = orientation_set(oset.name).quaternions
    same = ref.shape == oset.quaternions.shape and np.allclose(ref, oset.quaternions, atol=1e-12)
    return oset.name if same else None


def as_orientation_set(orientations: Orientations) -> OrientationSet:
    """An :class:`OrientationSet` from a set, a polytope name or unit quaternions ``(w, x, y, z)``.

    This is the one boundary check the solver, the enumerator and the estimator share: an array
    is validated (shape, finite, unit norm) and must give each orientation once (within
    :data:`~routesearch.core.duplicates.DUPLICATE_ARC_TOL`, found in O(n log n)). A
    :class:`scipy.spatial.transform.Rotation` is accepted wherever quaternions are.

    Raises
    ------
    InvalidInputError
        Malformed quaternions, or two rows that are the same orientation (q and ±q).

    Examples
    --------
    >>> len(as_orientation_set([[1, 0, 0, 0], [0, 1, 0, 0]]))
    2
    """
    if isinstance(orientations, OrientationSet):
        return orientations
    if isinstance(orientations, str):
        return orientation_set(orientations)
    q = check_quaternions(_from_rotation(orientations), param="orientations")
    # q and -q are one orientation; a route visits each orientation once (O(n log n))
    same = find_duplicate_orientations(q)
    if same is not None:
        i, j = same[0] + 1, same[1] + 1
        raise InvalidInputError(
            f"quaternions {i} and {j} (1-based) are the same orientation (q and ±q); give each "
            "orientation once (see routesearch.core.orientations.antipode_quotient)",
            param="orientations",
        )
    return OrientationSet("custom set", q, "user-supplied quaternions (w, x, y, z)")


def check_distinct_under(
    oset: OrientationSet, symmetry: str | PointGroup, side: str = "body", *, tree=None
) -> None:
    """Refuse a set two of whose orientations are one under the point group ``symmetry``.

    Under a symmetry, q and its equivalents ``q g`` (``g q`` on the world side) are one
    orientation: a route visits each once, so the set must not hold two of them. ``tree``: the
    caller's :class:`~routesearch.core.neighbours.OrientationTree` of the set under the group
    and side, when it has one (see :func:`~routesearch.core.point_groups.equivalent_pair`).

    Raises
    ------
    InvalidInputError
        Two labels equivalent within :data:`~routesearch.core.duplicates.DUPLICATE_ARC_TOL`,
        named with the group.

    Examples
    --------
    >>> s = as_orientation_set([[1, 0, 0, 0], [0, 0, 0, 1]])
    >>> try:
    ...     check_distinct_under(s, "222")
    ... except InvalidInputError as err:
    ...     print(err.message[:52])
    labels 1 and 2 of custom set are one orientation und
    """
    group = point_group(symmetry)
    if group.trivial:
        return
    pair = equivalent_pair(oset.quaternions, group, side, tree=tree)
    if pair is not None:
        i, j, arc = pair
        raise InvalidInputError(
            f"labels {i + 1} and {j + 1} of {oset.name} are one orientation under {group.name} "
            f"(misorientation {arc:.2g} rad); give each orientation once",
            param="symmetry",
        )


def orientation_quaternions(orientations: Orientations) -> np.ndarray:
    """The unit quaternions ``(w, x, y, z)`` of any orientation input, shape (n, 4).

    ``orientations`` is a polytope name, an :class:`OrientationSet` or an array of unit
    quaternions. Unlike :func:`as_orientation_set`, repeated orientations are allowed (the
    paper's printed vertex list repeats one): this is for measuring, not for routing.

    Examples
    --------
    >>> orientation_quaternions("16-cell").shape
    (4, 4)
    """
    if isinstance(orientations, OrientationSet):
        return orientations.quaternions
    if isinstance(orientations, str):
        return orientation_set(orientations).quaternions
    return check_quaternions(_from_rotation(orientations), param="orientations")


def _from_rotation(x):
    """A scipy ``Rotation`` as quaternions ``(w, x, y, z)`` (scipy is scalar-last); else ``x``."""
    if hasattr(x, "as_quat") and hasattr(x, "as_matrix"):
        xyzw = np.atleast_2d(np.asarray(x.as_quat(), dtype=np.float64))
        return xyzw[:, [3, 0, 1, 2]]
    return x


#: What every function taking an orientation set accepts: a polytope name, an
#: :class:`OrientationSet`, or unit quaternions ``(w, x, y, z)`` of shape (n, 4).
Orientations: TypeAlias = str | OrientationSet | ArrayLike
