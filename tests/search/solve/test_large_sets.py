"""Large sets: no n x n structure on the exact solver's path, refusals before the expensive work.

References: brute-force distances (numpy) for which orientations have a step within max_step;
tracemalloc for the memory a call allocates (an n x n float table would exceed the ceiling).
"""

from __future__ import annotations

import tracemalloc

import numpy as np
import pytest
from helpers import distances

from routesearch.core.grids import random_orientations
from routesearch.errors import InfeasibleRouteError, InvalidInputError
from routesearch.search.problem import RouteProblem
from routesearch.search.solve import shortest_route
from routesearch.search.solve.exact.costs import DENSE_LIMIT


def test_exact_path_holds_no_n_by_n_table():
    n = DENSE_LIMIT + 500  # an n x n float table: 72 MB
    p = RouteProblem(random_orientations(n, seed=4))
    tracemalloc.start()
    r = shortest_route(p, time_limit=2)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    assert sorted(r.labels) == list(range(1, n + 1))
    assert r.lower_bound <= r.length
    assert peak < 40e6
    assert not p.levels_built  # nor the level table behind the result


def test_isolated_orientation_refused_before_any_table():
    q = random_orientations(400, seed=5)
    a = distances(q, "quotient")
    np.fill_diagonal(a, np.inf)
    nearest = a.min(axis=1)
    step = float(np.sort(nearest)[-1]) * 0.999  # below the farthest orientation's nearest step
    p = RouteProblem(q)
    with pytest.raises(InfeasibleRouteError, match="too few such steps") as err:
        shortest_route(p, max_step=step, time_limit=30)
    assert err.value.param == "max_step"
    assert not p.levels_built and "angles" not in vars(p)


def test_max_step_that_admits_every_orientation_is_not_refused_early():
    q = random_orientations(12, seed=6)
    a = distances(q, "quotient")
    step = float(np.max(a)) + 0.01  # every step allowed: the complete graph
    r = shortest_route(RouteProblem(q), max_step=step, time_limit=5)
    assert sorted(r.labels) == list(range(1, 13))


def test_time_limit_shorter_than_the_level_tables_refused_at_once():
    p = RouteProblem(random_orientations(5000, seed=7))
    with pytest.raises(InvalidInputError, match="too short for the level method") as err:
        shortest_route(p, max_step=0.3, time_limit=1)
    assert err.value.param == "time_limit"
    assert not p.levels_built
