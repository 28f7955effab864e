"""The bulk columns of a route file (labels, quaternions, times, steps, motion), checked at once.

A route file of 10^5-10^6 nodes is a few long arrays and a few dozen small fields. The JSON
Schema (``schemas/route-1.schema.json``) says what each item of those arrays must be, but a
validator that visits every item (jsonschema) spends seconds per 10^4 nodes. So a file is checked
in two parts that together are the schema:

- its small fields by jsonschema against :func:`skeleton_schema`, the schema with the arrays'
  ``items`` and sizes left out (a few dozen values);
- each array as a numpy column (:data:`COLUMNS`) against the ``items``, ``minItems`` and
  ``maxItems`` read from the same schema (:func:`column_specs`): item types as jsonschema
  defines them (an integer may be written ``3.0``; ``true`` is no number), bounds, row widths.

An item refused here is explained by jsonschema itself (that item alone against its subschema),
so the message is the one a validation of the whole file gives. The binary form
(:mod:`routesearch.io.route_binary`) stores the same columns as arrays and is checked by the same
specs; both forms then build the route through the same field checks
(:mod:`routesearch.io.route_fields`).

Examples
--------
>>> specs = column_specs()
>>> specs["labels"].kind, specs["labels"].minimum, specs["quaternions"].width
('integer', 1, 4)
>>> cols = columns_from_json({"labels": [3, 1.0, 2], "quaternions": [[1, 0, 0, 0]] * 3}, "r")
>>> cols["labels"].tolist(), cols["quaternions"].shape
([3, 1, 2], (3, 4))
>>> columns_from_json({"labels": [3, True]}, "r")  # doctest: +IGNORE_EXCEPTION_DETAIL
Traceback (most recent call last):
RouteFileError: r: field labels/1: True is not of type 'integer'
"""

from __future__ import annotations

import copy
import itertools
import json
from dataclasses import dataclass, field
from functools import lru_cache
from importlib import resources
from typing import Any

import numpy as np

from routesearch.errors import RouteFileError, shown
from routesearch.io.route_fields import schema_message

__all__ = [
    "COLUMNS",
    "ColumnSpec",
    "RouteRecord",
    "check_sizes",
    "column_specs",
    "columns_from_arrays",
    "columns_from_json",
    "route_schema",
    "skeleton_schema",
]

#: Each bulk column of a route file: its key (also its member name in the binary form) and its
#: place in the schema, property names from the top (``*``: every item of the steps).
COLUMNS: dict[str, tuple[str, ...]] = {
    "labels": ("labels",),
    "quaternions": ("quaternions",),
    "times": ("times",),
    "steps.from": ("steps", "*", "from"),
    "steps.to": ("steps", "*", "to"),
    "steps.angle": ("steps", "*", "angle"),
    "steps.symbol": ("steps", "*", "symbol"),
    "steps.rotation_angle": ("steps", "*", "rotation_angle"),
    "motion.quaternions": ("motion", "quaternions"),
    "motion.equivalents": ("motion", "equivalents"),
}
#: The schema keywords a column's items may use (anything else is not checked in bulk, so a
#: schema that adds one fails here, loudly, rather than being checked less).
_ITEM_KEYWORDS = {"type", "minimum", "maximum", "minItems", "maxItems", "items", "description"}
_NUMBER_TYPES = {int, float}
#: A step's optional field it does not state.
_ABSENT = object()


@lru_cache(maxsize=1)
def route_schema() -> dict:
    """The JSON Schema of route files, as a dict."""
    text = (
        resources.files("routesearch.io").joinpath("schemas/route-1.schema.json").read_text("utf-8")
    )
    return json.loads(text)


