"""Reading a user's own set of orientations: quaternion, rotation-matrix and Euler-angle files.

Quaternions (``read_orientation_rows(path)``)
    ``.csv``: columns found by header name in any order, ``w,x,y,z`` or ``x,y,z,w`` (any order
    of the four names), the tool's own sample columns ``q_w,q_x,q_y,q_z`` or ``qw,qx,qy,qz``;
    other columns are ignored; a byte-order mark (Excel's "CSV UTF-8") is dropped; ``#`` lines
    are comments. Without a header the four columns are ``w,x,y,z``, or ``x,y,z,w`` with
    ``scalar_last=True``. ``.npy``: real numbers of shape (n, 4), scalar-first unless
    ``scalar_last``. ``.json``: a list of ``[w, x, y, z]`` or ``{"quaternions": [...]}``.
Rotation matrices (``form="matrices"``)
    ``.npy`` of shape (n, 3, 3) or (n, 9), or a CSV of 9 row-major columns (header
    ``R11..R33``/``r11..r33`` in any order, or none). Each must be orthonormal with determinant
    +1 within 1e-6 (``normalize`` projects onto the nearest rotation instead).
Euler angles (``form="euler"``, ``seq``)
    scipy's sequence strings (``"ZYZ"`` intrinsic, ``"xyz"`` extrinsic); one column per axis in
    a CSV (a header line is allowed) or an ``.npy`` of shape (n, len(seq)); radians unless
    ``degrees``.

Quaternions further than :data:`UNIT_TOL` from unit norm are refused unless ``normalize``, which
reports the worst deviation. Rows that are the same orientation (q and -q, or within
:data:`~routesearch.core.duplicates.DUPLICATE_ARC_TOL`) are refused naming both rows
(O(n log n), :func:`~routesearch.core.duplicates.find_duplicate_orientations`).

:func:`load_orientation_set` returns the :class:`~routesearch.core.orientations.OrientationSet`
(labels 1..n in file order, each quaternion with its first non-zero coordinate positive, the
paper's representative); :func:`read_orientation_rows` the rows and where each came from.

Examples
--------
>>> import tempfile, pathlib
>>> p = pathlib.Path(tempfile.mkdtemp()) / "q.csv"
>>> _ = p.write_text("\\ufeffid,x,y,z,w\\n7,0,0,0,1\\n8,-1,0,0,0\\n")
>>> load_orientation_set(p).quaternions.tolist()
[[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0]]
"""

from __future__ import annotations

import csv
import io
import math
import os
from dataclasses import dataclass

import numpy as np

from routesearch.core.duplicates import DUPLICATE_ARC_TOL, find_duplicate_orientations
from routesearch.core.orientations import MIN_ROUTE, OrientationSet
from routesearch.core.quaternions import canonical_sign
from routesearch.errors import RouteFileError
from routesearch.io.bounded_read import load_json_text, load_npy, read_text

__all__ = [
    "FORMS",
    "load_orientation_set",
    "MAX_ORIENTATIONS",
    "UNIT_TOL",
    "OrientationRows",
    "quaternions_from_rotation",
    "read_orientation_rows",
]

#: Largest deviation from unit norm (quaternions) or orthonormality (matrices) accepted as is.
UNIT_TOL = 1e-6
#: Most orientations read from one file.
MAX_ORIENTATIONS = 100_000
#: Largest Euler angle accepted, in degrees (a million turns; 1e300 rad used to pass silently).
MAX_EULER_ANGLE_DEG = 360e6
FORMS = ("quaternions", "matrices", "euler")

_QUAT_HEADERS = (("w", "x", "y", "z"), ("q_w", "q_x", "q_y", "q_z"), ("qw", "qx", "qy", "qz"))
_MATRIX_HEADER = tuple(f"r{i}{j}" for i in (1, 2, 3) for j in (1, 2, 3))


@dataclass(frozen=True)
class OrientationRows:
    """Unit quaternions ``(w, x, y, z)`` read from a file, with where each came from.

    ``where[k]`` names row ``k`` in the file ("line 5", "row 3") for messages; ``note`` says
    what was done to the input (normalised, converted), or is empty.
    """

    quaternions: np.ndarray
    where: tuple[str, ...]
    note: str = ""


def quaternions_from_rotation(rotation) -> np.ndarray:
    """Scalar-first quaternions ``(w, x, y, z)`` of a :class:`scipy.spatial.transform.Rotation`.

    Examples
    --------
    >>> from scipy.spatial.transform import Rotation
    >>> quaternions_from_rotation(Rotation.identity(2)).tolist()
    [[1.0, 0.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0]]
    """
    xyzw = np.atleast_2d(np.asarray(rotation.as_quat(), dtype=np.float64))
    return xyzw[:, [3, 0, 1, 2]]


