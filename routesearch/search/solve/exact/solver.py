"""Exact shortest routes through any orientation set: LKH first, Held-Karp bound, branch-and-cut.

:func:`solve_exact` takes plain inputs (quaternions or an arc matrix, metric, ends) and returns
an :class:`ExactOutcome`. Steps, each bounded by the one wall-clock deadline:

1. up to :data:`ENUMERATE_MAX` orientations: every route is enumerated (exact by itself);
2. a first tour: LKH-3 (``elkai``, optional) or iterated 2-opt/3-opt/Or-opt (:mod:`.ils`, on
   neighbour lists; above ``DENSE_LIMIT`` orientations the arcs come from the quaternions on
   the fly, so no ``n x n`` table is held);
3. the Held-Karp 1-tree bound with subgradient penalties, proved in real arithmetic;
4. sets above :data:`BRANCH_CUT_MAX`: more rounds of local search in the time left, and the
   Held-Karp bound is the answer; otherwise
5. the subtour/2-matching LP on the complete graph by pricing (:mod:`.root`), routes built from
   its values and local search on its cheap edges, reduced-cost elimination and branch-and-cut
   with subtour and 2-matching cuts, reliability branching and real (safe) dual bounds until the
   proof, the asked gap or the deadline (:mod:`.lpphase`).

``OPTIMAL`` only when the proved bound meets the route within ``LENGTH_TOL``; otherwise the
best route, the proved bound and the gap, and the reason. SIGINT/SIGTERM stop the search:
:class:`ExactInterrupted` carries the best route so far and the bound proved so far.
"""

from __future__ import annotations

import itertools
import math
import time
from dataclasses import dataclass, field

import numpy as np

from routesearch.core.metrics import LENGTH_TOL
from routesearch.errors import Terminated
from routesearch.search.solve.exact import budgets
from routesearch.search.solve.exact.costs import (
    DENSE_LIMIT,
    TourCosts,
    candidate_edges,
    tour_costs,
)
from routesearch.search.solve.exact.ils import neighbour_lists
from routesearch.search.solve.exact.lpphase import priced_bound, prove
from routesearch.search.solve.exact.lptour import tour_from_edges
from routesearch.search.solve.exact.onetree import dense_proof, held_karp
from routesearch.search.solve.exact.primal import (
    MISSING_ALPHA_MIN,
    PLAIN_SHARE,
    distinct_share,
    first_tour,
    lkh_available,
    missing_alpha_share,
    start_tour,
    widened_runs,
)
from routesearch.search.solve.exact.refine import improve_large, valid_tour
from routesearch.search.solve.exact.sparsebound import degree_bound, sparse_bound
from routesearch.search.solve.options import check_first_route

__all__ = ["ENUMERATE_MAX", "LENGTH_TOL", "ExactInterrupted", "ExactOutcome", "solve_exact"]

#: Up to this many orientations every route is enumerated.
ENUMERATE_MAX = 7
#: Nearest neighbours per node in the candidate graph of the subgradient ascent.
CANDIDATES = 10
#: Above this many orientations no branch-and-cut is tried: the answer is the best route and
#: the Held-Karp bound (an LP of that size does not close in minutes in this implementation).
BRANCH_CUT_MAX = 2000
#: Up to this many orientations the sets above BRANCH_CUT_MAX still get the root LP, priced
#: over every pair without an n x n table (:func:`.lpphase.priced_bound`): at hopf:2 (4,608)
#: it proves 583.539647452 (the optimum) in 47-66 s wall with the other core busy (30 s CPU),
#: 0.4 GB, where the Held-Karp ascent stops 1.6e-3 rad lower.
PRICED_LP_MAX = 5000
#: Sets whose move lists hold fewer distinct lengths than this share are lattices (no combs).
LATTICE_DISTINCT = 0.1


