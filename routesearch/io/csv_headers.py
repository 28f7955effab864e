"""Which columns of a CSV header hold the orientation: quaternion and Euler-angle names.

Names are compared lower-cased, after stripping spaces and a leading ``%`` or ``#``.

Quaternions (scalar-first order returned)
    ``w,x,y,z`` (any order of the four), ``q_w,q_x,q_y,q_z``, ``qw,qx,qy,qz``, ``a,b,c,d``
    (orix's and MTEX's names, scalar first), and ROS message fields: any prefix ending in
    ``orientation.x|y|z|w``, ``rotation.x|y|z|w`` or ``quaternion.x|y|z|w``, and a bare
    ``geometry_msgs/Quaternion``'s ``field.x|y|z|w`` (``rostopic echo -p`` writes
    ``field.pose.orientation.x``; ``field.transform.rotation.x`` for transforms). The TUM
    trajectory header ``timestamp tx ty tz qx qy qz qw`` is ``qx,qy,qz,qw``.
Euler angles (in the order of the sequence)
    ``phi1,Phi,phi2`` (Bunge), ``alpha,beta,gamma``, ``euler1,euler2,euler3``, ``e1,e2,e3``,
    ``angle1,angle2,angle3``; other columns are ignored.

Examples
--------
>>> quaternion_columns(["%time", "field.pose.orientation.x", "field.pose.orientation.y",
...                     "field.pose.orientation.z", "field.pose.orientation.w"], "f")
[4, 1, 2, 3]
>>> euler_columns(["x", "y", "phi1", "phi", "phi2", "ci"], 3, "f")
[2, 3, 4]
"""

from __future__ import annotations

from routesearch.errors import RouteFileError, mention, shown

__all__ = [
    "EULER_HEADERS",
    "IMPLIED_CONVENTION",
    "QUATERNION_HEADERS",
    "clean",
    "check_bunge_sequence",
    "check_implied",
    "euler_columns",
    "matrix_columns",
    "quaternion_columns",
    "quaternion_header",
]

#: Quaternion header names, each tuple scalar first (w, x, y, z).
QUATERNION_HEADERS: tuple[tuple[str, str, str, str], ...] = (
    ("w", "x", "y", "z"),
    ("q_w", "q_x", "q_y", "q_z"),
    ("qw", "qx", "qy", "qz"),
    ("a", "b", "c", "d"),
)

#: Euler-angle header names, in the order of the sequence's axes.
EULER_HEADERS: tuple[tuple[str, str, str], ...] = (
    ("phi1", "phi", "phi2"),
    ("alpha", "beta", "gamma"),
    ("euler1", "euler2", "euler3"),
    ("e1", "e2", "e3"),
    ("angle1", "angle2", "angle3"),
)

#: ROS fields holding a quaternion: a pose's orientation, a transform's rotation, a
#: QuaternionStamped's quaternion, and the members of a bare geometry_msgs/Quaternion.
_ROS_SUFFIXES = ("orientation.", "rotation.", "quaternion.", "field.")
_MATRIX_HEADER = tuple(f"r{i}{j}" for i in (1, 2, 3) for j in (1, 2, 3))

#: The convention quaternion header names imply (see :func:`quaternion_header`).
IMPLIED_CONVENTION: dict[tuple[str, ...], str] = {("a", "b", "c", "d"): "passive"}
#: The columns besides qx..qw that make a header TUM's.
_TUM_POSE = ("timestamp", "tx", "ty", "tz")


def clean(name: str) -> str:
    """A header cell as compared: lower-cased, stripped of spaces and a leading ``%``/``#``."""
    return name.strip().lstrip("%#").strip().lower()


def _located(header: list[str], wanted: tuple[str, ...], name: str) -> list[int] | None:
    if not all(c in header for c in wanted):
        return None
    twice = [c for c in wanted if header.count(c) > 1]
    if twice:
        raise RouteFileError(
            f"{name}: header {shown(','.join(header)[:60])} names the column {shown(twice[0])} "
            "more than once; each column may be named once"
        )
    return [header.index(c) for c in wanted]


