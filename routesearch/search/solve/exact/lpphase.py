"""From a route and a Held-Karp bound to a proof: the priced root LP, then branch-and-cut.

1. the subtour/2-matching LP on the complete graph (:mod:`.root`, by pricing);
2. more iterated local search on neighbour lists that hold the LP's cheap edges (reduced cost
   near 0 or in the LP's support): on clustered sets these are the links between clusters,
   which nearest-neighbour lists miss;
3. every edge whose reduced cost is below the gap to the best route enters the LP; the rest
   are in no shorter route (:func:`.root.add_survivors`);
4. branch-and-cut on that LP (:mod:`.branchcut`) until the deadline, the proof or the asked gap.

Every bound is proved in real arithmetic (the LP's safe dual bounds); routes are only ever
upper bounds.
"""

from __future__ import annotations

import math
import time

import numpy as np

from routesearch.core.metrics import LENGTH_TOL
from routesearch.search.solve.exact.branchcut import branch_and_cut
from routesearch.search.solve.exact.costs import TourCosts
from routesearch.search.solve.exact.ils import guided_neighbours, ils_tour
from routesearch.search.solve.exact.lptour import greedy_tour, tour_from_edges
from routesearch.search.solve.exact.merge import TourPool
from routesearch.search.solve.exact.primal import KICKS_PER_NODE
from routesearch.search.solve.exact.refine import ils_rounds, valid_tour
from routesearch.search.solve.exact.root import add_survivors, root_lp
from routesearch.search.solve.exact.symmetries import edge_symmetry

__all__ = ["ROOT_SHARE", "priced_bound", "prove"]

#: Share of the time left that the root LP may take (the rest: local search, branch-and-cut).
ROOT_SHARE = 0.6
#: Share of the time left after the root for more local search on the LP's neighbour lists.
#: Measured without LKH-3, runs alternating, each twice: 0.1 against 0.2 proved random:1000:1
#: (open, 60 s) in 48.6-48.9 s against 53.3-53.4 s, mixture-500 open (30 s) in 21.3-21.6 s
#: against 23.2-24.2 s, near-ties-O-8 open in 23.7-24.6 s against 25.1-25.2 s, with the same
#: routes; these rounds seldom shorten a route from LKH-3 (on random:1000:1 never).
SEARCH_SHARE = 0.1
#: ... on clustered sets (the solver's rule of the widened runs), whose links between clusters
#: these rounds still repair: on clusters-50x10-1deg closed (30 s) 0.1 left routes of 23.4458
#: and 23.3021 rad in two runs, 0.2 routes of 23.3076 and 23.3021.
SEARCH_SHARE_CLUSTERED = 0.2
#: Branch-and-cut starts only with the time of this many of the root's scans of every pair
#: left: one prices the edges it needs, and adding them to the LP takes about as long again.
SURVIVOR_SCANS = 2
#: Kicks per node of the local search after each route built from a branch-and-cut node's LP.
HEURISTIC_KICKS = 5
#: LP edges of smallest reduced cost added to each node's neighbour list.
GUIDED = 6
#: Seconds per edge that entering the LP and branch-and-cut on it take at least (adding the
#: columns alone: 8 us an edge, measured with 2 million at 2,000 orientations); with more edges
#: surviving elimination than the time left allows, the root LP's bound is the answer.
SECONDS_PER_KEPT_EDGE = 2e-5


def _start_edges(tour, hk, cand) -> tuple[np.ndarray, np.ndarray]:
    """The root LP's first columns: candidates, the route, the final 1-tree (when the bound
    came from the complete graph's)."""
    t = np.asarray(tour, dtype=np.int64)
    tree = np.asarray(hk.tree.edges() if hk.tree is not None else [], dtype=np.int64)
    tree = tree.reshape(-1, 2)
    ei = np.concatenate([cand[0], t, tree[:, 0]])
    ej = np.concatenate([cand[1], np.roll(t, -1), tree[:, 1]])
    return ei, ej


