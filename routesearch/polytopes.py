"""Vertices of the five centrally symmetric regular 4-polytopes as unit quaternions.

Every quaternion in routesearch is **scalar-first**, ``(w, x, y, z)``, as in the paper
(λ = λ0 + λ1 i + λ2 j + λ3 k). The vertices are computed from their closed-form coordinates;
nothing is downloaded or stored.

q and -q are the same rotation, so each antipodal pair of vertices is one orientation. The
*antipode-quotient* keeps one representative per pair: the one whose first non-zero coordinate is
positive (the paper's choice for the 24-cell).

Labels are 1-based. For the 24-cell they are the paper's own numbering λ(1)..λ(12) (read from
``data/paper_24cell_vertices.csv``, with the paper's misprint corrected, see
:mod:`routesearch.paper`). For the other polytopes the representatives are sorted in descending
lexicographic order of (w, x, y, z), so label 1 is the identity whenever it is a vertex.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np

from .errors import InvalidInputError

__all__ = [
    "POLYTOPES",
    "OrientationSet",
    "polytope_name",
    "antipode_quotient",
    "as_orientation_set",
    "canonical_sign",
    "check_quaternions",
    "orientation_set",
    "polytope_vertices",
]

PHI = (1.0 + np.sqrt(5.0)) / 2.0

#: Names accepted wherever a polytope is asked for, with their vertex counts.
POLYTOPES: dict[str, int] = {
    "16-cell": 8,
    "tesseract": 16,
    "24-cell": 24,
    "600-cell": 120,
    "120-cell": 600,
}
_ALIASES = {"8-cell": "tesseract", "hexadecachoron": "16-cell", "icositetrachoron": "24-cell"}

#: Tolerance for "the same quaternion" and "a zero coordinate" in float arithmetic. The polytope
#: coordinates are algebraic numbers whose distinct values differ by far more than this.
TOL = 1e-9


def check_quaternions(q, *, name: str = "quaternions", tol: float = 1e-6) -> np.ndarray:
    """Validate ``q`` as unit quaternions ``(w, x, y, z)`` and return a float64 ``(n, 4)`` array.

    Raises
    ------
    InvalidInputError
        Wrong shape, non-finite entries, or a norm further than ``tol`` from 1.

    Examples
    --------
    >>> check_quaternions([[1, 0, 0, 0]]).shape
    (1, 4)
    """
    try:
        arr = np.asarray(q, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise InvalidInputError(f"Expected {name} as numbers of shape (n, 4): {exc}") from None
    if arr.ndim != 2 or arr.shape[1] != 4 or arr.shape[0] == 0:
        raise InvalidInputError(f"Expected {name} of shape (n, 4) with n >= 1, got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        bad = int(np.argwhere(~np.isfinite(arr))[0, 0])
        raise InvalidInputError(f"{name}[{bad}] is not finite: {arr[bad].tolist()}")
    norms = np.linalg.norm(arr, axis=1)
    off = np.abs(norms - 1.0)
    if np.any(off > tol):
        bad = int(np.argmax(off))
        raise InvalidInputError(
            f"{name}[{bad}] has norm {norms[bad]:.9g}; unit quaternions are required "
            f"(tolerance {tol:g})"
        )
    return arr / norms[:, None]


def _signed_permutations(base, *, even_only: bool = False) -> np.ndarray:
    """All (even) permutations of ``base`` with every sign choice on its non-zero entries."""
    # Deduplicate on rounded keys (sign flips of a zero entry give the same vertex) but keep the
    # unrounded coordinates.
    out: dict[tuple, tuple] = {}
    for perm in itertools.permutations(range(4)):
        if even_only and _parity(perm):
            continue
        for signs in itertools.product((1.0, -1.0), repeat=4):
            v = tuple(signs[i] * base[perm[i]] + 0.0 for i in range(4))
            out.setdefault(tuple(round(c, 9) + 0.0 for c in v), v)
    return np.array([out[k] for k in sorted(out)], dtype=np.float64)


def _parity(perm) -> int:
    inversions = sum(1 for i in range(4) for j in range(i + 1, 4) if perm[i] > perm[j])
    return inversions % 2


def _sixteen_cell() -> np.ndarray:
    return _signed_permutations((1.0, 0.0, 0.0, 0.0))


def _tesseract() -> np.ndarray:
    return _signed_permutations((0.5, 0.5, 0.5, 0.5))


def _twenty_four_cell() -> np.ndarray:
    return np.vstack([_sixteen_cell(), _tesseract()])


def _six_hundred_cell() -> np.ndarray:
    snub = _signed_permutations((PHI / 2, 0.5, 1 / (2 * PHI), 0.0), even_only=True)
    return np.vstack([_twenty_four_cell(), snub])


def _hundred_twenty_cell() -> np.ndarray:
    s5 = np.sqrt(5.0)
    parts = [
        _signed_permutations((0.0, 0.0, 2.0, 2.0)),
        _signed_permutations((1.0, 1.0, 1.0, s5)),
        _signed_permutations((PHI**-2, PHI, PHI, PHI)),
        _signed_permutations((PHI**-1, PHI**-1, PHI**-1, PHI**2)),
        _signed_permutations((0.0, PHI**-2, 1.0, PHI**2), even_only=True),
        _signed_permutations((0.0, PHI**-1, PHI, s5), even_only=True),
        _signed_permutations((PHI**-1, 1.0, PHI, 2.0), even_only=True),
    ]
    return np.vstack(parts) / np.sqrt(8.0)


_BUILDERS = {
    "16-cell": _sixteen_cell,
    "tesseract": _tesseract,
    "24-cell": _twenty_four_cell,
    "600-cell": _six_hundred_cell,
    "120-cell": _hundred_twenty_cell,
}


def polytope_name(name: str) -> str:
    """Return the canonical polytope name for ``name`` (aliases and case accepted)."""
    key = str(name).strip().lower()
    key = _ALIASES.get(key, key)
    if key not in POLYTOPES:
        raise InvalidInputError(
            f"unknown polytope {name!r}; accepted: {', '.join(POLYTOPES)} (alias 8-cell)"
        )
    return key


def polytope_vertices(name: str) -> np.ndarray:
    """All vertices of a regular 4-polytope inscribed in the unit 3-sphere.

    Parameters
    ----------
    name : {"16-cell", "tesseract", "24-cell", "600-cell", "120-cell"}

    Returns
    -------
    ndarray, shape (n, 4)
        Unit quaternions ``(w, x, y, z)``, closed under q -> -q, in a fixed order.

    Examples
    --------
    >>> polytope_vertices("24-cell").shape
    (24, 4)
    """
    key = polytope_name(name)
    v = _BUILDERS[key]()
    # Unit norm by construction up to rounding; renormalise so every later dot product is exact
    # to machine precision.
    v = v / np.linalg.norm(v, axis=1)[:, None]
    assert v.shape[0] == POLYTOPES[key], (key, v.shape)
    return v


def canonical_sign(q) -> np.ndarray:
    """Flip each quaternion so that its first non-zero coordinate is positive.

    q and -q are the same rotation; this picks the paper's representative of the pair.

    Examples
    --------
    >>> canonical_sign([[0, -1, 0, 0]]).tolist()
    [[0.0, 1.0, 0.0, 0.0]]
    """
    q = np.array(q, dtype=np.float64, ndmin=2)
    nonzero = np.abs(q) > TOL
    first = np.argmax(nonzero, axis=1)
    sign = np.sign(q[np.arange(len(q)), first])
    sign[sign == 0] = 1.0
    return q * sign[:, None] + 0.0  # + 0.0 turns -0.0 into 0.0


def antipode_quotient(q, *, tol: float = TOL) -> np.ndarray:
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
    keep: list[int] = []
    for i in range(len(reps)):
        # |q_i . q_j| = 1 means the same orientation (q or -q).
        if keep and np.any(np.abs(np.abs(reps[keep] @ reps[i]) - 1.0) < tol):
            continue
        keep.append(i)
    return reps[keep]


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

    def index(self, label) -> int:
        """0-based row of a 1-based ``label``; raise a clear error when out of range."""
        accepted = f"{self.name} has labels 1..{len(self)}"
        try:
            k = int(str(label).strip()) if isinstance(label, str) else int(label)
        except (TypeError, ValueError):
            raise InvalidInputError(f"label {label!r} is not an integer; {accepted}") from None
        if isinstance(label, float) and label != k or isinstance(label, bool):
            raise InvalidInputError(f"label {label!r} is not an integer; {accepted}")
        if not 1 <= k <= len(self):
            raise InvalidInputError(f"label {label!r} out of range; {accepted}")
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
        from .paper import paper_vertices

        return OrientationSet(
            key,
            paper_vertices(corrected=True),
            "paper numbering λ(1)..λ(12), data/paper_24cell_vertices.csv, misprint λ(3) corrected",
        )
    reps = antipode_quotient(polytope_vertices(key))
    order = np.lexsort(tuple(-np.round(reps[:, c], 9) for c in (3, 2, 1, 0)))
    return OrientationSet(
        key, reps[order], "closed-form vertices; representatives sorted descending in (w, x, y, z)"
    )


def as_orientation_set(points) -> OrientationSet:
    """An :class:`OrientationSet` from a set, a polytope name or unit quaternions ``(w, x, y, z)``.

    This is the one boundary check the solver, the enumerator and the estimator share: an array
    is validated (shape, finite, unit norm) and must give each orientation once.

    Raises
    ------
    InvalidInputError
        Malformed quaternions, or two rows that are the same orientation (q and ±q).

    Examples
    --------
    >>> len(as_orientation_set([[1, 0, 0, 0], [0, 1, 0, 0]]))
    2
    """
    if isinstance(points, OrientationSet):
        return points
    if isinstance(points, str):
        return orientation_set(points)
    q = check_quaternions(points)
    # q and -q are one orientation; a route visits each orientation once.
    d = np.abs(q @ q.T)
    np.fill_diagonal(d, 0.0)
    same = np.argwhere(d > 1.0 - TOL)
    if same.size:
        i, j = (int(x) + 1 for x in same[0])
        raise InvalidInputError(
            f"quaternions {i} and {j} (1-based) are the same orientation (q and ±q); give each "
            "orientation once (see routesearch.antipode_quotient)"
        )
    return OrientationSet("custom set", q, "user-supplied quaternions (w, x, y, z)")
