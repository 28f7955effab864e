"""Tour merging: the shortest tour through the edges of a few good tours.

Independent runs of iterated local search end in different local optima that share most of
their edges; each misses the optimum in a few places, seldom the same ones. The union of their
edges is a sparse graph (about 1.3 N to 1.6 N edges for a handful of tours) whose shortest
tour is found by the branch-and-cut that proves the bound (:mod:`.branchcut`), in a fraction of
a second at a thousand orientations, and is never longer than the best of the tours, which is
in the graph (Applegate, Bixby, Chvatal & Cook, *The Traveling Salesman Problem*, ch. 15: tour
merging). Measured on random:1000:1 (open): sixteen runs of one second each, each 0.13-0.20 %
above the optimum, merge to 0.005 % above it; one run of sixteen seconds ends 0.05 % above.

Routes here are only ever upper bounds: what the merge proves about its sparse graph is not
used as a bound.
"""

from __future__ import annotations

import time

import numpy as np

from routesearch.search.solve.exact.branchcut import branch_and_cut
from routesearch.search.solve.exact.costs import TourCosts
from routesearch.search.solve.exact.ils import ils_tour
from routesearch.search.solve.exact.lptour import tour_from_edges

__all__ = ["MERGE_RUNS", "TourPool", "ils_runs", "merge_tours"]

#: Independent local-search runs merged into the first route.
MERGE_RUNS = 8
#: Share of the kicks of one long run that each of the merged runs makes: all of them together
#: make as many as the one long run would (easy sets are proved as fast as from one run: curve
#: 500 and 10 clusters of 20 in 2.8 s, where runs of a quarter each took 4.6-4.8 s).
RUN_KICKS = 1 / 8
#: Tours kept in a pool for later merges (the shortest distinct ones).
POOL_SIZE = 16
#: Share of the time left that a merge may take.
MERGE_SHARE = 0.1


def _cycle_edges(tours) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The distinct edges ``(i < j)`` of the tours, and in how many of them each is."""
    parts = []
    for t in tours:
        t = np.asarray(t, dtype=np.int64)
        u = np.roll(t, -1)
        parts.append(np.stack([np.minimum(t, u), np.maximum(t, u)], axis=1))
    pairs, count = np.unique(np.concatenate(parts), axis=0, return_counts=True)
    return pairs[:, 0], pairs[:, 1], count


def merge_tours(costs: TourCosts, tours: list, deadline: float) -> list[int]:
    """The shortest tour through the union of the edges of ``tours`` (found by branch-and-cut
    before ``deadline``; else the shortest found so far), never longer than the best of them.

    Examples
    --------
    >>> from routesearch.core.grids import random_orientations
    >>> from routesearch.search.solve.exact.costs import tour_costs
    >>> c = tour_costs(n=40, closed=True, start=None, end=None, q=random_orientations(40, 2))
    >>> runs = [ils_tour(c, list(range(40)), kicks=20, deadline=time.perf_counter() + 9, seed=s)[0]
    ...         for s in range(4)]
    >>> merged = merge_tours(c, runs, time.perf_counter() + 30)
    >>> sorted(merged) == list(range(40)), c.tour_length(merged) <= min(map(c.tour_length, runs))
    (True, True)
    """
    best = min(tours, key=costs.tour_length)
    if len(tours) < 2 or time.perf_counter() >= deadline:
        return list(best)
    ei, ej, count = _cycle_edges(tours)
    sp = costs.size - 1
    fixed = ((ei == sp) & np.isin(ej, costs.forced)) | ((ej == sp) & np.isin(ei, costs.forced))
    # an edge every tour uses is kept (a heuristic: the merge looks for a short tour, not for
    # the union's optimum), which leaves branch-and-cut only the places where tours differ
    fixed |= count == len(tours)
    upper = costs.tour_length(best)
    out = branch_and_cut(
        costs.size,
        ei,
        ej,
        costs.edge_cost(ei, ej),
        fixed_one=fixed,
        upper=upper,
        prune_tol=1e-12 * max(upper, 1.0),
        deadline=deadline,
    )
    if out.tour_edges is None:
        return list(best)
    tour = tour_from_edges(costs.size, out.tour_edges)
    return tour if costs.tour_length(tour) < upper else list(best)


class TourPool:
    """The shortest distinct tours seen (at most :data:`POOL_SIZE`), for merging."""

    def __init__(self, costs: TourCosts):
        self.costs = costs
        self.tours: list[tuple[float, list[int]]] = []

    def add(self, tour) -> None:
        """Keep ``tour`` if it is among the shortest and not already kept."""
        length = self.costs.tour_length(tour)
        if any(abs(length - v) <= 1e-12 * max(length, 1.0) for v, _ in self.tours):
            return
        self.tours.append((length, list(tour)))
        self.tours.sort(key=lambda lt: lt[0])
        del self.tours[POOL_SIZE:]

    def merged(self, tour, deadline: float, share: float = MERGE_SHARE) -> list[int]:
        """``tour`` merged with the pool (:func:`merge_tours`, within ``share`` of the time
        to ``deadline``); ``tour`` and the result join the pool."""
        self.add(tour)
        until = time.perf_counter() + share * max(deadline - time.perf_counter(), 0.0)
        out = merge_tours(self.costs, [t for _, t in self.tours], until)
        self.add(out)
        return out


def ils_runs(
    costs: TourCosts,
    start: list[int],
    *,
    kicks: int,
    deadline: float,
    seed: int,
    keep: dict | None,
    nbr: np.ndarray | None,
    pool: TourPool | None = None,
) -> tuple[list[int], int, TourPool]:
    """:data:`MERGE_RUNS` runs of :func:`.ils.ils_tour` from ``start`` (seeds ``seed``,
    ``seed + 1``, ...; each ``RUN_KICKS * kicks`` kicks and an equal share of the time left),
    merged (:func:`merge_tours`) with each other and the tours of ``pool`` (a new pool when
    None). Returns the tour, the kicks made and the pool of tours.
    ``keep["tour"]`` holds the best tour so far (for a signal)."""
    pool = TourPool(costs) if pool is None else pool
    done = 0
    per_run = max(1, int(RUN_KICKS * kicks))
    for r in range(MERGE_RUNS):
        left = deadline - time.perf_counter()
        if left <= 0 and pool.tours:
            break
        until = time.perf_counter() + (1 - MERGE_SHARE) * left / (MERGE_RUNS - r)
        t, k = ils_tour(costs, start, kicks=per_run, deadline=until, seed=seed + r, nbr=nbr)
        done += k
        pool.add(t)
        if keep is not None:
            keep["tour"] = pool.tours[0][1]
    best = pool.merged(pool.tours[0][1], deadline, share=1.0)
    if keep is not None:
        keep["tour"] = best
    return best, done, pool
