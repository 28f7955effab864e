"""A time limit shorter than the exact solver's quickest answer is refused before any work:
the limit is a wall-clock promise, and a first route and a bound cannot be had in less."""

from __future__ import annotations

import pytest

from routesearch import RouteProblem, random_orientations, shortest_route
from routesearch.errors import InvalidInputError
from routesearch.search.solve import dispatch
from routesearch.search.solve.dispatch import (
    QUICKEST_SECONDS_PER_NODE,
    QUICKEST_SECONDS_PER_PAIR,
)
from routesearch.search.solve.exact.costs import DENSE_LIMIT


def _no_search(*args, **kwargs):
    raise AssertionError("the search started although the limit was refused")


@pytest.mark.parametrize("n", [DENSE_LIMIT - 500, DENSE_LIMIT + 20_000])
def test_a_limit_below_the_quickest_answer_is_refused_before_the_search(n, monkeypatch):
    monkeypatch.setattr(dispatch, "solve_exact", _no_search)
    p = RouteProblem(random_orientations(n, seed=2))
    dense = n <= DENSE_LIMIT
    need = QUICKEST_SECONDS_PER_PAIR * n * n if dense else QUICKEST_SECONDS_PER_NODE * n
    with pytest.raises(InvalidInputError, match="too short for the exact solver") as err:
        shortest_route(p, time_limit=0.5 * need)
    assert err.value.param == "time_limit"
    assert f"{n:,} orientations" in err.value.message
    assert "angles" not in vars(p)  # no table was built to find out


def test_a_limit_that_covers_the_quickest_answer_reaches_the_search(monkeypatch):
    reached = []

    def record(*args, **kwargs):
        reached.append(kwargs["time_limit"])
        raise RuntimeError("stop here")

    monkeypatch.setattr(dispatch, "solve_exact", record)
    n = DENSE_LIMIT + 2_000
    with pytest.raises(RuntimeError, match="stop here"):
        shortest_route(RouteProblem(random_orientations(n, seed=3)), time_limit=30)
    assert reached and 0 < reached[0] <= 30
