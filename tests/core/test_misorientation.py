"""Misorientation distances: orix's angle_with_outer, a scipy brute force, and metric properties.

orix's data are passive (an orientation maps sample to crystal coordinates) and its crystal
symmetry acts as ``s g``. The active quaternion of passive ``g`` is its conjugate ``q = g*``, and
``(s g)* = g* s*``: orix's crystal symmetry is our body side on the conjugates. Given the active
quaternions themselves as orix data, orix's ``s q`` is our world side.
"""

from __future__ import annotations

import numpy as np
import pytest
from helpers import close_pairs, random_quaternions
from hypothesis import given, settings
from hypothesis import strategies as st
from orix.quaternion import Orientation
from orix.quaternion import symmetry as orix_symmetry
from scipy.spatial.transform import Rotation

from routesearch.core.metrics import angle_matrix, check_symmetry, pair_angles
from routesearch.core.point_groups import (
    equivalent_pair,
    equivalents,
    misorientation_arcs,
    misorientation_matrix,
    nearest_equivalents,
    point_group,
    smallest_misorientation,
)
from routesearch.core.quaternions import quaternion_conjugate, quaternion_multiply
from routesearch.core.route_equivalents import route_equivalents
from routesearch.errors import InvalidInputError

ORIX = {"1": "C1", "2": "C2", "222": "D2", "4": "C4", "422": "D4", "3": "C3", "32": "D3",
        "6": "C6", "622": "D6", "23": "T", "432": "O", "m-3m": "Oh", "6/mmm": "D6h"}  # fmt: skip
GROUPS = ["1", "2", "222", "4", "422", "3", "32", "312", "6", "622", "23", "432", "532"]

#: orix computes arccos(2 d² - 1), which loses half the digits near d = 1 (about 1e-8 rad at an
#: arc of zero); the two formulas agree to this everywhere.
ORIX_TOL = 2e-7


def _orix_angles(data: np.ndarray, name: str) -> np.ndarray:
    o = Orientation(data, symmetry=getattr(orix_symmetry, ORIX[name]))
    return o.angle_with_outer(o)


@pytest.mark.parametrize("name", sorted(ORIX))
def test_body_side_is_orix_s_crystal_symmetry_on_passive_data(name):
    passive = random_quaternions(30, seed=3)
    active = quaternion_conjugate(passive)
    ours = 2.0 * misorientation_matrix(active, name, "body")  # rotation angle = 2 x the arc
    assert np.abs(ours - _orix_angles(passive, name)).max() < ORIX_TOL


@pytest.mark.parametrize("name", sorted(ORIX))
def test_world_side_is_orix_s_symmetry_on_the_data_as_given(name):
    q = random_quaternions(30, seed=4)
    ours = 2.0 * misorientation_matrix(q, name, "world")
    assert np.abs(ours - _orix_angles(q, name)).max() < ORIX_TOL


def test_the_sides_differ_and_conjugation_swaps_them():
    q = random_quaternions(20, seed=5)
    body = misorientation_matrix(q, "432", "body")
    assert np.abs(body - misorientation_matrix(q, "432", "world")).max() > 0.1
    swapped = misorientation_matrix(quaternion_conjugate(q), "432", "world")
    assert np.allclose(body, swapped, atol=1e-12)


def _brute_force(q: np.ndarray, name: str, side: str) -> np.ndarray:
    """min over g of the rotation angle between the rotations, by scipy, halved (an S^3 arc)."""
    r = Rotation.from_quat(q[:, [1, 2, 3, 0]])
    g = Rotation.from_quat(point_group(name).quaternions[:, [1, 2, 3, 0]])
    n = len(q)
    out = np.full((n, n), np.inf)
    for k in range(len(g)):
        moved = r * g[k] if side == "body" else g[k] * r
        for i in range(n):
            out[i] = np.minimum(out[i], (r[i].inv() * moved).magnitude() / 2.0)
    return out


@pytest.mark.parametrize("side", ["body", "world"])
@pytest.mark.parametrize("name", GROUPS)
def test_matrix_is_the_brute_force_minimum_over_the_group(name, side):
    q = random_quaternions(9, seed=6)
    ours = misorientation_matrix(q, name, side)
    ref = _brute_force(q, name, side)
    np.fill_diagonal(ref, 0.0)
    assert np.abs(ours - ref).max() < 1e-7
    assert np.array_equal(ours, ours.T)


