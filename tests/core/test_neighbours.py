"""k-d tree neighbour lists and radius queries on orientations (routesearch.core.neighbours).

References: brute force over every pair from the dot products (numpy), under both metrics, on
sets with duplicates, antipodes (the same orientation under the quotient metric) and ties; under
a symmetry group the dense misorientation table (every equivalent of every pair compared), on
sets holding near pairs a group rotation apart, for both sides.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from routesearch.core.grids import random_orientations
from routesearch.core.neighbours import OrientationTree, nearest_neighbours
from routesearch.core.point_groups import misorientation_matrix, point_group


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


def _group_set(name, seed, n=250):
    """Random orientations with near pairs under ``name`` (a rotation of the group and a small
    turn apart), so that equivalents of one orientation crowd a neighbour list."""
    from helpers import close_pairs

    return np.vstack([random_orientations(n - 40, seed), close_pairs(20, seed, 1e-3, name)])


@pytest.mark.parametrize("side", ["body", "world"])
@pytest.mark.parametrize("name", ["432", "622", "222", "532"])
def test_symmetric_nearest_match_the_dense_table(name, side):
    q = _group_set(name, 7)
    a = misorientation_matrix(q, name, side)  # every equivalent compared: brute force
    np.fill_diagonal(a, np.inf)
    k = 8
    idx, arc = OrientationTree(q, group=point_group(name).quaternions, side=side).query(k)
    assert np.allclose(arc, np.sort(a, axis=1)[:, :k], atol=1e-12)  # the k smallest, in order
    assert np.allclose(np.take_along_axis(a, idx, axis=1), arc, atol=1e-12)
    assert np.all(idx != np.arange(len(q))[:, None])
    assert all(len(set(row)) == k for row in idx.tolist())  # distinct orientations


@pytest.mark.parametrize("side", ["body", "world"])
@pytest.mark.parametrize("name", ["432", "622", "222", "532"])
def test_symmetric_radius_query_finds_every_pair(name, side):
    q = _group_set(name, 8)
    a = misorientation_matrix(q, name, side)
    r = np.random.default_rng(9).uniform(0.0, 0.35, len(q))
    r[:5] = np.pi / 2  # a radius that takes in every orientation
    i, j = OrientationTree(q, group=point_group(name).quaternions, side=side).within(r)
    got = set(zip(i.tolist(), j.tolist(), strict=True))
    n = len(q)
    iu, ju = np.triu_indices(n, 1)
    inside = a[iu, ju] <= np.maximum(r[iu], r[ju])
    want = set(zip(iu[inside].tolist(), ju[inside].tolist(), strict=True))
    assert want <= got
    assert all(a[u, v] <= max(r[u], r[v]) + 1e-9 for u, v in got)


@pytest.mark.parametrize("n", [3, 5, 12])
def test_symmetric_nearest_on_sets_smaller_than_the_lists(n):
    q = random_orientations(n, 4)
    a = misorientation_matrix(q, "532")
    np.fill_diagonal(a, np.inf)
    idx, arc = OrientationTree(q, group=point_group("532").quaternions).query(6)
    k = min(6, n - 1)
    assert idx.shape == (n, k)
    assert np.allclose(arc, np.sort(a, axis=1)[:, :k], atol=1e-12)


@settings(max_examples=30, deadline=None)
@given(
    n=st.integers(2, 60),
    k=st.integers(1, 12),
    seed=st.integers(0, 10**6),
    name=st.sampled_from(["2", "222", "32", "432", "622", "532"]),
    side=st.sampled_from(["body", "world"]),
)
def test_symmetric_nearest_are_the_k_smallest_misorientations(n, k, seed, name, side):
    q = random_orientations(n, seed)
    a = misorientation_matrix(q, name, side)
    np.fill_diagonal(a, np.inf)
    idx, arc = OrientationTree(q, group=point_group(name).quaternions, side=side).query(k)
    k = min(k, n - 1)
    assert idx.shape == (n, k)
    assert np.allclose(arc, np.sort(a, axis=1)[:, :k], atol=1e-12)
    assert np.allclose(np.take_along_axis(a, idx, axis=1), arc, atol=1e-12)
