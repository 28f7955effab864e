import json

import numpy as np
import pytest
from helpers import distances
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from routesearch import RouteFileError, orientation_set
from routesearch.io.route_validation import validate_route
from routesearch.io.routefile import (
    load_route,
    route_from_json,
    route_from_labels,
    save_route,
)

PAPER_ROUTE = [1, 12, 11, 3, 8, 10, 2, 7, 9, 6, 5, 4]


def test_paper_route_steps_are_pi_over_3_and_rotations_2pi_over_3():
    r = route_from_labels(PAPER_ROUTE, "24-cell", "paper")
    np.testing.assert_allclose(r.step_angles, np.pi / 3, atol=1e-12)
    np.testing.assert_allclose(r.step_rotation_angles, 2 * np.pi / 3, atol=1e-12)
    assert r.to_dict()["length_symbol"] == "11π/3"


@settings(max_examples=40, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(
    polytope=st.sampled_from(["16-cell", "tesseract", "24-cell", "600-cell"]),
    metric=st.sampled_from(["quotient", "paper"]),
    closed=st.booleans(),
    data=st.data(),
)
def test_round_trip(tmp_path, polytope, metric, closed, data):
    n = len(orientation_set(polytope))
    labels = data.draw(st.permutations(range(1, n + 1)))
    k = data.draw(st.integers(2, n))
    r = route_from_labels(labels[:k], polytope, metric, closed=closed)
    path = tmp_path / "r.json"
    save_route(r, path, force=True)  # hypothesis reuses tmp_path across examples
    back = load_route(path)
    assert back.labels == r.labels and back.metric == metric and back.closed == closed
    np.testing.assert_array_equal(back.quaternions, r.quaternions)
    # the length recomputed here from the polytope's own quaternions and the labels
    w = distances(orientation_set(polytope).quaternions, metric)
    idx = np.array(labels[:k]) - 1
    want = w[idx[:-1], idx[1:]].sum() + (w[idx[-1], idx[0]] if closed else 0.0)
    assert back.length == pytest.approx(want, abs=1e-9)
    assert validate_route(back).ok == (k == n)


def _paper_dict():
    return route_from_labels(PAPER_ROUTE, "24-cell", "paper").to_dict()


@pytest.mark.parametrize(
    "mutate, match",
    [
        (lambda d: d.pop("labels"), "labels"),
        (lambda d: d.update(schema="routesearch.route/9"), "schema"),
        (lambda d: d["quaternions"][0].__setitem__(0, 2.0), "norm"),
        (lambda d: d.update(labels=d["labels"][:-1]), "one quaternion per label"),
        (lambda d: d.update(labels=[1, 1] + d["labels"][2:]), "appears twice"),
        (lambda d: d.update(length=1.0), "stated length"),
        (lambda d: d.update(times=list(range(12))[::-1]), "increasing"),
        (lambda d: d.update(metric="euclid"), "metric"),
        (lambda d: d.update(labels=[13] + d["labels"][1:]), "out of range|not ±"),
    ],
)
def test_bad_files_raise_route_file_error(mutate, match):
    d = _paper_dict()
    mutate(d)
    with pytest.raises(RouteFileError, match=match):
        route_from_json(json.dumps(d))


def test_nan_and_garbage_rejected():
    text = json.dumps(_paper_dict()).replace("0.5", "NaN", 1)
    with pytest.raises(RouteFileError, match="finite"):
        route_from_json(text)
    with pytest.raises(RouteFileError, match="not valid JSON"):
        route_from_json("{")


def test_save_refuses_to_overwrite(tmp_path):
    r = route_from_labels(PAPER_ROUTE, "24-cell", "paper")
    save_route(r, tmp_path / "a.json")
    before = (tmp_path / "a.json").read_bytes()
    from routesearch import OutputExistsError

    with pytest.raises(OutputExistsError, match="force=True"):
        save_route(route_from_labels([1, 2], "24-cell"), tmp_path / "a.json")
    assert (tmp_path / "a.json").read_bytes() == before


def test_validate_catches_skips():
    r = route_from_labels(PAPER_ROUTE[:-1], "24-cell", "paper")
    rep = validate_route(r)
    assert not rep.ok and "skips 1" in rep.problems[0]


def test_validate_custom_set_against_its_orientations():
    from routesearch import orientation_set

    q = orientation_set("600-cell").quaternions[:6]
    full = route_from_labels([3, 1, 2, 6, 5, 4], q, "quotient")
    alone = validate_route(full)
    assert alone.ok and not alone.coverage_checked and alone.orientations is None
    rep = validate_route(full, q)
    assert rep.ok and rep.coverage_checked and rep.visited == 6
    # the certificate matches an independent check: every step equal to the set's minimum,
    # both computed here from the quaternions and the labels
    w = distances(q, "quotient")
    smallest = w[~np.eye(6, dtype=bool)].min()
    idx = np.array([3, 1, 2, 6, 5, 4]) - 1
    steps = w[idx[:-1], idx[1:]]
    assert rep.minimum_step_certificate == bool(np.allclose(steps, smallest, atol=1e-9))
    # and a route made of smallest steps only does carry it
    chain = _smallest_step_chain(w)
    assert chain is not None  # these six have one (found by brute force)
    rep = validate_route(route_from_labels([i + 1 for i in chain], q, "quotient"), q)
    assert rep.ok and rep.minimum_step_certificate is True
    short = route_from_labels([3, 1, 2], q, "quotient")
    rep = validate_route(short, q)
    assert not rep.ok and "skips 3" in rep.problems[0]


def _smallest_step_chain(w):
    """A Hamiltonian path of smallest steps by brute force, or None."""
    import itertools

    n = len(w)
    low = w[~np.eye(n, dtype=bool)].min()
    for p in itertools.permutations(range(n)):
        if np.allclose(w[p[:-1], p[1:]], low, atol=1e-9):
            return list(p)
    return None


def test_certificate_false_when_a_step_is_longer():
    r = route_from_labels([1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12], "24-cell", "quotient")
    rep = validate_route(r)
    # 1-2 is π/2 (orthogonal), not the minimum π/3
    assert rep.ok and rep.minimum_step_certificate is False