@dataclass(frozen=True)
class ColumnSpec:
    """What every item of one column must be, read from the schema.

    ``kind`` is ``"integer"``, ``"number"``, ``"row"`` (``width`` numbers, a quaternion) or
    ``"text"`` (a string or null); ``required``: whether every step states it (step fields);
    ``min_items`` / ``max_items`` bound the column's length.
    """

    key: str
    kind: str
    item: dict
    width: int = 0
    required: bool = True
    minimum: float | None = None
    maximum: float | None = None
    min_items: int = 0
    max_items: int | None = None

    @property
    def path(self) -> str:
        """The column's array as the messages name it (``labels``, ``steps``)."""
        path = COLUMNS[self.key]
        return "/".join(path[:1] if "*" in path else path)

    def where(self, k: int) -> str:
        """Item ``k`` as the messages name it (``labels/3``, ``steps/3/angle``)."""
        path = COLUMNS[self.key]
        return f"{path[0]}/{k}/{path[-1]}" if "*" in path else f"{self.path}/{k}"


def _container(schema: dict, path: tuple[str, ...]) -> dict:
    node = schema
    for name in path:
        node = node["properties"][name]
    return node


@lru_cache(maxsize=1)
def column_specs() -> dict[str, ColumnSpec]:
    """Every column's :class:`ColumnSpec`, from :func:`route_schema`."""
    schema = route_schema()
    specs = {}
    for key, path in COLUMNS.items():
        if "*" in path:
            array = _container(schema, path[:1])
            steps = array["items"]
            item, required = steps["properties"][path[-1]], path[-1] in steps["required"]
        else:
            array = _container(schema, path)
            item, required = array["items"], True
        extra = set(item) - _ITEM_KEYWORDS
        assert not extra, f"schema keywords {extra} of {key} are not checked in bulk"
        kind = {"integer": "integer", "number": "number", "array": "row"}.get(
            item["type"] if isinstance(item["type"], str) else "", "text"
        )
        if kind == "row":
            assert item["minItems"] == item["maxItems"] and item["items"] == {"type": "number"}
        else:
            assert kind != "text" or item["type"] == ["string", "null"], item
        specs[key] = ColumnSpec(
            key,
            kind,
            item,
            width=item.get("minItems", 0) if kind == "row" else 0,
            required=required,
            minimum=item.get("minimum"),
            maximum=item.get("maximum"),
            min_items=array.get("minItems", 0),
            max_items=array.get("maxItems"),
        )
    return specs


@lru_cache(maxsize=1)
def skeleton_schema() -> dict:
    """The route schema without what the columns check: their items and sizes."""
    schema = copy.deepcopy(route_schema())
    for path in COLUMNS.values():
        array = _container(schema, path[:1] if "*" in path else path)
        for keyword in ("items", "minItems", "maxItems"):
            array.pop(keyword, None)
    return schema


@dataclass(frozen=True)
class RouteRecord:
    """A route file's content, checked against the schema: its small fields and its columns.

    ``fields`` holds every field of the file except the columns' arrays (``motion`` keeps its
    ``signs``); ``columns`` maps each :data:`COLUMNS` key the file states to its array (a step's
    unstated ``rotation_angle`` is NaN). Both forms of route file read into one.
    """

    fields: dict
    columns: dict[str, np.ndarray] = field(default_factory=dict)

    def column(self, key: str) -> np.ndarray | None:
        """The column ``key``, or None when the file does not state it."""
        return self.columns.get(key)


def _explain(value, spec: ColumnSpec, where: str, name: str) -> RouteFileError:
    """The refusal of one item, in jsonschema's words (the item alone against its schema)."""
    import jsonschema

    err = jsonschema.exceptions.best_match(
        jsonschema.Draft202012Validator(spec.item).iter_errors(value)
    )
    if err is None:  # valid for the schema, but outside what a route file can hold
        return RouteFileError(f"{name}: field {where}: {shown(value, 24)} is out of range")
    inner = "".join(f"/{x}" for x in err.absolute_path)
    return RouteFileError(f"{name}: field {where}{inner}: {schema_message(err)}")


def _first(bad) -> int:
    return int(np.flatnonzero(bad)[0])


