"""Least turning among the shortest routes by CP-SAT, against ranking the full listing."""

from __future__ import annotations

import numpy as np
import pytest

from routesearch import orientation_set
from routesearch.errors import InvalidInputError
from routesearch.search.lexicographic import least_turning_route
from routesearch.search.listing import optimal_route_array
from routesearch.search.problem import RouteProblem
from routesearch.search.ranking import TURNING_TOL, rank_routes, route_turning, turning_table
from routesearch.study.paper import paper_vertices


@pytest.mark.parametrize(
    ("name", "metric", "kw"),
    [
        ("16-cell", "quotient", {}),
        ("tesseract", "quotient", {}),
        ("tesseract", "quotient", {"closed": True}),
        ("tesseract", "paper", {"start": 2}),
        ("paper", "paper", {"start": 1}),
    ],
)
def test_least_turning_equals_the_best_of_the_listing(name, metric, kw):
    q = paper_vertices() if name == "paper" else orientation_set(name).quaternions
    shortest = metric == "quotient"
    listed = optimal_route_array(q, metric, **kw)
    best = rank_routes(RouteProblem(q, metric=metric, **kw), listed, top=1)
    res = least_turning_route(q, metric, time_limit=20, **kw)
    assert res.status == "OPTIMAL" and res.gap <= TURNING_TOL
    assert res.turning == pytest.approx(best.best_value, abs=TURNING_TOL)
    assert res.lower_bound <= best.best_value + 1e-12
    # the route is one of the listed optima, and its turning is recomputed independently
    assert any(np.array_equal(r, res.labels) for r in listed)
    table = turning_table(q, shortest=shortest)
    own = route_turning([res.labels], table, closed=kw.get("closed", False), base=1)[0]
    assert own == pytest.approx(res.turning, abs=1e-12)
    assert "least turning" in res.summary() and res.to_dict()["status"] == "OPTIMAL"


def test_sets_whose_optima_use_longer_steps_are_refused():
    rng = np.random.default_rng(3)
    q = rng.normal(size=(6, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    with pytest.raises(InvalidInputError, match="no route uses only the smallest step"):
        least_turning_route(q, "quotient", time_limit=5)


def test_a_first_route_refused_for_lack_of_time_leaves_the_search_without_a_hint(monkeypatch):
    # Under load the quarter of the limit given to the solver's first route can be too short
    # for its tables; the search must go on without that hint, and give the same optimum.
    import routesearch.search.solve as solve

    def refuse(problem, **kw):
        raise InvalidInputError("0.1 s is too short for the level method", param="time_limit")

    expected = least_turning_route(RouteProblem("tesseract"), time_limit=20)
    monkeypatch.setattr(solve, "shortest_route", refuse)
    got = least_turning_route(RouteProblem("tesseract"), time_limit=20)
    assert got.status == expected.status == "OPTIMAL"
    assert got.turning == pytest.approx(expected.turning, abs=TURNING_TOL)


def test_other_refusals_of_the_first_route_are_not_swallowed(monkeypatch):
    import routesearch.search.solve as solve

    def refuse(problem, **kw):
        raise InvalidInputError("something else is wrong", param="problem")

    monkeypatch.setattr(solve, "shortest_route", refuse)
    with pytest.raises(InvalidInputError, match="something else"):
        least_turning_route(RouteProblem("tesseract"), time_limit=20)
