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
from functools import lru_cache
from importlib import resources
from pathlib import Path

import numpy as np

from routesearch.core.point_groups import equivalent_pair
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
from routesearch.io.route_symmetry import check_symmetric_motion, conjugated, symmetric_motion
from routesearch.motion.signs import motion_quaternions
from routesearch.search.route import SCHEMA, Route, route_from_labels

__all__ = [
    "SCHEMA",
    "UNIT_TOL",
    "Route",
    "builtin_set",
    "check_stated_length",
    "load_route",
    "motion_record",
    "read_route_file",
    "route_from_labels",
    "route_schema",
    "save_route",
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