@dataclass
class ExactOutcome:
    """Best route, proved lower bound and what proves it.

    ``order`` lists 0-based orientation indices in route order (a closed tour lists each once).
    ``lower_bound`` holds in real arithmetic for every route meeting the constraints.
    """

    order: list[int]
    length: float
    lower_bound: float
    status: str  # "OPTIMAL" or "FEASIBLE"
    proof: str
    solve_time_s: float
    stats: dict = field(default_factory=dict)
    log: list[str] = field(default_factory=list)

    @property
    def gap(self) -> float:
        """``length - lower_bound`` (radians, 0 when optimal)."""
        return 0.0 if self.status == "OPTIMAL" else max(self.length - self.lower_bound, 0.0)

    @property
    def relative_gap(self) -> float:
        return self.gap / self.length if self.length > 0 else 0.0

    def summary(self) -> str:
        """One paragraph: status, length, bound, gap, time."""
        return (
            f"{self.status}: length {self.length:.9f} rad, proved bound {self.lower_bound:.9f} "
            f"(gap {self.relative_gap:.3%}), {self.solve_time_s:.2f} s\n{self.proof}"
        )

    def to_dict(self) -> dict:
        return {
            "order": [int(i) for i in self.order],
            "length": float(self.length),
            "lower_bound": float(self.lower_bound),
            "gap": float(self.gap),
            "status": self.status,
            "proof": self.proof,
            "solve_time_s": float(self.solve_time_s),
            "stats": dict(self.stats),
        }


class ExactInterrupted(KeyboardInterrupt):
    """SIGINT or SIGTERM during :func:`solve_exact`: ``outcome`` is the best route so far (its
    proof says it was interrupted), ``cause`` the KeyboardInterrupt or Terminated."""

    def __init__(self, outcome: ExactOutcome, cause: BaseException):
        super().__init__(f"interrupted after {outcome.solve_time_s:.1f} s")
        self.outcome = outcome
        self.cause = cause


def _route_from_tour(costs: TourCosts, tour: list[int]) -> list[int]:
    """Orientation order from a tour over the N nodes."""
    sp = costs.size - 1
    i = tour.index(sp)
    t = tour[i:] + tour[:i]
    if costs.closed:
        return t  # the special node is orientation n - 1
    order = t[1:]
    s, e = costs.start, costs.end
    if (s is not None and order[0] != s) or (s is None and e is not None and order[-1] != e):
        order = order[::-1]
    return order


def _enumerate(costs: TourCosts) -> tuple[list[int], float]:
    """Shortest tour by listing every one (small N only)."""
    sp = costs.size - 1
    best, best_t = math.inf, None
    for perm in itertools.permutations(range(sp)):
        if perm and perm[0] > perm[-1]:
            continue  # each undirected tour once
        t = [sp, *perm]
        if not valid_tour(costs, t):
            continue
        length = costs.tour_length(t)
        if length < best:
            best, best_t = length, t
    if best_t is None:
        raise ValueError("no tour meets the fixed ends")  # cannot happen: ends are validated
    return best_t, best


def solve_exact(
    q: np.ndarray | None = None,
    *,
    angles: np.ndarray | None = None,
    metric: str = "quotient",
    start: int | None = None,
    end: int | None = None,
    closed: bool = False,
    time_limit: float = 60.0,
    gap: float = 0.0,
    seed: int = 0,
    progress=None,
    first_route: str = "auto",
    group: np.ndarray | None = None,
    tree=None,
    automorphisms: np.ndarray | None = None,
) -> ExactOutcome:
    """Shortest route through every orientation, proved optimal or with a proved gap.

    Parameters
    ----------
    q : ndarray, shape (n, 4), optional
        Unit quaternions ``(w, x, y, z)`` (validated by the caller); or give ``angles``.
    angles : ndarray, shape (n, n), optional
        Arc matrix (radians) under ``metric``; used as the real distances when given.
    metric : {"quotient", "paper"}
        ``arccos|q_i . q_j|`` or ``arccos(q_i . q_j)``.
    start, end : int or None
        0-based fixed ends of an open route.
    closed : bool
        Closed tour instead of an open route.
    time_limit : float
        Wall-clock seconds for the whole call.
    gap : float
        Stop once ``(length - bound) / length <= gap`` (0: prove optimality).
    seed : int
        Seed of the heuristics (same inputs and seed, same route).
    progress : callable or None
        Called as ``progress(best, bound, elapsed)`` during long searches.
    first_route : {"auto", "lkh", "local-search"}
        Where the first route comes from (:data:`~routesearch.search.solve.options.FIRST_ROUTES`):
        LKH-3 where ``elkai`` is installed and the set fits it, else the built-in local search;
        LKH-3 (refused when it cannot run); the built-in iterated 2-opt/3-opt/Or-opt alone.
        The proof names the one that ran.
    group, tree : optional
        A symmetry group (m, 4) acting on the body side of ``q``: the arcs are misorientations,
        from ``q`` on demand; the caller's k-d tree of ``q`` under it (:func:`.tour_costs`).
    automorphisms : ndarray, shape (k, n), optional
        Permutations of the orientations that keep every distance
        (:func:`.symmetries.node_permutations`): branch-and-cut then branches on orbits.

    Examples
    --------
    >>> from routesearch.core.grids import hopf_grid
    >>> out = solve_exact(hopf_grid(0), time_limit=30)
    >>> out.status, len(out.order), bool(out.length - out.lower_bound <= 1e-9)
    ('OPTIMAL', 72, True)
    """
    t0 = time.perf_counter()
    n = len(angles) if angles is not None else len(np.asarray(q))
    check_first_route(first_route, n)
    if q is not None and (n > DENSE_LIMIT or group is not None):
        angles = None  # arcs row by row from the quaternions: memory O(n), not n x n
    kw = {"angles": angles, "q": q, "metric": metric, "group": group, "tree": tree}
    costs = tour_costs(n=n, closed=closed, start=start, end=end, **kw)
    costs.automorphisms = automorphisms
    # the best route and proved bound so far, for a signal that stops the search
    keep: dict = {"tour": None, "bound": 0.0, "why": "no bound proved yet", "steps": []}
    keep["use_lkh"] = first_route != "local-search"
    try:
        return _solve(costs, t0, float(time_limit), gap, seed, progress, keep)
    except (KeyboardInterrupt, Terminated) as exc:
        raise ExactInterrupted(_interrupted(costs, keep, exc, t0), exc) from None


