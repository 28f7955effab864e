"""The symmetry and convention fields of route files: what they record and how they are checked.

``symmetry: {"group": "432", "side": "body"}``
    The proper point group under which equivalent orientations are one, and where it acts
    (:mod:`routesearch.core.point_groups`); every step's ``angle`` is then the misorientation.
``motion.equivalents``
    For each node of the motion (the closing node of a closed tour included), the group element
    of the equivalent it passes: ``motion.quaternions[k]`` is ± ``q_k g`` (``g q_k`` on the world
    side) with ``g`` that element. Checked on reading by membership (each is an equivalent of its
    node) and length (each step is the shortest, the misorientation), not by recomputing the
    choice: a tie between two equally near equivalents may be broken either way.
``convention: "passive"``
    The file's quaternions (nodes and motion) are passive, as orix and MTEX store orientations
    (they map world to body coordinates): each is the conjugate of the active quaternion the
    tool works with. ``"active"`` (the default when absent) is scipy's.

Examples
--------
>>> from routesearch.search.route import Route
>>> import numpy as np
>>> r = Route([1, 2], np.array([[1.0, 0, 0, 0], [0, 0, 0, 1.0]]), symmetry="4")
>>> rec = symmetric_motion(r)
>>> rec["equivalents"].tolist(), rec["quaternions"][1].tolist()
([0, 3], [1.0, 0.0, 0.0, 0.0])
"""

from __future__ import annotations

import numpy as np

from routesearch.core.point_groups import (
    equivalents,
    misorientation_arcs,
    point_group,
)
from routesearch.errors import RouteFileError

__all__ = [
    "CONVENTIONS",
    "MOTION_TOL",
    "check_symmetric_motion",
    "conjugated",
    "membership",
    "symmetric_motion",
]

CONVENTIONS = ("active", "passive")
#: How far a recorded motion quaternion may be from an equivalent of its node, and a recorded
#: step from the misorientation (radians; files store 17 digits).
MOTION_TOL = 1e-9


def conjugated(q) -> np.ndarray:
    """Quaternions ``(w, x, y, z)`` with their vector parts negated: passive <-> active."""
    out = np.array(q, dtype=np.float64, copy=True)
    out[..., 1:] *= -1.0
    return out + 0.0


def symmetric_motion(route) -> dict:
    """The ``motion`` record of a route with a symmetry, as arrays: the equivalents (their
    group elements and quaternions), each step the shortest."""
    found = route.equivalents()
    assert found is not None, "a route with a symmetry"
    q, index = found
    return {
        "signs": "aligned",
        "equivalents": np.asarray(index, dtype=np.int64),
        "quaternions": np.asarray(q, dtype=np.float64) + 0.0,
    }


def membership(nodes: np.ndarray, q: np.ndarray, group: str, side: str) -> np.ndarray:
    """For each row, how close ``q[k]`` is to an equivalent of ``nodes[k]``: the largest
    ``|q_k . (node_k g)|`` over the group (1 for a member)."""
    e = equivalents(nodes, group, side)
    return np.abs(np.einsum("kd,kmd->km", q, e)).max(axis=1)


def check_symmetric_motion(stated: dict, route, name: str) -> None:
    """Refuse a recorded motion that leaves the nodes' equivalents or takes a longer step."""
    group = point_group(route.symmetry)
    side = route.symmetry_side
    got = np.asarray(stated["quaternions"], dtype=np.float64)
    nodes = np.asarray(route.quaternions, dtype=np.float64)
    if route.closed:
        nodes = np.vstack([nodes, nodes[:1]])
    if got.shape != nodes.shape:
        raise RouteFileError(
            f"{name}: motion.quaternions has {len(got)} rows; the route's motion passes "
            f"{len(nodes)} nodes (a closed tour returns to an equivalent of its start)"
        )
    near = membership(nodes, got, group.name, side)
    if np.any(near < 1.0 - MOTION_TOL):
        k = int(np.argmax(near < 1.0 - MOTION_TOL))
        raise RouteFileError(
            f"{name}: motion.quaternions[{k}] is no equivalent under {group.name} of node "
            f"{k} ({route.labels[k % len(route.labels)]}); drop the field or correct it"
        )
    index = stated.get("equivalents")
    if index is not None:
        index = np.asarray(index)
        if len(index) != len(nodes) or np.any((index < 0) | (index >= group.order)):
            raise RouteFileError(
                f"{name}: motion.equivalents must give one element 0..{group.order - 1} of "
                f"{group.name} per node"
            )
        e = equivalents(nodes, group, side)[np.arange(len(nodes)), index.astype(int)]
        if np.any(np.abs(np.einsum("kd,kd->k", e, got)) < 1.0 - MOTION_TOL):
            raise RouteFileError(
                f"{name}: motion.equivalents do not name the equivalents motion.quaternions pass"
            )
    dots = np.einsum("kd,kd->k", got[:-1], got[1:])
    steps = np.arccos(np.clip(np.abs(dots), -1.0, 1.0))
    best = misorientation_arcs(nodes[:-1], nodes[1:], group, side)
    long = (dots < 0) | (steps > best + 1e-7)
    if np.any(long):
        k = int(np.argmax(long))
        raise RouteFileError(
            f"{name}: motion step {k + 1} turns {np.degrees(2 * steps[k]):.6g}° where the "
            f"nearest equivalent is {np.degrees(2 * best[k]):.6g}° away; each step of a "
            "symmetric route's motion is the shortest"
        )
