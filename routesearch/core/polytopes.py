"""Vertices of the five centrally symmetric regular 4-polytopes as unit quaternions.

The vertices are computed from their closed-form coordinates; nothing is downloaded or stored.
Quaternions are scalar-first ``(w, x, y, z)``. q and -q are the same rotation, so each antipodal
pair of vertices is one orientation: :mod:`routesearch.core.orientations` makes the quotient.
"""

from __future__ import annotations

import itertools

import numpy as np

from routesearch.errors import InvalidInputError, shown

__all__ = ["POLYTOPES", "polytope_name", "polytope_vertices"]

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
            f"unknown polytope {shown(name)}; accepted: {', '.join(POLYTOPES)} (alias 8-cell)",
            param="polytope",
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
    if v.shape[0] != POLYTOPES[key]:  # a defect in the closed forms above, not user input
        raise RuntimeError(f"{key}: built {v.shape[0]} vertices, expected {POLYTOPES[key]}")
    return v
