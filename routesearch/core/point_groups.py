"""Proper point groups and the misorientation distance they induce on orientations.

A crystal, or a part a robot handles, may look the same after some rotations: its *point group*.
Orientations related by such a rotation are one orientation for a route, and the distance
between two orientations is the *misorientation*: the smallest S^3 arc over all equivalents
(and over q and -q, which stay one rotation).

Groups
    The eleven proper crystallographic point groups by their international and Schoenflies names
    as orix spells them -- ``1``/``C1``, ``2``/``C2``, ``222``/``D2``, ``4``/``C4``,
    ``422``/``D4``, ``3``/``C3``, ``32``/``D3``, ``6``/``C6``, ``622``/``D6``, ``23``/``T``,
    ``432``/``O`` -- in orix's axis settings (the main axis along z, a two-fold of the dihedral
    groups along x), orix's other settings ``211``, ``121``, ``112`` and ``312`` (two-folds along
    x, y, z, and D3 with a two-fold along y), and the icosahedral group ``532``/``I`` (its
    two-folds along x, y and z, so that it contains ``23``; its 60 rotations are the 600-cell's
    120 vertices up to sign). Any of the 32 crystallographic point-group names (``m-3m``,
    ``6/mmm``, ``-43m``, ``mm2``, ...) or their Schoenflies names (``Oh``, ``D6h``, ...) stands
    for its proper part: the rotations among its operations (an orientation is a proper rotation,
    and orix measures distances with those alone). Names are case-insensitive.

Sides
    For *active* quaternions q (they rotate body coordinates into world coordinates, scipy's
    convention) a symmetry of the body (crystal) gives the equivalents ``q g``
    (``side="body"``); a symmetry of the surroundings (sample, fixture) gives ``g q``
    (``side="world"``). For passive data (orix, MTEX: g maps sample to crystal coordinates) the
    active quaternion is the conjugate, and orix's crystal symmetry ``s g`` becomes ``q s^-1``:
    the body side again.

Every group is an (m, 4) array of unit quaternions ``(w, x, y, z)``, identity first, one of each
±pair with its first non-zero coordinate positive.

Examples
--------
>>> g = point_group("m-3m")
>>> g.name, g.schoenflies, g.order
('432', 'O', 24)
>>> q = np.array([[1.0, 0, 0, 0], [np.cos(np.pi / 4), 0, 0, np.sin(np.pi / 4)]])  # 90° about z
>>> round(float(misorientation_matrix(q, g)[0, 1]), 12)  # a four-fold of the cube: the same
0.0
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from routesearch.core.misorientation_blocks import PAIR_BLOCK, abs_dots, nearest_chords
from routesearch.core.quaternions import (
    ARCCOS_DOT,
    TOL,
    canonical_sign,
    quaternion_multiply,
)
from routesearch.errors import InvalidInputError, shown

__all__ = [
    "GROUP_NAMES",
    "SIDES",
    "PointGroup",
    "check_side",
    "equivalents",
    "fundamental_representatives",
    "misorientation_arcs",
    "misorientation_matrix",
    "nearest_equivalents",
    "point_group",
    "smallest_misorientation",
    "equivalent_pair",
]

SIDES: tuple[str, ...] = ("body", "world")

_S = np.sqrt(0.5)
_X2 = (0.0, 1.0, 0.0, 0.0)
_Y2 = (0.0, 0.0, 1.0, 0.0)
_Z2 = (0.0, 0.0, 0.0, 1.0)
_Z3 = (0.5, 0.0, 0.0, np.sqrt(3.0) / 2.0)
_Z4 = (_S, 0.0, 0.0, _S)
_Z6 = (np.sqrt(3.0) / 2.0, 0.0, 0.0, 0.5)
_D111 = (0.5, 0.5, 0.5, 0.5)  # three-fold about [111]
_PHI = (1.0 + np.sqrt(5.0)) / 2.0
_I5 = (_PHI / 2.0, 0.5 / _PHI, 0.0, 0.5)  # five-fold about (1/φ, 0, 1) direction, an icosian

#: (international name, Schoenflies name, generators) of each proper group.
_GENERATORS: dict[str, tuple[str, tuple[tuple[float, ...], ...]]] = {
    "1": ("C1", ()),
    "2": ("C2", (_Z2,)),
    "211": ("C2x", (_X2,)),
    "121": ("C2y", (_Y2,)),
    "222": ("D2", (_Z2, _X2)),
    "4": ("C4", (_Z4,)),
    "422": ("D4", (_Z4, _X2)),
    "3": ("C3", (_Z3,)),
    "32": ("D3", (_Z3, _X2)),
    "312": ("D3y", (_Z3, _Y2)),
    "6": ("C6", (_Z6,)),
    "622": ("D6", (_Z6, _X2)),
    "23": ("T", (_Z2, _X2, _D111)),
    "432": ("O", (_Z4, _D111)),
    "532": ("I", (_Z2, _X2, _D111, _I5)),
}

#: Full point-group names (international and Schoenflies, as orix spells them) and other
#: spellings of the proper groups, each with the proper group it stands for.
_ALIASES: dict[str, str] = {
    "112": "2",
    "321": "32",
    # triclinic, monoclinic, orthorhombic
    "-1": "1", "ci": "1", "m": "1", "cs": "1", "m11": "1", "1m1": "1", "11m": "1",
    "2/m": "2", "c2h": "2", "mm2": "2", "c2v": "2", "mmm": "222", "d2h": "222",
    # tetragonal
    "-4": "2", "s4": "2", "4/m": "4", "c4h": "4", "4mm": "4", "c4v": "4",
    "-42m": "222", "d2d": "222", "4/mmm": "422", "d4h": "422",
    # trigonal
    "-3": "3", "s6": "3", "c3i": "3", "3m": "3", "c3v": "3", "-3m": "32", "d3d": "32",
    # hexagonal
    "-6": "3", "c3h": "3", "6/m": "6", "c6h": "6", "6mm": "6", "c6v": "6",
    "-6m2": "312", "d3h": "312", "6/mmm": "622", "d6h": "622",
    # cubic and icosahedral
    "m-3": "23", "m3": "23", "th": "23", "-43m": "23", "td": "23",
    "m-3m": "432", "m3m": "432", "oh": "432",
    "235": "532", "m-3-5": "532", "-5-3m": "532", "ih": "532",
}  # fmt: skip

#: Every accepted group name (proper groups first), for messages and ``--help``.
GROUP_NAMES: tuple[str, ...] = tuple(
    [n for k, (s, _) in _GENERATORS.items() for n in (k, s)] + list(_ALIASES)
)

_LOOKUP: dict[str, str] = {
    **{k.lower(): k for k in _GENERATORS},
    **{s.lower(): k for k, (s, _) in _GENERATORS.items()},
    **_ALIASES,
}


@dataclass(frozen=True)
class PointGroup:
    """A proper point group: its names and its rotations as unit quaternions.

    Attributes
    ----------
    name : str
        International (Hermann-Mauguin) name of the proper group, e.g. ``"432"``.
    schoenflies : str
        Schoenflies name, e.g. ``"O"``.
    quaternions : ndarray, shape (m, 4)
        One unit quaternion ``(w, x, y, z)`` per rotation, identity first.
    """

    name: str
    schoenflies: str
    quaternions: np.ndarray

    @property
    def order(self) -> int:
        """Number of rotations in the group."""
        return len(self.quaternions)

    @property
    def trivial(self) -> bool:
        """True for the group of the identity alone (no symmetry beyond q ~ -q)."""
        return self.order == 1


def _closure(generators) -> np.ndarray:
    """All products of ``generators``: the group they generate, canonical signs, sorted."""
    found = [np.array([1.0, 0.0, 0.0, 0.0])]
    frontier = list(found)
    gens = [np.asarray(g, dtype=np.float64) for g in generators]
    while frontier:
        new = []
        for a, b in itertools.product(frontier, gens):
            c = canonical_sign(quaternion_multiply(a, b))[0]
            if all(abs(abs(float(c @ f)) - 1.0) > TOL for f in found):
                found.append(c)
                new.append(c)
        frontier = new
    q = np.array(found)
    # every coordinate of these groups is one of a few exact values: snap the products' rounding
    # noise to them (so that q g of a unit q stays as exact as q itself)
    exact = np.array([0.0, 0.5, _S, np.sqrt(3.0) / 2.0, 1.0, _PHI / 2.0, 0.5 / _PHI])
    near = np.abs(np.abs(q)[..., None] - exact).argmin(axis=-1)
    snapped = np.sign(q) * exact[near]
    assert np.abs(snapped - q).max() < 1e-12, "a group coordinate off the exact values"
    q = snapped
    order = np.lexsort(tuple(-np.round(q[:, c], 9) for c in (3, 2, 1, 0)))
    return canonical_sign(q[order])


_CACHE: dict[str, PointGroup] = {}


def point_group(name: str | PointGroup) -> PointGroup:
    """The proper point group of a name (proper, Laue or full point-group, either notation).

    Raises
    ------
    InvalidInputError
        A name that is no point group; the message lists the accepted names.

    Examples
    --------
    >>> [point_group(n).order for n in ("1", "C2", "D2", "4", "422", "3", "32", "6", "622")]
    [1, 2, 4, 4, 8, 3, 6, 6, 12]
    >>> point_group("6/mmm").name, point_group("T").order, point_group("I").order
    ('622', 12, 60)
    """
    if isinstance(name, PointGroup):
        return name
    key = _LOOKUP.get(str(name).strip().lower())
    if key is None:
        raise InvalidInputError(
            f"{shown(str(name), 32)} is not a point group; accepted: the proper groups "
            + ", ".join(f"{k}/{s}" for k, (s, _) in _GENERATORS.items())
            + ", or a Laue or full point-group name such as m-3m, 6/mmm, -3m, Oh (its proper "
            "part is used)",
            param="symmetry",
        )
    if key not in _CACHE:
        schoenflies, gens = _GENERATORS[key]
        q = _closure(gens)
        q.setflags(write=False)
        _CACHE[key] = PointGroup(key, schoenflies, q)
    return _CACHE[key]


def check_side(side: str) -> str:
    """``side`` if it is ``"body"`` or ``"world"``, else a clear error.

    Examples
    --------
    >>> check_side("world")
    'world'
    """
    if side not in SIDES:
        raise InvalidInputError(
            f"{shown(str(side)[:30])} is not a side; accepted: body (a symmetry of the body or "
            "crystal, equivalents q g) or world (of the surroundings, g q)",
            param="symmetry_side",
        )
    return side


def equivalents(q: ArrayLike, group: str | PointGroup, side: str = "body") -> np.ndarray:
    """Every symmetry-equivalent quaternion of each orientation, shape (n, m, 4).

    Row ``[i, k]`` is ``q_i g_k`` (``side="body"``) or ``g_k q_i`` (``side="world"``).

    Examples
    --------
    >>> e = equivalents([[1.0, 0, 0, 0]], "222")
    >>> e.shape, e[0, 0].tolist()
    ((1, 4, 4), [1.0, 0.0, 0.0, 0.0])
    """
    g = point_group(group).quaternions
    arr = np.asarray(q, dtype=np.float64).reshape(-1, 4)
    if check_side(side) == "body":
        return quaternion_multiply(arr[:, None, :], g[None, :, :])
    return quaternion_multiply(g[None, :, :], arr[:, None, :])


def misorientation_arcs(
    p: ArrayLike, q: ArrayLike, group: str | PointGroup, side: str = "body"
) -> np.ndarray:
    """The misorientation arc between rows ``p[k]`` and ``q[k]`` (radians, S^3 arc), shape (k,).

    ``min over g and ± of arccos(p . (q g))`` (``q g`` becomes ``g q`` on the world side): half
    the smallest rotation angle taking one orientation to an equivalent of the other. Where
    ``|dot|`` is near 1 (arccos ill-conditioned) the arc is the chord's, taken from both ends
    (``q`` to the nearest equivalent of ``p`` as well) and the smaller kept: the two are one
    arc but round differently, and so the arc of a pair is the same in either order. The
    values are :func:`misorientation_matrix`'s ``[i, j]`` for ``p = q_i``, ``q = q_j``, bit for
    bit; memory is bounded by a block of pairs
    (:data:`~routesearch.core.misorientation_blocks.PAIR_BLOCK`), not k m.

    Examples
    --------
    >>> p = [[1.0, 0, 0, 0]]
    >>> q = [[np.cos(0.5), 0, 0, np.sin(0.5)]]  # 57.3° about z
    >>> round(float(misorientation_arcs(p, q, "1")[0]), 6), round(float(
    ...     misorientation_arcs(p, q, "432")[0]), 6)  # 90° - 57.3° to the cube's four-fold
    (0.5, 0.285398)
    """
    a = np.asarray(p, dtype=np.float64).reshape(-1, 4)
    b = np.asarray(q, dtype=np.float64).reshape(-1, 4)
    pg = point_group(group)
    out = np.empty(len(a))
    for s in range(0, len(a), PAIR_BLOCK):
        block = slice(s, s + PAIR_BLOCK)
        out[block] = _block_arcs(a[block], b[block], pg, side)
    return out


def _block_arcs(a: np.ndarray, b: np.ndarray, group: PointGroup, side: str) -> np.ndarray:
    e = equivalents(b, group, side)
    best = abs_dots(a, e).max(axis=1)
    out = np.arccos(np.minimum(best, 1.0))
    near = np.flatnonzero(best > ARCCOS_DOT)
    own = np.arange(len(near))
    there = nearest_chords(a, e, near, near)
    back = nearest_chords(b[near], equivalents(a[near], group, side), own, own)
    out[near] = np.minimum(there, back)
    return out


def misorientation_matrix(q: ArrayLike, group: str | PointGroup, side: str = "body") -> np.ndarray:
    """Pairwise misorientation arcs (radians, S^3 arcs), shape (n, n), symmetric, zero diagonal.

    One compiled pass over the unordered pairs (:mod:`routesearch.core.misorientation_kernels`),
    m dot products each, memory n² for the table alone; near pairs (|dot| near 1) from the
    smaller chord of their two ends, as :func:`misorientation_arcs`.

    Examples
    --------
    >>> q = np.array([[1.0, 0, 0, 0], [0, 1.0, 0, 0], [0.5, 0.5, 0.5, 0.5]])
    >>> misorientation_matrix(q, "23").round(6).tolist()  # all three are rotations of T
    [[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]]
    """
    from routesearch.core.misorientation_kernels import largest_dots

    a = np.ascontiguousarray(np.asarray(q, dtype=np.float64).reshape(-1, 4))
    e = np.ascontiguousarray(equivalents(a, group, side))
    best = largest_dots(a, e)
    out = np.arccos(np.minimum(best, 1.0))
    i, j = np.nonzero(best > ARCCOS_DOT)  # symmetric: both orders of each near pair
    out[i, j] = nearest_chords(a, e, i, j)
    out[i, j] = np.minimum(out[i, j], out[j, i])
    np.fill_diagonal(out, 0.0)
    return out


def nearest_equivalents(
    reference: ArrayLike, q: ArrayLike, group: str | PointGroup, side: str = "body"
) -> tuple[np.ndarray, np.ndarray]:
    """The equivalent of each ``q[k]`` nearest ``reference[k]``, signed to a non-negative dot.

    Returns
    -------
    quaternions : ndarray, shape (k, 4)
        ``± q_k g`` (or ``± g q_k``) with the largest ``|reference_k . (q_k g)|``, its sign
        making the dot non-negative (the short way on S^3).
    index : ndarray of int, shape (k,)
        Which row of the group's quaternions gives it.

    Examples
    --------
    >>> e, k = nearest_equivalents([[1.0, 0, 0, 0]], [[0, 0, 0, 1.0]], "4")
    >>> e.round(6).tolist(), int(k[0])  # 180° about z (row 3 of the group) undoes it
    ([[1.0, 0.0, 0.0, 0.0]], 3)
    """
    a = np.asarray(reference, dtype=np.float64).reshape(-1, 4)
    e = equivalents(q, group, side)
    dots = np.einsum("kd,kmd->km", a, e)
    index = np.argmax(np.abs(dots), axis=1)
    rows = np.arange(len(a))
    sign = np.where(dots[rows, index] < 0, -1.0, 1.0)
    return e[rows, index] * sign[:, None] + 0.0, index  # + 0.0: no -0.0 in files


def equivalent_pair(
    q: ArrayLike,
    group: str | PointGroup,
    side: str = "body",
    *,
    tol: float = 1e-6,
    tree=None,
) -> tuple[int, int, float] | None:
    """The first two rows that are one orientation under the group (arc at most ``tol``), or None.

    A k-d tree over the ``2 n m`` signed equivalents
    (:class:`~routesearch.core.neighbours.OrientationTree`; ``tree``, when the caller has
    built it for ``q``, the group and the side) finds, for every row, the equivalents of other
    rows within the chord of ``tol``: O(n m log(n m)), no n x n table.

    Returns
    -------
    (i, j, arc) or None
        0-based rows ``i < j`` (the smallest ``i`` with a partner, and its smallest partner)
        and their misorientation arc.

    Examples
    --------
    >>> q = [[1.0, 0, 0, 0], [0, 1.0, 0, 0], [0.9, 0.1, 0, 0]]
    >>> equivalent_pair(q, "211")[:2]  # 180° about x: the identity again under 211
    (0, 1)
    >>> equivalent_pair(q, "1") is None
    True
    """
    from routesearch.core.neighbours import OrientationTree

    a = np.asarray(q, dtype=np.float64).reshape(-1, 4)
    pg = point_group(group)
    if len(a) < 2:
        return None
    if tree is None:
        tree = OrientationTree(a, group=pg.quaternions, side=check_side(side))
    i, j = tree.within(np.full(len(a), tol))  # pairs in order: the smallest i, then j
    if not len(i):
        return None
    arc = misorientation_arcs(a[i], a[j], pg, side)
    inside = np.flatnonzero(arc <= tol)
    if not len(inside):
        return None
    k = int(inside[0])
    return int(i[k]), int(j[k]), float(arc[k])


def smallest_misorientation(
    q: ArrayLike, group: str | PointGroup, side: str = "body", *, tree=None
) -> float:
    """The smallest misorientation arc between two different rows (radians), O(n m log(n m)).

    Each row's nearest other orientation comes from a k-d tree over all signed equivalents
    (:meth:`~routesearch.core.neighbours.OrientationTree.query`, exact; ``tree``, when the
    caller has built it for ``q``, the group and the side); the arc is then computed as
    :func:`misorientation_arcs` computes it, from the pair's lower row: the table's value
    (:func:`misorientation_matrix`), bit for bit. Fewer than two rows: ``inf``.

    Examples
    --------
    >>> q = [[1.0, 0, 0, 0], [np.cos(0.1), 0, 0, np.sin(0.1)], [0, 1.0, 0, 0]]
    >>> round(smallest_misorientation(q, "222"), 6)  # row 3 is the identity under 222
    0.0
    >>> round(smallest_misorientation(q, "1"), 6)
    0.1
    """
    from routesearch.core.neighbours import OrientationTree

    a = np.asarray(q, dtype=np.float64).reshape(-1, 4)
    pg = point_group(group)
    if len(a) < 2:
        return float("inf")
    if tree is None:
        tree = OrientationTree(a, group=pg.quaternions, side=check_side(side))
    j = tree.query(1)[0][:, 0]
    i = np.arange(len(a))
    lo, hi = np.minimum(i, j), np.maximum(i, j)  # each pair from its lower row, as the table
    return float(misorientation_arcs(a[lo], a[hi], pg, side).min())


def fundamental_representatives(
    q: ArrayLike, group: str | PointGroup, side: str = "body"
) -> np.ndarray:
    """Each orientation's equivalent nearest the identity, its scalar part made non-negative.

    The nearest-to-identity cell of a proper group is its fundamental zone (the one orix and
    MTEX reduce orientations into): ``max over g of |w(q g)|``. Routing these representatives
    with the plain metric is what one does without a symmetry-aware router.

    Examples
    --------
    >>> fundamental_representatives([[0, 0, 0, 1.0]], "2").round(6).tolist()  # 180° about z
    [[1.0, 0.0, 0.0, 0.0]]
    """
    e = equivalents(q, group, side)
    k = np.argmax(np.abs(e[..., 0]), axis=1)
    best = e[np.arange(len(e)), k]
    return best * np.where(best[:, :1] < 0, -1.0, 1.0) + 0.0
