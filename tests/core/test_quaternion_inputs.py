"""What the API accepts as quaternions: real numbers of any dtype, at any finite scale."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from routesearch.core.orientations import as_orientation_set, check_distinct_under
from routesearch.core.quaternions import check_quaternions, row_norms
from routesearch.errors import InvalidInputError

EYE = np.eye(4)


@pytest.mark.parametrize(
    "dtype",
    [
        np.int8,
        np.int16,
        np.int32,
        np.int64,
        np.uint8,
        np.uint64,
        np.float16,
        np.float32,
        np.float64,
        np.longdouble,
        ">i4",
        "<f4",
    ],  # fmt: skip
)
def test_every_real_dtype_is_accepted_as_scipy_accepts_it(dtype):
    q = EYE.astype(dtype)
    ours = as_orientation_set(q).quaternions
    scipy = Rotation.from_quat(np.asarray(q, dtype=np.float64)[:, [1, 2, 3, 0]])
    assert np.allclose(ours, scipy.as_quat()[:, [3, 0, 1, 2]] * np.sign(ours[:, :1] + 0.5))
    assert np.array_equal(ours, EYE)


def test_python_objects_that_are_numbers_are_accepted():
    from fractions import Fraction

    q = [[Fraction(1), 0, 0, 0], [0, 1.0, 0, 0]]
    assert check_quaternions(np.array(q, dtype=object)).tolist() == [[1, 0, 0, 0], [0, 1, 0, 0]]


@pytest.mark.parametrize(
    "bad, says",
    [
        (EYE.astype(complex), "complex"),
        (EYE + 0j, "complex"),
        (np.array([[1, 0, 0, 0j]], dtype=object), "complex"),
        (EYE.astype(bool), "booleans"),
        ([[True, False, False, False]], "booleans"),
        (np.array([["1", "0", "0", "0"]]), "text"),
        (np.array([[b"1", b"0", b"0", b"0"]]), "bytes"),
        (np.array([[1, "0", 0, 0]], dtype=object), "text"),
        (np.zeros((1, 4), dtype="datetime64[s]"), "dates"),
        (np.zeros((1, 4), dtype="timedelta64[s]"), "time spans"),
        (np.array([[10**400, 0, 0, 0]], dtype=object), "float64"),
        (np.full((1, 4), 1e4000, dtype=np.longdouble) if np.finfo(np.longdouble).max > 1e308
         else np.array([[np.inf, 0, 0, 0]]), "not finite|float64"),
    ],
)  # fmt: skip
def test_what_is_not_real_numbers_is_refused_not_converted(bad, says):
    import re
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no ComplexWarning, no overflow warning on the way
        with pytest.raises(InvalidInputError) as err:
            as_orientation_set(bad)
    assert re.search(says, str(err.value))


def test_a_scipy_rotation_is_accepted():
    r = Rotation.from_euler("z", [[0], [90]], degrees=True)
    assert as_orientation_set(r).quaternions.shape == (2, 4)


@pytest.mark.parametrize("scale", [1e-300, 1e-200, 1e-20, 1.0, 1e20, 1e200, 1e300, 1.7e308])
def test_row_norms_neither_overflow_nor_underflow(scale):
    q = np.array([[0.6, 0.8, 0.0, 0.0], [0.5, 0.5, 0.5, 0.5]]) * scale
    with np.errstate(all="raise"):
        norms = row_norms(q)
    assert np.allclose(norms / scale, 1.0, rtol=1e-15)


def test_off_unit_at_huge_scale_is_refused_with_its_norm_not_inf():
    with pytest.raises(InvalidInputError) as err:
        check_quaternions(np.eye(4) * 1e300)
    assert "norm 1e+300" in str(err.value)


def test_distinct_under_a_symmetry():
    s = as_orientation_set([[1, 0, 0, 0], [0.5, 0.5, 0.5, 0.5], [0.6, 0.8, 0, 0]])
    check_distinct_under(s, "4")  # no four-fold relates them
    with pytest.raises(InvalidInputError) as err:
        check_distinct_under(s, "23")  # 120° about [111] is in 23
    assert "labels 1 and 2" in err.value.message and err.value.param == "symmetry"
