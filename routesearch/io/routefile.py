"""The route file: the versioned JSON interface other tools consume.

Schema ``routesearch.route/1`` (JSON Schema: ``routesearch/io/schemas/route-1.schema.json``)::

    {
      "schema": "routesearch.route/1",
      "polytope": "24-cell",            # or null for a custom quaternion set
      "grid": "hopf:1",                 # optional: the built-in grid of a grid's route
      "metric": "paper",                # "quotient" | "paper"
      "closed": false,                  # true: a closing step back to the first node
      "labels": [1, 12, 11, ...],       # 1-based, in route order
      "quaternions": [[w, x, y, z], ...],   # scalar-first, the representatives in route order
      "times": null,                    # optional node times (s), strictly increasing
      "steps": [{"from": 1, "to": 12, "angle": 1.0472, "symbol": "π/3",
                 "rotation_angle": 2.0944}, ...],
      "length": 11.5192, "length_symbol": "11π/3",
      "lower_bound": 11.5192, "gap": 0.0,
      "status": "OPTIMAL",              # "OPTIMAL" | "FEASIBLE" | "GIVEN" (not solved here)
      "proof": "...", "solve_time_s": 0.01,
      "constraints": {"start": 1, "end": null},
      "motion": {"signs": "as_given",   # "aligned" for the quotient metric
                 "quaternions": [[w, x, y, z], ...]},
      "generator": "routesearch 0.1.0"
    }

``motion`` records the quaternions a motion along the route uses (optional when reading; always
written): for the quotient metric the representatives sign-aligned along the route (each step
the short rotation, q_k · q_(k+1) >= 0), for the paper metric the representatives as given.

Angles are radians: ``angle`` under the file's metric, ``rotation_angle`` the SO(3) angle of the
step's relative rotation. :func:`load_route` validates a file against the schema and then checks
the numbers (finite, unit norm within :data:`UNIT_TOL`, consistent lengths, distinct
orientations, increasing times); :func:`validate_route` independently re-derives the route from
the polytope's own vertices.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass
from functools import lru_cache
from importlib import resources
from pathlib import Path

import numpy as np

from routesearch.core.orientations import OrientationSet
from routesearch.core.point_groups import equivalent_pair, smallest_misorientation
from routesearch.core.quaternions import UNIT_TOL
from routesearch.errors import RouteFileError
from routesearch.io.bounded_read import load_json_text, read_text
from routesearch.io.outputs import atomic_output
from routesearch.io.route_fields import (
    builtin_set,
    check_builtin,
    check_labels,
    check_quaternion_rows,
    check_times,
    grid_of,
    schema_message,
)
from routesearch.io.route_symmetry import (
    check_symmetric_motion,
    conjugated,
    membership,
    symmetric_motion,
)
from routesearch.motion.signs import motion_quaternions
from routesearch.results import Result
from routesearch.search.route import SCHEMA, Route, route_from_labels, step_angles

__all__ = [
    "SCHEMA",
    "UNIT_TOL",
    "Route",
    "RouteCheck",
    "builtin_set",
    "check_stated_length",
    "load_route",
    "motion_record",
    "read_route_file",
    "route_from_labels",
    "route_schema",
    "save_route",
    "validate_route",
]

#: Route files larger than this are refused before parsing (a 120-cell route is ~100 kB).
MAX_FILE_BYTES = 64 * 1024 * 1024


@lru_cache(maxsize=1)
def route_schema() -> dict:
    """The JSON Schema of route files, as a dict."""
    text = (
        resources.files("routesearch.io").joinpath("schemas/route-1.schema.json").read_text("utf-8")
    )
    return json.loads(text)


def motion_record(route: Route) -> dict:
    """The file's ``motion`` field: which signs the motion uses, and those quaternions.

    Examples
    --------
    >>> r = route_from_labels([1, 2, 9], "24-cell", "quotient")
    >>> rec = motion_record(r)
    >>> rec["signs"], rec["quaternions"][2] == [-x for x in r.to_dict()["quaternions"][2]]
    ('aligned', True)
    """
    rec = _active_motion(route)
    if route.convention == "passive":
        rec["quaternions"] = conjugated(rec["quaternions"]).tolist()
    return rec


def _active_motion(route: Route) -> dict:
    if route.symmetry is not None:
        return symmetric_motion(route)
    shortest = route.metric == "quotient"
    q = motion_quaternions(route.quaternions, shortest=shortest)
    return {
        "signs": "aligned" if shortest else "as_given",
        "quaternions": [[float(c) + 0.0 for c in row] for row in q],
    }


def save_route(route: Route, path: str | os.PathLike, *, force: bool = False) -> Path:
    """Write ``route`` as JSON (atomically; an existing file only with ``force``).

    Examples
    --------
    >>> import tempfile, pathlib
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "r.json"
    >>> r = route_from_labels([1, 12, 11, 3, 8, 10, 2, 7, 9, 6, 5, 4], "24-cell", "paper")
    >>> save_route(r, path).name
    'r.json'
    >>> load_route(path).labels == r.labels
    True
    >>> save_route(r, path)  # never replaced without force
    Traceback (most recent call last):
    ...
    routesearch.errors.OutputExistsError: ...
    """
    data = route.to_dict()
    data["motion"] = motion_record(route)
    with atomic_output(path, force=force) as fh:
        json.dump(data, fh, indent=2, ensure_ascii=False)
        fh.write("\n")
    return Path(path)


def load_route(path: str | os.PathLike) -> Route:
    """Read and validate a route file of schema :data:`SCHEMA` (example: :func:`save_route`).

    Raises
    ------
    RouteFileError
        Unreadable (not a regular file, too large), not JSON, nested too deep, numbers too long,
        not following the schema, numerically invalid, or a stated length the quaternions
        contradict; the message names the problem.
    """
    route, data = read_route_file(path)
    check_stated_length(route, data, name=str(path))
    return route


def read_route_file(path: str | os.PathLike) -> tuple[Route, dict]:
    """The :class:`Route` of a file and the file's decoded object (its claims, for validate).

    Only the structure is checked here (what :func:`load_route` checks except the stated
    length); :func:`routesearch.io.route_claims.check_claims` checks the claims.
    """
    text = read_text(path, what="route file", max_bytes=MAX_FILE_BYTES)
    data = load_json_text(text, what=f"route file {str(path)!r}")
    return route_from_dict(data, name=str(path)), data


def check_stated_length(route: Route, data: dict, *, name: str) -> None:
    """Refuse a file whose stated length the quaternions contradict (beyond 1e-6 rad)."""
    if abs(route.length - float(data["length"])) > 1e-6:
        raise RouteFileError(
            f"{name}: stated length {data['length']!r} but the quaternions give {route.length:.9f}"
        )


def route_from_json(text: str, *, name: str = "route") -> Route:
    """Parse and validate the JSON text of a route file (see :func:`load_route`)."""
    data = load_json_text(text, what=name)
    route = route_from_dict(data, name=name)
    check_stated_length(route, data, name=name)
    return route


def route_from_dict(data, *, name: str = "route") -> Route:
    """Validate a decoded route-file object's structure and build the :class:`Route`."""
    import jsonschema

    if not isinstance(data, dict):
        raise RouteFileError(f"{name}: expected a JSON object of schema {SCHEMA}")
    if data.get("schema") != SCHEMA:
        raise RouteFileError(
            f"{name}: schema is {str(data.get('schema'))[:40]!r}; this version reads {SCHEMA!r}"
        )
    try:
        jsonschema.validate(data, route_schema())
    except jsonschema.ValidationError as exc:
        where = "/".join(str(x) for x in exc.absolute_path) or "(top level)"
        raise RouteFileError(f"{name}: field {where}: {schema_message(exc)}") from None
    labels = [int(x) for x in data["labels"]]
    check_labels(labels, name)
    passive = data.get("convention") == "passive"
    q = np.asarray(data["quaternions"], dtype=np.float64)
    q = conjugated(q) if passive else q
    if len(labels) != len(q):
        raise RouteFileError(
            f"{name}: {len(labels)} labels but {len(q)} quaternions; one quaternion per label"
        )
    q = check_quaternion_rows(q, name)
    times = check_times(data.get("times"), len(q), name)
    polytope, grid = data.get("polytope"), grid_of(data, name)
    check_builtin(builtin_set(polytope, grid), labels, q, name)
    cons = data.get("constraints") or {}
    route = Route(
        labels=labels,
        quaternions=q,
        metric=data["metric"],
        closed=bool(data["closed"]),
        polytope=polytope,
        times=times,
        lower_bound=data.get("lower_bound"),
        gap=data.get("gap"),
        status=data.get("status", "GIVEN"),
        proof=data.get("proof"),
        solve_time_s=data.get("solve_time_s"),
        constraints={"start": cons.get("start"), "end": cons.get("end")},
        symmetry=(data.get("symmetry") or {}).get("group"),
        symmetry_side=(data.get("symmetry") or {}).get("side", "body"),
        convention="passive" if passive else "active",
        grid=grid,
    )
    if route.symmetry is not None:
        pair = equivalent_pair(q, route.symmetry, route.symmetry_side)
        if pair is not None:
            raise RouteFileError(
                f"{name}: nodes {pair[0]} and {pair[1]} are one orientation under "
                f"{route.symmetry}; each once"
            )
    if data.get("motion") is not None:
        stated = dict(data["motion"])
        if passive:
            stated["quaternions"] = conjugated(stated["quaternions"])
        _check_motion(stated, route, name)
    return route


