"""Orientation sets shaped as measured ones are: clusters, curves, near-ties, mixtures.

Measured orientations are rarely uniform: grains of an EBSD map give tight clusters, a scan
gives orientations along a curve, a crystal's symmetry gives near-copies of one orientation
under a rotation group. These generators build such sets, deterministic per seed, for the
benchmarks (:mod:`bench.case_shapes`) and the tests of the exact solver.

Each returns unit quaternions ``(w, x, y, z)``, shape ``(n, 4)``, ``w >= 0``.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

__all__ = ["FAMILIES", "clusters", "curve", "family", "mixture", "near_ties"]


def _wxyz(rot: Rotation) -> np.ndarray:
    xyzw = rot.as_quat()
    q = np.column_stack([xyzw[:, 3], xyzw[:, :3]])
    return q * np.where(q[:, :1] < 0, -1.0, 1.0)


def _jitter(rng, n: int, spread_rad: float) -> Rotation:
    """``n`` small rotations: random axes, angles ~ ``spread_rad * |N(0, 1)|``."""
    axis = rng.standard_normal((n, 3))
    axis /= np.linalg.norm(axis, axis=1, keepdims=True)
    return Rotation.from_rotvec(axis * (spread_rad * np.abs(rng.standard_normal((n, 1)))))


def clusters(k: int, size: int, spread_deg: float, seed: int = 0) -> np.ndarray:
    """``k`` clusters of ``size`` orientations about Haar-random centres, ``spread_deg`` apart.

    Examples
    --------
    >>> clusters(3, 4, 2.0, seed=1).shape
    (12, 4)
    """
    rng = np.random.default_rng(seed)
    centres = Rotation.random(k, random_state=rng)
    parts = [centres[c] * _jitter(rng, size, np.radians(spread_deg)) for c in range(k)]
    return _wxyz(Rotation.concatenate(parts))


def curve(n: int, noise_deg: float = 0.5, seed: int = 0) -> np.ndarray:
    """``n`` orientations along a smooth closed curve on SO(3) (a rotation about an axis that
    itself precesses), visited in shuffled order, with ``noise_deg`` of jitter.

    Examples
    --------
    >>> curve(10, seed=2).shape
    (10, 4)
    """
    rng = np.random.default_rng(seed)
    t = np.sort(rng.uniform(0.0, 2 * np.pi, n))
    axis = np.column_stack([np.cos(t), np.sin(t), 0.6 * np.ones(n)])
    axis /= np.linalg.norm(axis, axis=1, keepdims=True)
    base = Rotation.random(random_state=rng)
    r = base * Rotation.from_rotvec(axis * (1.5 * np.sin(2 * t) + 0.3)[:, None])
    r = r * _jitter(rng, n, np.radians(noise_deg))
    return _wxyz(r)[rng.permutation(n)]


def near_ties(group: str, copies: int, jitter_deg: float = 0.05, seed: int = 0) -> np.ndarray:
    """``copies`` random orientations times every rotation of ``group`` ("T", "O", "I"), each
    jittered by ``jitter_deg``: many routes of nearly the same length.

    Examples
    --------
    >>> near_ties("O", 2, seed=3).shape
    (48, 4)
    """
    rng = np.random.default_rng(seed)
    g = Rotation.create_group(group)
    base = Rotation.random(copies, random_state=rng)
    parts = [g * base[c] for c in range(copies)]
    r = Rotation.concatenate(parts)
    return _wxyz(r * _jitter(rng, len(r), np.radians(jitter_deg)))


def mixture(n: int, seed: int = 0) -> np.ndarray:
    """Half clusters of 10 at 3 degrees, a quarter along a curve, a quarter uniform.

    Examples
    --------
    >>> mixture(40, seed=4).shape
    (40, 4)
    """
    rng = np.random.default_rng(seed)
    half = (n // 2) // 10 * 10
    quarter = (n - half) // 2
    parts = [
        clusters(half // 10, 10, 3.0, seed=seed + 1) if half else np.zeros((0, 4)),
        curve(quarter, seed=seed + 2) if quarter else np.zeros((0, 4)),
        _wxyz(Rotation.random(n - half - quarter, random_state=rng)),
    ]
    return np.vstack(parts)


#: Family specs of the benchmarks: name -> (generator, keyword arguments).
FAMILIES: dict[str, tuple] = {
    "clusters-15x20-2deg": (clusters, {"k": 15, "size": 20, "spread_deg": 2.0}),
    "clusters-8x40-5deg": (clusters, {"k": 8, "size": 40, "spread_deg": 5.0}),
    "clusters-10x20-3deg": (clusters, {"k": 10, "size": 20, "spread_deg": 3.0}),
    "clusters-50x10-1deg": (clusters, {"k": 50, "size": 10, "spread_deg": 1.0}),
    "clusters-25x20-4deg": (clusters, {"k": 25, "size": 20, "spread_deg": 4.0}),
    "clusters-5x100-8deg": (clusters, {"k": 5, "size": 100, "spread_deg": 8.0}),
    "curve-300": (curve, {"n": 300}),
    "curve-500": (curve, {"n": 500}),
    "near-ties-O-8": (near_ties, {"group": "O", "copies": 8}),
    "near-ties-I-5": (near_ties, {"group": "I", "copies": 5}),
    "mixture-300": (mixture, {"n": 300}),
    "mixture-500": (mixture, {"n": 500}),
}


def family(name: str, seed: int = 0) -> np.ndarray:
    """The set of a family in :data:`FAMILIES`, for ``seed``.

    Examples
    --------
    >>> family("clusters-15x20-2deg").shape
    (300, 4)
    """
    fn, kw = FAMILIES[name]
    return fn(**kw, seed=seed)