def _interrupted(costs: TourCosts, keep: dict, cause: BaseException, t0: float) -> ExactOutcome:
    """The outcome of a search stopped by ``cause``: the best route kept, the bound proved."""
    tour: list[int] | None = None if keep["tour"] is None else np.asarray(keep["tour"]).tolist()
    if tour is None or not valid_tour(costs, tour):
        tour = list(start_tour(costs, keep.get("nbr")))
    what = "SIGINT" if isinstance(cause, KeyboardInterrupt) else "SIGTERM"
    length = costs.tour_length(tour)
    lb = min(keep["bound"], length)
    status = "OPTIMAL" if length <= lb + LENGTH_TOL else "FEASIBLE"
    elapsed = time.perf_counter() - t0
    why = keep["why"]
    if status != "OPTIMAL":
        why = (
            f"not proved optimal (interrupted by {what} after {elapsed:.1f} s); "
            f"proved lower bound {lb:.9f}: {why}"
        )
    order = _route_from_tour(costs, tour)
    why = _naming_first_route(why, keep.get("first_route"))
    stats = {"interrupted": what}
    if keep.get("first_route") is not None:
        stats["first_route"] = keep["first_route"]
    return ExactOutcome(order, length, lb, status, why, elapsed, stats, keep["steps"])


def _naming_first_route(why: str, source: str | None) -> str:
    """The proof with the first route's source at its end (LKH-3 or the built-in search)."""
    return why if source is None else f"{why}; first route by {source}"


def _solve(costs, t0, time_limit, gap, seed, progress, keep) -> ExactOutcome:
    # 0.5 % of the time kept back: the last LP of branch-and-cut, the result and the exit run
    # after the deadline (random:1000:1 with --time-limit 300 ended 0.57 s late on a loaded
    # machine without it)
    # and per orientation for what follows the search (budgets.RESERVE_PER_NODE)
    deadline = (
        t0 + (1.0 - budgets.DEADLINE_RESERVE) * time_limit - budgets.RESERVE_PER_NODE * costs.n
    )
    keep["deadline"] = deadline
    n = costs.n
    steps: list[str] = keep["steps"]

    def done(tour, lb, why, stats):
        order = _route_from_tour(costs, tour)
        length = costs.tour_length(tour)
        lb = min(lb, length)
        status = "OPTIMAL" if length <= lb + LENGTH_TOL else "FEASIBLE"
        why = _naming_first_route(why, stats.get("first_route"))
        return ExactOutcome(order, length, lb, status, why, time.perf_counter() - t0, stats, steps)

    if costs.size - 1 <= ENUMERATE_MAX:
        tour, length = _enumerate(costs)
        why = f"every route through the {n} orientations was enumerated and compared"
        return done(tour, length, why, {"method": "enumeration"})
    if deadline - time.perf_counter() < budgets.setup_seconds(costs):
        return _no_time(costs, done, keep)
    large = costs.size - 1 > BRANCH_CUT_MAX
    tour, upper, hk, stats, hk_why = _route_and_bound(costs, deadline, seed, progress, t0, keep)
    bound, why = hk.bound, hk_why
    if _priced(costs) and upper - bound > max(LENGTH_TOL, gap * upper):
        bound, why = _priced_phase(costs, tour, upper, hk, deadline, keep, stats)
        if progress is not None:
            progress(upper, bound, time.perf_counter() - t0)
    if large and upper - bound > max(LENGTH_TOL, gap * upper):
        tour, upper = improve_large(costs, tour, upper, bound, deadline, gap, seed, keep)
        stats["ils_rounds"] = keep.get("rounds", 0)
        if progress is not None:
            progress(upper, bound, time.perf_counter() - t0)
    if hk.is_tour and hk.tree is not None:  # the 1-tree is itself a route: take it if shorter
        t = tour_from_edges(costs.size, hk.tree.edges())
        if valid_tour(costs, t) and costs.tour_length(t) < upper:
            tour, upper = t, costs.tour_length(t)
    if upper - bound <= LENGTH_TOL or costs.dense is None or large:
        if upper - bound > LENGTH_TOL:
            why += (
                f"; {n} orientations are more than the {BRANCH_CUT_MAX} of the "
                "branch-and-cut, so this is the bound"
            )
        return done(tour, bound, why, stats)
    if gap > 0 and (upper - hk.bound) <= gap * upper:
        return done(tour, hk.bound, hk_why + f"; within the requested gap {gap:g}", stats)
    if deadline - time.perf_counter() < budgets.lp_seconds(costs):
        why = hk_why + "; no time left for the LP and branch-and-cut, so this is the bound"
        return done(tour, hk.bound, why, stats)
    return _lp_phase(
        costs, tour, upper, hk, deadline, gap, progress, t0, stats, hk_why, done, keep, seed
    )


