"""search.problem: one validated request for every search (solve, count, list, estimate)."""

from __future__ import annotations

import numpy as np
import pytest
from helpers import SEARCHES, close_pairs, distances, random_quaternions

from routesearch import OrientationSet, orientation_set
from routesearch.errors import InvalidInputError
from routesearch.search.problem import RouteProblem, as_problem


@pytest.mark.parametrize("source", ["24-cell", "set", "array"])
def test_every_orientation_input_builds_the_same_problem(source):
    s = orientation_set("24-cell")
    given = {"24-cell": "24-cell", "set": s, "array": s.quaternions}[source]
    p = RouteProblem(given, metric="paper", start=3, end="5")
    assert (p.n, p.start, p.end, p.closed, p.steps) == (12, 2, 4, False, 11)
    np.testing.assert_allclose(p.angles, distances(s.quaternions, "paper"), atol=1e-12)
    assert p.level_values[0] == pytest.approx(np.pi / 3)
    assert np.all((p.levels == 0) == np.isclose(p.angles, np.pi / 3))


def test_closed_tours_are_listed_from_label_one_unless_given():
    p = RouteProblem("tesseract", closed=True)
    assert (p.start, p.first, p.steps) == (None, 0, 8)
    assert RouteProblem("tesseract", closed=True, start=4).first == 3


@pytest.mark.parametrize(
    ("kw", "match"),
    [
        ({"start": 0}, "out of range"),
        ({"start": 13}, "out of range"),
        ({"start": "x"}, "not an integer"),
        ({"start": 2, "end": 2}, "start equals end"),
        ({"end": 3, "closed": True}, "no separate end"),
        ({"metric": "euclid"}, "unknown metric"),
    ],
)
def test_bad_requests_are_refused_with_what_is_accepted(kw, match):
    metric = kw.pop("metric", "quotient")
    with pytest.raises(InvalidInputError, match=match):
        RouteProblem("24-cell", metric=metric, **kw)


def test_a_repeated_orientation_is_refused():
    q = orientation_set("16-cell").quaternions
    with pytest.raises(InvalidInputError, match="same orientation"):
        RouteProblem(np.vstack([q, -q[:1]]))


@pytest.mark.parametrize("form", ["array", "scipy single", "scipy stack of one", "angles 1x1"])
def test_a_single_orientation_is_no_route(form):
    # the one rule (core.orientations.MIN_ROUTE) of every door: a route file of one orientation
    # would be refused by its own schema (minItems 2) and by the motion (no step to move along)
    from scipy.spatial.transform import Rotation

    given = {
        "array": lambda: [[1.0, 0, 0, 0]],
        "scipy single": lambda: Rotation.from_quat([0.0, 0, 0, 1]),
        "scipy stack of one": lambda: Rotation.random(1, random_state=3),
    }
    with pytest.raises(InvalidInputError, match="at least 2 orientations") as err:
        if form == "angles 1x1":
            RouteProblem.from_angles([[0.0]], "dot")
        else:
            RouteProblem(given[form]())
    assert err.value.param == "orientations"


def test_route_files_take_what_problems_take():
    from routesearch.core.orientations import MIN_ROUTE
    from routesearch.io.routefile import route_schema

    fields = route_schema()["properties"]
    assert fields["labels"]["minItems"] == fields["quaternions"]["minItems"] == MIN_ROUTE
    RouteProblem(random_quaternions(MIN_ROUTE, 1))  # the smallest set is accepted


def test_closed_tours_need_three_orientations():
    q = orientation_set("16-cell").quaternions[:2]
    with pytest.raises(InvalidInputError, match="at least 3"):
        RouteProblem(OrientationSet("two", q, "test"), closed=True)


def test_from_angles_takes_an_explicit_distance_matrix():
    w = np.array([[0, 1, 2], [1, 0, 1], [2, 1, 0]], dtype=float)
    p = RouteProblem.from_angles(w, "line", start=1)
    assert (p.n, p.start, p.quaternions) == (3, 0, None)
    assert p.level_values.tolist() == [1.0, 2.0]
    with pytest.raises(InvalidInputError, match="square"):
        RouteProblem.from_angles(np.ones((2, 3)), "bad")


