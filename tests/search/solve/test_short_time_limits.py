"""Answers under time limits too short to prove anything, and answers for one seed.

Under any limit the answer must be a valid route of the stated length, with a lower bound no
higher than the true optimum, and OPTIMAL only when the route is the optimum (within
LENGTH_TOL). The optimum comes from every permutation (n <= 8) or the Held-Karp subset
programme of tests/helpers.py (n <= 12), on the problem's own distance table. Equal seeds give
equal answers (the result's dict, solve time aside, serialised byte for byte).
"""

import json

import numpy as np
import pytest
from helpers import (
    check_solve_result,
    held_karp,
    random_quaternions,
    shortest_length_brute_force,
)
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from routesearch import RouteProblem, shortest_route

VARIANTS = {
    "free": {},
    "start": {"start": 2},
    "end": {"end": 3},
    "both": {"start": 1, "end": 4},
    "closed": {"closed": True},
    "closed from 3": {"closed": True, "start": 3},
}


def optimum(p: RouteProblem) -> float:
    ref = shortest_length_brute_force if p.n <= 8 else held_karp
    return ref(p.angles, start=p.start, end=p.end, closed=p.closed)


@pytest.mark.parametrize("time_limit", [0.01, 0.1])
@pytest.mark.parametrize("variant", VARIANTS)
@pytest.mark.parametrize(("n", "symmetry"), [(9, None), (12, None), (10, "622"), (11, "432")])
def test_a_short_limit_never_claims_more_than_it_proved(n, symmetry, variant, time_limit):
    p = RouteProblem(random_quaternions(n, n), symmetry=symmetry, **VARIANTS[variant])
    check_solve_result(p, shortest_route(p, time_limit=time_limit), optimum(p))


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    n=st.integers(3, 9),
    seed=st.integers(0, 2**20),
    variant=st.sampled_from(sorted(VARIANTS)),
    symmetry=st.sampled_from([None, None, "222", "432", "622", "3"]),
    time_limit=st.sampled_from([0.05, 10.0]),
)
def test_random_sets_bound_below_and_optimal_only_when_so(n, seed, variant, symmetry, time_limit):
    kw = VARIANTS[variant]
    if n < 4 and "end" in kw:
        kw = {}
    p = RouteProblem(random_quaternions(n, seed), symmetry=symmetry, **kw)
    best = optimum(p)
    r = shortest_route(p, time_limit=time_limit, seed=seed % 7)
    check_solve_result(p, r, best)
    if time_limit >= 10.0:
        assert r.status == "OPTIMAL"


def stable_dict(r) -> str:
    d = r.to_dict()
    d.pop("solve_time_s")
    return json.dumps(d, sort_keys=True)


@pytest.mark.parametrize("variant", ["free", "both", "closed"])
@pytest.mark.parametrize("n", [7, 11])
def test_same_seed_same_answer(n, variant):
    q = random_quaternions(n, 40 + n)
    answers = {
        stable_dict(shortest_route(RouteProblem(q, **VARIANTS[variant]), seed=3)) for _ in range(2)
    }
    assert len(answers) == 1
    r = json.loads(answers.pop())
    assert r["status"] == "OPTIMAL"


def test_results_do_not_depend_on_the_order_they_are_asked_in():
    # a later solve of the same problem (caches warm, other problems solved in between) gives
    # the same route and the same dict
    q = random_quaternions(10, 77)
    first = stable_dict(shortest_route(RouteProblem(q, closed=True), seed=1))
    shortest_route(RouteProblem(random_quaternions(10, 78)), seed=1)
    assert stable_dict(shortest_route(RouteProblem(q, closed=True), seed=1)) == first
    assert np.isfinite(json.loads(first)["lower_bound"])
