"""Independent checks of a route: each orientation once, lengths recomputed, claims, symmetry.

:func:`validate_route` re-derives a route from its reference set (the polytope's own vertices,
or the set given) rather than trusting the file's quaternions; under a symmetry it checks that
each node is an equivalent of its reference orientation and recomputes every step as the
misorientation.
"""

from __future__ import annotations

import os
from dataclasses import dataclass

import numpy as np

from routesearch.core.orientations import OrientationSet
from routesearch.core.point_groups import smallest_misorientation
from routesearch.io.route_columns import RouteRecord
from routesearch.io.route_fields import builtin_set
from routesearch.io.route_symmetry import membership
from routesearch.io.routefile import read_route_file, record_from_json
from routesearch.results import Result
from routesearch.search.route import Route, step_angles

__all__ = ["RouteCheck", "validate_route"]


@dataclass
class RouteCheck(Result):
    """The outcome of :func:`validate_route`: an independent check of a route.

    Attributes
    ----------
    ok : bool
        No problem found.
    problems : list of str
        What is wrong, one sentence each.
    length : float
        The length recomputed from the reference set (radians, S³ arcs under ``metric``; NaN
        when labels fall outside the set).
    orientations : int or None
        Size of the reference set (None: a custom-set route checked against itself).
    visited : int
        Distinct labels on the route.
    coverage_checked : bool
        Whether "every orientation exactly once" was checked against a reference set.
    minimum_step_certificate : bool or None
        Every step has the smallest distance between two orientations of the set, so no route
        is shorter (None when unchecked or the route has problems).
    polytope, metric, claimed_status : str or None
        From the route file.
    grid : str or None
        The built-in grid the route file names (its coverage is checked against it).
    reference : str or None
        Name of the reference set given for a custom-set route.
    path : str or None
        The route file checked, when a path was given.
    """

    ok: bool
    problems: list[str]
    length: float
    orientations: int | None
    visited: int
    coverage_checked: bool
    minimum_step_certificate: bool | None
    polytope: str | None = None
    metric: str = "quotient"
    symmetry: str | None = None
    claimed_status: str | None = None
    reference: str | None = None
    path: str | None = None
    grid: str | None = None

    def summary(self) -> str:
        """The text ``routesearch validate`` prints."""
        from routesearch.core.angles import format_angle

        state = "valid" if self.ok else "INVALID"
        if self.polytope is not None or self.grid is not None:
            name = self.polytope or self.grid
        else:
            name = f"custom-set ({self.reference})" if self.reference else "custom-set"
        of = f"of {self.orientations} " if self.orientations is not None else ""
        if not np.isfinite(self.length):
            length = "length not recomputed (labels outside the set)"
        elif self.metric == "quotient":  # an S³ arc is half the rotation the body makes
            from routesearch.search.solve.result import rotation_text

            length = (
                f"recomputed total rotation {rotation_text(2 * self.length)}, length (S³ arc) "
                f"{format_angle(self.length)}"
            )
        else:  # the paper's metric measures arcs between chosen signs, not rotations
            length = f"recomputed length {format_angle(self.length)}"
        lines = [
            f"{self.path or 'route'}: {state} {name} route, metric {self.metric}, "
            + (f"symmetry {self.symmetry}, " if self.symmetry else "")
            + f"{self.visited} {of}orientations, {length}"
        ]
        lines += [f"  problem: {p}" for p in self.problems]
        if not self.coverage_checked:
            lines.append(
                "  coverage not checked: the file names no polytope or grid; give the set with "
                "--quaternions FILE (or --matrices, --euler, --grid SPEC)"
            )
        if self.minimum_step_certificate:
            lines.append(
                "  optimal: every step has the minimum distance between two orientations "
                "(certificate checked independently)"
            )
        elif self.ok:
            lines.append(
                f"  claimed status {self.claimed_status}; optimality not independently checked here"
            )
        return "\n".join(lines)


