"""Malformed route files: the loader either loads a valid route or raises its own error."""

import json

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from routesearch import RouteFileError
from routesearch.io.routefile import load_route, route_from_json, route_from_labels

VALID = route_from_labels([1, 12, 11, 3, 8, 10, 2, 7, 9, 6, 5, 4], "24-cell", "paper").to_dict()
VALID_TEXT = json.dumps(VALID)

json_values = st.recursive(
    st.none() | st.booleans() | st.integers() | st.floats(allow_nan=False) | st.text(max_size=8),
    lambda inner: (
        st.lists(inner, max_size=5) | st.dictionaries(st.text(max_size=8), inner, max_size=5)
    ),
    max_leaves=20,
)


def _loads_or_own_error(text: str):
    try:
        route = route_from_json(text)
    except RouteFileError:
        return None
    # whatever loads is a valid route
    assert len(route.labels) == len(route.quaternions) >= 2
    assert len(set(route.labels)) == len(route.labels)
    return route


@settings(max_examples=150, deadline=None)
@given(st.text(max_size=200))
def test_random_text(text):
    _loads_or_own_error(text)


@settings(max_examples=150, deadline=None)
@given(json_values)
def test_random_json(value):
    _loads_or_own_error(json.dumps(value))


@settings(max_examples=200, deadline=None)
@given(st.sampled_from(sorted(VALID)), json_values)
def test_mutated_field(key, value):
    d = json.loads(VALID_TEXT)
    d[key] = value
    _loads_or_own_error(json.dumps(d))


@settings(max_examples=150, deadline=None)
@given(st.integers(0, len(VALID_TEXT) - 1), st.integers(1, 20), st.text(max_size=5))
def test_byte_mutations(pos, cut, insert):
    _loads_or_own_error(VALID_TEXT[:pos] + insert + VALID_TEXT[pos + cut :])


@settings(max_examples=100, deadline=None)
@given(st.integers(0, 11), st.integers(0, 3), st.floats(allow_nan=False, allow_infinity=False))
def test_mutated_quaternion_entry(row, col, value):
    d = json.loads(VALID_TEXT)
    d["quaternions"][row][col] = value
    _loads_or_own_error(json.dumps(d))


@pytest.mark.parametrize("suffix", [".json", ".npz"])
def test_huge_file_refused_before_parsing(tmp_path, suffix):
    from routesearch.io.routefile import MAX_FILE_BYTES

    p = tmp_path / f"big{suffix}"
    with open(p, "wb") as fh:  # sparse: nothing is written, and nothing must be read
        fh.write(b"PK\x03\x04" if suffix == ".npz" else b"{")
        fh.seek(MAX_FILE_BYTES)
        fh.write(b"\n")
    with pytest.raises(RouteFileError, match=f"at most {MAX_FILE_BYTES:,} bytes are accepted"):
        load_route(p)


@pytest.mark.parametrize("name", ["missing.json", ""])
def test_missing_file(tmp_path, name):
    with pytest.raises(RouteFileError, match="cannot read|directory"):
        load_route(tmp_path / name)


def test_deeply_nested():
    with pytest.raises(RouteFileError):
        route_from_json("[" * 100000 + "]" * 100000)


@pytest.mark.parametrize(
    "name, content, match",
    [
        ("a.csv", "w,x,y,z\n1,0,0\n", "line 2: 3 values where the header names 4"),
        ("a.csv", "1,0,0,0\nfoo,0,0,0\n", "line 2: 'foo,0,0,0' is not 4 numbers"),
        ("a.csv", "2,0,0,0\n0,1,0,0\n", "norm"),
        ("a.csv", "1,0,0,0\n-1,0,0,0\n", "line 1 and line 2 are the same orientation"),
        ("a.csv", "1,0,0,0\n", "fewer than two"),
        ("a.csv", "1,0,0,0\n0,1,0,0\n", "do not name their columns; say their order"),
        ("a.csv", "w,x,y,z\n1,0,0,0,5\n0,1,0,0,5\n", "line 2: 5 values where the header names 4"),
        ("a.csv", "w,x,y,z,n\n1,0,0,0,5\n0,1,0,0\n", "line 3: 4 values where the header names 5"),
        ("a.json", "{", "not valid JSON"),
        ("a.xyz", "1,0,0,0", "accepted: .csv, .txt, .tum, .npy, .json"),
    ],
)
def test_bad_orientation_files(tmp_path, name, content, match):
    from routesearch.io.orientation_files import load_orientation_set

    p = tmp_path / name
    p.write_text(content)
    headerless = content[:1].isdigit() and "say their order" not in match
    with pytest.raises(RouteFileError, match=match):
        load_orientation_set(p, scalar_first=headerless)


def test_orientation_file_npy_round_trip(tmp_path):
    import numpy as np

    from routesearch import orientation_set
    from routesearch.io.orientation_files import load_orientation_set

    q = orientation_set("600-cell").quaternions
    np.save(tmp_path / "q.npy", -q)  # signs flipped: the same orientations
    s = load_orientation_set(tmp_path / "q.npy", scalar_first=True)
    np.testing.assert_allclose(s.quaternions, q)
