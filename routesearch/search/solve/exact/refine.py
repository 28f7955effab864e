"""Between the first route and branch-and-cut: elimination, more local search, a tighter bound.

Alpha-nearness elimination keeps the edges that some route shorter than the best can use (each
edge's proved lower bound from :func:`~.onetree.edge_lower_bounds`); while it keeps too many for
branch-and-cut, rounds of iterated local search shorten the route (:func:`improve_until_sparse`)
and the Held-Karp ascent is resumed from its penalties for a higher bound (:func:`tighten`).
Sets too large for branch-and-cut get the local-search rounds alone (:func:`improve_large`).
Routes here are only ever upper bounds; every bound is proved as in :mod:`.onetree`.
"""

from __future__ import annotations

import math
import time

import numpy as np

from routesearch.core.metrics import LENGTH_TOL
from routesearch.search.solve.exact.costs import TourCosts
from routesearch.search.solve.exact.ils import ils_tour
from routesearch.search.solve.exact.onetree import edge_lower_bounds, held_karp
from routesearch.search.solve.exact.primal import KICKS_PER_NODE

__all__ = [
    "MAX_EDGES_PER_NODE",
    "adjacent",
    "eliminate",
    "improve_large",
    "improve_until_sparse",
    "tighten",
    "valid_tour",
]

#: Branch-and-cut only when elimination leaves at most this many edges per orientation (60: on
#: random:1000:1 without LKH, 50 per node were kept and branch-and-cut on them lifted the proved
#: bound from 0.29 % to 0.17 % below the route in 150 s).
MAX_EDGES_PER_NODE = 60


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


def eliminate(costs, inner, special, upper):
    """Edges alpha-nearness keeps below ``upper``, and the bound on every route through the rest."""
    threshold = upper - LENGTH_TOL / 2
    m = costs.size - 1
    iu, ju = np.nonzero(np.triu(inner < threshold, 1))
    sj = np.nonzero(special < threshold)[0]
    out_inner = inner[np.triu(inner >= threshold, 1)]
    out_special = special[(special >= threshold) & np.isfinite(costs.special)]
    excluded = float(min(out_inner.min(initial=math.inf), out_special.min(initial=math.inf)))
    ei = np.concatenate([iu, np.full(len(sj), m)]).astype(np.int64)
    ej = np.concatenate([ju, sj]).astype(np.int64)
    return ei, ej, excluded


def improve_until_sparse(costs, tour, upper, inner, special, deadline, seed, keep, stats):
    """More iterated local search while elimination keeps too many edges for branch-and-cut.

    Each round doubles the kicks from the best tour (a new seed) and eliminates again with the
    shorter route; it stops when the kept graph is sparse enough, a round finds nothing, or
    half the time left is used (the rest is for branch-and-cut). Only ever an upper bound.
    """
    t_end = time.perf_counter() + 0.5 * (deadline - time.perf_counter())
    kept: dict = {}

    def too_many(u):
        kept["u"], kept["e"] = u, eliminate(costs, inner, special, u)
        return len(kept["e"][0]) > MAX_EDGES_PER_NODE * costs.size

    tour, upper, rounds = ils_rounds(costs, tour, upper, t_end, seed, keep, too_many)
    stats["ils_rounds"] = stats.get("ils_rounds", 0) + rounds
    fresh = kept.get("u") == upper  # else the last round ended on time: eliminate again
    ei, ej, excluded = kept["e"] if fresh else eliminate(costs, inner, special, upper)
    return tour, upper, ei, ej, excluded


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
    tour, upper, keep["rounds"] = ils_rounds(
        costs, tour, upper, t_end, seed, keep, lambda u: u - bound > max(LENGTH_TOL, gap * u)
    )
    return tour, upper


def tighten(costs, tour, upper, hk, deadline, seed, keep, stats, *, min_left):
    """While elimination keeps too many edges and more than ``min_left`` seconds remain: more
    local search, then the Held-Karp ascent resumed from its penalties, then elimination again.

    Returns ``(tour, upper, hk, (ei, ej, excluded))``; stops when a pass improves neither the
    route nor the bound. ``stats["hk_passes"]`` counts the resumed ascents.
    """
    inner, special = edge_lower_bounds(costs, hk)
    tour, upper, *kept = improve_until_sparse(
        costs, tour, upper, inner, special, deadline, seed, keep, stats
    )
    passes = 0
    while (
        len(kept[0]) > MAX_EDGES_PER_NODE * costs.size and deadline - time.perf_counter() > min_left
    ):
        left = deadline - time.perf_counter()
        more = held_karp(
            costs,
            upper,
            deadline=time.perf_counter() + 0.3 * left,
            candidates=keep["cand"],
            max_iter=4 * costs.size,
            pi0=hk.pi,
        )
        passes += 1
        before = upper
        if more.bound > hk.bound:
            hk = more
            inner, special = edge_lower_bounds(costs, hk)
        tour, upper, *kept = improve_until_sparse(
            costs, tour, upper, inner, special, deadline, seed + 100 * passes, keep, stats
        )
        if hk is not more and upper >= before:
            break
    stats["hk_passes"] = passes
    return tour, upper, hk, tuple(kept)