def validate_route(
    route: Route | str | os.PathLike,
    orientations=None,
    *,
    claims: RouteRecord | dict | None = None,
) -> RouteCheck:
    """Independent check of a route: each orientation once, length recomputed, certificate.

    The reference set is ``orientations`` (an :class:`OrientationSet` or an (n, 4) array of
    unit quaternions ``(w, x, y, z)``, labels 1..n) if given, else the route's polytope,
    recomputed from :func:`routesearch.polytope_vertices` through its labels, or its grid,
    regenerated from its spec (:func:`routesearch.core.grids.grid_set`); not from the file's
    own quaternions. A route of a custom set (no polytope or grid) without ``orientations``
    can only be checked against itself: its orientations must be distinct and its length must
    match its quaternions; ``coverage_checked`` is then false.

    Every claim is checked too (:func:`routesearch.io.route_claims.check_claims`): the stated
    steps and length (``claims``: the file's content, read when a path is given, or a decoded
    JSON route file), the lower bound, the gap, the status and its proof, the constraints; an
    OPTIMAL claim is also tested against a route found cheaply. Work and memory are O(n log n)
    in the size of the set (numpy over the labels, KD-trees for the smallest step), plus a
    dense matrix for the cheap route on sets of at most 2,000.

    Returns
    -------
    RouteCheck
        ``ok``, the ``problems``, the recomputed ``length`` and the certificate; it prints
        itself (``summary()``, what ``routesearch validate`` shows) and serialises
        (``to_dict()``, what ``--json`` shows).

    Examples
    --------
    >>> from routesearch.search.route import route_from_labels
    >>> r = route_from_labels([1, 12, 11, 3, 8, 10, 2, 7, 9, 6, 5, 4], "24-cell", "paper")
    >>> v = validate_route(r)
    >>> v.ok, v.minimum_step_certificate
    (True, True)
    >>> v.summary().startswith("route: valid 24-cell route, metric paper, 12 of 12 orientations")
    True
    """
    from routesearch.core.duplicates import smallest_distance
    from routesearch.core.metrics import LENGTH_TOL
    from routesearch.io.route_claims import check_claims

    path = None
    if not isinstance(route, Route):
        path = os.fspath(route)
        route, claims = read_route_file(route)
    elif isinstance(claims, dict):
        claims = record_from_json(claims, "claims")
    ref: OrientationSet | None
    if orientations is not None:
        ref = (
            orientations
            if isinstance(orientations, OrientationSet)
            else OrientationSet("custom set", np.asarray(orientations, dtype=np.float64), "user")
        )
    else:
        ref = builtin_set(route.polytope, route.grid)
    problems: list[str] = []
    got = np.asarray(route.labels, dtype=np.int64)
    distinct, counts = np.unique(got, return_counts=True)
    if np.any(counts > 1):
        problems.append(f"repeats orientation(s): {distinct[counts > 1][:10].tolist()}")
    outside = np.zeros(0, dtype=np.int64)
    if ref is None:
        q = route.quaternions
    else:
        inside = (distinct >= 1) & (distinct <= len(ref))
        seen = np.zeros(len(ref), dtype=bool)
        seen[distinct[inside] - 1] = True
        missing = np.flatnonzero(~seen) + 1
        outside = distinct[~inside]
        if len(missing):
            problems.append(f"skips {len(missing)} orientation(s): {missing[:10].tolist()}")
        if len(outside):
            problems.append(f"labels outside 1..{len(ref)}: {outside[:10].tolist()}")
        q = ref.quaternions[np.clip(got - 1, 0, len(ref) - 1)]
        if route.symmetry is None:
            same = np.abs(np.einsum("ij,ij->i", q, route.quaternions))
        else:  # under a symmetry a node may be given as any equivalent of its orientation
            same = membership(q, route.quaternions, route.symmetry, route.symmetry_side)
        if not len(outside) and np.any(same < 1 - 1e-6):
            k = int(np.argmax(same < 1 - 1e-6))
            problems.append(
                f"quaternion {k} is not ± orientation {int(got[k])} of the reference set"
                + ("" if route.symmetry is None else f" nor an equivalent under {route.symmetry}")
            )
    length = float("nan")
    certificate = None
    if not len(outside):
        # the paper metric depends on the signs: the file must use the set's representatives
        signs = np.einsum("ij,ij->i", q, route.quaternions)
        if route.metric == "paper" and ref is not None and np.any(signs < 0):
            problems.append("quaternions are not the set's representatives (paper metric)")
        steps = step_angles(q, route.metric, route.closed, route.symmetry, route.symmetry_side)[0]
        length = float(steps.sum())
        if abs(length - route.length) > LENGTH_TOL:
            problems.append(f"stated length {route.length:.12f} != recomputed {length:.12f}")
        if not problems:
            problems += check_claims(route, claims, steps, None if ref is None else ref.quaternions)
        if ref is not None:
            smallest = (
                smallest_distance(ref.quaternions, route.metric)
                if route.symmetry is None
                else smallest_misorientation(ref.quaternions, route.symmetry, route.symmetry_side)
            )
            certificate = bool(np.all(steps <= smallest + LENGTH_TOL / max(1, len(steps))))
    return RouteCheck(
        ok=not problems,
        problems=problems,
        length=length,
        orientations=None if ref is None else len(ref),
        visited=len(distinct),
        coverage_checked=ref is not None,
        minimum_step_certificate=certificate if not problems else None,
        polytope=route.polytope,
        metric=route.metric,
        symmetry=route.symmetry,
        claimed_status=route.status,
        reference=None if ref is None or orientations is None else ref.name,
        path=path,
        grid=route.grid,
    )
