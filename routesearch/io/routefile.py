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

Two forms hold the same fields: JSON (any suffix but ``.npz``), and for big routes (10^5-10^6
nodes) a binary ``.npz`` archive of the same columns (:mod:`routesearch.io.route_binary`).
:func:`save_route` picks the form by the suffix; a file named ``.npz`` must be the binary form,
any other is read as the form its content is. Both pass the same checks
(:mod:`routesearch.io.route_columns`): the schema's small fields by jsonschema, its arrays as
numpy columns, then the same field checks. The work of reading or writing is O(n) in the number
of nodes; nothing n x n is built.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from routesearch.core.angles import symbolic_angles
from routesearch.core.point_groups import equivalent_pair
from routesearch.core.quaternions import UNIT_TOL
from routesearch.errors import RouteFileError, shown
from routesearch.io.bounded_read import load_json_text, read_bytes
from routesearch.io.json_indent import indented
from routesearch.io.outputs import atomic_output
from routesearch.io.route_binary import BINARY_SUFFIX, is_binary, read_binary, write_binary
from routesearch.io.route_columns import (
    COLUMNS,
    RouteRecord,
    columns_from_arrays,
    columns_from_json,
    route_schema,
    skeleton_schema,
)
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
    "record_from_arrays",
    "record_from_json",
    "route_from_labels",
    "route_from_record",
    "route_record",
    "route_schema",
    "save_route",
]

#: Route files larger than this are refused before parsing: a JSON route file takes ~420 bytes
#: a node (a 120-cell route ~100 kB, 10^6 nodes ~420 MB); the binary form ~110 bytes a node.
MAX_FILE_BYTES = 512 * 1024 * 1024
#: The top-level fields a record holds as columns (``motion`` keeps its ``signs``).
_COLUMN_FIELDS = {path[0] for path in COLUMNS.values()} - {"motion"}


def _active_motion(route: Route) -> dict:
    """The motion's signs and quaternions (arrays), active."""
    if route.symmetry is not None:
        return symmetric_motion(route)
    shortest = route.metric == "quotient"
    q = motion_quaternions(route.quaternions, shortest=shortest)
    return {"signs": "aligned" if shortest else "as_given", "quaternions": q + 0.0}


def _file_motion(route: Route) -> dict:
    rec = _active_motion(route)
    if route.convention == "passive":
        rec["quaternions"] = conjugated(rec["quaternions"])
    return rec


def motion_record(route: Route) -> dict:
    """The file's ``motion`` field: which signs the motion uses, and those quaternions.

    Examples
    --------
    >>> r = route_from_labels([1, 2, 9], "24-cell", "quotient")
    >>> rec = motion_record(r)
    >>> rec["signs"], rec["quaternions"][2] == [-x for x in r.to_dict()["quaternions"][2]]
    ('aligned', True)
    """
    rec = _file_motion(route)
    return {k: v.tolist() if isinstance(v, np.ndarray) else v for k, v in rec.items()}


def route_record(route: Route) -> RouteRecord:
    """What a route file of ``route`` holds: its small fields and its columns (arrays).

    Examples
    --------
    >>> rec = route_record(route_from_labels([1, 2, 9], "24-cell", "quotient"))
    >>> rec.column("labels").tolist(), rec.column("steps.to").tolist(), rec.fields["motion"]
    ([1, 2, 9], [2, 9], {'signs': 'aligned'})
    """
    labels = np.asarray(route.labels, dtype=np.int64)
    angle, rotation = route.step_angles, route.step_rotation_angles
    symbols = symbolic_angles(angle)
    sign = np.array([1.0, -1.0, -1.0, -1.0]) if route.convention == "passive" else 1.0
    motion = _file_motion(route)
    columns = {
        "labels": labels,
        "quaternions": np.asarray(route.quaternions, dtype=np.float64) * sign + 0.0,
        "steps.from": labels[: len(angle)],
        "steps.to": np.roll(labels, -1)[: len(angle)],
        "steps.angle": angle,
        "steps.symbol": np.asarray(["" if x is None else x for x in symbols], dtype=np.str_),
        "steps.rotation_angle": rotation,
        "motion.quaternions": motion.pop("quaternions"),
    }
    if route.times is not None:
        columns["times"] = np.asarray(route.times, dtype=np.float64)
    if "equivalents" in motion:
        columns["motion.equivalents"] = motion.pop("equivalents")
    fields = route.to_dict(columns=False)
    fields["motion"] = motion
    return RouteRecord(fields, columns)


