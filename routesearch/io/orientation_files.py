"""Reading a user's own orientations: quaternions, rotation matrices, Euler angles, EBSD maps.

Quaternions (``form="quaternions"``)
    ``.csv``/``.txt``: columns found by header name in any order (:mod:`routesearch.io.csv_headers`:
    ``w,x,y,z``, ``q_w,...``, ``qw,...``, orix's and MTEX's ``a,b,c,d``, ROS
    ``*.orientation.x|y|z|w``, TUM ``timestamp tx ty tz qx qy qz qw``), other columns ignored; a
    byte-order mark is dropped; ``#`` lines are comments. ``.tum``: a TUM trajectory
    (``timestamp tx ty tz qx qy qz qw`` per line, whitespace-separated). ``.npy``: real numbers
    of shape (n, 4). A file that does not name its columns (``.npy``, a CSV without a header)
    must say its order, ``scalar_first=True`` (w, x, y, z) or ``scalar_last=True`` (x, y, z, w).
    ``.json``: a list of ``[w, x, y, z]`` or ``{"quaternions": [...]}``.
Rotation matrices (``form="matrices"``)
    ``.npy`` of shape (n, 3, 3) or (n, 9), or a CSV of 9 row-major columns (header
    ``R11..R33``/``r11..r33`` in any order, or none). Each must be orthonormal with determinant
    +1 within 1e-6 (``normalize`` projects onto the nearest rotation instead).
Euler angles (``form="euler"``, ``seq``)
    scipy's sequence strings (``"ZYZ"`` intrinsic, ``"xyz"`` extrinsic) or ``"bunge"`` (ZXZ,
    passive, degrees); a CSV with the angle columns named (``phi1,Phi,phi2``,
    ``alpha,beta,gamma``, ...; other columns ignored) or exactly one column per axis, or an
    ``.npy`` of shape (n, len(seq)). Radians unless ``degrees``: an angle beyond ±2π without
    ``degrees`` is refused (it would be read as many turns), and angles all within ±2π with
    ``degrees`` get a note.
EBSD maps (``form="ebsd"``)
    ``.ang`` and ``.ctf`` read through orix (:mod:`routesearch.io.ebsd_files`), its phase's
    point group offered as the symmetry.

``passive=True`` declares that the file's rotations map world (sample) to body (crystal)
coordinates (:mod:`routesearch.io.read_options`); they are inverted to the active convention
used everywhere inside. Quaternions further than :data:`UNIT_TOL` from unit norm are refused
unless ``normalize``, which reports the worst deviation. Rows that are the same orientation (q
and -q, or within :data:`~routesearch.core.duplicates.DUPLICATE_ARC_TOL`) are refused naming
both rows.

Examples
--------
>>> import tempfile, pathlib
>>> p = pathlib.Path(tempfile.mkdtemp()) / "q.csv"
>>> _ = p.write_text("\\ufeffid,x,y,z,w\\n7,0,0,0,1\\n8,-1,0,0,0\\n")
>>> load_orientation_set(p).quaternions.tolist()
[[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0]]
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass

import numpy as np

from routesearch.core.duplicates import DUPLICATE_ARC_TOL, find_duplicate_orientations
from routesearch.core.orientations import MIN_ROUTE, OrientationSet
from routesearch.core.quaternions import UNIT_TOL, canonical_sign, row_norms
from routesearch.errors import RouteFileError, mention, python_spelling, shown, spelled
from routesearch.io.bounded_read import load_json_text, load_npy, read_text
from routesearch.io.csv_headers import (
    check_bunge_sequence,
    check_implied,
    euler_columns,
    matrix_columns,
    quaternion_header,
)
from routesearch.io.ebsd_files import EBSD_SUFFIXES
from routesearch.io.read_options import FORMS, ReadOptions
from routesearch.io.text_tables import Table, numbers, read_table

__all__ = [
    "FORMS",
    "MAX_ORIENTATIONS",
    "OrientationFile",
    "OrientationRows",
    "ReadOptions",
    "load_orientation_set",
    "quaternions_from_rotation",
    "read_orientation_file",
    "read_orientation_rows",
]

#: Most orientations read from one file.
MAX_ORIENTATIONS = 100_000
#: Largest Euler angle accepted, in degrees (a million turns; 1e300 rad used to pass silently).
MAX_EULER_ANGLE_DEG = 360e6
#: Largest Euler angle read as radians without ``degrees`` (a little over a turn either way).
RADIAN_LIMIT = 2 * math.pi + 1e-9

_ORDER = (
    f"say their order with {mention('scalar_first')} (w, x, y, z) or {mention('scalar_last')} "
    "(x, y, z, w, the order of scipy's as_quat() by default)"
)


@dataclass(frozen=True)
class OrientationRows:
    """Unit quaternions ``(w, x, y, z)`` read from a file (active), with where each came from.

    ``where[k]`` names row ``k`` in the file ("line 5", "row 3", "pixel 17") for messages;
    ``note`` says what was done to the input (normalised, converted), or is empty (``told``:
    the same with the parameters it names marked, :func:`routesearch.errors.mention`);
    ``symmetry`` is the point group the file states (an EBSD phase's), or None; ``passive``
    whether the file's convention is passive.
    """

    quaternions: np.ndarray
    where: tuple[str, ...]
    note: str = ""
    symmetry: str | None = None
    passive: bool = False
    told: str = ""


@dataclass(frozen=True)
class OrientationFile:
    """An orientation file read whole: the set, and what the file says about its conventions."""

    orientations: OrientationSet
    rows: OrientationRows
    #: The set's ``source`` with the parameters it names marked (:func:`routesearch.errors.mention`,
    #: e.g. "drop degrees=True"): :meth:`described` spells them for another reader.
    told: str = ""

    def described(self, spell=python_spelling) -> str:
        """What was read and done to it, the parameters named as ``spell`` spells them."""
        return spelled(self.told, spell)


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


def _where(t: Table) -> list[str]:
    return [f"line {k}" for k in t.lines]


def _npy(path, name: str, shapes) -> np.ndarray:
    arr = load_npy(path, what="orientation file", shapes=shapes, max_rows=MAX_ORIENTATIONS)
    return _filled(arr, name)


def _filled(rows, name: str):
    """``rows`` (an array or a list), refused when there is none."""
    if len(rows) == 0:
        raise RouteFileError(f"{name} holds no orientations")
    return rows


def _ordered(q: np.ndarray, o: ReadOptions, name: str, what: str) -> np.ndarray:
    if not (o.scalar_first or o.scalar_last):
        raise RouteFileError(f"{name}: {what} do not name their columns; {_ORDER}")
    return q[:, [3, 0, 1, 2]] if o.scalar_last else q


def _no_order_given(o: ReadOptions, name: str, why: str) -> None:
    if o.scalar_first or o.scalar_last:
        flag = mention("scalar_first" if o.scalar_first else "scalar_last")
        raise RouteFileError(f"{name}: {why}; {flag} is only for files that do not")


def _quaternion_table(t: Table, name: str, o: ReadOptions, tum: bool) -> tuple:
    if tum:
        _no_order_given(o, name, "a TUM trajectory fixes its columns (qx qy qz qw)")
        check_implied("active", o.passive, name, "a TUM trajectory's quaternions")
        if t.header is None and {len(r) for r in t.rows} != {8}:
            bad = next(k for k, r in zip(t.lines, t.rows, strict=True) if len(r) != 8)
            raise RouteFileError(
                f"{name} line {bad}: a TUM trajectory line holds 8 values, timestamp tx ty tz "
                "qx qy qz qw"
            )
        cols = [7, 4, 5, 6] if t.header is None else quaternion_header(t.header, name)[0]
    elif t.header is not None:
        _no_order_given(o, name, "its header names the columns")
        cols, convention = quaternion_header(t.header, name)
        if cols is not None:
            named = ",".join(t.header[c] for c in cols)
            check_implied(convention, o.passive, name, "ROS fields" if "." in named else named)
    else:
        if {len(r) for r in t.rows} != {4}:
            bad = next(k for k, r in zip(t.lines, t.rows, strict=True) if len(r) != 4)
            raise RouteFileError(
                f"{name} line {bad}: expected 4 columns of a quaternion, or a header naming them"
            )
        return _ordered(numbers(t, [0, 1, 2, 3], name), o, name, "headerless rows"), _where(t)
    if cols is None:
        raise RouteFileError(
            f"{name}: header {shown(','.join(t.header or [])[:60])} names no quaternion columns; "
            "accepted headers: w,x,y,z or x,y,z,w (any order), q_w,..., qw,..., a,b,c,d (orix, "
            "MTEX), ROS *.orientation|rotation|quaternion.x|y|z|w, TUM timestamp tx ty tz qx qy "
            "qz qw, or no header"
        )
    return numbers(t, cols, name), _where(t)


def _quaternion_json(text: str, name: str, o: ReadOptions) -> tuple:
    _no_order_given(o, name, "JSON quaternions are [w, x, y, z] by definition")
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
    _filled(data, name)
    q = np.array(data, dtype=np.float64).reshape(-1, 4)
    return q, [f"quaternion {k}" for k in range(1, len(q) + 1)]


def _real(x) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool)


def _text(path, suffix: str, name: str, accepted: str) -> str:
    if suffix in EBSD_SUFFIXES:
        raise RouteFileError(f"{name} is an EBSD map; read it with {mention('form', 'ebsd')}")
    if suffix not in accepted.split(", "):
        raise RouteFileError(
            f"orientation file {name}: unknown format {shown(suffix)}; accepted: {accepted}"
        )
    return read_text(path, what="orientation file")


def _read_quaternions(path, suffix: str, name: str, o: ReadOptions) -> tuple:
    if suffix == ".npy":
        arr = _npy(path, name, ((None, 4),))
        return _ordered(arr, o, name, ".npy quaternions"), [
            f"row {k}" for k in range(1, len(arr) + 1)
        ]
    accepted = ".csv, .txt, .tum, .npy, .json"
    if suffix == ".json":
        return _quaternion_json(_text(path, suffix, name, accepted), name, o)
    t = read_table(_text(path, suffix, name, accepted), name)
    return _quaternion_table(t, name, o, tum=suffix == ".tum")


def _columns_or_positions(t: Table, found, width: int, name: str, what: str) -> list[int]:
    if found is not None:
        return found
    if {len(r) for r in t.rows} == {width} and (t.header is None or len(t.header) == width):
        return list(range(width))
    raise RouteFileError(f"{name}: {what}")


def _read_matrices(path, suffix: str, name: str, o: ReadOptions) -> tuple:
    from scipy.spatial.transform import Rotation

    if suffix == ".npy":
        arr = _npy(path, name, ((None, 3, 3), (None, 9)))
        where = [f"row {k}" for k in range(1, len(arr) + 1)]
    else:
        t = read_table(_text(path, suffix, name, ".csv, .txt, .npy"), name)
        found = None if t.header is None else matrix_columns(t.header)
        what = (
            "expected 9 row-major columns R11,R12,R13,R21,...,R33 per row (header optional, "
            "or naming R11..R33 in any order)"
        )
        arr = numbers(t, _columns_or_positions(t, found, 9, name, what), name)
        where = _where(t)
    m = arr.reshape(-1, 3, 3)
    # a matrix scaled by 1e300 has no square within the float range: judge its shape from the
    # matrix divided by its largest entry, and its distance from a rotation as it stands
    scale = np.abs(m).max(axis=(1, 2))
    det = np.linalg.det(m / np.where(scale > 0, scale, 1.0)[:, None, None])
    if np.any(det <= 0):
        k = int(np.argmax(det <= 0))
        raise RouteFileError(
            f"{name} {where[k]}: determinant {det[k] * scale[k] ** 3:.6g}; a rotation has +1"
        )
    with np.errstate(over="ignore", invalid="ignore"):
        off = np.abs(m @ np.swapaxes(m, 1, 2) - np.eye(3)).max(axis=(1, 2))
    off = np.where(np.isfinite(off), off, np.inf)
    worst = int(np.argmax(off))
    note = ""
    if off[worst] > UNIT_TOL:
        if not o.normalize:
            raise RouteFileError(
                f"{name} {where[worst]}: not a rotation matrix (|R R^T - I| = {off[worst]:.3g} > "
                f"{UNIT_TOL:g}); fix it or pass {mention('normalize')} for the nearest rotation"
            )
        m = m / scale[:, None, None]  # the nearest rotation of s R is that of R, for s > 0
        note = f"projected onto rotations, worst |R R^T - I| {off[worst]:.3g} ({where[worst]})"
    return quaternions_from_rotation(Rotation.from_matrix(m)), where, note


def _euler_units(arr: np.ndarray, where: list[str], name: str, o: ReadOptions) -> str:
    # beyond ~1e15 rad a float angle has no digits left below a turn: refuse what has no meaning
    degrees = o.angles_in_degrees
    limit = MAX_EULER_ANGLE_DEG if degrees else math.radians(MAX_EULER_ANGLE_DEG)
    big = np.abs(arr) > limit
    if np.any(big):
        k = int(np.argmax(big.any(axis=1)))
        unit = "degrees" if degrees else "rad"
        raise RouteFileError(
            f"{name} {where[k]}: Euler angle beyond {limit:.3g} {unit}; give angles of at most "
            "a few turns (a float that large has no precision left within one turn)"
        )
    turns = np.abs(arr) > RADIAN_LIMIT
    if not degrees and np.any(turns):
        k = int(np.argmax(turns.any(axis=1)))
        value = float(arr[k][turns[k]][0])
        raise RouteFileError(
            f"{name} {where[k]}: Euler angle {value:g} lies outside ±2π rad; if the angles are "
            f"degrees, pass {mention('degrees')}"
        )
    if degrees and len(arr) > 1 and not np.any(turns):
        fix = (  # bunge reads degrees whatever is given: its radians are passive ZXZ
            f"read them as {mention('seq', 'ZXZ')} with {mention('passive')} (Bunge's in radians)"
            if (o.seq or "").strip().lower() == "bunge"
            else f"drop {mention('degrees')}"
        )
        return (
            "all Euler angles lie within ±2π (±6.28) yet are read as degrees; if they are "
            f"radians, {fix}"
        )
    return ""


def _read_euler(path, suffix: str, name: str, o: ReadOptions) -> tuple:
    from scipy.spatial.transform import Rotation

    seq = o.euler_sequence or ""
    try:
        Rotation.from_euler(seq, [0.0] * len(seq))
    except (ValueError, TypeError):
        raise RouteFileError(
            f"Euler sequence {shown(seq)} not understood; give up to 3 axes, all intrinsic (e.g. "
            "ZYZ, XYZ) or all extrinsic (zyz, xyz), or bunge"
        ) from None
    if suffix == ".npy":
        arr = _npy(path, name, ((None, len(seq)),))
        where = [f"row {k}" for k in range(1, len(arr) + 1)]
    else:
        t = read_table(_text(path, suffix, name, ".csv, .txt, .npy"), name)
        found = None if t.header is None else euler_columns(t.header, len(seq), name)
        check_bunge_sequence(t.header, found, o.seq or seq, name)
        what = (
            f"expected {len(seq)} angle columns for sequence {seq!r}, or a header naming them "
            "(phi1,Phi,phi2; alpha,beta,gamma; euler1,euler2,euler3; other columns ignored)"
        )
        arr = numbers(t, _columns_or_positions(t, found, len(seq), name, what), name)
        where = _where(t)
    if not np.all(np.isfinite(arr)):
        raise RouteFileError(f"{name}: Euler angles must be finite numbers")
    arr = arr.reshape(len(arr), -1)
    note = _euler_units(arr, where, name, o)
    r = Rotation.from_euler(seq, arr, degrees=o.angles_in_degrees)
    if o.passive_data:
        note = "; ".join(
            x
            for x in (
                note,
                f"passive Euler angles read as frame rotations (Bunge): the body's active "
                f"rotation is {seq} of the angles, the passive orientation (orix's) its inverse",
            )
            if x
        )
    return quaternions_from_rotation(r), where, note


def _unit(q: np.ndarray, where: list[str], name: str, normalize: bool) -> tuple[np.ndarray, str]:
    norms = row_norms(q)
    off = np.abs(norms - 1.0)
    zero = ~np.any(q != 0.0, axis=1)
    if np.any(zero):
        k = int(np.argmax(zero))
        raise RouteFileError(f"{name} {where[k]}: a zero quaternion is no orientation")
    worst = int(np.argmax(off))
    if off[worst] <= UNIT_TOL:
        return q / norms[:, None], ""
    if not normalize:
        raise RouteFileError(
            f"{name} {where[worst]}: norm {norms[worst]:.9g} is {off[worst]:.3g} off unit (more "
            f"than {UNIT_TOL:g}); give unit quaternions or pass {mention('normalize')}"
        )
    scaled = q / np.max(np.abs(q), axis=1)[:, None]  # exact powers aside, no digits lost
    return scaled / np.linalg.norm(scaled, axis=1)[
        :, None
    ], f"normalised, worst deviation {off[worst]:.3g} ({where[worst]})"


def _read(path, name: str, suffix: str, o: ReadOptions) -> OrientationRows:
    symmetry = None
    if o.form == "quaternions":
        q, where = _read_quaternions(path, suffix, name, o)
        q, note = _unit(q, where, name, o.normalize)
    elif o.form == "matrices":
        q, where, note = _read_matrices(path, suffix, name, o)
    elif o.form == "euler":
        q, where, note = _read_euler(path, suffix, name, o)
    else:
        from routesearch.io.ebsd_files import read_ebsd

        if suffix not in EBSD_SUFFIXES:
            raise RouteFileError(f"{name}: an EBSD map is {' or '.join(EBSD_SUFFIXES)}")
        ebsd = read_ebsd(path, select=o.select)
        q, where, note, symmetry = ebsd.quaternions, ebsd.where, ebsd.note, ebsd.point_group
    if o.passive and o.form in ("quaternions", "matrices"):
        q = q * np.array([1.0, -1.0, -1.0, -1.0])  # world -> body given: its inverse is active
        note = "; ".join(x for x in (note, "passive rotations inverted to active") if x)
    passive = o.passive_data or o.form == "ebsd"
    return OrientationRows(q, tuple(where), spelled(note), symmetry, passive, told=note)


def read_orientation_rows(path: str | os.PathLike, **options) -> OrientationRows:
    """Read orientations from a file into active unit quaternions ``(w, x, y, z)``.

    ``options`` are the fields of :class:`~routesearch.io.read_options.ReadOptions` (``form``,
    ``seq``, ``degrees``, ``scalar_first``, ``scalar_last``, ``normalize``, ``passive``,
    ``select``).

    Raises
    ------
    RouteFileError
        Unreadable or malformed file (one line naming the file, the row and what is accepted),
        off-unit without ``normalize``, or two rows that are the same orientation.
    InvalidInputError
        Options that contradict each other.
    """
    o = ReadOptions(**options)
    name = repr(os.fspath(path))
    suffix = os.path.splitext(os.fspath(path))[1].lower()
    rows = _read(path, name, suffix, o)
    q = rows.quaternions
    if len(q) == 0:
        raise RouteFileError(f"{name} holds no orientations")
    if len(q) > MAX_ORIENTATIONS:
        raise RouteFileError(
            f"{name} holds {len(q):,} orientations; at most {MAX_ORIENTATIONS:,}"
            + (
                f" (keep fewer with {mention('select', 'every:K')} or "
                f"{mention('select', 'random:N:SEED')})"
                if o.form == "ebsd"
                else ""
            )
        )
    if not np.all(np.isfinite(q)):
        k = int(np.argwhere(~np.isfinite(q))[0, 0])
        raise RouteFileError(f"{name} {rows.where[k]}: not a finite number")
    dup = find_duplicate_orientations(q)
    if dup is not None:
        i, j, arc = dup
        raise RouteFileError(
            f"{name}: {rows.where[i]} and {rows.where[j]} are the same orientation (arc "
            f"{arc:.2g} rad, q and -q count as one, tolerance {DUPLICATE_ARC_TOL:g}); give each "
            "orientation once"
        )
    return rows


def read_orientation_file(
    path: str | os.PathLike, *, name: str | None = None, **options
) -> OrientationFile:
    """The orientations of a file as a set, with what the file states (see the module docstring).

    Raises
    ------
    RouteFileError
        See :func:`read_orientation_rows`; also fewer than two orientations.
    """
    rows = read_orientation_rows(path, **options)
    base = os.path.basename(os.fspath(path))
    if len(rows.quaternions) < MIN_ROUTE:
        raise RouteFileError(f"{base}: fewer than two orientations; a route needs two or more")
    form = options.get("form", "quaternions")
    told = f"{base} ({form})" + (f"; {rows.told}" if rows.told else "")
    stem = os.path.splitext(base)[0]
    oset = OrientationSet(name or stem, canonical_sign(rows.quaternions), spelled(told))
    return OrientationFile(oset, rows, told)


def load_orientation_set(
    path: str | os.PathLike, *, name: str | None = None, **options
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
    return read_orientation_file(path, name=name, **options).orientations
