"""Built-in orientation grids (routesearch.core.grids): Hopf fibration, Haar-random, groups.

Checked against independent facts: HEALPix's published pixel centres (healpy, when installed),
the Hopf fibration read back through scipy's rotations, counts, spacing, Haar statistics and
group closure.
"""

import math

import numpy as np
import pytest
from scipy import stats
from scipy.spatial.transform import Rotation

from routesearch.core.grids import (
    grid_orientations,
    group_orientations,
    healpix_centres,
    hopf_grid,
    random_orientations,
)
from routesearch.errors import InvalidInputError


def rotations(q):
    """scipy rotations from scalar-first quaternions (explicit conversion to scalar-last)."""
    return Rotation.from_quat(np.asarray(q)[:, [1, 2, 3, 0]])


def quotient_arcs(q):
    d = np.abs(np.clip(q @ q.T, -1, 1))
    np.fill_diagonal(d, 0.0)
    return np.arccos(d)


@pytest.mark.parametrize("r", [0, 1, 2])
def test_hopf_grid_counts_and_unit_norm(r):
    q = hopf_grid(r)
    assert q.shape == (72 * 8**r, 4)
    assert np.allclose(np.linalg.norm(q, axis=1), 1.0, atol=1e-14)


@pytest.mark.parametrize("nside", [1, 2, 4, 8])
def test_healpix_centres_match_healpy(nside):
    healpy = pytest.importorskip("healpy")
    theta, phi = healpix_centres(nside)
    t_ref, p_ref = healpy.pix2ang(nside, np.arange(12 * nside**2))
    assert np.allclose(theta, t_ref, atol=1e-14) and np.allclose(phi, p_ref, atol=1e-14)


@pytest.mark.parametrize("nside", [1, 2, 4])
def test_healpix_centres_are_equal_area_rings(nside):
    # Equal-area pixels: the share of centres with z > 2/3 is the polar caps' 2 Nside (Nside-1)
    # per cap plus none on the boundary; the centres are symmetric under z -> -z.
    theta, phi = healpix_centres(nside)
    z = np.cos(theta)
    assert np.allclose(np.sort(z), np.sort(-z), atol=1e-14)
    assert np.count_nonzero(z > 2 / 3 + 1e-12) == 2 * nside * (nside - 1)
    assert np.all((phi >= 0) & (phi < 2 * math.pi))


@pytest.mark.parametrize("r", [0, 1])
def test_hopf_fibres_project_to_healpix_centres(r):
    # The base point of each orientation, R(q)^-1 e_x, is a HEALPix centre (read through scipy),
    # and every centre carries the same number (6 * 2**r) of orientations.
    q = hopf_grid(r)
    base = rotations(q).inv().apply([1.0, 0.0, 0.0])
    theta, phi = healpix_centres(2**r)
    centres = np.column_stack(
        [np.cos(theta), -np.sin(theta) * np.sin(phi), np.sin(theta) * np.cos(phi)]
    )
    dots = base @ centres.T
    assert np.allclose(dots.max(axis=1), 1.0, atol=1e-12)
    counts = np.bincount(dots.argmax(axis=1), minlength=len(centres))
    assert np.all(counts == 6 * 2**r)


def test_hopf_fibre_is_a_uniform_circle():
    # Orientations over one HEALPix pixel differ by rotations about x by multiples of 2 pi / m.
    r, m = 1, 12
    q = hopf_grid(r)
    rot = rotations(q[:m])
    rel = (rot * rot[0].inv()).as_rotvec()
    assert np.allclose(rel[:, 1:], 0.0, atol=1e-12)
    steps = np.sort(np.mod(rel[:, 0] / (2 * math.pi / m), m))
    assert np.allclose(steps, np.round(steps), atol=1e-9)
    assert len(np.unique(np.round(steps))) == m


@pytest.mark.parametrize("r", [0, 1])
def test_hopf_grid_no_duplicates_and_uniform_spacing(r):
    a = quotient_arcs(hopf_grid(r))
    np.fill_diagonal(a, np.inf)
    nearest = a.min(axis=1)
    assert nearest.min() > 0.05 / 2**r  # no orientation twice (q and -q are one)
    assert nearest.max() / nearest.min() < 2.0  # nearly uniform spacing


def test_hopf_refinement_halves_the_covering_radius():
    probe = random_orientations(400, seed=11)

    def covering(q):
        return float(np.arccos(np.clip(np.abs(probe @ q.T), 0, 1)).min(axis=1).max())

    c0, c1 = covering(hopf_grid(0)), covering(hopf_grid(1))
    assert 0.35 < c1 / c0 < 0.65


def test_hopf_grid_scipy_round_trip():
    q = hopf_grid(1)
    back = rotations(q).as_quat()[:, [3, 0, 1, 2]]
    assert np.allclose(np.abs(np.sum(back * q, axis=1)), 1.0, atol=1e-12)


def test_random_orientations_seeded_and_haar():
    a = random_orientations(2000, seed=5)
    assert np.array_equal(a, random_orientations(2000, seed=5))
    assert not np.allclose(a, random_orientations(2000, seed=6))
    assert np.allclose(np.linalg.norm(a, axis=1), 1.0)
    # Haar measure: rotation angles as scipy's independent Rotation.random draws them.
    ref = Rotation.random(2000, random_state=7).magnitude()
    ours = rotations(a).magnitude()
    assert stats.ks_2samp(ours, ref).pvalue > 1e-3
    # and against the closed form P(angle <= t) = (t - sin t) / pi
    assert stats.kstest(ours, lambda t: (t - np.sin(t)) / np.pi).pvalue > 1e-3


@pytest.mark.parametrize(("group", "size"), [("T", 12), ("O", 24), ("I", 60)])
def test_group_orientations_closed_under_composition(group, size):
    q = group_orientations(group)
    assert q.shape == (size, 4)
    rot = rotations(q)
    a = quotient_arcs(q)
    np.fill_diagonal(a, np.inf)
    assert a.min() > 0.1  # distinct orientations
    for i in range(size):
        prod = (rot[i] * rot).as_quat()[:, [3, 0, 1, 2]]
        assert np.allclose(np.abs(prod @ q.T).max(axis=1), 1.0, atol=1e-12)


def test_grid_orientations_by_name():
    assert np.array_equal(grid_orientations("hopf:1"), hopf_grid(1))
    assert np.array_equal(grid_orientations("random:30:4"), random_orientations(30, 4))
    assert np.array_equal(grid_orientations("group:o"), group_orientations("O"))


@pytest.mark.parametrize(
    "spec",
    ["hopf", "hopf:x", "hopf:9", "random:10", "random:0:1", "random:5:-1", "group:X", "cube"],
)
def test_grid_orientations_refuses_bad_names(spec):
    with pytest.raises(InvalidInputError, match="accepted|must be"):
        grid_orientations(spec)
