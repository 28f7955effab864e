"""The independent-probes baseline of the estimate benchmark against exact counts."""

from __future__ import annotations

import math

import numpy as np
import pytest

from bench.sis_baseline import sis_estimate
from routesearch.search.counting import count_optimal_routes
from routesearch.search.problem import RouteProblem

# cases whose optimum uses only smallest steps, each kind of ends
CASES = [
    ("tesseract", "paper", {"closed": True}),
    ("24-cell", "quotient", {"start": 1, "end": 4}),
    ("24-cell", "paper", {"start": 1}),
    ("24-cell", "paper", {"end": 5}),
    ("24-cell", "paper", {"closed": True}),
]


@pytest.mark.parametrize("name,metric,kw", CASES)
def test_the_mean_over_seeds_is_the_exact_count(name, metric, kw):
    exact = count_optimal_routes(name, metric, **kw)
    assert exact.all_smallest
    problem = RouteProblem(name, metric=metric, **kw)
    runs = [sis_estimate(problem, samples=500, seed=seed) for seed in range(8)]
    est = np.array([r["estimate"] for r in runs])
    # each run's half-width is 1.96 standard errors: pooled, the mean's standard error
    se = math.sqrt(sum(((r["ci_high"] - r["ci_low"]) / 2 / 1.96) ** 2 for r in runs)) / len(runs)
    assert abs(est.mean() - exact.count) <= 4 * se + 1e-9 * exact.count
    assert sum(r["ci_low"] <= exact.count <= r["ci_high"] for r in runs) >= 6


def test_a_set_without_all_smallest_routes_estimates_zero():
    # tesseract quotient from 1 to 4: no route has every step at the smallest distance
    assert not count_optimal_routes("tesseract", start=1, end=4).all_smallest
    r = sis_estimate(RouteProblem("tesseract", start=1, end=4), samples=200, seed=0)
    assert r["estimate"] == 0 and r["completed_probes"] == 0
