"""Which columns of a CSV header hold the orientation: quaternion and Euler-angle names.

Names are compared lower-cased, after stripping spaces and a leading ``%`` or ``#``.

Quaternions (scalar-first order returned)
    ``w,x,y,z`` (any order of the four), ``q_w,q_x,q_y,q_z``, ``qw,qx,qy,qz``, ``a,b,c,d``
    (orix's and MTEX's names, scalar first), and ROS message fields: any prefix ending in
    ``orientation.x|y|z|w`` or ``rotation.x|y|z|w`` (``rostopic echo -p`` writes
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

from routesearch.errors import RouteFileError, shown

__all__ = ["EULER_HEADERS", "QUATERNION_HEADERS", "euler_columns", "quaternion_columns", "clean"]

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

_ROS_SUFFIXES = ("orientation.", "rotation.")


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
    for names in QUATERNION_HEADERS:
        cols = _located(header, names, name)
        if cols is not None:
            return cols
    return _ros_columns(header, name)


def euler_columns(header: list[str], axes: int, name: str) -> list[int] | None:
    """Columns of the ``axes`` Euler angles in a cleaned header, or None."""
    for names in EULER_HEADERS:
        cols = _located(header, names[:axes], name)
        if cols is not None and (axes == 3 or names[axes] not in header):
            return cols
    return None