@pytest.mark.parametrize("side", ["body", "world"])
@pytest.mark.parametrize("name", ["432", "622", "532"])
def test_close_pairs_are_one_distance_both_ways(name, side):
    """Near pairs take the chord to the nearest equivalent, which rounds differently from
    either end: the table, the pairs and each pair's two orders still give one value, and it is
    the brute force's (scipy's rotation angles, independent of the chord formula)."""
    q = close_pairs(20, 8, 0.004, name)  # 20 pairs close under the body-side symmetry
    if side == "world":  # the world side on the conjugates is the body side
        q = quaternion_conjugate(q)
    m = misorientation_matrix(q, name, side)
    assert np.array_equal(m, m.T)
    i, j = np.nonzero(~np.eye(len(q), dtype=bool))
    d = pair_angles(q, i, j, symmetry=name, symmetry_side=side)
    assert np.array_equal(d, pair_angles(q, j, i, symmetry=name, symmetry_side=side))
    assert np.allclose(d, m[i, j], rtol=0, atol=1e-13)  # arccos of dots rounded apart
    near = m[i, j] < 0.01
    assert near.sum() == 2 * 20
    assert np.array_equal(d[near], m[i, j][near])  # the same chord formula, bit for bit
    there = misorientation_arcs(q[i[near]], q[j[near]], name, side)
    assert np.array_equal(there, misorientation_arcs(q[j[near]], q[i[near]], name, side))
    assert np.array_equal(there, m[i, j][near])
    ref = _brute_force(q, name, side)
    np.fill_diagonal(ref, 0.0)
    assert np.abs(m - ref).max() < 1e-12


def test_pair_arcs_hold_a_block_of_pairs_not_every_pair_s_equivalents(monkeypatch):
    """Memory of misorientation_arcs is bounded by its block of pairs, whatever their number:
    the equivalents of all k pairs (k m 4 floats) would take 8 times the bound here (a block
    of 100 pairs holds about 0.8 MB at once); and the blocks do not change a bit of the
    result."""
    import tracemalloc

    from routesearch.core import misorientation_blocks, point_groups

    q = close_pairs(3000, 9, 0.004, "532")  # near pairs (the chord) in every block
    i, j = np.arange(6000), np.roll(np.arange(6000), 3000)
    whole = misorientation_arcs(q[i], q[j], "532")
    block = 100
    for module in (point_groups, misorientation_blocks):
        monkeypatch.setattr(module, "PAIR_BLOCK", block)
    tracemalloc.start()
    blocked = misorientation_arcs(q[i], q[j], "532")
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert np.array_equal(blocked, whole)
    assert peak < 6000 * 60 * 4 * 8 / 8  # 60 rotations, 4 floats of 8 bytes each


@pytest.mark.parametrize("name", GROUPS)
def test_pair_arcs_are_the_matrix_entries(name):
    q = random_quaternions(12, seed=7)
    m = misorientation_matrix(q, name, "body")
    i, j = np.triu_indices(12, 1)
    assert np.allclose(misorientation_arcs(q[i], q[j], name), m[i, j], atol=1e-15)
    assert np.allclose(pair_angles(q, i, j, symmetry=name), m[i, j], atol=1e-15)


def test_closed_forms():
    z = np.array([1.0, 0, 0, 0])

    def about(axis, deg):
        r = Rotation.from_rotvec(np.radians(deg) * np.asarray(axis) / np.linalg.norm(axis))
        return r.as_quat()[[3, 0, 1, 2]]

    cases = [
        ("432", about([0, 0, 1], 45), 22.5),  # halfway between cube four-folds
        ("432", about([0, 0, 1], 90), 0.0),
        ("432", about([1, 1, 1], 60), 30.0),  # the Σ3 twin: 60° is its disorientation
        ("622", about([0, 0, 1], 30), 15.0),
        ("622", about([0, 0, 1], 60), 0.0),
        ("4", about([1, 0, 0], 90), 45.0),  # no two-fold about x in 4
        ("422", about([1, 0, 0], 180), 0.0),
    ]
    for name, q, arc_deg in cases:
        got = misorientation_arcs([z], [q], name)[0]
        assert np.degrees(got) == pytest.approx(arc_deg, abs=1e-9), name


