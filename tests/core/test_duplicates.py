"""find_duplicate_orientations on sets past the dense size (the KD-tree) against brute force."""

import numpy as np
import pytest
from helpers import random_quaternions

from routesearch.core.duplicates import DENSE_MAX, find_duplicate_orientations


def _brute_force(q, tol):
    """The first row with a partner within ``tol`` (S^3 arc, q or -q) and its nearest one."""
    arc = 2.0 * np.arcsin(np.clip(np.linalg.norm(q[:, None] - q[None], axis=2) / 2, 0, 1))
    anti = 2.0 * np.arcsin(np.clip(np.linalg.norm(q[:, None] + q[None], axis=2) / 2, 0, 1))
    d = np.minimum(arc, anti)
    np.fill_diagonal(d, np.inf)
    rows = np.flatnonzero(d.min(axis=1) <= tol)
    if not len(rows):
        return None
    i = int(rows[0])
    j = int(np.argmin(d[i]))
    return min(i, j), max(i, j)


def _turned(q, arc, rng):
    """``q`` rotated on S^3 by ``arc`` towards a random direction."""
    v = rng.normal(size=4)
    v -= v.dot(q) * q
    v /= np.linalg.norm(v)
    return np.cos(arc) * q + np.sin(arc) * v


@pytest.mark.parametrize("seed", range(6))
@pytest.mark.parametrize("arc", [0.0, 4e-7, 9.9e-7, 1.2e-6, 1e-4])
def test_duplicates_past_the_dense_size_match_brute_force(seed, arc):
    rng = np.random.default_rng(seed)
    n = DENSE_MAX + 300
    q = random_quaternions(n, seed)
    i, j = sorted(rng.choice(n, 2, replace=False))
    q[j] = rng.choice([-1.0, 1.0]) * _turned(q[i], arc, rng)
    got = find_duplicate_orientations(q)
    want = _brute_force(q, 1e-6)
    assert (got if got is None else got[:2]) == want
    if arc < 1e-6:
        assert got is not None and got[:2] == (i, j) and got[2] == pytest.approx(arc, abs=1e-9)
