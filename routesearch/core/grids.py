"""Built-in orientation grids beside the polytopes: Hopf-fibration, Haar-random and rotation groups.

All functions return unit quaternions scalar-first ``(w, x, y, z)``, one orientation per row,
with the sign chosen so that the first non-zero component is positive (``q`` and ``-q`` are one
orientation).

* :func:`hopf_grid` -- Yershova, Jain, LaValle & Mitchell (2010), "Generating uniform incremental
  grids on SO(3) using the Hopf fibration": the HEALPix grid on S^2 at ``Nside = 2**r``
  (``12 * 4**r`` pixel centres) times a uniform grid of ``6 * 2**r`` points on the fibre S^1,
  ``72 * 8**r`` orientations in all. Points are listed HEALPix pixel by pixel in the RING scheme
  (Gorski et al. 2005), the fibre angle varying fastest.
* :func:`random_orientations` -- Haar-random (uniform) rotations: normalised standard normal
  4-vectors from ``numpy.random.default_rng(seed)``.
* :func:`group_orientations` -- the rotation groups of the tetrahedron (12), octahedron (24) and
  icosahedron (60), from :meth:`scipy.spatial.transform.Rotation.create_group` (scalar-last there,
  converted explicitly).
* :func:`grid_orientations` -- the same sources by name: ``"hopf:R"``, ``"random:N:SEED"``,
  ``"group:T"``, ``"group:O"``, ``"group:I"``.
"""

from __future__ import annotations

import math

import numpy as np

from routesearch.core.orientations import MIN_ROUTE
from routesearch.core.seeds import check_seed
from routesearch.errors import InvalidInputError, shown

__all__ = [
    "GRID_FORMS",
    "builtin_grid",
    "grid_spec",
    "MAX_HOPF_RESOLUTION",
    "MAX_RANDOM_SIZE",
    "grid_orientations",
    "grid_set",
    "group_orientations",
    "healpix_centres",
    "hopf_grid",
    "random_orientations",
]

#: The accepted grid names, for messages.
GRID_FORMS = "hopf:R (R = 0..4), random:N:SEED (N >= 2, SEED >= 0) or group:T|O|I"
#: hopf:5 would hold 2.4 million orientations, beyond what any solver here can route.
MAX_HOPF_RESOLUTION = 4
#: Largest random set accepted by name (a route through more is beyond the solvers here).
MAX_RANDOM_SIZE = 1_000_000

GROUP_SIZES = {"T": 12, "O": 24, "I": 60}


def _signed(q: np.ndarray) -> np.ndarray:
    """Flip rows so that the first component beyond 1e-12 in magnitude is positive."""
    q = np.asarray(q, dtype=float)
    lead = np.argmax(np.abs(q) > 1e-12, axis=1)
    sign = np.sign(q[np.arange(len(q)), lead])
    sign[sign == 0] = 1.0
    return q * sign[:, None]


def healpix_centres(nside: int) -> tuple[np.ndarray, np.ndarray]:
    """Colatitude and longitude of the ``12 * nside**2`` HEALPix pixel centres, RING order.

    Closed forms of Gorski et al. (2005), as in HEALPix's ``pix2ang_ring``.

    Parameters
    ----------
    nside : int
        HEALPix resolution parameter (a power of two for the Hopf grid; any positive int here).

    Returns
    -------
    theta, phi : ndarray, shape (12 * nside**2,)
        Colatitude in [0, pi] and longitude in [0, 2 pi), radians.

    Examples
    --------
    >>> theta, phi = healpix_centres(1)
    >>> len(theta), round(float(np.cos(theta[0])), 6)
    (12, 0.666667)
    """
    nside = int(nside)
    npix = 12 * nside * nside
    ncap = 2 * nside * (nside - 1)
    p = np.arange(npix, dtype=np.int64)
    z = np.empty(npix)
    phi = np.empty(npix)
    north = p < ncap
    south = p >= npix - ncap
    equator = ~(north | south)
    # polar caps: ring i holds 4 i pixels
    pn = p[north]
    i = (1 + np.floor(np.sqrt(1 + 2 * pn)).astype(np.int64)) >> 1
    j = pn + 1 - 2 * i * (i - 1)
    z[north] = 1.0 - i * i / (3.0 * nside * nside)
    phi[north] = (j - 0.5) * (math.pi / 2) / i
    ps = npix - p[south]
    i = (1 + np.floor(np.sqrt(2 * ps - 1)).astype(np.int64)) >> 1
    j = 4 * i + 1 - (ps - 2 * i * (i - 1))
    z[south] = -1.0 + i * i / (3.0 * nside * nside)
    phi[south] = (j - 0.5) * (math.pi / 2) / i
    # equatorial belt: rings of 4 nside pixels, alternate rings shifted by half a pixel
    pe = p[equator] - ncap
    ring = pe // (4 * nside) + nside
    j = pe - 4 * nside * (ring - nside) + 1
    shift = np.where((ring + nside) % 2 == 1, 1.0, 0.5)
    z[equator] = (2 * nside - ring) * 2.0 / (3.0 * nside)
    phi[equator] = (j - shift) * math.pi / (2 * nside)
    return np.arccos(np.clip(z, -1.0, 1.0)), phi