def test_largest_cubic_misorientation_is_62_8_degrees():
    """No two cubic orientations are further apart than 62.80° (Mackenzie 1958); the bound is
    nearly attained by a dense random set."""
    q = random_quaternions(400, seed=8)
    worst = np.degrees(2.0 * misorientation_matrix(q, "432").max())
    # the corner of the cubic fundamental zone: Rodrigues vector (√2-1)(1, 1, √2-1)
    r = np.sqrt(2) - 1
    mackenzie = np.degrees(2 * np.arctan(r * np.sqrt(2 + r * r)))
    assert mackenzie == pytest.approx(62.7994, abs=1e-4)
    assert 60.0 < worst <= mackenzie + 1e-9


@settings(max_examples=40, deadline=None)
@given(
    seed=st.integers(0, 2**31 - 1),
    name=st.sampled_from(GROUPS),
    side=st.sampled_from(["body", "world"]),
)
def test_metric_properties(seed, name, side):
    """Invariant under the group on either argument, symmetric, a metric (triangle inequality)."""
    rng = np.random.default_rng(seed)
    q = random_quaternions(6, seed=seed)
    m = misorientation_matrix(q, name, side)
    e = equivalents(q, name, side)
    picks = rng.integers(0, point_group(name).order, size=6)
    signs = rng.choice([-1.0, 1.0], size=6)
    moved = e[np.arange(6), picks] * signs[:, None]
    assert np.allclose(misorientation_matrix(moved, name, side), m, atol=1e-7)
    assert np.all(m <= np.arccos(0.0) + 1e-12)  # never more than the plain arc's bound π/2
    plain = angle_matrix(q)
    assert np.all(m <= plain + 1e-12)
    # triangle inequality d(i, k) <= d(i, j) + d(j, k) (arcs snapped to 0 near 0: that much)
    assert np.all(m[:, None, :] <= m[:, :, None] + m[None, :, :] + 1e-7)


@pytest.mark.parametrize("side", ["body", "world"])
@pytest.mark.parametrize("name", ["2", "32", "432", "532"])
def test_route_equivalents_make_every_step_the_misorientation(name, side):
    q = random_quaternions(10, seed=9)
    e, index = route_equivalents(q, name, side, closed=True)
    assert e.shape == (11, 4) and np.array_equal(e[0], q[0]) and index[0] == 0
    # each is ± the node's equivalent its index names
    node = np.vstack([q, q[:1]])
    picked = equivalents(node, name, side)[np.arange(11), index]
    assert np.allclose(np.abs(np.einsum("ij,ij->i", picked, e)), 1.0, atol=1e-12)
    dots = np.einsum("ij,ij->i", e[:-1], e[1:])
    assert np.all(dots >= 0)  # the short way on S^3
    steps = np.arccos(np.clip(dots, -1, 1))
    want = misorientation_arcs(node[:-1], node[1:], name, side)
    assert np.allclose(steps, want, atol=1e-7)


def _step_by_step(q, name, side, closed):
    """The route's equivalents chosen one node after another, each the nearest equivalent of
    the next node to the previous choice (``nearest_equivalents``, one product per element)."""
    nodes = np.vstack([q, q[:1]]) if closed else q
    out, index = [nodes[0]], [0]
    for k in range(1, len(nodes)):
        e, i = nearest_equivalents(out[-1][None], nodes[k][None], name, side)
        out.append(e[0])
        index.append(int(i[0]))
    return np.array(out), np.array(index)


@pytest.mark.parametrize("side", ["body", "world"])
@pytest.mark.parametrize("name", ["2", "32", "432", "532"])
@pytest.mark.parametrize("closed", [False, True])
def test_route_equivalents_are_the_step_by_step_choice(name, side, closed):
    q = random_quaternions(200, seed=13)
    e, index = route_equivalents(q, name, side, closed=closed)
    want_e, want_index = _step_by_step(q, name, side, closed)
    assert np.array_equal(index, want_index)  # no ties on random sets: the same elements
    assert np.allclose(e, want_e, atol=1e-14)


