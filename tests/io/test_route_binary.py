"""The binary route file (.npz): the same fields as JSON, the same refusals, bounded reading."""

import dataclasses
import io
import json
import tracemalloc
import zipfile

import numpy as np
import pytest
from helpers import random_quaternions
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from routesearch import RouteFileError, orientation_set
from routesearch.io import route_binary
from routesearch.io.route_binary import write_binary
from routesearch.io.route_columns import RouteRecord
from routesearch.io.route_validation import validate_route
from routesearch.io.routefile import (
    load_route,
    read_route_file,
    record_from_json,
    route_from_labels,
    route_record,
    save_route,
)


def _both(tmp_path, route):
    """The route saved as JSON and as .npz, and each file's content as read."""
    j, b = tmp_path / "r.json", tmp_path / "r.npz"
    save_route(route, j, force=True)
    save_route(route, b, force=True)
    return read_route_file(j), read_route_file(b)


#: A 24-cell route of the paper metric (each step pi/3).
PAPER_ROUTE = [1, 12, 11, 3, 8, 10, 2, 7, 9, 6, 5, 4]


@settings(max_examples=30, deadline=None)
@given(
    polytope=st.sampled_from(["16-cell", "24-cell", "600-cell"]),
    metric=st.sampled_from(["quotient", "paper"]),
    closed=st.booleans(),
    symmetry=st.sampled_from([None, "222", "432"]),
    passive=st.booleans(),
    timed=st.booleans(),
    data=st.data(),
)
def test_binary_and_json_files_hold_the_same_fields(
    tmp_path_factory, polytope, metric, closed, symmetry, passive, timed, data
):
    n = len(orientation_set(polytope))
    labels = data.draw(st.permutations(range(1, n + 1)))
    k = data.draw(st.integers(2, min(n, 30)))
    if symmetry is not None:
        metric = "quotient"
        q = orientation_set(polytope).quaternions
        keep = _distinct_under(q, symmetry)
        labels = [x for x in labels if x - 1 in keep]
        assume(len(labels) >= 2)
        k = min(k, len(labels))
    r = route_from_labels(labels[:k], polytope, metric, closed=closed)
    r.symmetry = symmetry
    r.convention = "passive" if passive else "active"
    r.times = np.cumsum(np.linspace(0.5, 1.5, k)) if timed else None
    (rj, cj), (rb, cb) = _both(tmp_path_factory.mktemp("f"), r)
    assert cj.fields == cb.fields  # every small field, claims and motion signs included
    assert cj.columns.keys() == cb.columns.keys()
    for key, col in cj.columns.items():  # every column, value for value
        np.testing.assert_array_equal(col, cb.columns[key], err_msg=key)
    assert rj.labels == rb.labels == r.labels and rb.symmetry == symmetry
    np.testing.assert_array_equal(rj.quaternions, rb.quaternions)
    assert rb.length == pytest.approx(r.length, abs=1e-12)


def _distinct_under(q, symmetry):
    from scipy.spatial.transform import Rotation

    from routesearch.core.point_groups import point_group

    g = Rotation.from_quat(point_group(symmetry).quaternions[:, [1, 2, 3, 0]])
    rot = Rotation.from_quat(q[:, [1, 2, 3, 0]])
    keep = []
    for i in range(len(q)):  # brute force: orientation i is new if no kept one is an equivalent
        if all(np.min((rot[j].inv() * rot[i] * g).magnitude()) > 1e-6 for j in keep):
            keep.append(i)
    return set(keep)


def test_same_route_same_bytes(tmp_path):
    r = route_from_labels(PAPER_ROUTE, "24-cell", "paper")
    a, b = save_route(r, tmp_path / "a.npz"), save_route(r, tmp_path / "b.npz")
    assert a.read_bytes() == b.read_bytes()
    with np.load(a) as z:  # numpy reads it as it reads any .npz
        assert z["labels"].tolist() == PAPER_ROUTE
        assert json.loads(z["fields.json"])["schema"] == "routesearch.route/1"


def _mutations():
    """Changes of a valid route's content, each made the same way in both forms."""

    def col(key, f):
        return lambda d, c: f(c[key])

    def field(key, value):
        return lambda d, c: d.__setitem__(key, value)

    return {
        "label below 1": col("labels", lambda a: a.__setitem__(0, 0)),
        "label twice": col("labels", lambda a: a.__setitem__(1, a[0])),
        "label out of the set": col("labels", lambda a: a.__setitem__(0, 13)),
        "norm 2": col("quaternions", lambda a: a.__setitem__((3, 0), 2.0)),
        "negative angle": col("steps.angle", lambda a: a.__setitem__(2, -1.0)),
        "times decreasing": col("times", lambda a: a.__setitem__(slice(None), a[::-1].copy())),
        "motion sign": col("motion.quaternions", lambda a: a.__setitem__(4, -a[4])),
        "metric": field("metric", "euclid"),
        "schema": field("schema", "routesearch.route/9"),
        "status": field("status", "PROVED"),
        "length": field("length", 1.0),
        "grid and polytope": field("grid", "hopf:0"),
    }


