"""The relative rotation of every step of a route: its angle and axis, in the body or space frame.

A step from orientation q_i to q_j is the rotation ``conj(q_i) q_j`` about an axis fixed in the
body, or ``q_j conj(q_i)`` about an axis fixed in space; both turn by the same angle, twice the
S^3 arc between the orientations.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from routesearch.core.quaternions import quaternion_conjugate, quaternion_multiply
from routesearch.errors import InvalidInputError, shown
from routesearch.results import Result

__all__ = ["StepRotations", "step_rotations"]


@dataclass
class StepRotations(Result):
    """Rotation of each step of a route.

    Attributes
    ----------
    angle : ndarray, shape (steps,)
        SO(3) rotation angle, radians in [0, π].
    axis : ndarray, shape (steps, 3)
        Unit rotation axes (zero for a step that does not rotate).
    arc : ndarray, shape (steps,)
        S^3 arc ``arccos(q_i·q_j)`` on the given representatives.
    axis_angles_deg : ndarray, shape (steps, 3)
        Angle of each axis with the global x, y and z axes, degrees.
    """

    angle: np.ndarray
    axis: np.ndarray
    arc: np.ndarray
    axis_angles_deg: np.ndarray

    def summary(self) -> str:
        """One line per step: rotation angle (degrees) and axis."""
        return "\n".join(
            f"step {k + 1}: {np.degrees(a):.4f}° about ({x:+.6f}, {y:+.6f}, {z:+.6f})"
            for k, (a, (x, y, z)) in enumerate(zip(self.angle, self.axis, strict=True))
        )

    def rows(self) -> list[dict]:
        """One row per step."""
        return [
            {
                "step": k + 1,
                "rotation_angle": float(a),
                "arc": float(c),
                "axis_x": x,
                "axis_y": y,
                "axis_z": z,
            }
            for k, (a, c, (x, y, z)) in enumerate(
                zip(self.angle, self.arc, self.axis.tolist(), strict=True)
            )
        ]


def step_rotations(
    quaternions: ArrayLike, route: Sequence[int], *, frame: str = "body"
) -> StepRotations:
    """Rotation angle and axis of every step of a route.

    Parameters
    ----------
    quaternions : array_like, shape (n, 4)
        Unit quaternions ``(w, x, y, z)`` of labels 1..n.
    route : sequence of int
        1-based labels in visiting order.
    frame : {"body", "space"}
        ``body``: the relative rotation ``conj(q_i) q_j`` (about axes fixed in the body);
        ``space``: ``q_j conj(q_i)`` (about axes fixed in space). Both have the same angle.

    Returns
    -------
    StepRotations

    Examples
    --------
    >>> q = np.array([[1, 0, 0, 0], [0.5, 0.5, 0.5, 0.5]])
    >>> r = step_rotations(q, [1, 2])
    >>> round(float(np.degrees(r.angle[0])), 6), r.axis[0].round(6).tolist()
    (120.0, [0.57735, 0.57735, 0.57735])
    """
    q = np.asarray(quaternions, dtype=np.float64)
    idx = np.asarray(route, dtype=np.int64) - 1
    a, b = q[idx[:-1]], q[idx[1:]]
    if frame == "body":
        rel = quaternion_multiply(quaternion_conjugate(a), b)
    elif frame == "space":
        rel = quaternion_multiply(b, quaternion_conjugate(a))
    else:
        raise InvalidInputError(f"must be 'body' or 'space', got {shown(frame)}", param="frame")
    # q and -q are the same rotation: take w >= 0 so the angle lies in [0, π].
    rel = rel * np.where(rel[:, :1] < 0, -1.0, 1.0)
    angle = 2.0 * np.arccos(np.clip(rel[:, 0], -1.0, 1.0))
    vec = rel[:, 1:]
    norm = np.linalg.norm(vec, axis=1)
    axis = np.divide(vec, norm[:, None], out=np.zeros_like(vec), where=norm[:, None] > 1e-12)
    arc = np.arccos(np.clip(np.einsum("ij,ij->i", a, b), -1.0, 1.0))
    return StepRotations(angle, axis, arc, np.degrees(np.arccos(np.clip(axis, -1.0, 1.0))))