def _is_number(cell: str) -> bool:
    try:
        float(cell)
    except ValueError:
        return False
    return True


def _csv_table(text: str, name: str) -> tuple[list[str] | None, list[list[str]], list[int]]:
    """Header (lower-cased names, or None), data rows and their 1-based line numbers."""
    lines = [
        (k, ln)
        for k, ln in enumerate(text.splitlines(), 1)
        if ln.strip() and not ln.lstrip().startswith("#")
    ]
    if not lines:
        raise RouteFileError(f"{name} has no data rows")
    numbers = [k for k, _ in lines]
    rows = list(csv.reader(io.StringIO("\n".join(ln for _, ln in lines))))
    header = None
    if rows and not all(_is_number(c) for c in rows[0] if c.strip()):
        header = [c.strip().lower() for c in rows[0]]
        rows, numbers = rows[1:], numbers[1:]
    if len(rows) > MAX_ORIENTATIONS:
        raise RouteFileError(f"{name} has {len(rows):,} rows; at most {MAX_ORIENTATIONS:,}")
    return header, rows, numbers


def _columns(header: list[str], wanted: tuple[str, ...], name: str) -> list[int] | None:
    """Where the columns ``wanted`` are, or None; a wanted name given twice is refused."""
    if not all(c in header for c in wanted):
        return None
    twice = [c for c in wanted if header.count(c) > 1]
    if twice:
        raise RouteFileError(
            f"{name}: header {','.join(header)[:60]!r} names the column {twice[0]!r} more than "
            "once; each column may be named once"
        )
    return [header.index(c) for c in wanted]


def _numbers(rows: list[list[str]], cols: list[int], numbers: list[int], name: str) -> np.ndarray:
    out = np.empty((len(rows), len(cols)), dtype=np.float64)
    for r, (row, line) in enumerate(zip(rows, numbers, strict=True)):
        try:
            out[r] = [float(row[c]) for c in cols]
        except (ValueError, IndexError):
            shown = ",".join(row)[:60]
            raise RouteFileError(
                f"{name} line {line}: {shown!r} is not {len(cols)} numbers where the columns are"
            ) from None
    if not np.all(np.isfinite(out)):
        r = int(np.argwhere(~np.isfinite(out))[0, 0])
        raise RouteFileError(f"{name} line {numbers[r]}: not a finite number")
    return out


def _quaternion_csv(text: str, name: str, scalar_last: bool) -> tuple[np.ndarray, list[str]]:
    header, rows, numbers = _csv_table(text, name)
    if header is not None:
        if scalar_last:
            raise RouteFileError(
                f"{name} has a header naming its columns; scalar_last=True is only for headerless "
                "files"
            )
        cols = next((c for h in _QUAT_HEADERS if (c := _columns(header, h, name))), None)
        if cols is None:
            raise RouteFileError(
                f"{name}: header {','.join(header)[:60]!r} names no quaternion columns; accepted "
                "headers: w,x,y,z or x,y,z,w (any order), q_w,q_x,q_y,q_z, or no header"
            )
    else:
        width = {len(r) for r in rows}
        if width != {4}:
            bad = next(k for k, r in zip(numbers, rows, strict=True) if len(r) != 4)
            raise RouteFileError(
                f"{name} line {bad}: expected 4 columns (w,x,y,z, or x,y,z,w with "
                "scalar_last=True) or a header naming them"
            )
        cols = [3, 0, 1, 2] if scalar_last else [0, 1, 2, 3]
    return _numbers(rows, cols, numbers, name), [f"line {k}" for k in numbers]


def _quaternion_json(text: str, name: str) -> np.ndarray:
    obj = load_json_text(text, what=name)
    data = obj.get("quaternions") if isinstance(obj, dict) else obj
    if not isinstance(data, list) or not all(
        isinstance(r, list) and len(r) == 4 and all(_real(x) for x in r) for r in data
    ):
        raise RouteFileError(
            f'{name}: expected a list of [w, x, y, z] number lists (or {{"quaternions": ...}})'
        )
    if len(data) > MAX_ORIENTATIONS:
        raise RouteFileError(f"{name} has {len(data):,} quaternions; at most {MAX_ORIENTATIONS:,}")
    return np.array(data, dtype=np.float64).reshape(-1, 4)


def _real(x) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool)


