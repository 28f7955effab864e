"""The fields of a route file, each checked on reading: labels, quaternions, times, the set.

:func:`routesearch.io.routefile.route_from_dict` validates the structure against the JSON Schema
and then each field here, in order; every refusal is one :class:`RouteFileError` line naming the
file and the field.
"""

from __future__ import annotations

import numpy as np

from routesearch.core.duplicates import find_duplicate_orientations
from routesearch.core.orientations import OrientationSet, orientation_set
from routesearch.core.quaternions import UNIT_TOL, row_norms
from routesearch.errors import RouteFileError, shown

__all__ = [
    "BOUNDS",
    "MAX_LABEL",
    "builtin_set",
    "check_builtin",
    "check_labels",
    "check_quaternion_rows",
    "check_times",
    "grid_of",
    "schema_message",
]

#: Largest label accepted in a route file.
MAX_LABEL = 10**9


def check_labels(labels, name: str) -> None:
    """Labels within 1..:data:`MAX_LABEL` (the schema's minimum is checked before), each once."""
    arr = np.asarray(labels, dtype=np.int64)
    if np.any(arr > MAX_LABEL):
        big = int(arr[np.argmax(arr > MAX_LABEL)])
        raise RouteFileError(f"{name}: label {str(big)[:20]} is out of range (1..{MAX_LABEL:,})")
    uniq, counts = np.unique(arr, return_counts=True)
    if np.any(counts > 1):
        dup = int(uniq[np.argmax(counts > 1)])
        raise RouteFileError(f"{name}: label {dup} appears twice; a route visits each once")


def check_quaternion_rows(q: np.ndarray, name: str) -> np.ndarray:
    if not np.all(np.isfinite(q)):
        raise RouteFileError(f"{name}: quaternions must be finite numbers")
    norms = row_norms(q)  # the true norm of huge or tiny entries, for the message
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


def check_times(times, n: int, name: str):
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


def check_builtin(s: OrientationSet | None, labels, q, name: str) -> None:
    """The file's quaternions are ± the orientations of its labels in the set it names."""
    if s is None:
        return
    labels = np.asarray(labels, dtype=np.int64)
    if labels.max() > len(s):
        raise RouteFileError(f"{name}: label {labels.max()} out of range; {s.name} has 1..{len(s)}")
    same = np.abs(np.einsum("ij,ij->i", s.quaternions[labels - 1], q))
    off = np.flatnonzero(same < 1 - 1e-6)
    if off.size:
        k = int(off[0])
        raise RouteFileError(
            f"{name}: quaternion {k} is not ± the {s.name} orientation of label {labels[k]}"
        )


def grid_of(data: dict, name: str) -> str | None:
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
        raise RouteFileError(
            f"{name}: field grid: {shown(grid)} is spelled {shown(spec)} in route files"
        )
    return spec


#: What a bound of the schema accepts, as a reader would say it.
BOUNDS = {
    "minItems": "at least {} items",
    "maxItems": "at most {} items",
    "minimum": ">= {}",
    "maximum": "<= {}",
    "exclusiveMinimum": "> {}",
    "exclusiveMaximum": "< {}",
    "minLength": "at least {} characters",
    "maxLength": "at most {} characters",
}


def schema_message(exc) -> str:
    """jsonschema's message, its middle cut when long (the end says what is wrong), and the
    bound that is accepted (``[[0, 1, 0, 0]] is too short; accepted: at least 2 items``)."""
    msg = exc.message if len(exc.message) <= 200 else f"{exc.message[:90]} ... {exc.message[-90:]}"
    bound = BOUNDS.get(exc.validator)
    return msg if bound is None else f"{msg}; accepted: {bound.format(exc.validator_value)}"