def _numbers(values: list, spec: ColumnSpec, name: str) -> np.ndarray:
    """A list of JSON numbers as float64 or int64, item types and bounds as the schema says."""
    kinds = set(map(type, values))
    if not kinds <= _NUMBER_TYPES:
        k = next(i for i, v in enumerate(values) if type(v) not in _NUMBER_TYPES)
        raise _explain(values[k], spec, spec.where(k), name)
    if spec.kind == "number" or float in kinds:
        arr = np.asarray(values, dtype=np.float64)
    else:
        try:
            arr = np.asarray(values, dtype=np.int64)
        except OverflowError:
            k = next(i for i, v in enumerate(values) if abs(v) >= 2**63)
            raise _explain(values[k], spec, spec.where(k), name) from None
    return _bounded(arr, spec, name, lambda k: values[k])


def _bounded(arr: np.ndarray, spec: ColumnSpec, name: str, item) -> np.ndarray:
    """``arr`` checked against the spec's bounds (and integrality); ``item(k)`` the k-th item
    as the file states it, for the message."""
    bad = np.zeros(arr.shape[:1], dtype=bool)
    flat = arr if arr.ndim == 2 else arr[:, None]
    if arr.dtype.kind == "f":
        bad |= ~np.isfinite(flat).all(axis=1) & ~np.isnan(flat).all(axis=1)
        if spec.kind == "integer":
            bad |= (flat != np.trunc(flat)).any(axis=1) | (np.abs(flat) >= 2.0**63).any(axis=1)
    if spec.minimum is not None:
        bad |= (flat < spec.minimum).any(axis=1)
    if spec.maximum is not None:
        bad |= (flat > spec.maximum).any(axis=1)
    if bad.any():
        k = _first(bad)
        raise _explain(item(k), spec, spec.where(k), name)
    return arr.astype(np.int64) if spec.kind == "integer" else arr


def _rows(values: list, spec: ColumnSpec, name: str) -> np.ndarray:
    """A list of rows of ``spec.width`` numbers as an (n, width) float64 array."""
    ok = set(map(type, values)) <= {list} and set(map(len, values)) <= {spec.width}
    if ok and set(map(type, itertools.chain.from_iterable(values))) <= _NUMBER_TYPES:
        arr = np.asarray(values, dtype=np.float64).reshape(-1, spec.width)
        return _bounded(arr, spec, name, lambda k: values[k])
    for k, v in enumerate(values):
        if not (type(v) is list and len(v) == spec.width and set(map(type, v)) <= _NUMBER_TYPES):
            raise _explain(v, spec, spec.where(k), name)
    raise AssertionError("unreachable: some row was refused")  # pragma: no cover


def _texts(values: list, spec: ColumnSpec, name: str) -> np.ndarray:
    kinds = set(map(type, values))
    if not kinds <= {str, type(None)}:
        k = next(i for i, v in enumerate(values) if not (v is None or type(v) is str))
        raise _explain(values[k], spec, spec.where(k), name)
    return np.asarray(["" if v is None else v for v in values], dtype=np.str_)


def _column(values: list, spec: ColumnSpec, name: str) -> np.ndarray:
    if spec.kind == "row":
        return _rows(values, spec, name)
    if spec.kind == "text":
        return _texts(values, spec, name)
    return _numbers(values, spec, name)


def _step_values(steps: list, spec: ColumnSpec, name: str) -> list:
    """One field of every step (a step is an object; a required field is there, an optional
    one it does not state is NaN)."""
    field_name = COLUMNS[spec.key][-1]
    if not spec.required:
        values = [s.get(field_name, _ABSENT) for s in steps]
        if spec.kind == "text":
            return [None if v is _ABSENT else v for v in values]
        return [np.nan if v is _ABSENT else v for v in values]
    try:
        return [s[field_name] for s in steps]
    except KeyError:
        k = next(i for i, s in enumerate(steps) if field_name not in s)
        raise RouteFileError(
            f"{name}: field steps/{k}: {shown(field_name)} is a required property"
        ) from None


def _json_values(data: dict, path: tuple[str, ...]):
    """The list at ``path`` of a decoded file (None where the file states none)."""
    node: Any = data
    for name in path[:-1]:
        node = node.get(name) if isinstance(node, dict) else None
    return node.get(path[-1]) if isinstance(node, dict) else None


