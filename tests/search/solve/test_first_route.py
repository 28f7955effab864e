"""The first route when the time left is shorter than loading the compiled local search."""

from __future__ import annotations

import json
import subprocess
import sys
import textwrap

import pytest

from routesearch.core.grids import random_orientations
from routesearch.search.solve.exact.costs import tour_costs
from routesearch.search.solve.exact.primal import COMPILED_LOAD_SECONDS, two_opt_tour

# In a fresh process, where nothing compiled is loaded yet: the first route within a budget
# below the load time comes from the numpy 2-opt, which looks at the clock between moves
# (LKH-3 left out: it would come first, in its own process).
SCRIPT = textwrap.dedent(
    """
    import json, sys
    sys.modules["elkai"] = None  # the default install, without LKH-3
    from routesearch.core.grids import random_orientations
    from routesearch.search.solve.exact.costs import tour_costs
    from routesearch.search.solve.exact.primal import first_tour

    n, start, end, budget = json.loads(sys.argv[1])
    q = random_orientations(n, 5)
    costs = tour_costs(n=n, closed=False, start=start, end=end, q=q)
    tour, source = first_tour(costs, budget=budget)
    print(json.dumps({"tour": [int(x) for x in tour], "source": source,
                      "length": costs.tour_length(tour)}))
    """
)


def _first_route(n, start, end, budget):
    out = subprocess.run(
        [sys.executable, "-c", SCRIPT, json.dumps([n, start, end, budget])],
        capture_output=True,
        check=True,
        timeout=120,
    )
    return json.loads(out.stdout)


@pytest.mark.parametrize("start, end", [(None, None), (3, None), (3, 17)])
def test_a_short_budget_gets_a_whole_route_without_the_compiled_search(start, end):
    n = 40
    got = _first_route(n, start, end, 0.2 * COMPILED_LOAD_SECONDS)
    assert got["source"] == "nearest neighbour and 2-opt"
    tour = got["tour"]
    assert sorted(tour) == list(range(n + 1))  # the N orientations and the special node
    i = tour.index(n)
    ends = {tour[i - 1], tour[(i + 1) % len(tour)]}
    assert {x for x in (start, end) if x is not None} <= ends  # fixed ends stay ends
    costs = tour_costs(n=n, closed=False, start=start, end=end, q=random_orientations(n, 5))
    nearest = two_opt_tour(costs, deadline=0.0)  # nearest neighbour, no move made
    assert got["length"] <= costs.tour_length(nearest) + 1e-12


def test_a_long_budget_gets_the_compiled_search():
    got = _first_route(40, None, None, 5 * COMPILED_LOAD_SECONDS)
    assert "iterated 2-opt/3-opt/Or-opt" in got["source"]


# --- which first route: the first_route option ---------------------------------------------


def _small_problem(n=12, seed=5):
    from routesearch.search.problem import RouteProblem

    return RouteProblem(random_orientations(n, seed), closed=True)


def test_local_search_is_used_when_asked_even_with_lkh_installed():
    from helpers import held_karp

    from routesearch.search.solve import shortest_route

    p = _small_problem()
    r = shortest_route(p, time_limit=30, first_route="local-search", method="exact")
    assert "iterated 2-opt/3-opt/Or-opt" in r.proof.rsplit("first route by ", 1)[1]
    assert "LKH-3" not in r.proof
    assert r.status == "OPTIMAL"
    # the optimum by dynamic programming over subsets, an independent method
    assert abs(r.length - held_karp(p.angles, closed=True)) <= 1e-9


def test_lkh_is_used_when_asked():
    pytest.importorskip("elkai")
    from routesearch.search.solve.exact import solve_exact

    q = random_orientations(30, 2)
    out = solve_exact(q, time_limit=30, first_route="lkh")
    assert out.stats["first_route"] == "LKH-3 (elkai)"
    assert out.proof.endswith("; first route by LKH-3 (elkai)")


@pytest.mark.parametrize("bad", ["LKH", "local_search", "", None, 1, "auto "])
def test_an_unknown_first_route_is_refused_naming_the_accepted(bad):
    from routesearch.errors import InvalidInputError
    from routesearch.search.solve import shortest_route

    with pytest.raises(InvalidInputError) as err:
        shortest_route(_small_problem(), time_limit=5, first_route=bad)
    assert err.value.param == "first_route"
    assert "auto, lkh, local-search" in str(err.value)


def test_lkh_without_elkai_is_refused_saying_how_to_get_it(monkeypatch):
    from routesearch.errors import InvalidInputError
    from routesearch.search.solve import shortest_route

    monkeypatch.setitem(sys.modules, "elkai", None)  # as if elkai were not installed
    with pytest.raises(InvalidInputError) as err:
        shortest_route(_small_problem(), time_limit=5, first_route="lkh")
    assert err.value.param == "first_route" and "pip install elkai" in str(err.value)
    # the other choices still run, from the built-in local search
    r = shortest_route(_small_problem(), time_limit=30, first_route="auto", method="exact")
    assert "iterated 2-opt/3-opt/Or-opt" in r.proof.rsplit("first route by ", 1)[1]


def test_lkh_beyond_its_full_matrix_is_refused_before_the_search():
    pytest.importorskip("elkai")
    from routesearch.errors import InvalidInputError
    from routesearch.search.problem import RouteProblem
    from routesearch.search.solve import shortest_route
    from routesearch.search.solve.exact.primal import LKH_MAX

    p = RouteProblem(random_orientations(LKH_MAX, 1))  # an open route: LKH_MAX + 1 nodes
    with pytest.raises(InvalidInputError) as err:
        shortest_route(p, time_limit=1e-3, first_route="lkh")  # refused before the time check
    assert err.value.param == "first_route" and f"{LKH_MAX - 1:,}" in str(err.value)


def test_without_a_matrix_the_search_starts_from_the_better_descent():
    # above DENSE_LIMIT (here: the matrix dropped) the first route starts from the greedy route
    # or nearest neighbour, whichever is shorter after a descent; kicks only shorten it
    import dataclasses
    import time

    from routesearch.core.grids import hopf_grid
    from routesearch.search.solve.exact.ils import ils_tour, neighbour_lists
    from routesearch.search.solve.exact.primal import first_tour, start_tour

    q = hopf_grid(1)
    c = dataclasses.replace(
        tour_costs(n=len(q), closed=False, start=None, end=None, q=q), dense=None
    )
    nbr = neighbour_lists(c)
    far = time.perf_counter() + 60
    descents = {
        "the greedy route": ils_tour(c, start_tour(c, nbr), kicks=0, deadline=far, nbr=nbr)[0],
        "nearest neighbour": ils_tour(
            c, two_opt_tour(c, deadline=0.0), kicks=0, deadline=far, nbr=nbr
        )[0],
    }
    lengths = {k: c.tour_length(t) for k, t in descents.items()}
    tour, source = first_tour(c, budget=3.0, nbr=nbr, use_lkh=False)
    assert sorted(tour) == list(range(c.size))
    assert c.tour_length(tour) <= min(lengths.values()) + 1e-12
    assert f"from {min(lengths, key=lengths.get)} (" in source
