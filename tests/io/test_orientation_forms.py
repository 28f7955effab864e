"""The orientation readers and checks against independent methods.

Input forms round-tripped through scipy's Rotation; the O(n log n) duplicate and nearest-pair
searches against brute force; exclusive output creation between two writers in one process.
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from routesearch.core.duplicates import (
    find_duplicate_orientations,
    first_appearances,
    smallest_distance,
)
from routesearch.core.orientations import as_orientation_set
from routesearch.core.quaternions import canonical_sign
from routesearch.errors import OutputExistsError, RouteFileError
from routesearch.io.orientation_files import load_orientation_set
from routesearch.io.outputs import atomic_output, stale_temporaries

SEEDS = st.integers(0, 2**32 - 1)


def _rotations(n, seed):
    return Rotation.random(n, random_state=seed)


def _wxyz(r):
    return r.as_quat()[:, [3, 0, 1, 2]]


def _same_orientations(a, b):
    return np.allclose(np.abs(np.einsum("ij,ij->i", a, b)), 1.0, atol=1e-9)


@settings(max_examples=25, deadline=None)
@given(seed=SEEDS, order=st.permutations(["w", "x", "y", "z"]), bom=st.booleans())
def test_csv_columns_by_name_in_any_order(tmp_path_factory, seed, order, bom):
    r = _rotations(6, seed)
    q = _wxyz(r)
    col = {"w": 0, "x": 1, "y": 2, "z": 3}
    header = ["id", *order, "note"]
    lines = [",".join(header)] + [
        ",".join([str(k), *(repr(float(q[k, col[c]])) for c in order), "x"]) for k in range(6)
    ]
    p = tmp_path_factory.mktemp("csv") / "q.csv"
    p.write_text(("\ufeff" if bom else "") + "\n".join(lines) + "\n", encoding="utf-8")
    got = load_orientation_set(p).quaternions
    np.testing.assert_allclose(got, canonical_sign(q), atol=1e-12)


@settings(max_examples=15, deadline=None)
@given(seed=SEEDS, flat=st.booleans())
def test_matrices_round_trip_through_scipy(tmp_path_factory, seed, flat):
    r = _rotations(7, seed)
    m = r.as_matrix()
    p = tmp_path_factory.mktemp("m") / "m.npy"
    np.save(p, m.reshape(7, 9) if flat else m)
    got = load_orientation_set(p, form="matrices").quaternions
    assert _same_orientations(got, _wxyz(r))
    np.testing.assert_allclose(Rotation.from_quat(got[:, [1, 2, 3, 0]]).as_matrix(), m, atol=1e-9)


@settings(max_examples=15, deadline=None)
@given(
    seed=SEEDS,
    seq=st.sampled_from(["ZYZ", "XYZ", "zyx", "xyz", "ZXZ", "yxy"]),
    degrees=st.booleans(),
)
def test_euler_round_trip_through_scipy(tmp_path_factory, seed, seq, degrees):
    r = _rotations(5, seed)
    angles = r.as_euler(seq, degrees=degrees)
    p = tmp_path_factory.mktemp("e") / "e.csv"
    np.savetxt(p, angles, delimiter=",")
    got = load_orientation_set(p, form="euler", seq=seq, degrees=degrees).quaternions
    assert _same_orientations(got, _wxyz(r))


def test_scalar_last_and_normalize(tmp_path):
    q = _wxyz(_rotations(4, 3))
    p = tmp_path / "q.csv"
    np.savetxt(p, q[:, [1, 2, 3, 0]], delimiter=",")
    assert _same_orientations(load_orientation_set(p, scalar_last=True).quaternions, q)
    np.savetxt(p, 1.01 * q, delimiter=",")
    with pytest.raises(RouteFileError, match="off unit"):
        load_orientation_set(p, scalar_first=True)
    s = load_orientation_set(p, normalize=True, scalar_first=True)
    assert _same_orientations(s.quaternions, q) and "worst deviation 0.01" in s.source


def test_scipy_rotation_accepted_as_orientations():
    r = _rotations(5, 9)
    s = as_orientation_set(r)
    assert _same_orientations(s.quaternions, _wxyz(r))


def _brute_duplicate(q, tol):
    n = len(q)
    for i, j in itertools.combinations(range(n), 2):
        if np.arccos(min(1.0, abs(float(q[i] @ q[j])))) <= tol:
            return i, j
    return None


@settings(max_examples=40, deadline=None)
@given(seed=SEEDS, n=st.integers(2, 40), plant=st.booleans(), big=st.booleans())
def test_duplicates_match_brute_force(seed, n, plant, big):
    rng = np.random.default_rng(seed)
    q = _wxyz(_rotations(n, seed))
    if plant:
        i, j = sorted(rng.choice(n, 2, replace=False))
        q[j] = -q[i] if rng.random() < 0.5 else q[i]
    tol = 1e-6
    want = _brute_duplicate(q, tol)
    if big:  # the KD-tree path (the dense path serves small sets)
        import routesearch.core.duplicates as dup

        old, dup.DENSE_MAX = dup.DENSE_MAX, 0
        try:
            got = find_duplicate_orientations(q, tol=tol)
        finally:
            dup.DENSE_MAX = old
    else:
        got = find_duplicate_orientations(q, tol=tol)
    assert (got is None) == (want is None)
    if want is not None:
        assert got[:2] == want or np.arccos(min(1.0, abs(q[got[0]] @ q[got[1]]))) <= tol


@settings(max_examples=30, deadline=None)
@given(seed=SEEDS, n=st.integers(2, 60), metric=st.sampled_from(["quotient", "paper"]))
def test_smallest_distance_matches_brute_force(seed, n, metric):
    import routesearch.core.duplicates as dup

    q = _wxyz(_rotations(n, seed))
    d = q @ q.T
    d = np.abs(d) if metric == "quotient" else d
    np.fill_diagonal(d, -np.inf)
    want = float(np.arccos(np.clip(d.max(), -1, 1)))
    old, dup.DENSE_MAX = dup.DENSE_MAX, 0
    try:
        tree = smallest_distance(q, metric)
    finally:
        dup.DENSE_MAX = old
    assert abs(smallest_distance(q, metric) - want) < 1e-12
    assert abs(tree - want) < 1e-7  # chord-based neighbour search; the angle is recomputed


def test_first_appearances_keeps_the_first_of_each_orientation():
    q = _wxyz(_rotations(5, 1))
    rows = np.vstack([q, -q[[3, 0]], q[[1]]])
    assert first_appearances(rows).tolist() == [0, 1, 2, 3, 4]


def test_two_writers_one_target_exactly_one_wins(tmp_path):
    target = tmp_path / "out.txt"
    a = atomic_output(target)
    b = atomic_output(target)  # both checked while the target did not exist
    with a as fa:
        fa.write("first\n")
    with pytest.raises(OutputExistsError, match="another process"), b as fb:
        fb.write("second\n")
    assert target.read_text() == "first\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.txt"]
    assert stale_temporaries(tmp_path) == []


def _arc(a, b) -> float:
    """S^3 arc between two orientations, minimised over the sign, accurate for tiny arcs."""
    chord = min(np.linalg.norm(a - b), np.linalg.norm(a + b))
    return float(2 * np.arcsin(min(1.0, chord / 2)))


def _nudged(q, arc, rng):
    """q moved by ``arc`` along a random direction of S^3 (tangent at q)."""
    v = rng.standard_normal(4)
    v -= (v @ q) * q
    v /= np.linalg.norm(v)
    return np.cos(arc) * q + np.sin(arc) * v


@settings(max_examples=80, deadline=None)
@given(
    seed=SEEDS,
    n=st.integers(3, 30),
    plants=st.lists(
        st.tuples(st.sampled_from([0.0, 0.5, 0.99, 0.999, 1.001, 1.01, 3.0]), st.booleans()),
        min_size=1,
        max_size=4,
    ),
    dense=st.booleans(),
)
def test_near_duplicates_at_the_tolerance_match_brute_force(seed, n, plants, dense):
    # rows planted at 0.5x, 0.99x (the same orientation) and 1.01x, 3x the tolerance (two
    # orientations), under either sign: the boundary the plain random sets never reach
    import routesearch.core.duplicates as dup

    rng = np.random.default_rng(seed)
    tol = 1e-6
    q = _wxyz(_rotations(n, seed))
    rows = [q]
    for factor, flip in plants:
        src = q[rng.integers(n)]
        rows.append(((-1) ** flip * _nudged(src, factor * tol, rng))[None])
    q = np.vstack(rows)
    m = len(q)
    close = np.array([[i != j and _arc(q[i], q[j]) <= tol for j in range(m)] for i in range(m)])
    keep = []
    for i in range(m):  # brute force: a row goes when an earlier kept row is within tol
        if not any(close[i, j] for j in keep):
            keep.append(i)
    pairs = {(i, j) for i in range(m) for j in range(i + 1, m) if close[i, j]}
    old, dup.DENSE_MAX = dup.DENSE_MAX, (10**6 if dense else 0)
    try:
        got = find_duplicate_orientations(q, tol=tol)
        kept = first_appearances(q, tol=tol).tolist()
    finally:
        dup.DENSE_MAX = old
    assert kept == keep
    assert (got is None) == (not pairs)
    if pairs:
        i, j, arc = got
        assert (i, j) in pairs and i == min(a for a, _ in pairs)
        # both paths take the arc from the chord |q -+ q'|, exact to ~1e-16
        assert arc == pytest.approx(_arc(q[i], q[j]), rel=1e-6, abs=1e-12)
