"""A route file's columns checked in bulk refuse what jsonschema refuses on the whole file.

The oracle is jsonschema validating every item against the full schema (what the reader did
before it checked columns with numpy); the reader under test validates the small fields against
the schema without the columns' items and the columns with numpy. Single mutations of a valid
file, anywhere (a field, an item of a column, a field of a step), must be refused by both or by
neither, and a refusal names the field the oracle names.
"""

import copy
import json

import jsonschema
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from routesearch import RouteFileError
from routesearch.io.route_columns import route_schema
from routesearch.io.routefile import motion_record, record_from_json, route_from_labels

ROUTE = route_from_labels([1, 12, 11, 3, 8, 10, 2, 7, 9, 6, 5, 4], "24-cell", "paper")
VALID = {**ROUTE.to_dict(), "motion": motion_record(ROUTE), "times": [float(t) for t in range(12)]}

json_values = st.recursive(
    st.none()
    | st.booleans()
    | st.integers(-(2**62), 2**62)
    | st.floats(allow_nan=False, allow_infinity=False)
    | st.text(max_size=4),
    lambda inner: st.lists(inner, max_size=5) | st.dictionaries(st.text(max_size=6), inner),
    max_leaves=8,
)
#: Where a mutation lands: a path into the file (``#`` stands for an item index).
PLACES = [
    ("labels", "#"),
    ("quaternions", "#"),
    ("quaternions", "#", "#"),
    ("times", "#"),
    ("steps", "#"),
    ("steps", "#", "from"),
    ("steps", "#", "to"),
    ("steps", "#", "angle"),
    ("steps", "#", "symbol"),
    ("steps", "#", "rotation_angle"),
    ("motion", "quaternions", "#"),
    ("motion", "quaternions", "#", "#"),
    ("motion", "signs"),
    ("motion", "equivalents"),
    ("labels",),
    ("quaternions",),
    ("steps",),
    ("times",),
]


def _oracle(data) -> list:
    """Every error of the full schema (the schema's ``const`` on ``schema`` included)."""
    return list(jsonschema.Draft202012Validator(route_schema()).iter_errors(data))


def _reader_refusal(data) -> str | None:
    try:
        record_from_json(data, "r")
    except RouteFileError as exc:
        return str(exc)
    return None


def _set(data, path, index, value):
    node = data
    for key in path[:-1]:
        node = node[index % len(node) if key == "#" else key]
    last = path[-1]
    if last == "#":
        node[index % len(node)] = value
    elif value is _DELETE:
        node.pop(last, None)
    else:
        node[last] = value


_DELETE = object()


def _check(data):
    errors = _oracle(data)
    refusal = _reader_refusal(data)
    if refusal is not None and "is out of range" in refusal:
        return  # valid for the schema, beyond an int64: refused by the reader only, on purpose
    assert (refusal is None) == (not errors), (refusal, [e.message[:80] for e in errors])
    if len(errors) == 1:
        where = "/".join(str(x) for x in errors[0].absolute_path) or "(top level)"
        assert refusal.startswith(f"r: field {where}:"), (refusal, where)


@settings(max_examples=200, deadline=None)
@given(place=st.sampled_from(PLACES), index=st.integers(0, 11), value=json_values)
def test_a_mutation_anywhere_is_refused_as_the_full_schema_refuses_it(place, index, value):
    data = copy.deepcopy(VALID)
    _set(data, place, index, value)
    _check(data)


@settings(max_examples=100, deadline=None)
@given(place=st.sampled_from([p for p in PLACES if p[-1] != "#"]), index=st.integers(0, 11))
def test_a_field_removed_is_refused_as_the_full_schema_refuses_it(place, index):
    data = copy.deepcopy(VALID)
    _set(data, place, index, _DELETE)
    _check(data)


@pytest.mark.parametrize(
    "value, accepted",
    [(3.0, True), (3.5, False), (True, False), (0, False), (-(2**70), False), ("3", False)],
)
def test_an_integer_is_what_json_schema_calls_one(value, accepted):
    # jsonschema's draft 2020-12: 3.0 is an integer, true is not, and the labels' minimum is 1
    data = copy.deepcopy(VALID)
    data["labels"][0] = value
    assert (not _oracle(data)) == accepted
    refusal = _reader_refusal(data)
    assert (refusal is None) == accepted, refusal


def test_the_columns_of_a_valid_file_are_its_values():
    record = record_from_json(json.loads(json.dumps(VALID)), "r")
    assert record.column("labels").tolist() == VALID["labels"]
    assert record.column("quaternions").tolist() == VALID["quaternions"]
    assert record.column("steps.angle").tolist() == [s["angle"] for s in VALID["steps"]]
    assert record.column("motion.quaternions").tolist() == VALID["motion"]["quaternions"]
    assert "labels" not in record.fields and record.fields["motion"] == {"signs": "as_given"}


@pytest.mark.parametrize("value", ["\x00", "a\x00b" * 20, {"\x00": 1}, ["\x00"]])
@pytest.mark.parametrize("place", [("steps", "#"), ("labels", "#"), ("quaternions", "#")])
def test_a_value_of_the_file_is_shown_escaped(place, value):
    # a message quotes a file's value as Python spells it: raw control characters (NUL marks a
    # parameter's mention in routesearch's messages) never reach it
    data = copy.deepcopy(VALID)
    _set(data, place, 3, value)
    refusal = _reader_refusal(data)
    assert refusal is not None and "\x00" not in refusal
    _check(data)