@pytest.mark.parametrize("what", sorted(_mutations()))
def test_a_change_is_refused_alike_in_both_forms(tmp_path, what):
    r = route_from_labels(PAPER_ROUTE, "24-cell", "paper")
    r.times = np.arange(12.0)
    rec = route_record(r)
    fields, columns = dict(rec.fields), {k: v.copy() for k, v in rec.columns.items()}
    _mutations()[what](fields, columns)
    (tmp_path / "r.npz").write_bytes(_archive(RouteRecord(fields, columns)))
    data = json.loads(json.dumps(_as_json(fields, columns)))
    (tmp_path / "r.json").write_text(json.dumps(data))
    msgs = []
    for name in ("r.json", "r.npz"):
        with pytest.raises(RouteFileError) as err:
            load_route(tmp_path / name)
        msgs.append(str(err.value).replace(str(tmp_path / name), "FILE"))
    assert msgs[0] == msgs[1]


def _as_json(fields, columns) -> dict:
    """The JSON form of a (possibly mutated) record, built here from its arrays."""
    d = dict(fields)
    d["labels"] = columns["labels"].tolist()
    d["quaternions"] = columns["quaternions"].tolist()
    d["times"] = columns["times"].tolist()
    keys = ("from", "to", "angle", "symbol", "rotation_angle")
    rows = zip(*(columns[f"steps.{k}"].tolist() for k in keys), strict=True)
    d["steps"] = [dict(zip(keys, row, strict=True)) for row in rows]
    for step in d["steps"]:
        step["symbol"] = step["symbol"] or None
    d["motion"] = {**fields["motion"], "quaternions": columns["motion.quaternions"].tolist()}
    return d


def _archive(record: RouteRecord) -> bytes:
    buf = io.BytesIO()
    write_binary(record, buf)
    return buf.getvalue()


def _zip(members: dict, method=zipfile.ZIP_STORED) -> bytes:
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", compression=method) as zf:
        for name, data in members.items():
            zf.writestr(name, data)
    return buf.getvalue()


def _npy(arr, allow_pickle=False) -> bytes:
    buf = io.BytesIO()
    np.save(buf, arr, allow_pickle=allow_pickle)
    return buf.getvalue()


def _valid_members() -> dict:
    rec = route_record(route_from_labels(PAPER_ROUTE, "24-cell", "paper"))
    members = {"fields.json": json.dumps(rec.fields)}
    members.update({f"{k}.npy": _npy(v) for k, v in rec.columns.items()})
    return members


def _hostile():
    def change(**kw):
        m = _valid_members()
        m.update(kw)
        return _zip({k: v for k, v in m.items() if v is not None})

    labels = np.array(PAPER_ROUTE)
    fields = json.loads(_valid_members()["fields.json"])
    q_nan = np.load(io.BytesIO(_valid_members()["quaternions.npy"]))
    q_nan[2, 1] = np.nan
    huge_header = bytearray(_npy(labels))
    huge_header[8:10] = (60000).to_bytes(2, "little")
    return {
        "not a zip": b"PK\x03\x04" + b"\0" * 100,
        "unknown member": change(**{"evil.py": b"print(1)"}),
        "no fields": change(**{"fields.json": None}),
        "fields not json": change(**{"fields.json": b"{nope"}),
        "fields hold labels": change(**{"fields.json": json.dumps({**fields, "labels": [1]})}),
        "pickled labels": change(**{"labels.npy": _npy(np.array([1, "x"], object), True)}),
        "bool labels": change(**{"labels.npy": _npy(labels > 0)}),
        "float labels": change(**{"labels.npy": _npy(labels + 0.5)}),
        "labels 2-D": change(**{"labels.npy": _npy(labels.reshape(3, 4))}),
        "labels missing": change(**{"labels.npy": None}),
        "quaternions NaN": change(**{"quaternions.npy": _npy(q_nan)}),
        "quaternions (n, 3)": change(**{"quaternions.npy": _npy(q_nan[:, :3])}),
        "header claims more": change(**{"labels.npy": _npy(labels)[:-16]}),
        "header too long": change(**{"labels.npy": bytes(huge_header)}),
        "complex angles": change(**{"steps.angle.npy": _npy(np.ones(11) * 1j)}),
        "steps of two lengths": change(**{"steps.to.npy": _npy(labels[1:5])}),
        "a required step column missing": change(**{"steps.from.npy": None}),
        "encrypted-looking member": change(**{"times.npy": b"\x93NUMPY\x09\x09"}),
    }