def save_route(route: Route, path: str | os.PathLike, *, force: bool = False) -> Path:
    """Write ``route`` (atomically; an existing file only with ``force``): as a binary ``.npz``
    archive when ``path`` ends in ``.npz``, else as JSON.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "r.json"
    >>> r = route_from_labels([1, 12, 11, 3, 8, 10, 2, 7, 9, 6, 5, 4], "24-cell", "paper")
    >>> save_route(r, path).name
    'r.json'
    >>> load_route(path).labels == r.labels
    True
    >>> load_route(save_route(r, path.with_suffix(".npz"))).labels == r.labels
    True
    >>> save_route(r, path)  # never replaced without force
    Traceback (most recent call last):
    ...
    routesearch.errors.OutputExistsError: ...
    """
    if Path(path).suffix.lower() == BINARY_SUFFIX:
        with atomic_output(path, "wb", force=force) as fh:
            write_binary(route_record(route), fh)
        return Path(path)
    data = route.to_dict()
    data["motion"] = motion_record(route)
    with atomic_output(path, force=force) as fh:
        fh.write(indented(data))
        fh.write("\n")
    return Path(path)


def load_route(path: str | os.PathLike) -> Route:
    """Read and validate a route file of schema :data:`SCHEMA` (example: :func:`save_route`).

    Raises
    ------
    RouteFileError
        Unreadable (not a regular file, too large), not JSON nor a binary route file, nested
        too deep, numbers too long, not following the schema, numerically invalid, or a stated
        length the quaternions contradict; the message names the problem.
    """
    route, record = read_route_file(path)
    check_stated_length(route, record, name=str(path))
    return route


def read_route_file(path: str | os.PathLike) -> tuple[Route, RouteRecord]:
    """The :class:`Route` of a file (JSON or binary) and the file's content (its claims).

    Only the structure is checked here (what :func:`load_route` checks except the stated
    length); :func:`routesearch.io.route_claims.check_claims` checks the claims.
    """
    name = str(path)
    data = read_bytes(path, what="route file", max_bytes=MAX_FILE_BYTES)
    if Path(path).suffix.lower() == BINARY_SUFFIX and not is_binary(data):
        raise RouteFileError(
            f"route file {shown(name)} is named {BINARY_SUFFIX} but is not a zip archive; a "
            f"binary route file is the archive save_route writes for a {BINARY_SUFFIX} name"
        )
    if is_binary(data):
        fields, arrays = read_binary(data, name)
        record = record_from_arrays(fields, arrays, name)
    else:
        try:
            text = data.decode("utf-8-sig")
        except UnicodeDecodeError as exc:
            raise RouteFileError(
                f"route file {shown(name)} is not UTF-8 text (byte {exc.start}) nor a binary route "
                f"file ({BINARY_SUFFIX}); save it as UTF-8"
            ) from None
        del data
        record = record_from_json(load_json_text(text, what=f"route file {shown(name)}"), name)
    return route_from_record(record, name=name), record


def check_stated_length(route: Route, record: RouteRecord | dict, *, name: str) -> None:
    """Refuse a file whose stated length the quaternions contradict (beyond 1e-6 rad)."""
    stated = record.fields["length"] if isinstance(record, RouteRecord) else record["length"]
    if abs(route.length - float(stated)) > 1e-6:
        raise RouteFileError(
            f"{name}: stated length {shown(stated)} but the quaternions give {route.length:.9f}"
        )


def route_from_json(text: str, *, name: str = "route") -> Route:
    """Parse and validate the JSON text of a route file (see :func:`load_route`)."""
    record = record_from_json(load_json_text(text, what=name), name)
    route = route_from_record(record, name=name)
    check_stated_length(route, record, name=name)
    return route


def route_from_dict(data, *, name: str = "route") -> Route:
    """Validate a decoded route-file object's structure and build the :class:`Route`."""
    return route_from_record(record_from_json(data, name), name=name)


