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