def _priced(costs) -> bool:
    """Whether a set too large for branch-and-cut still gets the priced root LP."""
    return BRANCH_CUT_MAX < costs.size - 1 <= PRICED_LP_MAX


def _priced_phase(costs, tour, upper, hk, deadline, keep, stats) -> tuple[float, str]:
    """The priced root LP of a set too large for branch-and-cut, before its last local search
    (which then stops as soon as a route meets the LP's bound): the better bound and its
    proof. With less than half the LP's estimated time left it is not started (it could not
    finish); it may take 80 % of the time left."""
    lp_time = budgets.LP_SECONDS_PER_PAIR * costs.size**2
    left = deadline - time.perf_counter()
    if left < 0.5 * lp_time:
        return hk.bound, keep["why"]
    lp_bound, lp_why = priced_bound(costs, tour, upper, hk, deadline - 0.2 * left, keep)
    stats["lp_bound"] = lp_bound
    if lp_bound <= hk.bound:
        return hk.bound, keep["why"]
    keep["bound"], keep["why"] = lp_bound, f"{keep['why']}; {lp_why}"
    return lp_bound, keep["why"]


def _prover(costs, keep):
    """How a bound is proved for given penalties: the dense 1-tree, or the sparse bound of
    :mod:`.sparsebound` (k-d tree radius queries) when no matrix is stored."""
    if costs.dense is not None:
        return dense_proof

    def prove(c, pi):
        return sparse_bound(c, pi, costs.tree()).bound, None

    return prove


def _no_time(costs, done, keep) -> ExactOutcome:
    """The answer when the time left is shorter than the search's set-up: a quick route
    (:func:`.primal.start_tour`) and the minimum 1-tree without penalties (proved as in
    :mod:`.onetree` or :mod:`.sparsebound`), or the degree bound when not even that fits."""
    nbr = None if costs.dense is not None else neighbour_lists(costs)
    tour = start_tour(costs, nbr)
    late = keep["deadline"] - time.perf_counter() < budgets.BOUND_SECONDS_PER_NODE * costs.size
    if late and nbr is not None:  # not even the sparse 1-tree fits: the cheapest bound
        bound = degree_bound(costs, costs.tree())
        what = "degree bound from each orientation's two nearest others"
    else:
        bound, _ = _prover(costs, keep)(costs, np.zeros(costs.size - 1))
        what = "1-tree bound"
    why = (
        f"{what} {bound:.9f} (no penalties: the time left was too short for the search; "
        "the route is the quick first route)"
    )
    how = "nearest neighbour" if nbr is None else "greedy on neighbour lists"
    return done(tour, bound, why, {"first_route": how, "held_karp": bound})


