"""Route files name the built-in set their labels index (a polytope or a grid), and validation
checks coverage against that set, regenerated from its name.

A route of a ``--grid`` set did not record its grid: a Hopf route with a node dropped validated
as "valid, coverage not checked".
"""

from __future__ import annotations

import json

import pytest
from bad_inputs import given_route as _given

from routesearch import OrientationSet, RouteProblem, load_route, save_route, shortest_route
from routesearch.core.grids import grid_orientations, grid_set
from routesearch.errors import RouteFileError
from routesearch.io.route_validation import validate_route
from routesearch.io.routefile import route_from_labels


@pytest.mark.parametrize("spec", ["hopf:0", "random:30:4", "group:T"])
def test_a_solved_grid_route_records_its_grid_and_is_checked_against_it(tmp_path, spec):
    r = shortest_route(RouteProblem(grid_set(spec)), time_limit=20).to_route()
    assert r.grid == spec and r.polytope is None
    save_route(r, tmp_path / "r.json")
    assert json.loads((tmp_path / "r.json").read_text())["grid"] == spec
    back = load_route(tmp_path / "r.json")
    assert back.grid == spec and back.labels == r.labels
    v = validate_route(tmp_path / "r.json")
    n = len(grid_orientations(spec))
    assert v.ok and v.coverage_checked and v.orientations == n == v.visited
    assert v.summary().startswith(f"{tmp_path / 'r.json'}: valid {spec} route")


def test_a_grid_route_with_a_node_dropped_is_invalid(tmp_path):
    s = grid_set("hopf:0")
    full = route_from_labels(list(range(1, len(s) + 1)), s).to_dict()
    path = tmp_path / "drop.json"
    path.write_text(json.dumps(_given(full, drop=6)))
    v = validate_route(path)
    assert not v.ok and v.coverage_checked
    assert v.problems == ["skips 1 orientation(s): [6]"]
    # the same file without its grid: nothing to check coverage against, as before
    anonymous = _given(full, drop=6)
    del anonymous["grid"]
    path.write_text(json.dumps(anonymous))
    v = validate_route(path)
    assert v.ok and not v.coverage_checked
    # ... unless the set is given
    v = validate_route(path, s)
    assert not v.ok and "skips 1 orientation(s): [6]" in v.problems


def test_only_the_grid_itself_is_recorded_as_the_grid():
    s = grid_set("hopf:0")
    moved = OrientationSet("hopf:0", s.quaternions[::-1].copy(), "a file named like the grid")
    assert RouteProblem(moved).grid is None
    assert route_from_labels([1, 2, 3], moved).grid is None
    assert RouteProblem(s).grid == "hopf:0"
    # polytope routes keep their files as they were: no grid field
    assert "grid" not in route_from_labels([1, 2, 3], "24-cell").to_dict()


def _hopf_file(**changes) -> str:
    s = grid_set("hopf:0")
    d = _given(route_from_labels([1, 2, 3, 4], s).to_dict())
    d.update(changes)
    return json.dumps(d)


@pytest.mark.parametrize(
    ("changes", "match"),
    [
        ({"grid": "hopf:9"}, "field grid: 'hopf:9': R must be"),
        ({"grid": "cube"}, "field grid: 'cube' is not known"),
        ({"grid": "Hopf:0"}, "spelled 'hopf:0'"),
        ({"grid": "hopf:0", "polytope": "24-cell"}, "both a polytope and a grid"),
        ({"grid": "hopf:1"}, "is not ± the hopf:1 orientation of label 1"),
        ({"grid": "group:T", "labels": [1, 2, 3, 99]}, "label 99 out of range; group:T has 1..12"),
        ({"grid": 7}, "field grid"),
    ],
)
def test_a_file_naming_a_grid_it_does_not_follow_is_refused(tmp_path, changes, match):
    path = tmp_path / "r.json"
    path.write_text(_hopf_file(**changes))
    with pytest.raises(RouteFileError, match=match):
        load_route(path)