@pytest.mark.parametrize("what", sorted(_hostile()))
def test_hostile_archives_are_refused_in_one_line(tmp_path, what):
    p = tmp_path / "r.npz"
    p.write_bytes(_hostile()[what])
    with pytest.raises(RouteFileError) as err:
        load_route(p)
    assert "\n" not in str(err.value) and str(p) in str(err.value)


def test_a_deflated_member_is_read_within_the_budget(tmp_path, monkeypatch):
    # a member that inflates past what the archive may hold is cut off as it is read, whatever
    # size the archive states
    monkeypatch.setattr(route_binary, "MAX_DATA_BYTES", 1 << 20)
    m = _valid_members()
    m["times.npy"] = _npy(np.zeros(300_000))  # 2.4 MB of zeros: a few kB deflated
    p = tmp_path / "r.npz"
    p.write_bytes(_zip(m, zipfile.ZIP_DEFLATED))
    assert p.stat().st_size < 100_000
    with pytest.raises(RouteFileError, match="claim|over"):
        load_route(p)


def test_a_custom_set_route_validates_alike_in_both_forms(tmp_path):
    q = random_quaternions(300, 7)
    r = route_from_labels(list(range(1, 301)), q, "quotient")
    (rj, cj), (rb, cb) = _both(tmp_path, r)
    a, b = validate_route(rj, q, claims=cj), validate_route(rb, q, claims=cb)
    assert a.ok and b.ok and a.length == b.length
    assert a.summary() == b.summary()


def test_claims_of_a_decoded_json_file_are_checked(tmp_path):
    r = route_from_labels(PAPER_ROUTE, "24-cell", "paper")
    d = json.loads((save_route(r, tmp_path / "r.json")).read_text())
    d["steps"][4]["angle"] = 0.001
    check = validate_route(r, claims=d)
    assert not check.ok and "step 5" in check.problems[0]
    assert validate_route(r, claims=record_from_json(d, "x")).problems == check.problems


def _same_route(a, b):
    """Every field of two Routes equal, arrays value for value."""
    for f in dataclasses.fields(a):
        x, y = getattr(a, f.name), getattr(b, f.name)
        if isinstance(x, np.ndarray) or isinstance(y, np.ndarray):
            np.testing.assert_array_equal(x, y, err_msg=f.name)
        else:
            assert x == y, f.name


def _grid_route():
    from routesearch.core.grids import grid_set

    s = grid_set("hopf:1")
    labels = np.random.default_rng(3).permutation(len(s))[:400] + 1
    return route_from_labels(labels.tolist(), s, "quotient", closed=True)


def _solved_route():
    from routesearch import RouteProblem, shortest_route

    return shortest_route(RouteProblem(random_quaternions(9, 4), metric="paper")).to_route()


ROUTES = {
    "120-cell": lambda: route_from_labels(list(range(60, 0, -1)), "120-cell", "paper"),
    "random set": lambda: route_from_labels(list(range(1, 301)), random_quaternions(300, 7)),
    "grid hopf:1": _grid_route,
    "symmetric": lambda: route_from_labels(
        [1, 2], np.array([[1.0, 0, 0, 0], [0.9, 0.3, 0.3, np.sqrt(0.01)]]), symmetry="432"
    ),
    "solved": _solved_route,
}


@pytest.mark.parametrize("what", sorted(ROUTES))
def test_both_forms_load_to_the_same_route(tmp_path, what):
    r = ROUTES[what]()
    j, b = save_route(r, tmp_path / "r.json"), save_route(r, tmp_path / "r.npz")
    from_json, from_binary = load_route(j), load_route(b)
    _same_route(from_json, from_binary)
    assert from_binary.labels == [int(x) for x in r.labels]
    np.testing.assert_allclose(from_binary.quaternions, r.quaternions, rtol=0, atol=1e-15)


def _custom_record():
    r = route_from_labels(list(range(1, 41)), random_quaternions(40, 11))
    rec = route_record(r)
    return dict(rec.fields), {k: v.copy() for k, v in rec.columns.items()}


