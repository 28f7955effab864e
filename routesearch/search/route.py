"""A route through an orientation set: labels in order, their quaternions, how it was found.

The data model behind route files (:mod:`routesearch.io.routefile` reads and writes it, schema
``routesearch.route/1``) and behind every solver's result.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from routesearch.core.angles import symbolic_angle
from routesearch.core.metrics import check_metric
from routesearch.core.orientations import OrientationSet, orientation_set
from routesearch.core.polytopes import POLYTOPES

__all__ = ["SCHEMA", "Route", "route_from_labels", "step_angles"]

#: The route-file schema this data model serialises to.
SCHEMA = "routesearch.route/1"


def step_angles(q: np.ndarray, metric: str, closed: bool) -> tuple[np.ndarray, np.ndarray]:
    """Each step's arc under ``metric`` and its SO(3) rotation angle, radians, in route order.

    ``q`` holds the route's quaternions ``(w, x, y, z)`` in order; a closed route includes the
    closing step back to the first.

    Examples
    --------
    >>> arc, rot = step_angles(np.array([[1.0, 0, 0, 0], [0.5, 0.5, 0.5, 0.5]]), "quotient", False)
    >>> round(float(arc[0] / np.pi), 6), round(float(rot[0] / np.pi), 6)
    (0.333333, 0.666667)
    """
    a, b = q, np.roll(q, -1, axis=0)
    if not closed:
        a, b = a[:-1], b[:-1]
    d = np.clip(np.einsum("ij,ij->i", a, b), -1.0, 1.0)
    angle = np.arccos(np.abs(d) if metric == "quotient" else d)
    rotation = 2.0 * np.arccos(np.abs(d))
    return angle, rotation


@dataclass
class Route:
    """A route through orientations, with how it was obtained.

    ``quaternions`` has shape (n, 4), scalar-first, row k the orientation of ``labels[k]``.
    ``steps``, ``length`` and ``length_symbol`` are derived from the quaternions.
    """

    labels: list[int]
    quaternions: np.ndarray
    metric: str = "quotient"
    closed: bool = False
    polytope: str | None = None
    times: np.ndarray | None = None
    lower_bound: float | None = None
    gap: float | None = None
    status: str = "GIVEN"
    proof: str | None = None
    solve_time_s: float | None = None
    constraints: dict = field(default_factory=lambda: {"start": None, "end": None})
    #: The built-in grid the labels index (``"hopf:1"``), for a route of one; None otherwise.
    grid: str | None = None

    @property
    def step_angles(self) -> np.ndarray:
        """Angle of every step under the route's metric (radians), closing step included."""
        return step_angles(self.quaternions, self.metric, self.closed)[0]

    @property
    def step_rotation_angles(self) -> np.ndarray:
        """SO(3) rotation angle of every step (radians)."""
        return step_angles(self.quaternions, self.metric, self.closed)[1]

    @property
    def length(self) -> float:
        return float(self.step_angles.sum())

    def steps(self) -> list[dict]:
        ang, rot = step_angles(self.quaternions, self.metric, self.closed)
        nxt = self.labels[1:] + ([self.labels[0]] if self.closed else [])
        return [
            {
                "from": int(a),
                "to": int(b),
                "angle": float(x),
                "symbol": symbolic_angle(x),
                "rotation_angle": float(r),
            }
            for a, b, x, r in zip(self.labels, nxt, ang, rot, strict=False)
        ]

    def to_dict(self) -> dict:
        """The JSON-ready dict of schema :data:`SCHEMA`."""
        from routesearch import __version__

        length = self.length
        return {
            "schema": SCHEMA,
            "polytope": self.polytope,
            **({"grid": self.grid} if self.grid is not None else {}),
            "metric": self.metric,
            "closed": self.closed,
            "labels": [int(x) for x in self.labels],
            "quaternions": [[float(c) + 0.0 for c in row] for row in self.quaternions],
            "times": None if self.times is None else [float(t) for t in self.times],
            "steps": self.steps(),
            "length": length,
            "length_symbol": symbolic_angle(length, max_denominator=60),
            "lower_bound": self.lower_bound,
            "gap": self.gap,
            "status": self.status,
            "proof": self.proof,
            "solve_time_s": self.solve_time_s,
            "constraints": dict(self.constraints),
            "generator": f"routesearch {__version__}",
        }


def route_from_labels(
    labels,
    source: OrientationSet | str | np.ndarray,
    metric: str = "quotient",
    *,
    closed: bool = False,
    **meta,
) -> Route:
    """Build a :class:`Route` from 1-based labels into an orientation set.

    Examples
    --------
    >>> r = route_from_labels([1, 12, 11, 3, 8, 10, 2, 7, 9, 6, 5, 4], "24-cell", "paper")
    >>> r.step_angles.round(6).tolist() == [round(float(np.pi / 3), 6)] * 11
    True
    """
    check_metric(metric)
    if isinstance(source, str):
        source = orientation_set(source)
    grid = None
    if isinstance(source, OrientationSet):
        polytope = source.name if source.name in POLYTOPES else None
        if polytope is None:
            from routesearch.core.grids import builtin_grid

            grid = builtin_grid(source)
        q = source.quaternions
        idx = [source.index(x) for x in labels]
    else:
        polytope = None
        q = np.asarray(source, dtype=np.float64)
        tmp = OrientationSet("custom set", q, "user")
        idx = [tmp.index(x) for x in labels]
    return Route(
        labels=[i + 1 for i in idx],
        quaternions=q[idx].copy(),
        metric=metric,
        closed=closed,
        polytope=meta.pop("polytope", polytope),
        grid=meta.pop("grid", grid),
        **meta,
    )