def _ros_columns(header: list[str], name: str) -> list[int] | None:
    """Columns ``<prefix>orientation.w|x|y|z`` of one message field, scalar first."""
    prefixes = sorted(
        {
            h[:-1]
            for h in header
            if any(h == s + "x" or h.endswith("." + s + "x") for s in _ROS_SUFFIXES)
        }
    )
    found = [
        cols
        for p in prefixes
        if (cols := _located(header, (p + "w", p + "x", p + "y", p + "z"), name)) is not None
    ]
    if len(found) > 1:
        raise RouteFileError(
            f"{name}: header holds {len(found)} orientation fields "
            f"({', '.join(p.rstrip('.') for p in prefixes)[:80]}); keep the one to route in a "
            "file of its own"
        )
    return found[0] if found else None


def quaternion_columns(header: list[str], name: str) -> list[int] | None:
    """Columns of w, x, y, z in a cleaned header (see the module docstring), or None."""
    return quaternion_header(header, name)[0]


def quaternion_header(header: list[str], name: str) -> tuple[list[int] | None, str | None]:
    """The columns of w, x, y, z in a cleaned header, and the convention its names imply.

    ``"passive"`` for orix's and MTEX's ``a,b,c,d`` (their orientations map sample to crystal
    coordinates), ``"active"`` for ROS message fields and TUM's ``qx..qw`` (the pose of a frame
    in its parent, by their specifications), None for names that imply none.

    Examples
    --------
    >>> quaternion_header(["a", "b", "c", "d"], "f"), quaternion_header(["w", "x", "y", "z"], "f")
    (([0, 1, 2, 3], 'passive'), ([0, 1, 2, 3], None))
    """
    for names in QUATERNION_HEADERS:
        cols = _located(header, names, name)
        if cols is not None:
            tum = names[0] == "qw" and all(c in header for c in _TUM_POSE)
            return cols, "active" if tum else IMPLIED_CONVENTION.get(names)
    cols = _ros_columns(header, name)
    return cols, None if cols is None else "active"


def check_implied(convention: str | None, passive: bool, name: str, names: str) -> None:
    """Refuse a convention declared (``passive``) that the column ``names`` contradict, and a
    passive convention the names imply but the reader left unsaid."""
    if convention == "passive" and not passive:
        raise RouteFileError(
            f"{name}: columns {names} are orix's and MTEX's names, whose orientations are passive "
            f"(sample to crystal coordinates); pass {mention('passive')}, or name the columns "
            "w,x,y,z if these quaternions are active"
        )
    if convention == "active" and passive:
        raise RouteFileError(
            f"{name}: {names} hold active rotations by their specification (the pose of the "
            f"frame in its parent); drop {mention('passive')}"
        )


def check_bunge_sequence(header: list[str] | None, cols: list[int] | None, seq: str, name: str):
    """Refuse Euler columns named phi1, Phi, phi2 (Bunge's: intrinsic ZXZ) read in another
    sequence ``seq``, and alpha, beta, gamma (Matthies' ZYZ, as MTEX exports them) read as
    Bunge's (``seq="bunge"``): either way they would be other rotations."""
    named = [header[c] for c in cols] if header and cols else []
    bunge = seq.strip().lower() == "bunge"
    if named == list(EULER_HEADERS[0]) and not (bunge or seq.strip() == "ZXZ"):
        raise RouteFileError(
            f"{name}: columns phi1, Phi, phi2 are Bunge's Euler angles (intrinsic ZXZ, passive, "
            f"degrees); read them with {mention('seq', 'bunge')}, not as {seq}"
        )
    if named == list(EULER_HEADERS[1]) and bunge:
        raise RouteFileError(
            f"{name}: columns alpha, beta, gamma are Matthies' Euler angles (ZYZ) as MTEX names "
            f"them, not Bunge's (ZXZ); read them with {mention('seq', 'ZYZ')} and "
            f"{mention('degrees')} (and {mention('passive')} for MTEX's), or name Bunge's "
            "columns phi1, Phi, phi2"
        )


def matrix_columns(header: list[str]) -> list[int] | None:
    """Columns of R11, R12, ..., R33 (row-major) in a cleaned header, or None."""
    if all(c in header for c in _MATRIX_HEADER):
        return [header.index(c) for c in _MATRIX_HEADER]
    return None


def euler_columns(header: list[str], axes: int, name: str) -> list[int] | None:
    """Columns of the ``axes`` Euler angles in a cleaned header, or None."""
    for names in EULER_HEADERS:
        cols = _located(header, names[:axes], name)
        if cols is not None and (axes == 3 or names[axes] not in header):
            return cols
    return None
