"""What a solve result serialises: the levels its steps take, not every pair's."""

from __future__ import annotations

import math

from routesearch.core.grids import random_orientations
from routesearch.core.metrics import TOL
from routesearch.search.problem import RouteProblem
from routesearch.search.solve import shortest_route


def test_polytope_route_has_one_level_of_a_third_of_pi():
    # every step of the 24-cell's optimal routes in the paper metric is pi/3 (its edge)
    d = shortest_route(RouteProblem("24-cell", metric="paper", start=1)).to_dict()
    assert list(d["level_values"]) == ["0"]
    assert abs(d["level_values"]["0"] - math.pi / 3) <= 1e-12


def test_level_values_are_those_of_the_steps_only():
    n = 120
    p = RouteProblem(random_orientations(n, seed=4))
    r = shortest_route(p, time_limit=30)
    d = r.to_dict()
    # one value per level a step takes: O(route), not the n (n - 1) / 2 levels of the set
    assert set(d["level_values"]) == {str(int(lv)) for lv in r.step_levels}
    assert len(d["level_values"]) <= n - 1 < n * (n - 1) // 2
    pairs = p.angles[p.angles > 0]
    for step, lv in zip(d["steps"], r.step_levels, strict=True):
        value = d["level_values"][str(int(lv))]
        assert value - TOL <= step["angle"] <= value + TOL
        # the level's index counts the distinct distances of the set below it (no ties here)
        assert int(lv) == len({round(float(a), 9) for a in pairs if a < value - TOL})