def _cheap_pairs(root) -> tuple[np.ndarray, np.ndarray]:
    """The LP's support and, per node, its :data:`GUIDED` columns of least reduced cost."""
    lp, r = root.lp, root.r_lo
    m = min(len(r), lp.m)
    ei, ej, r = lp.ei[:m], lp.ej[:m], np.where(root.x[:m] > 1e-9, -math.inf, r[:m])
    ends = np.concatenate([ei, ej])
    other = np.concatenate([ej, ei])
    rr = np.concatenate([r, r])
    order = np.lexsort((rr, ends))
    ends, other = ends[order], other[order]
    first = np.searchsorted(ends, ends, side="left")
    rank = np.arange(len(ends)) - first
    pick = rank < GUIDED
    return ends[pick], other[pick]


def priced_bound(costs: TourCosts, tour, upper, hk, deadline, keep) -> tuple[float, str]:
    """The root LP alone, for sets too large for branch-and-cut: its proved bound and what
    proves it. The pricing takes :data:`.root.BLOCK` rows of costs at a time, computed on
    demand, so no ``N x N`` table is held. The local search after it keeps its own lists: on
    hopf:2, 90 s of it on lists that also held the LP's cheap edges found nothing, on the
    nearest-neighbour lists it found the optimum."""
    root = root_lp(costs, _start_edges(tour, hk, keep["cand"]), upper, deadline)
    why = (
        f"the subtour/2-matching LP on the complete graph ({root.rounds} pricing rounds over "
        f"every pair, {root.priced} edges priced in, {_cuts(root.lp)}; bound from "
        f"HiGHS duals refined on the basis and checked in real arithmetic) proves "
        f"{root.bound:.9f}"
    )
    if not root.complete:
        why += " (pricing stopped by the time limit; every edge's reduced cost still counted)"
    return root.bound, why


def _cuts(lp) -> str:
    """The cuts an LP found, for the proof: how many, and how many of them are combs."""
    combs = lp.comb_count
    some = f", {combs} of them combs with node-set teeth" if combs else ""
    return f"{lp.cut_count} cuts{some}"