def _load(path, suffix: str, name: str, shapes) -> tuple[np.ndarray, str] | tuple[None, str]:
    if suffix == ".npy":
        return load_npy(path, what="orientation file", shapes=shapes, max_rows=MAX_ORIENTATIONS), ""
    quaternions = shapes == ((None, 4),)
    if suffix in (".csv", ".txt") or (suffix == ".json" and quaternions):
        return None, read_text(path, what="orientation file")
    raise RouteFileError(
        f"orientation file {name}: unknown format {suffix!r}; accepted: .csv, .npy"
        + (", .json" if quaternions else "")
    )


def _read_quaternions(path, suffix, name, scalar_last) -> tuple[np.ndarray, list[str]]:
    arr, text = _load(path, suffix, name, ((None, 4),))
    if arr is not None:
        where = [f"row {k}" for k in range(1, len(arr) + 1)]
        return (arr[:, [3, 0, 1, 2]] if scalar_last else arr), where
    if suffix == ".json":
        if scalar_last:
            raise RouteFileError("scalar_last=True applies to headerless .csv and .npy files only")
        q = _quaternion_json(text, name)
        return q, [f"quaternion {k}" for k in range(1, len(q) + 1)]
    return _quaternion_csv(text, name, scalar_last)


def _array_or_columns(path, suffix, name, shapes, columns) -> tuple[np.ndarray, list[str]]:
    """An ``.npy`` array of one of ``shapes``, or the CSV columns ``columns(header, rows)``."""
    arr, text = _load(path, suffix, name, shapes)
    if arr is not None:
        return arr, [f"row {k}" for k in range(1, len(arr) + 1)]
    header, rows, numbers = _csv_table(text, name)
    return _numbers(rows, columns(header, rows), numbers, name), [f"line {k}" for k in numbers]


def _read_matrices(path, suffix, name, normalize) -> tuple[np.ndarray, list[str], str]:
    from scipy.spatial.transform import Rotation

    def columns(header, rows):
        cols = list(range(9)) if header is None else _columns(header, _MATRIX_HEADER, name)
        if cols is None:
            raise RouteFileError(
                f"{name}: header {','.join(header)[:60]!r} does not name R11..R33; give 9 "
                "row-major columns R11,R12,R13,R21,...,R33 (header optional)"
            )
        if header is None and {len(r) for r in rows} != {9}:
            raise RouteFileError(f"{name}: expected 9 columns per row (R11..R33, row-major)")
        return cols

    arr, where = _array_or_columns(path, suffix, name, ((None, 3, 3), (None, 9)), columns)
    m = arr.reshape(-1, 3, 3)
    if not np.all(np.isfinite(m)):
        raise RouteFileError(f"{name}: matrices must be finite numbers")
    det = np.linalg.det(m)
    if np.any(det <= 0):
        k = int(np.argmax(det <= 0))
        raise RouteFileError(f"{name} {where[k]}: determinant {det[k]:.6g}; a rotation has +1")
    off = np.abs(m @ np.swapaxes(m, 1, 2) - np.eye(3)).max(axis=(1, 2))
    worst = int(np.argmax(off))
    note = ""
    if off[worst] > UNIT_TOL:
        if not normalize:
            raise RouteFileError(
                f"{name} {where[worst]}: not a rotation matrix (|R R^T - I| = {off[worst]:.3g} > "
                f"{UNIT_TOL:g}); fix it or pass normalize=True for the nearest rotation"
            )
        note = f"projected onto rotations, worst |R R^T - I| {off[worst]:.3g} ({where[worst]})"
    return quaternions_from_rotation(Rotation.from_matrix(m)), where, note


def _read_euler(path, suffix, name, seq, degrees) -> tuple[np.ndarray, list[str]]:
    from scipy.spatial.transform import Rotation

    try:
        Rotation.from_euler(seq, [0.0] * len(seq))
    except (ValueError, TypeError):
        raise RouteFileError(
            f"Euler sequence {seq!r} not understood; give up to 3 axes, all intrinsic (e.g. "
            "ZYZ, XYZ) or all extrinsic (zyz, xyz)"
        ) from None

    def columns(header, rows):
        if {len(r) for r in rows} != {len(seq)}:
            raise RouteFileError(f"{name}: expected {len(seq)} angle columns for sequence {seq!r}")
        return list(range(len(seq)))

    arr, where = _array_or_columns(path, suffix, name, ((None, len(seq)),), columns)
    if not np.all(np.isfinite(arr)):
        raise RouteFileError(f"{name}: Euler angles must be finite numbers")
    # beyond ~1e15 rad a float angle has no digits left below a turn: refuse what has no meaning
    limit = MAX_EULER_ANGLE_DEG if degrees else math.radians(MAX_EULER_ANGLE_DEG)
    big = np.abs(arr) > limit
    if np.any(big):
        k = int(np.argmax(big.reshape(len(arr), -1).any(axis=1)))
        unit = "degrees" if degrees else "rad"
        raise RouteFileError(
            f"{name} {where[k]}: Euler angle beyond {limit:.3g} {unit}; give angles of at most "
            "a few turns (a float that large has no precision left within one turn)"
        )
    r = Rotation.from_euler(seq, arr.reshape(-1, len(seq)), degrees=degrees)
    return quaternions_from_rotation(r), where