@pytest.mark.parametrize("side", ["body", "world"])
def test_route_equivalents_through_ties_take_the_lowest_numbered(side):
    # the cube's rotations up to 222: six orientations whose every step has several equally
    # near equivalents (a lattice's ties)
    cube = point_group("432").quaternions
    a = misorientation_matrix(cube, "222", side)
    keep = [0]
    for i in range(1, len(cube)):  # one rotation of each coset
        if a[i, keep].min() > 1e-9:
            keep.append(i)
    q = cube[keep][::-1]
    assert len(q) == 6
    e, index = route_equivalents(q, "222", side, closed=True)
    node = np.vstack([q, q[:1]])
    dots = np.einsum("ij,ij->i", e[:-1], e[1:])
    assert np.all(dots >= 0)
    steps = np.arccos(np.clip(dots, -1, 1))
    assert np.allclose(steps, misorientation_arcs(node[:-1], node[1:], "222", side), atol=1e-7)
    for k in range(1, len(node)):  # of the equally near, the lowest-numbered element
        near = np.abs(equivalents(node[k][None], "222", side)[0] @ e[k - 1])
        assert index[k] == int(np.flatnonzero(near >= near.max() - 1e-12)[0])


@pytest.mark.parametrize("side", ["body", "world"])
@pytest.mark.parametrize("name", ["2", "432", "622", "532"])
def test_smallest_misorientation_is_the_tables_smallest(name, side):
    q = close_pairs(40, seed=14, arc=1e-5, symmetry=name)
    a = misorientation_matrix(q, name, side)
    np.fill_diagonal(a, np.inf)
    assert smallest_misorientation(q, name, side) == a.min()  # a near pair: the chord
    far = random_quaternions(50, seed=15)  # no near pair: the smallest comes from arccos
    a = misorientation_matrix(far, name, side)
    np.fill_diagonal(a, np.inf)
    assert smallest_misorientation(far, name, side) == a.min()


def test_nearest_equivalent_beats_every_other_equivalent():
    ref = random_quaternions(15, seed=10)
    q = random_quaternions(15, seed=11)
    best, _ = nearest_equivalents(ref, q, "622")
    all_dots = np.abs(np.einsum("kd,kmd->km", ref, equivalents(q, "622")))
    assert np.allclose(np.einsum("ij,ij->i", ref, best), all_dots.max(axis=1), atol=1e-15)


@pytest.mark.parametrize("side", ["body", "world"])
def test_equivalent_pair_finds_what_the_matrix_shows(side):
    q = random_quaternions(40, seed=12)
    assert equivalent_pair(q, "432", side) is None
    g = point_group("432").quaternions[7]
    twin = q[30].copy()
    q[17] = -(quaternion_multiply(twin, g) if side == "body" else quaternion_multiply(g, twin))
    found = equivalent_pair(q, "432", side)
    assert found is not None and found[:2] == (17, 30) and found[2] < 1e-7
    assert misorientation_matrix(q, "432", side)[17, 30] < 1e-7


def test_metric_api_with_symmetry():
    q = random_quaternions(8, seed=13)
    assert np.array_equal(angle_matrix(q, symmetry="1"), angle_matrix(q))
    assert np.allclose(
        angle_matrix(q, symmetry="m-3m"), misorientation_matrix(q, "432"), atol=1e-15
    )
    world = angle_matrix(q, symmetry="O", symmetry_side="world")
    assert np.allclose(world, misorientation_matrix(q, "432", "world"), atol=1e-15)
    with pytest.raises(InvalidInputError) as err:
        check_symmetry("paper", "432")
    assert err.value.param == "metric"
    assert check_symmetry("paper", "1") is None  # the trivial group changes nothing
    with pytest.raises(InvalidInputError) as err:
        angle_matrix(q, symmetry="432", symmetry_side="crystal")
    assert err.value.param == "symmetry_side"


@pytest.mark.parametrize("name", ["432", "622", "222", "32"])
def test_fundamental_representatives_are_orix_s_reduced_orientations(name):
    from routesearch.core.point_groups import fundamental_representatives

    passive = random_quaternions(25, seed=14)
    o = Orientation(passive, symmetry=getattr(orix_symmetry, ORIX[name])).reduce()
    ours = fundamental_representatives(quaternion_conjugate(passive), name)
    assert np.allclose(np.abs(np.einsum("ij,ij->i", ours, quaternion_conjugate(o.data))), 1.0,
                       atol=1e-12)  # fmt: skip
    assert np.all(ours[:, 0] >= 0)