def _tampered():
    def col(key, f):
        return lambda c: c.__setitem__(key, f(c[key]))

    def rows(a, i, v):
        a = a.copy()
        a[i] = v
        return a

    return {  # what is changed, and what the one line must say
        "labels as float": (col("labels", lambda a: a + 0.0), "dtype float64"),
        "labels as bool": (col("labels", lambda a: a > 0), "dtype bool"),
        "quaternions as float32": (col("quaternions", lambda a: a.astype(np.float16)), None),
        "quaternions (n, 5)": (col("quaternions", lambda a: np.c_[a, a[:, :1]]), "shape"),
        "quaternions 1-D": (col("quaternions", lambda a: a.ravel()), "shape"),
        "quaternion NaN": (col("quaternions", lambda a: rows(a, 7, np.nan)), "finite"),
        "quaternion of norm 1.1": (col("quaternions", lambda a: rows(a, 7, a[7] * 1.1)), "norm"),
        "an orientation twice (-q)": (
            col("quaternions", lambda a: rows(a, 9, -a[3])),
            "nodes 3 and 9 are the same orientation",
        ),
        "one label too few": (col("labels", lambda a: a[:-1]), "39 labels but 40 quaternions"),
        "times too short": (lambda c: c.__setitem__("times", np.arange(39.0)), "39 times"),
        "steps too long": (col("steps.angle", lambda a: np.r_[a, a[:1]]), "steps"),
    }


@pytest.mark.parametrize("what", sorted(_tampered()))
def test_tampered_columns_are_refused_in_one_line(tmp_path, what):
    change, says = _tampered()[what]
    fields, columns = _custom_record()
    change(columns)
    p = tmp_path / "r.npz"
    p.write_bytes(_archive(RouteRecord(fields, columns)))
    with pytest.raises(RouteFileError) as err:
        load_route(p)
    msg = str(err.value)
    assert "\n" not in msg and str(p) in msg
    assert says is None or says in msg, msg


def test_a_json_route_named_npz_is_refused(tmp_path):
    r = route_from_labels(PAPER_ROUTE, "24-cell", "paper")
    p = tmp_path / "r.npz"
    p.write_bytes(save_route(r, tmp_path / "r.json").read_bytes())
    with pytest.raises(RouteFileError, match=r"is named \.npz but is not a zip archive"):
        load_route(p)


@pytest.mark.parametrize("keep", [0.1, 0.5, 0.9, 0.999])
def test_a_truncated_archive_is_refused_in_one_line(tmp_path, keep):
    r = route_from_labels(list(range(1, 301)), random_quaternions(300, 7))
    data = save_route(r, tmp_path / "whole.npz").read_bytes()
    p = tmp_path / "r.npz"
    p.write_bytes(data[: int(len(data) * keep)])
    with pytest.raises(RouteFileError) as err:
        load_route(p)
    assert "\n" not in str(err.value)


def test_a_pickle_is_never_loaded(tmp_path, monkeypatch):
    # a member holding a pickle is refused on its header; were it not, numpy.load would still
    # refuse it (allow_pickle=False): nothing in the file is ever unpickled
    import pickle

    monkeypatch.setattr(pickle, "loads", lambda *a, **k: pytest.fail("unpickled"))
    monkeypatch.setattr(pickle, "load", lambda *a, **k: pytest.fail("unpickled"))
    m = _valid_members()
    m["labels.npy"] = _npy(np.array([1, 2, "x"], dtype=object), allow_pickle=True)
    p = tmp_path / "r.npz"
    p.write_bytes(_zip(m))
    with pytest.raises(RouteFileError, match="labels.npy has dtype object"):
        load_route(p)


def test_reading_and_validating_build_nothing_n_by_n(tmp_path):
    # 6,000 nodes: an n x n table takes 36 MB of bytes, 288 MB of float64; writing, reading and
    # validating either form stay below the smaller
    import jsonschema  # noqa: F401  (imported before: their modules are not the route's memory)
    import scipy.spatial  # noqa: F401

    n = 6000
    q = random_quaternions(n, 5)
    r = route_from_labels(list(range(1, n + 1)), q)
    validate_route(save_route(r, tmp_path / "warm.npz"), q)  # lazily imported modules
    for name in ("r.json", "r.npz"):
        tracemalloc.start()
        try:
            path = save_route(r, tmp_path / name)
            check = validate_route(path, q)
            _same_route(load_route(path), check_route := load_route(path))
            peak = tracemalloc.get_traced_memory()[1]
        finally:
            tracemalloc.stop()
        assert check.ok and check.length == pytest.approx(r.length)
        assert check_route.labels == r.labels
        assert peak < n * n, f"{name}: {peak / 1e6:.0f} MB"