def columns_from_json(data: dict, name: str) -> dict[str, np.ndarray]:
    """The columns of a decoded route file whose small fields follow :func:`skeleton_schema`."""
    specs = column_specs()
    steps = data.get("steps")
    if steps is not None and not set(map(type, steps)) <= {dict}:
        k = next(i for i, s in enumerate(steps) if type(s) is not dict)
        what = shown(steps[k], 40)  # as jsonschema shows it (repr), never raw text of the file
        raise RouteFileError(f"{name}: field steps/{k}: {what} is not of type 'object'")
    out = {}
    for key, path in COLUMNS.items():
        spec = specs[key]
        if "*" in path:
            if steps is None:
                continue
            values = _step_values(steps, spec, name)
        else:
            values = _json_values(data, path)
            if values is None:
                continue
        out[key] = _column(values, spec, name)
    check_sizes(out, name)
    return out


#: The dtype kinds a binary column of each kind may have.
_KINDS = {"integer": "iu", "number": "iuf", "row": "iuf", "text": "U"}
_KIND_WORDS = {
    "integer": "integers (signed or unsigned)",
    "number": "real numbers (integer or float)",
    "row": "real numbers (integer or float)",
    "text": "unicode strings",
}


def columns_from_arrays(arrays: dict[str, np.ndarray], name: str) -> dict[str, np.ndarray]:
    """The columns of a binary route file: dtypes, shapes, finiteness, then the same item
    bounds and sizes as :func:`columns_from_json`."""
    specs = column_specs()
    out = {}
    for key, arr in arrays.items():
        spec = specs[key]
        want = (None, spec.width) if spec.kind == "row" else (None,)
        if arr.dtype.kind not in _KINDS[spec.kind] or arr.dtype.hasobject:
            raise RouteFileError(
                f"{name}: column {key} has dtype {arr.dtype}; accepted: {_KIND_WORDS[spec.kind]}"
            )
        if arr.ndim != len(want) or (spec.kind == "row" and arr.shape[1] != spec.width):
            shape = f"(n, {spec.width})" if spec.kind == "row" else "(n,)"
            raise RouteFileError(f"{name}: column {key} has shape {arr.shape}; expected {shape}")
        if spec.kind == "text":
            out[key] = arr
            continue
        if arr.dtype.kind == "f" and not np.all(np.isfinite(arr)):
            raise RouteFileError(f"{name}: column {key} must hold finite numbers")
        if arr.dtype.kind == "u" and arr.size and int(arr.max()) >= 2**63:
            k = _first((arr if arr.ndim == 2 else arr[:, None]).max(axis=1) >= 2**63)
            raise _explain(arr[k].tolist(), spec, spec.where(k), name)
        arr = arr.astype(np.float64 if spec.kind != "integer" else arr.dtype, copy=False)
        out[key] = _bounded(arr, spec, name, lambda k, a=arr: a[k].tolist())
    check_sizes(out, name)
    return out


def _items(n: int) -> str:
    return f"{n:,} item" + ("" if n == 1 else "s")


def check_sizes(columns: dict[str, np.ndarray], name: str) -> None:
    """Each column's length within the schema's ``minItems`` / ``maxItems``; the steps' fields
    one per step."""
    specs = column_specs()
    for key, arr in columns.items():
        spec = specs[key]
        if len(arr) < spec.min_items:
            raise RouteFileError(
                f"{name}: field {spec.path}: {_items(len(arr))}; accepted: at least "
                f"{spec.min_items} items"
            )
        if spec.max_items is not None and len(arr) > spec.max_items:
            raise RouteFileError(
                f"{name}: field {spec.path}: {_items(len(arr))}; accepted: at most "
                f"{spec.max_items:,} items"
            )
    steps = {len(a) for k, a in columns.items() if k.startswith("steps.")}
    if len(steps) > 1:
        raise RouteFileError(f"{name}: the steps' columns differ in length; one value per step")
    required = [k for k, s in specs.items() if k.startswith("steps.") and s.required]
    missing = [k for k in required if steps and k not in columns]
    if missing:
        field_name = COLUMNS[missing[0]][-1]
        raise RouteFileError(f"{name}: field steps: {shown(field_name)} is a required property")
