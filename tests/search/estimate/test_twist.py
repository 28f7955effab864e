"""The twisted estimator: unbiased on exact cases, reproducible, features as in the kernel."""

from __future__ import annotations

import math
import time

import numpy as np
import pytest

from routesearch import orientation_set
from routesearch.search.counting import count_optimal_routes
from routesearch.search.estimate import estimate_path_count, estimate_route_count, hamilton_target
from routesearch.search.estimate.smc.population import run_population
from routesearch.search.estimate.smc.twist import fit_twist, route_features
from tests.search.estimate.test_smc import hamilton_paths_dp, induced

# (polytope, metric, 1-based options) with an exact count
CASES = [
    ("tesseract", "paper", {}),
    ("tesseract", "paper", {"closed": True}),
    ("24-cell", "quotient", {"start": 1, "end": 4}),
    ("24-cell", "paper", {"start": 1}),
    ("24-cell", "paper", {"closed": True}),
]


@pytest.mark.parametrize("name,metric,kw", CASES)
def test_twisted_mean_is_the_exact_count_within_its_error(name, metric, kw):
    s = orientation_set(name)
    truth = count_optimal_routes(s, metric, **kw).count
    runs = [
        estimate_route_count(s, metric, method="twisted", samples=600, seed=seed, **kw)
        for seed in range(8)
    ]
    assert all(r.estimator == "twisted" and "twisted" in r.method for r in runs)
    covered = sum(r.ci_low <= truth <= r.ci_high for r in runs)
    assert covered >= 6  # nominal 95 %; the coverage study measures it
    mean = np.mean([r.estimate for r in runs])
    se = math.sqrt(sum(r.std_error**2 for r in runs)) / len(runs)
    assert abs(mean - truth) <= 4 * se + 1e-9 * truth


@pytest.mark.parametrize("name,size,seed", [("120-cell", 18, 1), ("600-cell", 16, 0)])
def test_twisted_unbiased_on_induced_subgraphs(name, size, seed):
    adj = induced(name, size, seed)
    truth = hamilton_paths_dp(adj)
    r = estimate_path_count(adj, method="twisted", samples=3000, seed=seed)
    assert abs(r.estimate - truth) <= 4 * r.std_error + 1e-9 * truth


def test_twisted_is_the_same_for_any_number_of_workers():
    s = orientation_set("24-cell")
    one = estimate_route_count(s, "paper", start=1, method="twisted", samples=1500, seed=3)
    two = estimate_route_count(s, "paper", start=1, method="twisted", samples=1500, seed=3,
                               workers=2)  # fmt: skip
    assert one.estimate == two.estimate and one.ci_high == two.ci_high


def test_route_features_match_the_kernel_features_of_the_move_made():
    # the numpy features of the routes after a move equal the numba features of that move
    # (without resampling particle i at stage t + 1 is the child of particle i at stage t)
    s = orientation_set("600-cell")
    from routesearch.core.metrics import angle_matrix, distance_levels

    adj = distance_levels(angle_matrix(s.quaternions, "quotient"))[1] == 0
    t = hamilton_target(adj)
    seen = []

    def rec(stage, visited, rdeg, heads, feats, k):
        seen.append((stage, visited.copy(), rdeg.copy(), heads.copy(), feats.copy(), k.copy()))

    run_population(t, 30, np.random.default_rng(4), threshold=0.0, recorder=rec)  # no resampling
    d1 = int(t.degrees.max()) + 1
    checked = 0
    for before, after in zip(seen[:-1], seen[1:], strict=True):
        st, feats, k = before[0], before[4], before[5]
        vis2, rd2, heads2 = after[1], after[2], after[3]
        phi = route_features(vis2, rd2, heads2, d1)
        for i in range(len(k)):
            if k[i] > 0:
                assert any((feats[i, j] == phi[i]).all() for j in range(k[i])) or st == 0
                checked += 1
        if checked > 300:
            break
    assert checked > 300


def test_fit_is_deterministic_and_zero_at_the_end():
    t = hamilton_target(induced("120-cell", 18, 1))
    a = fit_twist(t, np.random.SeedSequence(7), particles=50)
    b = fit_twist(t, np.random.SeedSequence(7), particles=50)
    assert a is not None and b is not None and (a == b).all()
    assert (a[t.n] == 0).all()


def test_twisted_keeps_the_time_limit_pilot_included():
    from routesearch.errors import InvalidInputError

    s = orientation_set("600-cell")
    t0 = time.perf_counter()
    try:
        r = estimate_route_count(s, method="twisted", time_limit=1.5, population=50, seed=1)
    except InvalidInputError as exc:  # the pilot or the batches did not fit: one message
        assert "time_limit" in str(exc)
    else:
        assert r.time_limited and r.batches >= 2 and r.estimator == "twisted"
    assert time.perf_counter() - t0 <= 1.5 + 1.0
