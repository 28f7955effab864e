"""Quaternion algebra and conversions: the one place routesearch handles raw quaternions.

Every quaternion in routesearch is **scalar-first**, ``(w, x, y, z)``, as in the paper
(λ = λ0 + λ1 i + λ2 j + λ3 k). scipy's ``Rotation`` is scalar-last ``(x, y, z, w)`` unless told
otherwise: :func:`xyzw_from_wxyz` and :func:`wxyz_from_xyzw` convert explicitly. q and -q are the
same rotation (the double cover S^3 -> SO(3)).

This module imports numpy only.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from routesearch.errors import InvalidInputError, shown

__all__ = [
    "ARCCOS_DOT",
    "FRAMES",
    "TOL",
    "UNIT_TOL",
    "angular_velocity_from_quaternion",
    "as_real_array",
    "canonical_sign",
    "check_quaternions",
    "chord_arcs",
    "direction_cosines_from_quaternion",
    "matrix_from_quaternion",
    "quaternion_conjugate",
    "quaternion_multiply",
    "row_norms",
    "wxyz_from_xyzw",
    "xyzw_from_wxyz",
]

#: Tolerance for "the same quaternion" and "a zero coordinate" in float arithmetic. The polytope
#: coordinates are algebraic numbers whose distinct values differ by far more than this.
TOL = 1e-9

#: How far from norm 1 an input quaternion may be before it is refused (it is then renormalised).
UNIT_TOL = 1e-6

#: Frames an angular velocity can be expressed in.
FRAMES = ("space", "body")

#: Rows per block in the vectorised hot paths: large enough to amortise numpy's per-call
#: overhead, small enough that a block's temporaries stay in cache (measured best at 2^12).
BLOCK = 4096


#: numpy kinds of real numbers (signed, unsigned integers, floats); booleans, complex numbers,
#: strings, dates and records are not coordinates.
REAL_KINDS = "iuf"


def _refuse_kind(kind: str, name: str, param: str | None) -> None:
    what = {
        "b": "booleans",
        "c": "complex numbers (their imaginary parts would be dropped)",
        "U": "text",
        "S": "bytes",
        "M": "dates",
        "m": "time spans",
        "V": "records",
    }.get(kind, f"values of numpy kind {shown(kind)}")
    raise InvalidInputError(
        f"{name} must be real numbers (integers or floats), got {what}", param=param
    )


def as_real_array(x: ArrayLike, *, name: str = "quaternions", param: str | None = None):
    """``x`` as a float64 array, refusing what is not real numbers instead of converting it.

    numpy would take the real part of complex numbers (with a warning), parse strings and read
    booleans as 0 and 1; integers of any width and floats of any precision are accepted (scipy's
    ``Rotation.from_quat`` takes integers too).

    Raises
    ------
    InvalidInputError
        Complex numbers, booleans, strings, dates, or a value too large for a float64 (a Python
        integer beyond 1.8e308).

    Examples
    --------
    >>> as_real_array([[1, 0], [0, 1]]).dtype
    dtype('float64')
    >>> try:
    ...     as_real_array([1 + 0j])
    ... except InvalidInputError as err:
    ...     print(err.message[:66])
    quaternions must be real numbers (integers or floats), got complex
    """
    try:
        raw = np.asarray(x)
    except (TypeError, ValueError) as exc:  # ragged nesting
        raise InvalidInputError(f"Expected {name} as numbers: {exc}", param=param) from None
    if raw.dtype.kind == "O":
        for v in raw.flat:
            if isinstance(v, (bool, np.bool_, complex, np.complexfloating, str, bytes)):
                _refuse_kind(np.asarray(v).dtype.kind, name, param)
    elif raw.dtype.kind not in REAL_KINDS:
        _refuse_kind(raw.dtype.kind, name, param)
    try:
        with np.errstate(over="raise"):
            return np.asarray(raw, dtype=np.float64)
    except (TypeError, ValueError, OverflowError, FloatingPointError) as exc:
        raise InvalidInputError(f"Expected {name} as float64 numbers: {exc}", param=param) from None


def row_norms(q: np.ndarray) -> np.ndarray:
    """Euclidean norm of each row, without overflow or underflow for any finite entries.

    Each row is scaled by its largest magnitude first: a quaternion scaled by 1e300 has a norm
    of about 2e300, not infinity, and one scaled by 1e-200 has a norm above zero.

    Examples
    --------
    >>> row_norms(np.array([[3e300, 4e300, 0, 0], [3e-200, 4e-200, 0, 0]])).tolist()
    [5e+300, 5e-200]
    """
    q = np.asarray(q, dtype=np.float64)
    with np.errstate(over="ignore", under="ignore"):
        norms = np.linalg.norm(q, axis=-1)
    # rescale only the rows whose squares left the float range (ordinary rows keep the plain
    # norm, bit for bit)
    bad = ~np.isfinite(norms) | (norms < 1e-150) | (norms > 1e150)
    if np.any(bad):
        rows = q[bad]
        scale = np.max(np.abs(rows), axis=-1)
        safe = np.where(scale > 0, scale, 1.0)
        norms = norms.copy()
        norms[bad] = scale * np.linalg.norm(rows / safe[..., None], axis=-1)
    return norms


def check_quaternions(
    q: ArrayLike, *, name: str = "quaternions", tol: float = UNIT_TOL, param: str | None = None
) -> np.ndarray:
    """Validate ``q`` as unit quaternions ``(w, x, y, z)`` and return a float64 ``(n, 4)`` array.

    Raises
    ------
    InvalidInputError
        Wrong shape, non-finite entries, or a norm further than ``tol`` from 1.

    Examples
    --------
    >>> check_quaternions([[1, 0, 0, 0]]).shape
    (1, 4)
    """
    param = name if param is None else param
    arr = as_real_array(q, name=name, param=param)
    if arr.ndim != 2 or arr.shape[1] != 4 or arr.shape[0] == 0:
        raise InvalidInputError(
            f"expected {name} of shape (n, 4) with n >= 1, got {arr.shape}", param=param
        )
    if not np.all(np.isfinite(arr)):
        bad = int(np.argwhere(~np.isfinite(arr))[0, 0])
        raise InvalidInputError(f"{name}[{bad}] is not finite: {arr[bad].tolist()}", param=param)
    norms = row_norms(arr)
    off = np.abs(norms - 1.0)
    if np.any(off > tol):
        bad = int(np.argmax(off))
        raise InvalidInputError(
            f"{name}[{bad}] has norm {norms[bad]:.9g}; unit quaternions are required "
            f"(tolerance {tol:g})",
            param=param,
        )
    return arr / norms[:, None]


def canonical_sign(q: ArrayLike) -> np.ndarray:
    """Flip each quaternion so that its first non-zero coordinate is positive.

    q and -q are the same rotation; this picks the paper's representative of the pair.

    Examples
    --------
    >>> canonical_sign([[0, -1, 0, 0]]).tolist()
    [[0.0, 1.0, 0.0, 0.0]]
    """
    q = np.array(q, dtype=np.float64, ndmin=2)
    nonzero = np.abs(q) > TOL
    first = np.argmax(nonzero, axis=1)
    sign = np.sign(q[np.arange(len(q)), first])
    sign[sign == 0] = 1.0
    return q * sign[:, None] + 0.0  # + 0.0 turns -0.0 into 0.0


def _as_quaternion_array(q, name: str = "q") -> np.ndarray:
    arr = as_real_array(q, name=name, param=name)
    if arr.ndim == 0 or arr.shape[-1] != 4:
        raise InvalidInputError(f"expected {name} of shape (..., 4), got {arr.shape}", param=name)
    return arr


def xyzw_from_wxyz(q: ArrayLike) -> np.ndarray:
    """Scalar-last quaternions ``(x, y, z, w)`` (scipy's default) from scalar-first ones.

    Examples
    --------
    >>> xyzw_from_wxyz([1.0, 0.0, 0.0, 0.0]).tolist()
    [0.0, 0.0, 0.0, 1.0]
    """
    return np.roll(_as_quaternion_array(q), -1, axis=-1)


def wxyz_from_xyzw(q: ArrayLike) -> np.ndarray:
    """Scalar-first quaternions ``(w, x, y, z)`` (the paper's order) from scalar-last ones.

    Examples
    --------
    >>> wxyz_from_xyzw([0.0, 0.0, 0.0, 1.0]).tolist()
    [1.0, 0.0, 0.0, 0.0]
    """
    return np.roll(_as_quaternion_array(q), 1, axis=-1)


def quaternion_conjugate(q: ArrayLike) -> np.ndarray:
    """q* = (w, -x, -y, -z) for quaternions ``(w, x, y, z)`` of shape (..., 4)."""
    out = np.array(_as_quaternion_array(q), dtype=np.float64, copy=True)
    out[..., 1:] *= -1.0
    return out


#: Above this ``|p . q|`` an S^3 arc is taken from :func:`chord_arcs`, not ``arccos``: arccos of a
#: dot product rounded to 1e-16 errs by about 1e-16 / sin(arc), 4e-10 at the arc of 1e-6 rad
#: between the closest orientations a set may hold, against 1e-14 below this (arcs > 0.02 rad).
ARCCOS_DOT = 0.9998


def chord_arcs(p: ArrayLike, q: ArrayLike, *, either_sign: bool = True) -> np.ndarray:
    """S^3 arcs between rows of unit quaternions, ``2 atan2(|p - s q|, |p + s q|)``.

    Well conditioned at every arc, also near 0 and pi where ``arccos(p . q)`` is not.
    ``either_sign``: ``s`` is the sign of ``p . q`` (the arc between orientations, q ~ -q);
    otherwise ``s = 1`` (the arc between the representatives given).

    Examples
    --------
    >>> q = [[np.cos(1e-7), np.sin(1e-7), 0.0, 0.0]]  # 1e-7 rad from the identity
    >>> a = chord_arcs([[1.0, 0.0, 0.0, 0.0]], q)
    >>> round(float(a[0]) * 1e7, 9), round(float(np.arccos(np.cos(1e-7))) * 1e7, 4)
    (1.0, 0.9996)
    """
    a = np.asarray(p, dtype=np.float64)
    b = np.asarray(q, dtype=np.float64)
    if either_sign:
        b = b * np.where(np.einsum("...k,...k->...", a, b) < 0.0, -1.0, 1.0)[..., None]
    return 2.0 * np.arctan2(np.linalg.norm(a - b, axis=-1), np.linalg.norm(a + b, axis=-1))


def quaternion_multiply(p: ArrayLike, q: ArrayLike) -> np.ndarray:
    """Hamilton product p q of scalar-first quaternions, broadcasting over leading axes.

    Examples
    --------
    >>> i, j = [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0]
    >>> quaternion_multiply(i, j).tolist()  # i j = k
    [0.0, 0.0, 0.0, 1.0]
    """
    p = _as_quaternion_array(p, "p")
    q = _as_quaternion_array(q, "q")
    pw, px, py, pz = np.moveaxis(p, -1, 0)
    qw, qx, qy, qz = np.moveaxis(q, -1, 0)
    shape = np.broadcast_shapes(p.shape, q.shape)
    out = np.empty(shape, dtype=np.float64)
    out[..., 0] = pw * qw - px * qx - py * qy - pz * qz
    out[..., 1] = pw * qx + px * qw + py * qz - pz * qy
    out[..., 2] = pw * qy - px * qz + py * qw + pz * qx
    out[..., 3] = pw * qz + px * qy - py * qx + pz * qw
    return out


def matrix_from_quaternion(q: ArrayLike) -> np.ndarray:
    """The paper's rotation matrix R of unit quaternions ``(w, x, y, z)``, shape (..., 3, 3).

    R11 = 1 - 2(λ2² + λ3²), R12 = 2(λ1λ2 - λ0λ3), ... exactly as printed in section 2; it is the
    active rotation r = R r0 (the same matrix as scipy's ``Rotation.as_matrix``). q and -q give
    the same R. The quaternion is not renormalised.

    Examples
    --------
    >>> R = matrix_from_quaternion([0.5, 0.5, 0.5, 0.5])  # 2π/3 about (1, 1, 1)
    >>> R.round(12).tolist()
    [[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]
    """
    q = _as_quaternion_array(q)
    lead = q.shape[:-1]
    flat = q.reshape(-1, 4)
    out = np.empty((len(flat), 3, 3), dtype=np.float64)
    for lo in range(0, len(flat), BLOCK):
        _matrix_block(flat[lo : lo + BLOCK], out[lo : lo + BLOCK])
    return out.reshape(lead + (3, 3))


def _matrix_block(q: np.ndarray, out: np.ndarray) -> None:
    # One cache-sized block: the temporaries stay in L2 and the strided writes into out are
    # cheap (about 3x faster than one pass over 10^6 rows).
    w, x, y, z = q.T
    x2, y2, z2 = x + x, y + y, z + z
    xx, yy, zz = x * x2, y * y2, z * z2
    out[:, 0, 0] = 1.0 - (yy + zz)
    out[:, 1, 1] = 1.0 - (zz + xx)
    out[:, 2, 2] = 1.0 - (xx + yy)
    a, b = x * y2, w * z2
    out[:, 0, 1] = a - b  # R12 = 2(λ1λ2 - λ0λ3)
    out[:, 1, 0] = a + b  # R21 = 2(λ1λ2 + λ0λ3)
    a, b = x * z2, w * y2
    out[:, 0, 2] = a + b  # R13 = 2(λ1λ3 + λ0λ2)
    out[:, 2, 0] = a - b  # R31 = 2(λ1λ3 - λ0λ2)
    a, b = y * z2, w * x2
    out[:, 1, 2] = a - b  # R23 = 2(λ2λ3 - λ0λ1)
    out[:, 2, 1] = a + b  # R32 = 2(λ2λ3 + λ0λ1)


def direction_cosines_from_quaternion(q: ArrayLike) -> np.ndarray:
    """The paper's direction-cosine matrix Q = Rᵀ of quaternions ``(w, x, y, z)``, (..., 3, 3).

    Row i of Q holds the space coordinates of body axis i, the points the paper's figure 2 traces
    on S^2. (The printed Q writes its diagonal as λ0² + λ1² - λ2² - λ3² etc., which equals R's
    1 - 2λ2² - 2λ3² on unit quaternions.)

    Examples
    --------
    >>> Q = direction_cosines_from_quaternion([0.5, 0.5, 0.5, 0.5])
    >>> Q.round(12).tolist()
    [[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]]
    """
    return np.ascontiguousarray(np.swapaxes(matrix_from_quaternion(q), -1, -2))


def angular_velocity_from_quaternion(
    q: ArrayLike, qdot: ArrayLike, *, frame: str = "space"
) -> np.ndarray:
    """Angular velocity from a unit quaternion and its time derivative, shape (..., 3).

    ``frame="space"``: ω = vec(2 q̇ q*); ``frame="body"``: vec(2 q* q̇). Passing q̈ as ``qdot``
    gives the angular acceleration (the dropped term q̇ q̇* is real).

    Examples
    --------
    >>> a = 0.3  # q(t) = (cos(a t/2), 0, 0, sin(a t/2)) at t = 0 spins about z at a rad/s
    >>> angular_velocity_from_quaternion([1, 0, 0, 0], [0, 0, 0, a / 2]).tolist()
    [0.0, 0.0, 0.3]
    """
    if frame not in FRAMES:
        raise InvalidInputError(f"{shown(frame)} is not one of {', '.join(FRAMES)}", param="frame")
    q = _as_quaternion_array(q)
    qdot = _as_quaternion_array(qdot, "qdot")
    if frame == "space":
        prod = quaternion_multiply(qdot, quaternion_conjugate(q))
    else:
        prod = quaternion_multiply(quaternion_conjugate(q), qdot)
    return 2.0 * prod[..., 1:]
