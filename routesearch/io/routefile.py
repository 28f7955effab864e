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
orientations, increasing times); :func:`routesearch.io.route_validation.validate_route`
independently re-derives the route from the set's own orientations.
"""

from __future__ import annotations

import json
import os
from functools import lru_cache
from importlib import resources
from pathlib import Path

import numpy as np

from routesearch.core.duplicates import find_duplicate_orientations
from routesearch.core.orientations import OrientationSet, orientation_set
from routesearch.core.point_groups import equivalent_pair
from routesearch.core.quaternions import UNIT_TOL
from routesearch.errors import RouteFileError
from routesearch.io.bounded_read import load_json_text, read_text
from routesearch.io.outputs import atomic_output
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
#: Largest label accepted in a route file.
MAX_LABEL = 10**9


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


def _check_labels(labels: list[int], name: str) -> None:
    big = next((x for x in labels if x > MAX_LABEL), None)
    if big is not None:
        raise RouteFileError(f"{name}: label {str(big)[:20]} is out of range (1..{MAX_LABEL:,})")
    arr = np.asarray(labels, dtype=np.int64)
    uniq, first, counts = np.unique(arr, return_index=True, return_counts=True)
    if np.any(counts > 1):
        dup = int(uniq[np.argmax(counts > 1)])
        raise RouteFileError(f"{name}: label {dup} appears twice; a route visits each once")


def _check_quaternions(q: np.ndarray, name: str) -> np.ndarray:
    if not np.all(np.isfinite(q)):
        raise RouteFileError(f"{name}: quaternions must be finite numbers")
    with np.errstate(over="ignore", invalid="ignore"):  # huge entries: inf norm, caught below
        norms = np.linalg.norm(q, axis=1)
    bad = np.flatnonzero(np.abs(norms - 1) > UNIT_TOL)
    if bad.size:
        raise RouteFileError(
            f"{name}: quaternion {int(bad[0])} has norm {norms[bad[0]]:.9g}; unit norm "
            f"(within {UNIT_TOL:g}) is required"
        )
    q = q / norms[:, None]
    dup = find_duplicate_orientations(q)
    if dup is not None:
        i, j, _ = dup
        raise RouteFileError(
            f"{name}: nodes {i} and {j} are the same orientation (q and ±q); each once"
        )
    return q


def _check_times(times, n: int, name: str):
    if times is None:
        return None
    times = np.asarray(times, dtype=np.float64)
    if len(times) != n:
        raise RouteFileError(f"{name}: {len(times)} times for {n} nodes; one per node")
    if not np.all(np.isfinite(times)) or np.any(np.diff(times) <= 0):
        raise RouteFileError(f"{name}: times must be finite and strictly increasing")
    return times


def builtin_set(polytope: str | None, grid: str | None) -> OrientationSet | None:
    """The built-in set a route file names (its polytope, else its grid), or None."""
    if polytope is not None:
        return orientation_set(polytope)
    if grid is not None:
        from routesearch.core.grids import grid_set

        return grid_set(grid)
    return None


def _check_builtin(s: OrientationSet | None, labels, q, name: str) -> None:
    """The file's quaternions are ± the orientations of its labels in the set it names."""
    if s is None:
        return
    if max(labels) > len(s):
        raise RouteFileError(f"{name}: label {max(labels)} out of range; {s.name} has 1..{len(s)}")
    same = np.abs(np.einsum("ij,ij->i", s.quaternions[np.array(labels) - 1], q))
    off = np.flatnonzero(same < 1 - 1e-6)
    if off.size:
        k = int(off[0])
        raise RouteFileError(
            f"{name}: quaternion {k} is not ± the {s.name} orientation of label {labels[k]}"
        )


def _grid_of(data: dict, name: str) -> str | None:
    """The file's ``grid`` in its canonical spelling (None if absent); refused if not a grid's
    spec, or given beside a polytope."""
    from routesearch.core.grids import grid_spec
    from routesearch.errors import InvalidInputError

    grid = data.get("grid")
    if grid is None:
        return None
    if data.get("polytope") is not None:
        raise RouteFileError(f"{name}: names both a polytope and a grid; a route has one set")
    try:
        spec = grid_spec(grid)
    except InvalidInputError as exc:
        raise RouteFileError(f"{name}: field grid: {exc.message}") from None
    if spec != grid:
        raise RouteFileError(f"{name}: field grid: {grid!r} is spelled {spec!r} in route files")
    return spec


#: What a bound of the schema accepts, as a reader would say it.
_BOUNDS = {
    "minItems": "at least {} items",
    "maxItems": "at most {} items",
    "minimum": ">= {}",
    "maximum": "<= {}",
    "exclusiveMinimum": "> {}",
    "exclusiveMaximum": "< {}",
    "minLength": "at least {} characters",
    "maxLength": "at most {} characters",
}


def _schema_message(exc) -> str:
    """jsonschema's message, its middle cut when long (the end says what is wrong), and the
    bound that is accepted (``[[0, 1, 0, 0]] is too short; accepted: at least 2 items``)."""
    msg = exc.message if len(exc.message) <= 200 else f"{exc.message[:90]} ... {exc.message[-90:]}"
    bound = _BOUNDS.get(exc.validator)
    return msg if bound is None else f"{msg}; accepted: {bound.format(exc.validator_value)}"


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
        raise RouteFileError(f"{name}: field {where}: {_schema_message(exc)}") from None
    labels = [int(x) for x in data["labels"]]
    _check_labels(labels, name)
    passive = data.get("convention") == "passive"
    q = np.asarray(data["quaternions"], dtype=np.float64)
    q = conjugated(q) if passive else q
    if len(labels) != len(q):
        raise RouteFileError(
            f"{name}: {len(labels)} labels but {len(q)} quaternions; one quaternion per label"
        )
    q = _check_quaternions(q, name)
    times = _check_times(data.get("times"), len(q), name)
    polytope, grid = data.get("polytope"), _grid_of(data, name)
    _check_builtin(builtin_set(polytope, grid), labels, q, name)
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