def hopf_grid(resolution: int) -> np.ndarray:
    """Yershova et al.'s Hopf-fibration grid on SO(3) at ``resolution`` r: ``72 * 8**r`` rows.

    Hopf coordinates ``(theta, phi)`` on S^2 (HEALPix centres at ``Nside = 2**r``) and ``psi``
    on S^1 (``m = 6 * 2**r`` points ``(k + 1/2) 2 pi / m``) give the quaternion
    ``(cos(theta/2) cos(psi/2), cos(theta/2) sin(psi/2), sin(theta/2) cos(phi + psi/2),
    sin(theta/2) sin(phi + psi/2))``; ``psi`` over [0, 2 pi) covers each fibre of SO(3) once.

    Parameters
    ----------
    resolution : int
        r in 0..:data:`MAX_HOPF_RESOLUTION`.

    Returns
    -------
    ndarray, shape (72 * 8**r, 4)
        Unit quaternions ``(w, x, y, z)``.

    Examples
    --------
    >>> hopf_grid(0).shape, hopf_grid(1).shape
    ((72, 4), (576, 4))
    """
    r = _small_int(resolution, "resolution", 0, MAX_HOPF_RESOLUTION)
    theta, phi = healpix_centres(2**r)
    m = 6 * 2**r
    psi = (np.arange(m) + 0.5) * (2 * math.pi / m)
    t = np.repeat(theta, m)[:, None]
    f = np.repeat(phi, m)[:, None]
    s = np.tile(psi, len(theta))[:, None]
    q = np.hstack(
        [
            np.cos(t / 2) * np.cos(s / 2),
            np.cos(t / 2) * np.sin(s / 2),
            np.sin(t / 2) * np.cos(f + s / 2),
            np.sin(t / 2) * np.sin(f + s / 2),
        ]
    )
    return _signed(q)


def random_orientations(n: int, seed: int | None = None) -> np.ndarray:
    """``n`` Haar-random (uniformly distributed) orientations.

    Normalised standard normal 4-vectors are uniform on S^3, hence Haar-distributed on SO(3).

    Parameters
    ----------
    n : int
        Number of orientations (>= 1).
    seed : int or None
        Seed of ``numpy.random.default_rng`` in ``0..2**31 - 1``; the same seed gives the same
        set (None: fresh entropy, a new set each call).

    Returns
    -------
    ndarray, shape (n, 4)
        Unit quaternions ``(w, x, y, z)``.

    Examples
    --------
    >>> q = random_orientations(5, seed=1)
    >>> q.shape, bool(np.allclose(np.linalg.norm(q, axis=1), 1))
    ((5, 4), True)
    """
    n = _small_int(n, "n", 1, MAX_RANDOM_SIZE)
    rng = np.random.default_rng(None if seed is None else check_seed(seed))
    g = rng.standard_normal((n, 4))
    return _signed(g / np.linalg.norm(g, axis=1, keepdims=True))


def group_orientations(group: str) -> np.ndarray:
    """The rotations of the tetrahedral ``"T"`` (12), octahedral ``"O"`` (24) or icosahedral
    ``"I"`` (60) group, from scipy's ``Rotation.create_group``.

    Returns
    -------
    ndarray, shape (12 | 24 | 60, 4)
        Unit quaternions ``(w, x, y, z)`` (scipy's scalar-last output converted explicitly).

    Examples
    --------
    >>> group_orientations("O").shape
    (24, 4)
    """
    from scipy.spatial.transform import Rotation

    xyzw = Rotation.create_group(_group(group)).as_quat()
    return _signed(np.column_stack([xyzw[:, 3], xyzw[:, :3]]))


def _group(group) -> str:
    g = str(group).strip().upper()
    if g not in GROUP_SIZES:
        raise InvalidInputError(f"{shown(group)} is not known; accepted: T, O or I", param="group")
    return g