def _route_and_bound(costs, deadline, seed, progress, t0, keep):
    """The first route (LKH-3 or ILS) and the Held-Karp bound, within shares of the time."""
    steps = keep["steps"]
    large = costs.size - 1 > BRANCH_CUT_MAX
    share = 0.5 if large else 0.3
    budget = share * (deadline - time.perf_counter())
    first_until = time.perf_counter() + budget
    keep["nbr"] = neighbour_lists(costs)
    # on sets whose move lists lack many alpha-near edges (clusters) the built-in search runs
    # twice: on the nearest-neighbour lists, then, once the ascent has penalties, on lists
    # widened by alpha-nearness (widened_runs)
    clustered = costs.dense is not None and not large
    clustered = clustered and missing_alpha_share(costs, keep["nbr"]) >= MISSING_ALPHA_MIN
    keep["clustered"] = clustered
    # there the root LP gets combs with node-set teeth (:mod:`.combs`), but not on lattices:
    # on random sets they only slowed the LPs (random:1000:1: 149 branch-and-cut nodes in
    # 60 s against 370), and on the degenerate LPs of a lattice's equal distances they added
    # rows without lifting the bound (orix's 15-degree sample under 432: proved in 16 s
    # without them, FEASIBLE after 60 s with them)
    keep["combs"] = clustered and distinct_share(costs, keep["nbr"]) >= LATTICE_DISTINCT
    widen = clustered and not (keep["use_lkh"] and lkh_available())
    tour, source = first_tour(
        costs,
        budget=budget * (PLAIN_SHARE if widen else 1.0),
        seed=seed,
        keep=keep,
        nbr=keep["nbr"],
        use_lkh=keep["use_lkh"],
    )
    keep["tour"], keep["first_route"] = tour, source
    upper = costs.tour_length(tour)
    steps.append(f"first route by {source}: {upper:.9f} rad")
    edges = list(zip(tour, tour[1:] + tour[:1], strict=True))
    cand = keep["cand"] = candidate_edges(costs, CANDIDATES, edges)
    # large: the rest for more local search; otherwise the priced LP gives the bound, and the
    # ascent only its penalties' 1-tree edges as the LP's first columns
    hk_share = 0.1 if not large else 0.2 if _priced(costs) else 0.7
    hk_deadline = time.perf_counter() + hk_share * (deadline - time.perf_counter())
    prove_seconds = 0.0 if costs.dense is not None else budgets.PROVE_SECONDS_PER_NODE * costs.size
    hk_deadline = min(hk_deadline, deadline - prove_seconds)  # the bound is proved after it
    # large sets get no branch-and-cut: let the ascent use the time it is given
    hk = held_karp(
        costs,
        upper,
        prove=_prover(costs, keep),
        deadline=hk_deadline,
        candidates=cand,
        max_iter=20_000 if large else min(300, 2 * costs.size),
        prove_seconds=prove_seconds,
        on_progress=None
        if progress is None
        else (lambda b: progress(upper, b, time.perf_counter() - t0)),
    )
    # runs that all ended at one length leave the widened runs little to find (curve-500:
    # 2 s more for the same route)
    disagree = "pool" in keep and len(keep["pool"].tours) > 1
    if widen and disagree and hk.tree is not None and upper - hk.bound > LENGTH_TOL:
        tour, more = widened_runs(costs, tour, hk, deadline=first_until, seed=seed, keep=keep)
        source = f"{source}, {more}"
        keep["tour"], keep["first_route"] = tour, source
        upper = costs.tour_length(tour)
        steps.append(f"{more}: {upper:.9f} rad")
    stats = {"first_route": source, "held_karp": hk.bound, "hk_iterations": hk.iterations}
    hk_why = _hk_why(hk)
    steps.append(hk_why)
    keep["bound"], keep["why"] = hk.bound, hk_why
    if progress is not None:
        progress(upper, hk.bound, time.perf_counter() - t0)
    return tour, upper, hk, stats, hk_why


def _hk_why(hk) -> str:
    return (
        f"Held-Karp 1-tree bound {hk.bound:.9f} ({hk.iterations} subgradient steps; the "
        "minimum 1-tree of the complete graph for the final penalties, less a rounding margin)"
    )


def _lp_phase(costs, tour, upper, hk, deadline, gap, progress, t0, stats, hk_why, done, keep, seed):
    """The priced root LP and branch-and-cut (:mod:`.lpphase`), reporting as it goes."""

    def report(best, bound):
        if bound > keep["bound"]:  # for a signal: the bound proved so far
            keep["bound"] = bound
            keep["why"] = f"{hk_why}; the LP and branch-and-cut had proved {bound:.9f} when stopped"
        if progress is not None:
            progress(best, bound, time.perf_counter() - t0)

    tour, lb, why = prove(costs, tour, upper, hk, deadline, gap, seed, keep, stats, report)
    return done(tour, lb, f"{hk_why}; {why}", stats)