def _check_motion(stated: dict, route: Route, name: str) -> None:
    if route.symmetry is not None:
        check_symmetric_motion(stated, route, name)
        return
    want = _active_motion(route)
    if stated["signs"] != want["signs"]:
        raise RouteFileError(
            f"{name}: motion.signs is {stated['signs']!r}, but a {route.metric}-metric route "
            f"moves with {want['signs']!r} quaternions"
        )
    got = np.asarray(stated["quaternions"], dtype=np.float64)
    if got.shape != (len(route.labels), 4) or not np.allclose(
        got, want["quaternions"], rtol=0, atol=1e-9
    ):
        raise RouteFileError(
            f"{name}: motion.quaternions are not the route's quaternions with signs "
            f"{want['signs']!r}; drop the field or correct it"
        )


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
        length = (
            f"recomputed length {format_angle(self.length)}"
            if np.isfinite(self.length)
            else "length not recomputed (labels outside the set)"
        )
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
    route: Route | str | os.PathLike, orientations=None, *, claims: dict | None = None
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
    steps and length (``claims``, the decoded file, when a path is given or passed), the lower
    bound, the gap, the status and its proof, the constraints; an OPTIMAL claim is also tested
    against a route found cheaply. Work is O(n log n) in the size of the set (KD-tree), plus a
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
    from collections import Counter

    from routesearch.core.duplicates import smallest_distance
    from routesearch.core.metrics import LENGTH_TOL
    from routesearch.io.route_claims import check_claims

    path = None
    if not isinstance(route, Route):
        path = os.fspath(route)
        route, claims = read_route_file(route)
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
    got = list(route.labels)
    repeated = sorted(x for x, c in Counter(got).items() if c > 1)
    if repeated:
        problems.append(f"repeats orientation(s): {repeated[:10]}")
    if ref is None:
        q = route.quaternions
        outside: list[int] = []
    else:
        want = set(range(1, len(ref) + 1))
        missing = sorted(want - set(got))
        outside = sorted(set(got) - want)
        if missing:
            problems.append(f"skips {len(missing)} orientation(s): {missing[:10]}")
        if outside:
            problems.append(f"labels outside 1..{len(ref)}: {outside[:10]}")
        q = ref.quaternions[np.clip(np.array(got) - 1, 0, len(ref) - 1)]
        if route.symmetry is None:
            same = np.abs(np.einsum("ij,ij->i", q, route.quaternions))
        else:  # under a symmetry a node may be given as any equivalent of its orientation
            same = membership(q, route.quaternions, route.symmetry, route.symmetry_side)
        if not outside and np.any(same < 1 - 1e-6):
            k = int(np.argmax(same < 1 - 1e-6))
            problems.append(
                f"quaternion {k} is not ± orientation {got[k]} of the reference set"
                + ("" if route.symmetry is None else f" nor an equivalent under {route.symmetry}")
            )
    length = float("nan")
    certificate = None
    if not outside:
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
        visited=len(set(got)),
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