def prove(costs: TourCosts, tour, upper, hk, deadline, gap, seed, keep, stats, report):
    """Root LP, guided local search, branch-and-cut; returns ``(tour, bound, why)``.

    ``report(best, bound)`` is told of progress (and keeps the bound for a signal).
    """
    m = costs.size - 1
    t_root = time.perf_counter() + ROOT_SHARE * (deadline - time.perf_counter())
    edges = _start_edges(tour, hk, keep["cand"])
    root = root_lp(costs, edges, upper, t_root, combs=keep.get("combs", False))
    bound = max(hk.bound, root.bound)
    stats.update(lp_bound=root.bound, pricing_rounds=root.rounds, priced_edges=root.priced)
    why = (
        f"the subtour/2-matching LP on the complete graph ({root.rounds} pricing rounds, "
        f"{root.priced} edges priced in, {_cuts(root.lp)}; bound from HiGHS duals "
        f"checked in real arithmetic) proves {root.bound:.9f}"
    )
    if not root.complete:
        why += " (pricing stopped by the time limit; every edge's reduced cost still counted)"
    report(upper, bound)

    def open_gap(u):
        return u - bound > max(LENGTH_TOL, gap * u)

    best = {"tour": tour, "upper": upper, "calls": 0}
    pool = keep.get("pool") or TourPool(costs)
    pool.add(tour)

    def from_lp(x, kicks, until=deadline):
        """A route from LP values ``x`` (greedy, then local search until ``until`` at the
        latest, then merged with the pool of routes); its length if shorter."""
        best["calls"] += 1
        t = greedy_tour(costs, root.lp.ei[: len(x)], root.lp.ej[: len(x)], x)
        t, _ = ils_tour(
            costs, t, kicks=kicks, deadline=until, seed=seed + best["calls"], nbr=keep["nbr"]
        )
        t = pool.merged(t, until)
        length = costs.tour_length(t)
        if valid_tour(costs, t) and length < best["upper"]:
            best.update(tour=t, upper=length)
            keep["tour"] = t
            return length
        return None

    if open_gap(upper) and time.perf_counter() < deadline:
        # the route from the root LP and the rounds after it share one share of the time
        # left: its KICKS_PER_NODE kicks alone would take 28 of 60 s on random:1000:1
        share = SEARCH_SHARE_CLUSTERED if keep.get("clustered") else SEARCH_SHARE
        t_end = time.perf_counter() + share * (deadline - time.perf_counter())
        keep["nbr"] = guided_neighbours(costs, keep["nbr"], *_cheap_pairs(root))
        from_lp(root.x, KICKS_PER_NODE * costs.size, t_end)
        tour, upper, rounds = ils_rounds(
            costs, best["tour"], best["upper"], t_end, seed + 7, keep, open_gap
        )
        best.update(tour=tour, upper=upper)
        stats["guided_rounds"] = rounds
    if not open_gap(upper) or time.perf_counter() > deadline:
        return tour, bound, why
    left = deadline - time.perf_counter()
    if left < SURVIVOR_SCANS * root.scan_seconds:
        why += (
            f"; the {max(left, 0.0):.2g} s left would not hold the pricing of every pair that "
            "branch-and-cut needs first, so this is the bound"
        )
        return best["tour"], bound, why
    excluded = add_survivors(
        root, costs, upper, LENGTH_TOL / 2, limit=int(left / SECONDS_PER_KEPT_EDGE)
    )
    if excluded is None:
        why += (
            f"; more edges have a reduced cost below the gap than branch-and-cut can take in the "
            f"{max(left, 0.0):.2g} s left, so this is the bound"
        )
        return best["tour"], bound, why
    lp = root.lp
    stats["edges_kept"] = int(lp.m)
    fixed = ((lp.ei == m) & np.isin(lp.ej, costs.forced)) | (
        (lp.ej == m) & np.isin(lp.ei, costs.forced)
    )
    symmetry = edge_symmetry(costs, lp.ei, lp.ej, lp.cost)
    bc = branch_and_cut(
        costs.size,
        lp.ei,
        lp.ej,
        lp.cost,
        fixed_one=fixed,
        upper=upper,
        prune_tol=LENGTH_TOL / 2,
        deadline=deadline,
        stop_gap=gap * upper,
        on_progress=lambda u, b: report(u, max(bound, min(b, excluded))),
        lp=lp,
        heuristic=lambda x: from_lp(x, HEURISTIC_KICKS * costs.size),
        symmetry=symmetry,
    )
    stats.update(nodes=bc.nodes, cuts=bc.cuts, lp_routes=best["calls"])
    tour = best["tour"]
    if bc.tour_edges is not None and bc.tour_length < best["upper"]:
        tour = tour_from_edges(costs.size, bc.tour_edges)
    # a route through an excluded edge may have a twin on the kept ones only up to the margin
    lb = max(bound, min(bc.bound, math.nextafter(excluded - bc.twin_margin, -math.inf)))
    why += (
        f"; {lp.m} edges have a reduced cost below the gap (every route through another is "
        f">= {excluded:.9f}); branch-and-cut on them ({bc.nodes} nodes, {_cuts(lp)}): "
        f"{bc.status.lower()}, bound {bc.bound:.9f}"
    )
    if bc.orbital and symmetry is not None:
        why += (
            f" ({bc.orbital} orbital branchings under the {symmetry.count + 1} rotations that map "
            f"the set onto itself; costs changed by at most {symmetry.eps:.1g} under them)"
        )
    if bc.status != "OPTIMAL":
        why += " (stopped by the time limit or the requested gap)"
    return tour, lb, why
