"""The subtour LP's deadline (routesearch.search.solve.exact.lp.SubtourLP.solve).

HiGHS compares its ``time_limit`` option with the run time of the instance summed over every
run so far (checked here on HiGHS itself): a limit set to the time left alone would stop every
later solve at once, and the LP bounds of a long branch-and-cut would come from unfinished LPs.
"""

from __future__ import annotations

import time

import highspy
import numpy as np
from helpers import distances

from routesearch.core.grids import random_orientations
from routesearch.search.solve.exact.costs import tour_costs
from routesearch.search.solve.exact.lp import SubtourLP


def _lp(n=30, seed=4):
    a = distances(random_orientations(n, seed=seed), "quotient")
    c = tour_costs(n=n, closed=True, start=None, end=None, angles=a)
    ei, ej = np.triu_indices(c.size, 1)
    lo, hi = np.zeros(len(ei)), np.ones(len(ei))
    return SubtourLP(c.size, ei, ej, c.edge_cost(ei, ej), lo, hi, 100.0), lo, hi


def _busy(lp, times=15):
    """Solve from scratch ``times`` times: HiGHS's summed run time grows."""
    for _ in range(times):
        lp.h.clearSolver()
        lp.solve()
    return lp.h.getRunTime()


def test_highs_time_limit_counts_the_run_time_of_every_run():
    lp, lo, hi = _lp()
    spent = _busy(lp)
    lp.h.setOptionValue("time_limit", 0.9 * spent)  # above this run's time, below the sum
    lp.h.clearSolver()
    lp.h.run()
    assert lp.h.getModelStatus() == highspy.HighsModelStatus.kTimeLimit


def test_solve_reaches_the_optimum_when_time_is_left():
    lp, lo, hi = _lp()
    spent = _busy(lp)
    # as much time left as the runs so far took together: a warm re-solve after one bound
    # change needs a small part of it
    hi = hi.copy()
    x, _ = lp.solve()
    hi[int(np.argmax(x))] = 0.0
    lp.set_bounds(lo, hi)
    x, _ = lp.solve(deadline=time.perf_counter() + spent)
    assert lp.optimal
    assert x[int(np.argmax(hi == 0.0))] == 0.0
