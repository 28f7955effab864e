"""The route-count estimator against exact counts: coverage, unbiasedness, honesty, errors."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from routesearch import orientation_set
from routesearch.cli.main import main
from routesearch.errors import InvalidInputError
from routesearch.search.counting import count_optimal_routes
from routesearch.search.estimate.sis import estimate_route_count

# Cases whose optimum uses only smallest steps, so the exact count is what is estimated.
CASES = [
    ("tesseract", "paper", {}),
    ("tesseract", "paper", {"closed": True}),
    ("24-cell", "quotient", {}),
    ("24-cell", "quotient", {"start": 1, "end": 4}),
    ("24-cell", "paper", {"start": 1}),
    ("24-cell", "paper", {"end": 5}),
    ("24-cell", "paper", {"closed": True}),
]


@pytest.mark.parametrize("name,metric,kw", CASES)
def test_exact_count_inside_ci_for_most_seeds(name, metric, kw):
    s = orientation_set(name)
    exact = count_optimal_routes(s, metric, **kw)
    assert exact.all_smallest
    runs = [estimate_route_count(s, metric, samples=1500, seed=seed, **kw) for seed in range(10)]
    covered = sum(r.ci_low <= exact.count <= r.ci_high for r in runs)
    assert covered >= 8  # nominal 95 %; 8 of 10 leaves room for chance, not for bias
    # pooled over the seeds: the mean of unbiased estimates, within 4 pooled standard errors
    mean = np.mean([r.estimate for r in runs])
    se = math.sqrt(sum(r.std_error**2 for r in runs)) / len(runs)
    assert abs(mean - exact.count) <= 4 * se + 1e-9 * exact.count


@pytest.mark.parametrize("proposal", ["uniform", "degree"])
def test_unbiased_with_a_large_sample(proposal):
    s = orientation_set("24-cell")
    exact = count_optimal_routes(s, "quotient", start=1).count
    r = estimate_route_count(s, start=1, samples=60_000, seed=11, proposal=proposal)
    assert abs(r.estimate - exact) <= 4 * r.std_error
    assert r.std_error / r.estimate < 0.02


def test_deterministic_for_a_seed():
    s = orientation_set("24-cell")
    a = estimate_route_count(s, samples=500, seed=7)
    b = estimate_route_count(s, samples=500, seed=7)
    c = estimate_route_count(s, samples=500, seed=8)
    assert a.estimate == b.estimate and a.ci_low == b.ci_low
    assert a.estimate != c.estimate


def test_zero_when_no_all_smallest_route_exists():
    # tesseract quotient: its smallest-distance graph is bipartite K(4,4) with λ(1), λ(4) on
    # one side, so no all-π/3 route joins them; the exact optimum uses a longer step.
    s = orientation_set("tesseract")
    exact = count_optimal_routes(s, start=1, end=4)
    assert not exact.all_smallest and exact.count > 0
    r = estimate_route_count(s, start=1, end=4, samples=200, seed=0)
    assert r.estimate == 0 and not r.exists and r.successes == 0
    assert "does NOT show" in r.summary()


@settings(max_examples=20, deadline=None)
@given(n=st.integers(3, 8), seed=st.integers(0, 1000))
def test_a_completed_probe_means_an_all_smallest_route_exists(n, seed):
    rng = np.random.default_rng(seed)
    q = rng.normal(size=(n, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    r = estimate_route_count(q, samples=200, seed=seed)
    exact = count_optimal_routes(q)
    if r.exists:
        assert exact.all_smallest
        assert r.ci_low <= exact.count <= r.ci_high or r.ess < 20


def test_600cell_gives_an_interval():
    r = estimate_route_count(orientation_set("600-cell"), samples=400, seed=0)
    assert r.exists and 0 < r.ci_low < r.estimate < r.ci_high
    assert r.log10_estimate == pytest.approx(math.log10(r.estimate))
    assert r.neighbours_per_orientation == [12]


@pytest.mark.parametrize(
    "kw,match",
    [
        ({"samples": 0}, "samples"),
        ({"samples": 2.5}, "samples"),
        ({"proposal": "greedy"}, "proposal"),
        ({"confidence": 1.5}, "confidence"),
        ({"beta": float("nan")}, "beta"),
        ({"start": 99}, "out of range"),
        ({"start": 2, "end": 2}, "start equals end"),
        ({"closed": True, "end": 3}, "closed tour"),
        ({"metric": "euclid"}, "metric"),
    ],
)
def test_bad_input(kw, match):
    with pytest.raises(InvalidInputError, match=match):
        estimate_route_count(orientation_set("24-cell"), **kw)


def test_cli_estimate_json_and_errors(capsys):
    argv = ["estimate", "-p", "24-cell", "--samples", "3000", "--compare-exact", "--json"]
    assert main(argv) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["exact"] is False and d["exact_inside_ci"] is True
    for bad in (["--samples", "0"], ["--samples", "-5"], ["--confidence", "2"], ["-p", "x"]):
        try:
            code = main(["estimate", *bad])
        except SystemExit as exc:
            code = exc.code
        assert code == 2
        err = capsys.readouterr().err.strip()
        assert len(err.splitlines()) == 1 and "error" in err