def _check_skeleton(data: dict, name: str) -> None:
    import jsonschema

    if data.get("schema") != SCHEMA:
        raise RouteFileError(
            f"{name}: schema is {shown(str(data.get('schema'))[:40])}; this version reads "
            f"{shown(SCHEMA)}"
        )
    try:
        jsonschema.validate(data, skeleton_schema())
    except jsonschema.ValidationError as exc:
        where = "/".join(str(x) for x in exc.absolute_path) or "(top level)"
        raise RouteFileError(f"{name}: field {where}: {schema_message(exc)}") from None


def record_from_json(data, name: str) -> RouteRecord:
    """A decoded JSON route file checked against the schema, as a :class:`RouteRecord`."""
    if not isinstance(data, dict):
        raise RouteFileError(f"{name}: expected a JSON object of schema {SCHEMA}")
    _check_skeleton(data, name)
    columns = columns_from_json(data, name)
    fields = {k: v for k, v in data.items() if k not in _COLUMN_FIELDS}
    if isinstance(fields.get("motion"), dict):
        fields["motion"] = {
            k: v for k, v in fields["motion"].items() if k not in ("quaternions", "equivalents")
        }
    return RouteRecord(fields, columns)


def record_from_arrays(fields, arrays: dict[str, np.ndarray], name: str) -> RouteRecord:
    """A binary route file's small fields and arrays checked against the schema."""
    if not isinstance(fields, dict):
        raise RouteFileError(f"{name}: its fields are not a JSON object of schema {SCHEMA}")
    motion = fields.get("motion")
    stated = sorted(_COLUMN_FIELDS & set(fields))
    if isinstance(motion, dict):
        stated += sorted({"quaternions", "equivalents"} & set(motion))
    if stated:
        raise RouteFileError(
            f"{name}: its fields state {shown(stated[0])}, which a binary route file holds as an "
            "array"
        )
    shadow = dict(fields)  # what the skeleton sees: an (unchecked) empty list per column
    for key in arrays:
        path = COLUMNS[key]
        if "*" in path or len(path) == 1:
            shadow[path[0]] = []
        elif isinstance(shadow.get(path[0]), dict):
            shadow[path[0]] = {**shadow[path[0]], path[1]: []}
    _check_skeleton(shadow, name)
    return RouteRecord(dict(fields), columns_from_arrays(arrays, name))


def route_from_record(record: RouteRecord, *, name: str = "route") -> Route:
    """The :class:`Route` of a route file's checked content (its numbers checked here)."""
    data, col = record.fields, record.column
    labels = record.columns["labels"]  # both required: the skeleton has checked they are there
    check_labels(labels, name)
    passive = data.get("convention") == "passive"
    q = record.columns["quaternions"]
    q = conjugated(q) if passive else q
    if len(labels) != len(q):
        raise RouteFileError(
            f"{name}: {len(labels)} labels but {len(q)} quaternions; one quaternion per label"
        )
    q = check_quaternion_rows(q, name)
    times = check_times(col("times"), len(q), name)
    polytope, grid = data.get("polytope"), grid_of(data, name)
    check_builtin(builtin_set(polytope, grid), labels, q, name)
    cons = data.get("constraints") or {}
    route = Route(
        labels=labels.tolist(),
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
    motion = col("motion.quaternions")
    if motion is not None:
        stated = {
            "signs": data["motion"]["signs"],
            "quaternions": conjugated(motion) if passive else motion,
            "equivalents": col("motion.equivalents"),
        }
        _check_motion(stated, route, name)
    return route


def _check_motion(stated: dict, route: Route, name: str) -> None:
    if route.symmetry is not None:
        check_symmetric_motion(stated, route, name)
        return
    want = _active_motion(route)
    if stated["signs"] != want["signs"]:
        raise RouteFileError(
            f"{name}: motion.signs is {shown(stated['signs'])}, but a {route.metric}-metric route "
            f"moves with {shown(want['signs'])} quaternions"
        )
    got = np.asarray(stated["quaternions"], dtype=np.float64)
    if got.shape != (len(route.labels), 4) or not np.allclose(
        got, want["quaternions"], rtol=0, atol=1e-9
    ):
        raise RouteFileError(
            f"{name}: motion.quaternions are not the route's quaternions with signs "
            f"{shown(want['signs'])}; drop the field or correct it"
        )