def _unit(q: np.ndarray, where: list[str], name: str, normalize: bool) -> tuple[np.ndarray, str]:
    with np.errstate(over="ignore", invalid="ignore"):
        norms = np.linalg.norm(q, axis=1)
    off = np.abs(norms - 1.0)
    worst = int(np.argmax(off))
    if np.any(norms < 1e-12):
        k = int(np.argmax(norms < 1e-12))
        raise RouteFileError(f"{name} {where[k]}: a zero quaternion is no orientation")
    if off[worst] <= UNIT_TOL:
        return q / norms[:, None], ""
    if not normalize:
        raise RouteFileError(
            f"{name} {where[worst]}: norm {norms[worst]:.9g} is {off[worst]:.3g} off unit (more "
            f"than {UNIT_TOL:g}); give unit quaternions or pass normalize=True"
        )
    return q / norms[:, None], f"normalised, worst deviation {off[worst]:.3g} ({where[worst]})"


def read_orientation_rows(
    path: str | os.PathLike,
    *,
    form: str = "quaternions",
    seq: str | None = None,
    degrees: bool = False,
    scalar_last: bool = False,
    normalize: bool = False,
) -> OrientationRows:
    """Read orientations from a file into unit quaternions ``(w, x, y, z)``, refusing repeats.

    Raises
    ------
    RouteFileError
        Unreadable or malformed file (one line naming the file, the row and what is accepted),
        off-unit without ``normalize``, or two rows that are the same orientation.
    """
    name = repr(os.fspath(path))
    suffix = os.path.splitext(os.fspath(path))[1].lower()
    note = ""
    if form == "quaternions":
        q, where = _read_quaternions(path, suffix, name, scalar_last)
    elif form == "matrices":
        q, where, note = _read_matrices(path, suffix, name, normalize)
    elif form == "euler":
        if not seq:
            raise RouteFileError("Euler angles need a sequence such as ZYZ or xyz")
        q, where = _read_euler(path, suffix, name, seq, degrees)
    else:
        raise RouteFileError(f"unknown orientation form {form!r}; accepted: {', '.join(FORMS)}")
    if len(q) == 0:
        raise RouteFileError(f"{name} holds no orientations")
    if not np.all(np.isfinite(q)):
        k = int(np.argwhere(~np.isfinite(q))[0, 0])
        raise RouteFileError(f"{name} {where[k]}: not a finite number")
    if form == "quaternions":
        q, note = _unit(q, where, name, normalize)
    dup = find_duplicate_orientations(q)
    if dup is not None:
        i, j, arc = dup
        raise RouteFileError(
            f"{name}: {where[i]} and {where[j]} are the same orientation (arc {arc:.2g} rad, q "
            f"and -q count as one, tolerance {DUPLICATE_ARC_TOL:g}); give each orientation once"
        )
    return OrientationRows(q, tuple(where), note)


def load_orientation_set(
    path: str | os.PathLike,
    *,
    name: str | None = None,
    form: str = "quaternions",
    seq: str | None = None,
    degrees: bool = False,
    scalar_last: bool = False,
    normalize: bool = False,
) -> OrientationSet:
    """The orientations of a file as an :class:`OrientationSet` (see the module docstring).

    Raises
    ------
    RouteFileError
        See :func:`read_orientation_rows`; also fewer than two orientations.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> d = pathlib.Path(tempfile.mkdtemp())
    >>> _ = (d / "plan.csv").write_text("x,y,z,w,label\\n0,0,0,1,home\\n1,0,0,0,flip\\n")
    >>> s = load_orientation_set(d / "plan.csv")  # columns found by name, scalar-last here
    >>> s.name, s.quaternions.tolist()
    ('plan', [[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0]])
    """
    rows = read_orientation_rows(
        path, form=form, seq=seq, degrees=degrees, scalar_last=scalar_last, normalize=normalize
    )
    base = os.path.basename(os.fspath(path))
    if len(rows.quaternions) < MIN_ROUTE:
        raise RouteFileError(f"{base}: fewer than two orientations; a route needs two or more")
    note = f"{base} ({form})" + (f"; {rows.note}" if rows.note else "")
    stem = os.path.splitext(base)[0]
    return OrientationSet(name or stem, canonical_sign(rows.quaternions), note)
