"""k-d tree neighbour lists and radius queries on orientations (routesearch.core.neighbours).

References: brute force over every pair from the dot products (numpy), under both metrics, on
sets with duplicates, antipodes (the same orientation under the quotient metric) and ties.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from routesearch.core.neighbours import OrientationTree, nearest_neighbours


def _arcs(q, metric):
    d = np.clip(q @ q.T, -1.0, 1.0)
    return np.arccos(np.abs(d) if metric == "quotient" else d)


def _awkward(seed, n=60):
    """Random orientations with duplicates, antipodes and a rotation group's ties."""
    rng = np.random.default_rng(seed)
    q = rng.standard_normal((n, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    xyzw = Rotation.create_group("O").as_quat()
    group = np.column_stack([xyzw[:, 3], xyzw[:, :3]])
    return np.vstack([q, q[:3], -q[3:6], group])


@pytest.mark.parametrize("metric", ["quotient", "paper"])
def test_nearest_match_brute_force(metric):
    q = _awkward(1)
    a = _arcs(q, metric)
    np.fill_diagonal(a, np.inf)
    idx, arc = nearest_neighbours(q, 5, metric)
    kth = np.sort(a, axis=1)[:, :5]
    assert np.allclose(arc, kth, atol=1e-7)  # the k smallest distances, nearest first
    assert np.allclose(np.take_along_axis(a, idx, axis=1), arc, atol=1e-7)
    assert np.all(idx != np.arange(len(q))[:, None])


@settings(max_examples=25)
@given(seed=st.integers(0, 10**6), scale=st.floats(0.01, 1.5))
def test_radius_query_finds_every_pair(seed, scale):
    q = _awkward(seed, n=40)
    rng = np.random.default_rng(seed + 1)
    r = scale * rng.uniform(0, 1, len(q))
    a = _arcs(q, "quotient")
    i, j = OrientationTree(q).within(r)
    got = set(zip(i.tolist(), j.tolist(), strict=True))
    n = len(q)
    want = {(u, v) for u in range(n) for v in range(u + 1, n) if a[u, v] <= max(r[u], r[v])}
    assert want <= got  # every pair within the radius is found
    assert all(a[u, v] <= max(r[u], r[v]) + 1e-9 for u, v in got)  # and little else


@pytest.mark.parametrize("side", ["body", "world"])
def test_nearest_under_a_symmetry_match_brute_force(side):
    from routesearch.core.quaternions import quaternion_multiply

    rng = np.random.default_rng(3)
    q = rng.standard_normal((30, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    xyzw = Rotation.create_group("O").as_quat()
    group = np.column_stack([xyzw[:, 3], xyzw[:, :3]])
    # brute force: the smallest quotient arc over every equivalent of the second orientation
    best = np.full((30, 30), -1.0)
    for g in group:
        eq = quaternion_multiply(q, g) if side == "body" else quaternion_multiply(g, q)
        best = np.maximum(best, np.abs(q @ eq.T))
    a = np.arccos(np.clip(best, -1, 1))
    np.fill_diagonal(a, np.inf)
    _, arc = nearest_neighbours(q, 3, "quotient", group, side)
    assert np.allclose(arc, np.sort(a, axis=1)[:, :3], atol=1e-7)
