"""The estimate's options: each checked once where it is built, naming the parameter."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from routesearch.errors import InvalidInputError
from routesearch.search.estimate import EstimateOptions, estimate_route_count
from routesearch.search.estimate.options import MAX_GIVEN_POPULATION, MAX_SAMPLES, MAX_WORKERS

BAD = [
    ({"samples": 0}, "samples", "positive integer"),
    ({"samples": -3}, "samples", "positive integer"),
    ({"samples": 2.5}, "samples", "positive integer"),
    ({"samples": True}, "samples", "positive integer"),
    ({"samples": 1}, "samples", "at least 2"),
    ({"samples": MAX_SAMPLES + 1}, "samples", "at most"),
    ({"samples": 100, "population": 1000}, "samples", "twice the population"),
    ({"time_limit": 0}, "time_limit", "positive finite number of seconds"),
    ({"time_limit": float("nan")}, "time_limit", "positive finite number of seconds"),
    ({"time_limit": float("inf")}, "time_limit", "positive finite number of seconds"),
    ({"time_limit": "5"}, "time_limit", "must be a number"),
    ({"population": 0}, "population", "positive integer"),
    ({"population": MAX_GIVEN_POPULATION + 1}, "population", "at most 1,000,000"),
    ({"workers": 0}, "workers", "positive integer"),
    ({"workers": MAX_WORKERS + 1}, "workers", f"at most {MAX_WORKERS}"),
    ({"seed": -1}, "seed", "non-negative integer"),
    ({"seed": 1.5}, "seed", "non-negative integer"),
    ({"seed": "7"}, "seed", "non-negative integer"),
    ({"confidence": 1}, "confidence", "(0, 1)"),
    ({"confidence": float("nan")}, "confidence", "(0, 1)"),
    ({"beta": float("inf")}, "beta", ">= 0"),
    ({"beta": -1}, "beta", ">= 0"),
    ({"threshold": 1.5}, "threshold", "[0, 1]"),
    ({"alpha": -0.1}, "alpha", "[0, 1]"),
    ({"method": "magic"}, "method", "accepted: auto, smc, frontier"),
    ({"method": "sis"}, "method", "accepted"),
    ({"method": "twisted"}, "method", "accepted"),
    ({"scheduler": 3}, "scheduler", "address"),
    ({"lookahead": "yes"}, "lookahead", "True or False"),
]


@pytest.mark.parametrize("kw,param,words", BAD, ids=[str(b[0]) for b in BAD])
def test_a_bad_option_is_refused_naming_it(kw, param, words):
    with pytest.raises(InvalidInputError) as err:
        EstimateOptions(**kw)
    assert err.value.param == param and words in err.value.message
    assert "\n" not in str(err.value) and "np." not in str(err.value)


@pytest.mark.parametrize("kw,param,words", BAD[:8], ids=[str(b[0]) for b in BAD[:8]])
def test_the_keyword_form_is_checked_the_same_way(kw, param, words):
    with pytest.raises(InvalidInputError) as err:
        estimate_route_count("16-cell", **kw)
    assert err.value.param == param and words in err.value.message


def test_numpy_scalars_are_accepted_and_shown_as_numbers():
    o = EstimateOptions(samples=np.int64(400), seed=np.uint32(3), time_limit=np.float64(2.5))
    assert (o.samples, o.seed, o.time_limit) == (400, 3, 2.5)
    assert type(o.samples) is int and type(o.seed) is int and type(o.time_limit) is float
    with pytest.raises(InvalidInputError) as err:
        EstimateOptions(seed=np.float64(2.0))
    assert "np." not in err.value.message and "2.0" in err.value.message


def test_options_are_frozen_and_checked_again_when_replaced():
    o = EstimateOptions(samples=4000)
    with pytest.raises(dataclasses.FrozenInstanceError):
        o.samples = 3  # type: ignore[misc]
    with pytest.raises(InvalidInputError) as err:
        dataclasses.replace(o, population=3000)
    assert err.value.param == "samples"


def test_a_huge_seed_is_a_seed_and_the_reported_entropy_repeats_the_run():
    a = estimate_route_count("24-cell", method="smc", samples=200, seed=None)
    b = estimate_route_count("24-cell", method="smc", samples=200, seed=a.entropy)
    assert a.entropy > 2**64 and a.batch_log10 == b.batch_log10


def test_an_unknown_keyword_is_a_type_error_naming_the_options():
    with pytest.raises(TypeError, match="samples"):
        estimate_route_count("16-cell", sample=100)