def grid_spec(spec: str) -> str:
    """The canonical name of a grid spec (``"hopf:R"``, ``"random:N:SEED"``, ``"group:G"``),
    the name its sets and route files carry; refused as :func:`grid_orientations` refuses it.

    Examples
    --------
    >>> grid_spec(" Random:010:3"), grid_spec("group:i"), grid_spec("HOPF:1")
    ('random:10:3', 'group:I', 'hopf:1')
    """
    kind, args = _parse_spec(spec)
    return ":".join([kind, *map(str, args)])


def grid_orientations(spec: str) -> np.ndarray:
    """Orientations of a built-in grid named ``"hopf:R"``, ``"random:N:SEED"`` or ``"group:G"``.

    Raises
    ------
    InvalidInputError
        The name does not follow one of the accepted forms (:data:`GRID_FORMS`), or a number in
        it is out of range; ``param`` is ``"spec"`` and the message names the part at fault.

    Examples
    --------
    >>> grid_orientations("hopf:0").shape, grid_orientations("random:10:3").shape
    ((72, 4), (10, 4))
    >>> grid_orientations("group:I").shape
    (60, 4)
    """
    kind, args = _parse_spec(spec)
    if kind == "hopf":
        return hopf_grid(*args)
    if kind == "random":
        return random_orientations(*args)
    return group_orientations(*args)


def _parse_spec(spec: str) -> tuple[str, tuple]:
    """``(kind, arguments)`` of a grid spec, every part checked."""
    text = str(spec).strip()
    kind, _, rest = text.partition(":")
    kind = kind.lower()
    parts = rest.split(":") if rest else []
    try:
        if kind == "hopf" and len(parts) == 1:
            r = _parse_int(parts[0], "resolution")
            return kind, (_small_int(r, "resolution", 0, MAX_HOPF_RESOLUTION),)
        if kind == "random" and len(parts) == 2:
            n, seed = _parse_int(parts[0], "n"), _parse_int(parts[1], "seed")
            n = _small_int(n, "n", MIN_ROUTE, MAX_RANDOM_SIZE)  # a set to route through
            return kind, (n, check_seed(seed))
        if kind == "group" and len(parts) == 1:
            return kind, (_group(parts[0]),)
    except InvalidInputError as exc:
        part = _SPEC_PARTS.get(exc.param or "", "")
        accepted = "" if "accepted" in exc.message else f"; accepted: {GRID_FORMS}"
        raise InvalidInputError(
            f"{shown(text)}: {part} {exc.message}{accepted}", param="spec"
        ) from None
    raise InvalidInputError(f"{shown(text)} is not known; accepted: {GRID_FORMS}", param="spec")


#: The parameters of the grid functions as a spec names them (``random:N:SEED``).
_SPEC_PARTS = {"resolution": "R", "n": "N", "seed": "SEED", "group": "the group"}


def _parse_int(text: str, param: str) -> int:
    try:
        return int(text.strip()) if len(text) <= 40 else int("x")
    except ValueError:
        raise InvalidInputError(
            f"must be an integer, got {shown(text[:40])}", param=param
        ) from None


def _small_int(value, name: str, low: int, high: int) -> int:
    integral = isinstance(value, (int, np.integer)) and not isinstance(value, (bool, np.bool_))
    if not integral or not low <= int(value) <= high:
        raise InvalidInputError(
            f"must be an integer in {low}..{high:,}, got {shown(value)}", param=name
        )
    return int(value)


def grid_set(spec: str):
    """The :class:`~routesearch.core.orientations.OrientationSet` of a grid name (see
    :func:`grid_orientations`), named by its spec.

    Examples
    --------
    >>> s = grid_set("hopf:0")
    >>> s.name, len(s)
    ('hopf:0', 72)
    """
    from routesearch.core.orientations import OrientationSet

    name = grid_spec(spec)
    source = f"built-in grid {name} (routesearch.core.grids)"
    return OrientationSet(name, grid_orientations(name), source)


def builtin_grid(oset) -> str | None:
    """The grid's spec if ``oset`` is exactly a built-in grid's set (not a file named like one).

    Examples
    --------
    >>> from routesearch.core.orientations import OrientationSet
    >>> builtin_grid(grid_set("group:T"))
    'group:T'
    >>> s = grid_set("hopf:0")
    >>> builtin_grid(OrientationSet("hopf:0", s.quaternions[::-1], "reordered")) is None
    True
    """
    try:
        name = grid_spec(oset.name)
    except InvalidInputError:
        return None
    if name != oset.name or len(oset) > MAX_RANDOM_SIZE:
        return None
    ref = grid_orientations(name)
    same = ref.shape == oset.quaternions.shape and np.allclose(ref, oset.quaternions, atol=1e-12)
    return name if same else None
