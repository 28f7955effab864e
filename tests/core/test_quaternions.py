"""core.quaternions against scipy's Rotation (scalar-last, converted explicitly)."""

from __future__ import annotations

import numpy as np
import pytest
from helpers import random_unit
from hypothesis import given
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from routesearch.core.quaternions import (
    angular_velocity_from_quaternion,
    canonical_sign,
    check_quaternions,
    direction_cosines_from_quaternion,
    matrix_from_quaternion,
    quaternion_conjugate,
    quaternion_multiply,
    wxyz_from_xyzw,
    xyzw_from_wxyz,
)
from routesearch.errors import InvalidInputError

seeds = st.integers(0, 2**32 - 1)


@given(seeds)
def test_hamilton_product_is_scipy_composition(seed):
    p, q = random_unit(np.random.default_rng(seed), 2)
    ours = quaternion_multiply(p, q)
    ref = (Rotation.from_quat(xyzw_from_wxyz(p)) * Rotation.from_quat(xyzw_from_wxyz(q))).as_quat()
    # q and -q are one rotation: compare up to sign
    ref = wxyz_from_xyzw(ref)
    assert min(np.abs(ours - ref).max(), np.abs(ours + ref).max()) < 1e-12


@given(seeds)
def test_matrix_and_direction_cosines_match_scipy(seed):
    q = random_unit(np.random.default_rng(seed), 7)
    ref = Rotation.from_quat(xyzw_from_wxyz(q)).as_matrix()
    np.testing.assert_allclose(matrix_from_quaternion(q), ref, atol=1e-13)
    np.testing.assert_allclose(
        direction_cosines_from_quaternion(q), ref.transpose(0, 2, 1), atol=1e-13
    )


def test_conversions_round_trip_and_conjugate_inverts():
    q = random_unit(np.random.default_rng(3), 50)
    np.testing.assert_array_equal(wxyz_from_xyzw(xyzw_from_wxyz(q)), q)
    unit = quaternion_multiply(q, quaternion_conjugate(q))
    np.testing.assert_allclose(unit, np.tile([1.0, 0, 0, 0], (50, 1)), atol=1e-14)


def test_angular_velocity_of_a_constant_spin():
    # q(t) = exp(t * w/2) for a fixed axis: omega = w in both frames
    w = np.array([0.3, -0.2, 0.5])
    t = 0.7
    half = np.linalg.norm(w) * t / 2
    axis = w / np.linalg.norm(w)
    q = np.concatenate([[np.cos(half)], np.sin(half) * axis])
    qdot = np.linalg.norm(w) / 2 * np.concatenate([[-np.sin(half)], np.cos(half) * axis])
    for frame in ("space", "body"):
        np.testing.assert_allclose(angular_velocity_from_quaternion(q, qdot, frame=frame), w)


def test_canonical_sign_picks_the_first_nonzero_positive_and_keeps_the_rotation():
    q = random_unit(np.random.default_rng(4), 20) * np.where(np.arange(20) % 2, -1, 1)[:, None]
    c = canonical_sign(q)
    first = c[np.arange(20), np.argmax(np.abs(c) > 1e-9, axis=1)]
    assert np.all(first > 0)
    np.testing.assert_allclose(matrix_from_quaternion(c), matrix_from_quaternion(q), atol=1e-14)


@pytest.mark.parametrize(
    ("bad", "match"),
    [
        ([[1, 0, 0]], r"shape \(n, 4\)"),
        ([[np.nan, 0, 0, 1]], "not finite"),
        ([[2, 0, 0, 0]], "norm 2"),
        ("abc", "numbers"),
        (np.zeros((0, 4)), "n >= 1"),
    ],
)
def test_check_quaternions_names_the_problem(bad, match):
    with pytest.raises(InvalidInputError, match=match):
        check_quaternions(bad)


def test_check_quaternions_renormalises_within_tolerance():
    q = check_quaternions([[1 + 5e-7, 0, 0, 0]])
    assert q[0, 0] == 1.0