def test_a_big_set_builds_without_tables_and_refuses_them_in_one_line():
    from helpers import random_quaternions

    from routesearch.errors import TooLargeError
    from routesearch.search.problem import MAX_DENSE

    q = random_quaternions(MAX_DENSE + 1, 5)
    p = RouteProblem(q)
    assert p.n == MAX_DENSE + 1 and not p.dense
    # distances on demand agree with a direct computation, without any n x n table
    i, j = np.array([0, 17, MAX_DENSE]), np.array([5, 3, 0])
    want = np.arccos(np.clip(np.abs(np.einsum("ij,ij->i", q[i], q[j])), -1, 1))
    np.testing.assert_allclose(p.distance(i, j), want, atol=1e-12)
    assert "angles" not in vars(p)
    with pytest.raises(TooLargeError, match="at most 10,000 orientations"):
        p.angles  # noqa: B018 - the property refuses


@pytest.mark.parametrize("metric", ["quotient", "paper"])
def test_distance_on_demand_equals_the_table(metric):
    q = random_quaternions(40, 3)
    fresh, tabled = RouteProblem(q, metric=metric), RouteProblem(q, metric=metric)
    a = tabled.angles  # built once and kept
    assert tabled.angles is a
    i, j = np.meshgrid(np.arange(40), np.arange(40), indexing="ij")
    np.testing.assert_allclose(fresh.distance(i, j), a, atol=1e-12)
    off = ~np.eye(40, dtype=bool)  # the reference leaves arccos(1 - eps) on the diagonal
    np.testing.assert_allclose(a[off], distances(q, metric)[off], atol=1e-12)
    assert np.all(np.diag(fresh.distance(i, j)) == 0.0)


@pytest.mark.parametrize("side", ["body", "world"])
@pytest.mark.parametrize("symmetry", ["432", "622"])
def test_distance_on_demand_is_the_table_bit_for_bit_under_a_symmetry(symmetry, side):
    """Misorientations on demand (any size) and from the table are one computation: the same
    bits in either order, close pairs (the chord) included."""
    q = close_pairs(30, 4, 0.004, symmetry)
    fresh = RouteProblem(q, symmetry=symmetry, symmetry_side=side)
    a = RouteProblem(q, symmetry=symmetry, symmetry_side=side).angles
    i, j = np.meshgrid(np.arange(60), np.arange(60), indexing="ij")
    assert np.array_equal(fresh.distance(i, j), a)
    assert np.array_equal(fresh.distance(j, i), a)


def test_as_problem_keeps_a_problem_and_refuses_parameters_beside_it():
    p = RouteProblem("24-cell", metric="paper", start=1)
    assert as_problem(p) is p
    for kw in ({"start": 2}, {"end": 3}, {"closed": False}):
        with pytest.raises(InvalidInputError) as err:
            as_problem(p, **kw)
        assert err.value.param == next(iter(kw))
    with pytest.raises(InvalidInputError) as err:
        as_problem(p, "quotient")
    assert err.value.param == "metric"
    old = as_problem("24-cell", "paper", start=1)
    assert (old.n, old.metric, old.start, old.closed) == (12, "paper", 0, False)


def test_errors_name_the_parameter_at_fault():
    cases = [({"start": 13}, "start"), ({"end": "x"}, "end"), ({"metric": "euclid"}, "metric"),
             ({"start": 2, "end": 2}, "end"), ({"end": 2, "closed": True}, "end")]  # fmt: skip
    for kw, param in cases:
        with pytest.raises(InvalidInputError) as err:
            RouteProblem("24-cell", **kw)
        assert err.value.param == param, kw
        assert str(err.value).startswith(f"{param}: ")


