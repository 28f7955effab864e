"""Rounds of iterated local search between the bound's steps, and what a valid route is.

:func:`ils_rounds` runs rounds of iterated local search (each doubling the kicks, a new seed)
while the gap is open; sets too large for branch-and-cut get them until the time is used
(:func:`improve_large`). Routes here are only ever upper bounds.
"""

from __future__ import annotations

import time

import numpy as np

from routesearch.core.metrics import LENGTH_TOL
from routesearch.search.solve.exact.costs import TourCosts
from routesearch.search.solve.exact.ils import compiled_loaded, ils_tour
from routesearch.search.solve.exact.primal import COMPILED_LOAD_SECONDS, KICKS_PER_NODE

__all__ = ["adjacent", "ils_rounds", "improve_large", "valid_tour"]


def valid_tour(costs: TourCosts, tour) -> bool:
    """Whether ``tour`` visits every node once, on finite edges, with the forced ends."""
    if tour is None or sorted(tour) != list(range(costs.size)):
        return False
    t = np.asarray(tour)
    return bool(np.all(np.isfinite(costs.edge_cost(t, np.roll(t, -1))))) and all(
        adjacent(tour, costs.size - 1, f) for f in costs.forced
    )


def adjacent(tour, a, b) -> bool:
    """Whether ``a`` and ``b`` are neighbours in ``tour``."""
    i = tour.index(a)
    return b in (tour[i - 1], tour[(i + 1) % len(tour)])


def ils_rounds(costs, tour, upper, t_end, seed, keep, wanted):
    """Rounds of iterated local search while ``wanted(upper)`` and before ``t_end``: each
    doubles the kicks from the best tour (a new seed); a round that finds nothing ends them.
    Returns the tour, its length and the rounds run (only ever an upper bound)."""
    rounds, kicks = 0, KICKS_PER_NODE * costs.size
    while time.perf_counter() < t_end and wanted(upper):
        rounds, kicks = rounds + 1, 2 * kicks
        t, _ = ils_tour(
            costs, tour, kicks=kicks, deadline=t_end, seed=seed + rounds, keep=keep, nbr=keep["nbr"]
        )
        length = costs.tour_length(t)
        if not (valid_tour(costs, t) and length < upper):
            break
        tour, upper = t, length
        keep["tour"] = tour
    return tour, upper, rounds


def improve_large(costs, tour, upper, bound, deadline, gap, seed, keep):
    """More iterated local search on a set too large for branch-and-cut, until the time is
    used (a small reserve kept), the gap is within ``gap`` or a round finds nothing."""
    t_end = deadline - 0.02 * max(deadline - time.perf_counter(), 0.0) - 0.05
    if not compiled_loaded():  # the load comes first and no deadline interrupts it
        t_end -= COMPILED_LOAD_SECONDS
    tour, upper, keep["rounds"] = ils_rounds(
        costs, tour, upper, t_end, seed, keep, lambda u: u - bound > max(LENGTH_TOL, gap * u)
    )
    return tour, upper
