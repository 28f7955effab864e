"""A route through an orientation set: labels in order, their quaternions, how it was found.

The data model behind route files (:mod:`routesearch.io.routefile` reads and writes it, schema
``routesearch.route/1``) and behind every solver's result.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from routesearch.core.angles import symbolic_angle, symbolic_angles
from routesearch.core.metrics import check_metric, check_symmetry
from routesearch.core.orientations import OrientationSet, orientation_set
from routesearch.core.point_groups import misorientation_arcs
from routesearch.core.polytopes import POLYTOPES
from routesearch.core.quaternions import ARCCOS_DOT, chord_arcs
from routesearch.core.route_equivalents import route_equivalents

__all__ = ["SCHEMA", "Route", "route_from_labels", "step_angles"]

#: The route-file schema this data model serialises to.
SCHEMA = "routesearch.route/1"


def step_angles(
    q: np.ndarray,
    metric: str,
    closed: bool,
    symmetry: str | None = None,
    symmetry_side: str = "body",
) -> tuple[np.ndarray, np.ndarray]:
    """Each step's arc under ``metric`` and its SO(3) rotation angle, radians, in route order.

    ``q`` holds the route's quaternions ``(w, x, y, z)`` in order; a closed route includes the
    closing step back to the first. Under a ``symmetry`` (a point group,
    :mod:`routesearch.core.point_groups`) each step is the misorientation: the arc to the
    nearest equivalent, and the rotation the body makes is twice that.

    Examples
    --------
    >>> arc, rot = step_angles(np.array([[1.0, 0, 0, 0], [0.5, 0.5, 0.5, 0.5]]), "quotient", False)
    >>> round(float(arc[0] / np.pi), 6), round(float(rot[0] / np.pi), 6)
    (0.333333, 0.666667)
    """
    a, b = q, np.roll(q, -1, axis=0)
    if not closed:
        a, b = a[:-1], b[:-1]
    group = check_symmetry(metric, symmetry, symmetry_side)
    if group is not None:
        arcs = misorientation_arcs(a, b, group, symmetry_side)
        return arcs, 2.0 * arcs
    d = np.clip(np.einsum("ij,ij->i", a, b), -1.0, 1.0)
    angle = np.arccos(np.abs(d) if metric == "quotient" else d)
    rotation = 2.0 * np.arccos(np.abs(d))
    # as the metrics: the chord where arccos is ill-conditioned (|dot| near 1)
    near = np.abs(d) > ARCCOS_DOT
    arc = chord_arcs(a[near], b[near])
    angle[near] = arc if metric == "quotient" else chord_arcs(a[near], b[near], either_sign=False)
    rotation[near] = 2.0 * arc
    return angle, rotation


@dataclass
class Route:
    """A route through orientations, with how it was obtained.

    ``quaternions`` has shape (n, 4), scalar-first, row k the orientation of ``labels[k]``.
    ``steps``, ``length`` and ``length_symbol`` are derived from the quaternions. ``symmetry``
    names the point group under which equivalent orientations are one (None: none beyond
    q ~ -q) and ``symmetry_side`` where it acts (``"body"``: q g, ``"world"``: g q).
    The quaternions are active (body -> world) always; ``convention="passive"`` writes them
    passive (conjugated) in :meth:`to_dict`, as orix and MTEX store orientations.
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
    symmetry: str | None = None
    symmetry_side: str = "body"
    convention: str = "active"

    def _steps(self) -> tuple[np.ndarray, np.ndarray]:
        return step_angles(
            self.quaternions, self.metric, self.closed, self.symmetry, self.symmetry_side
        )

    @property
    def step_angles(self) -> np.ndarray:
        """Angle of every step under the route's metric (radians), closing step included."""
        return self._steps()[0]

    @property
    def step_rotation_angles(self) -> np.ndarray:
        """SO(3) rotation angle of every step (radians)."""
        return self._steps()[1]

    def equivalents(self) -> tuple[np.ndarray, np.ndarray] | None:
        """The equivalents the motion uses under the symmetry (None without one): each node's
        quaternion ``(w, x, y, z)`` (the closing node appended for a closed tour) and its
        group element, chosen in order so that each step is the shortest
        (:func:`~routesearch.core.route_equivalents.route_equivalents`)."""
        group = check_symmetry(self.metric, self.symmetry, self.symmetry_side)
        if group is None:
            return None
        return route_equivalents(self.quaternions, group, self.symmetry_side, closed=self.closed)

    @property
    def length(self) -> float:
        return float(self.step_angles.sum())

    def motion_route(self) -> Route:
        """The route a motion follows: under a symmetry, an open route through the chosen
        equivalents (:meth:`equivalents`; a closed tour's closing node is the start's
        equivalent nearest the last node, appended), sign-aligned, without symmetry; else the
        route itself.

        Examples
        --------
        >>> r = Route([1, 2], np.array([[1.0, 0, 0, 0], [0, 0, 0, 1.0]]), symmetry="2")
        >>> m = r.motion_route()
        >>> m.quaternions.tolist(), m.symmetry, float(m.length)
        ([[1.0, 0.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0]], None, 0.0)
        """
        found = self.equivalents()
        if found is None:
            return self
        q, _ = found
        labels = list(self.labels) + ([self.labels[0]] if self.closed else [])
        times = None if self.closed else self.times
        return Route(labels=labels, quaternions=q, metric="quotient", times=times)

    def steps(self) -> list[dict]:
        ang, rot = self._steps()
        labels = np.asarray(self.labels, dtype=np.int64).tolist()
        nxt = labels[1:] + ([labels[0]] if self.closed else [])
        keys = ("from", "to", "angle", "symbol", "rotation_angle")
        rows = zip(labels, nxt, ang.tolist(), symbolic_angles(ang), rot.tolist(), strict=False)
        return [dict(zip(keys, row, strict=True)) for row in rows]

    def to_dict(self, *, columns: bool = True) -> dict:
        """The JSON-ready dict of schema :data:`SCHEMA` (``columns=False``: without labels,
        quaternions, times and steps, which a binary route file stores as arrays)."""
        from routesearch import __version__

        length = self.length
        rot = self.step_rotation_angles
        sign = np.array([1.0, -1.0, -1.0, -1.0]) if self.convention == "passive" else 1.0
        bulk: dict = {"convention": self.convention}
        if columns:
            bulk = {
                "labels": np.asarray(self.labels, dtype=np.int64).tolist(),
                "quaternions": (np.asarray(self.quaternions) * sign + 0.0).tolist(),
                "convention": self.convention,
                "times": None if self.times is None else np.asarray(self.times, float).tolist(),
                "steps": self.steps(),
            }
        return {
            "schema": SCHEMA,
            "polytope": self.polytope,
            **({"grid": self.grid} if self.grid is not None else {}),
            "metric": self.metric,
            "closed": self.closed,
            **bulk,
            "length": length,
            "length_symbol": symbolic_angle(length, max_denominator=60),
            "total_rotation": float(rot.sum()),
            "lower_bound": self.lower_bound,
            "gap": self.gap,
            "status": self.status,
            "proof": self.proof,
            "solve_time_s": self.solve_time_s,
            "constraints": dict(self.constraints),
            "symmetry": None
            if self.symmetry is None
            else {"group": self.symmetry, "side": self.symmetry_side},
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