@pytest.mark.parametrize("search", ["count", "solve", "list"])
def test_the_old_call_form_gives_what_the_problem_gives(search):
    from routesearch import count_optimal_routes, iter_optimal_routes, shortest_route

    p = RouteProblem("tesseract", metric="paper", start=2)
    if search == "count":
        assert (
            count_optimal_routes(p).count
            == count_optimal_routes("tesseract", "paper", start=2).count
        )
    elif search == "solve":
        assert shortest_route(p).labels == shortest_route("tesseract", "paper", start=2).labels
    else:
        got = list(iter_optimal_routes(p, limit=5))
        assert got == list(iter_optimal_routes("tesseract", "paper", start=2, limit=5))


@pytest.mark.parametrize("side", ["body", "world"])
def test_neighbours_under_a_symmetry_are_the_nearest_misorientations(side):
    from routesearch.core.point_groups import misorientation_matrix

    q = random_quaternions(60, 3)
    p = RouteProblem(q, symmetry="432", symmetry_side=side)
    a = misorientation_matrix(q, "432", side)  # the dense reference, by the group's formula
    np.fill_diagonal(a, np.inf)
    idx, d = p.neighbours(3)
    np.testing.assert_allclose(d, np.sort(a, axis=1)[:, :3], atol=1e-12)
    np.testing.assert_allclose(a[np.arange(60)[:, None], idx], d, atol=1e-12)


def _call(name: str, problem, tmp_path):
    import routesearch

    fn = getattr(routesearch, name)
    if name == "write_optimal_routes":
        return fn(problem, tmp_path / "routes.jsonl", progress=False)
    if name == "iter_optimal_routes":
        return list(fn(problem, limit=3))
    if name == "estimate_route_count":
        return fn(problem, samples=200, seed=0)
    if name == "shortest_route":
        return fn(problem, time_limit=20)
    if name == "least_turning_route":
        return fn(problem, time_limit=20)
    return fn(problem)


@pytest.mark.parametrize("name", SEARCHES)
def test_each_search_validates_the_set_once_and_builds_its_tables_once(name, monkeypatch, tmp_path):
    """One trip for the orientation set: validated when the problem is built, never again, and
    its distance table built once, however many parts of the search read it."""
    import routesearch.core.metrics as metrics
    import routesearch.core.orientations as orientations
    import routesearch.search.problem as problem_module

    q = orientation_set("tesseract").quaternions
    calls = {"validate": 0, "table": 0}
    real_check = orientations.check_quaternions
    real_table = problem_module.angle_matrix

    def counted_check(*args, **kwargs):
        calls["validate"] += 1
        return real_check(*args, **kwargs)

    def counted_table(*args, **kwargs):
        calls["table"] += 1
        return real_table(*args, **kwargs)

    monkeypatch.setattr(orientations, "check_quaternions", counted_check)
    monkeypatch.setattr(problem_module, "angle_matrix", counted_table)
    monkeypatch.setattr(metrics, "angle_matrix", counted_table)
    p = RouteProblem(q)
    assert calls == {"validate": 1, "table": 0}  # built: validated, no table yet
    _call(name, p, tmp_path)
    assert calls["validate"] == 1, f"{name} validated the set again"
    assert calls["table"] <= 1, f"{name} built the distance table {calls['table']} times"


@pytest.mark.parametrize("symmetry", [None, "432", "622"])
def test_levels_rank_every_pair_as_a_sweep_over_every_cell(symmetry):
    """The level table against its definition, cell by cell (the greedy starts over every
    off-diagonal distance, each cell in the last level starting at or below it), on a set
    whose close pairs take the chord formula."""
    p = RouteProblem(close_pairs(40, 5, 0.004, symmetry), symmetry=symmetry)
    a = p.angles
    off = ~np.eye(p.n, dtype=bool)
    starts: list[float] = []
    for x in np.unique(a[off]):
        if not starts or x - starts[-1] > 1e-9:
            starts.append(float(x))
    assert p.level_values.tolist() == starts
    want = np.where(off, np.searchsorted(np.array(starts), a, side="right") - 1, -1)
    assert np.array_equal(p.levels, want)
