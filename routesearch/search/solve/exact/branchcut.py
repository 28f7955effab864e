"""Branch-and-cut on the surviving sparse graph: HiGHS LPs, subtour cuts, safe dual bounds.

The LP is the subtour relaxation of the symmetric tour problem with 2-matching and comb cuts:
``x(delta(v)) = 2`` at every node, ``x(delta(S)) >= 2``, blossoms and combs for the node sets
and handles separated on fractional points (the cut loop of :mod:`.cutloop`; combs at the
root), ``0 <= x_e <= 1``. Every
row has a slack column (cost :data:`SLACK_FACTOR` times the incumbent, above any route) so
that every LP is feasible and every node's bound comes from duals.

Bounds in real arithmetic (Neumaier & Shcherbina 2004): for *any* row multipliers ``y`` (those
of cut rows clipped to ``>= 0``), every ``x`` in a node's box satisfies
``c.x >= b.y + sum_e min(l_e r_e, u_e r_e)`` with ``r = c - A^T y``. The reduced costs are
computed in floating point and widened by a rigorous bound on their rounding error before the
minimum is taken, and the sums are correctly rounded, so a node is pruned only when this
*real* bound reaches the best route minus the prune tolerance. HiGHS's own tolerances affect
only how good the bound is, never whether it holds.
"""

from __future__ import annotations

import heapq
import math
import time
from dataclasses import dataclass, field

import numpy as np

from routesearch.search.solve.exact.branching import Pseudocosts, choose_edge
from routesearch.search.solve.exact.components import components
from routesearch.search.solve.exact.cutloop import node_lp
from routesearch.search.solve.exact.lp import SubtourLP

__all__ = ["BranchCutOutcome", "branch_and_cut", "node_lp", "slack_cost"]

UNIT_ROUNDOFF = 2.0**-53
#: Slack cost per unit is this times the incumbent's length (plus 10 rad): dear enough never to
#: pay at a node that can hold a better tour, small enough to keep the duals (and so the
#: rounding margin of the reduced costs) small.
SLACK_FACTOR = 2.0


def slack_cost(upper: float) -> float:
    """Cost per unit of a row's slack, for an incumbent of length ``upper``."""
    return SLACK_FACTOR * upper + 10.0


#: Nodes between two calls of the caller's route heuristic.
HEURISTIC_EVERY = 10
#: Share of the search's time that route heuristic calls finding nothing may take: a call is
#: skipped while those calls took more than this share of the time since the search began.
#: On random:1000:1 the first route is optimal, and its five calls (each a local search and a
#: merge with the pool of routes) took 12 of the 39 s of the search: at 0.1 the tree closes
#: in 49 s of the 60, at 1 it did not close. Calls that find a shorter route are not counted:
#: on near-ties-O-8 closed, three of fifteen did.
HEURISTIC_SHARE = 0.1
#: Nodes between two purges of the cut rows left slack (:meth:`.lp.SubtourLP.purge`).
PURGE_EVERY = 10
#: The children of the first this many nodes get the root's separation (every separator,
#: exact blossoms, the longer tail), the others the quick one. The cuts they find hold in the
#: whole tree, and on degenerate LPs branching alone barely lifts them. LKH-3 hidden, 30 s:
#: near-ties-O-8 closed ends at a gap of 0.057 % (0.21 % without), orix's 15-degree sample
#: under 432 is proved in 31.7 s (FEASIBLE after 60 s), its 10-degree one reaches 48.3374 in
#: 60 s (48.3222). It costs time where the quick cuts suffice: random:1000:1 proved in 57.6 s
#: against 52.5 s without, run in turn (the children's full cut loops took 5.4 s; every call of
#: branch-and-cut has them, the merge of first routes too), mixture-500 open in 27.2 s (22.1
#: s); with 31 nodes near-ties-O-8 closed ended at 0.092 %.
FULL_SEPARATION_NODES = 7


@dataclass
class BranchCutOutcome:
    """What the branch-and-cut established on the sparse graph."""

    status: str  # "OPTIMAL" (tree closed), "STOPPED" (time or gap limit), "NONE"
    tour_edges: list[tuple[int, int]] | None  # best tour found by the LP (or None)
    tour_length: float
    bound: float  # proved real lower bound on every tour of the sparse graph
    nodes: int
    cuts: int
    log: list[str] = field(default_factory=list)
    orbital: int = 0  # orbital branchings made (:mod:`.symmetries`)
    # how much longer a route's twin can be after the orbital branchings on a path: ``bound``
    # is lowered by it, and so must be any other bound the caller combines with it
    twin_margin: float = 0.0


def _is_tour(n, ei, ej, x) -> list[tuple[int, int]] | None:
    """The tour if x is integral and forms one Hamiltonian cycle."""
    if np.any(np.minimum(x, 1.0 - x) > 1e-6):
        return None
    chosen = np.nonzero(x > 0.5)[0]
    if len(chosen) != n:
        return None
    deg = np.bincount(ei[chosen], minlength=n) + np.bincount(ej[chosen], minlength=n)
    if np.any(deg != 2):
        return None
    if components(n, ei[chosen], ej[chosen])[0] != 1:
        return None
    return list(zip(ei[chosen].tolist(), ej[chosen].tolist(), strict=True))


def _fix_by_reduced_cost(lo, hi, bound, r_lo, target):
    """Fix edges whose other value would lift the real bound to ``target``: x_e = 1 (with
    r_e > 0) raises it by r_e; x_e = 0 (with r_e < 0) by -r_e. Returns new (lo, hi)."""
    lo, hi = lo.copy(), hi.copy()
    free = lo < hi
    hi[free & (bound + np.maximum(r_lo, 0.0) >= target)] = 0.0
    # r_hi >= r_lo: forcing x_e = 0 lifts the bound by -min(0, r_lo) at least when r_hi < 0;
    # use the rounded-down reduced cost only where it is clearly negative (a safe direction).
    lo[free & (r_lo < 0) & (bound - r_lo * 0.999999 >= target) & (hi > 0)] = 1.0
    return lo, hi


def _tie_edge(lp, lo, hi, x, deadline) -> int | None:
    """At a node whose LP solution is a tour but whose real bound falls short of it by more
    than the tolerance: the free edge at 0 of most negative reduced cost, to branch on.

    HiGHS's duals may leave reduced costs down to minus its dual feasibility tolerance (1e-10)
    on edges at 0, and each counts in full against the real bound: a dozen of them put the
    bound of the optimal tour's own node more than ``LENGTH_TOL`` below it (seen on
    random:1000:1, a closed tree 1.6e-9 short). Fixing such an edge to 0 takes
    its term out of the bound (the tour stays the LP's optimum); fixing it to 1 changes the LP,
    whose bound then rises far. None when no free edge at 0 has a negative reduced cost.
    """
    _, _, r_lo, _ = node_lp(lp, lo, hi, deadline, min_cut=False)
    tie = (lo < hi) & (x < 0.5) & (r_lo < 0.0)
    if not tie.any():
        return None
    return int(np.argmin(np.where(tie, r_lo, math.inf)))


def _pack(lo, hi, x, base, decided):
    """An open node: the edges whose bounds differ from ``base``, the support of ``x`` and
    ``decided``, its branching decisions (:class:`Decisions`)."""
    idx = np.nonzero((lo != base[0]) | (hi != base[1]))[0].astype(np.int32)
    sup = np.nonzero(x)[0].astype(np.int32)
    return idx, lo[idx].astype(np.int8), hi[idx].astype(np.int8), sup, x[sup].copy(), decided


def _unpack(packed, base):
    """``(lo, hi, x, decided)`` of a node packed by :func:`_pack` (exactly as they were)."""
    idx, lo8, hi8, sup, xs, decided = packed
    lo, hi = base[0].copy(), base[1].copy()
    lo[idx], hi[idx] = lo8, hi8
    x = np.zeros(len(lo))
    x[sup] = xs
    return lo, hi, x, decided


@dataclass(frozen=True)
class Decisions:
    """The branching decisions on the path to a node: the edges set to 1 and to 0 by
    branching (not by reduced costs), and how many of the branchings were orbital."""

    ones: np.ndarray = field(default_factory=lambda: np.empty(0, dtype=np.int64))
    zeros: np.ndarray = field(default_factory=lambda: np.empty(0, dtype=np.int64))
    orbital: int = 0

    def child(self, value: float, edges: np.ndarray, orbital: bool) -> Decisions:
        """The decisions of the child that sets ``edges`` to ``value``."""
        extra = int(orbital)
        if value == 1.0:
            return Decisions(np.union1d(self.ones, edges), self.zeros, self.orbital + extra)
        return Decisions(self.ones, np.union1d(self.zeros, edges), self.orbital + extra)


def _branch_sets(symmetry, decided: Decisions, e: int) -> tuple[np.ndarray, bool]:
    """The edges the 0-child of a branching on ``e`` sets to 0: ``e``'s orbit under the
    automorphisms that keep the node's decisions (:mod:`.symmetries`), and whether that is more
    than ``e`` itself."""
    one = np.array([e], dtype=np.int64)
    if symmetry is None:
        return one, False
    orbit = symmetry.orbit(e, symmetry.stabilizer(decided.ones, decided.zeros))
    return orbit, len(orbit) > 1


def branch_and_cut(
    n_nodes: int,
    ei: np.ndarray,
    ej: np.ndarray,
    cost: np.ndarray,
    *,
    fixed_one: np.ndarray,
    upper: float,
    prune_tol: float,
    deadline: float,
    stop_gap: float = 0.0,
    on_progress=None,
    lp: SubtourLP | None = None,
    heuristic=None,
    symmetry=None,
) -> BranchCutOutcome:
    """Shortest tour on the edges ``(ei, ej)`` with real costs ``cost``.

    ``upper`` is the length of a known tour (which need not use only these edges); nodes whose
    real bound reaches ``upper - prune_tol`` are pruned. ``fixed_one`` marks edges every tour
    must use. Stops at ``deadline`` or once ``best - bound <= stop_gap``. ``lp``, when given,
    is a root LP already built on these edges (its columns and cuts are kept). ``heuristic(x)``,
    when given, is called with the LP solution of the root and of nodes
    :data:`HEURISTIC_EVERY` apart (twice as far after each call that finds nothing) and
    returns the length of a route it found (or None); a shorter one becomes the incumbent that
    prunes (its route is the caller's to keep). ``symmetry``, when given, is the problem's
    :class:`~.symmetries.EdgeSymmetry`: branchings then set a whole orbit to 0 (orbital
    branching), and the bound is lowered by ``N * eps`` for each on a path (the twins' rounding).
    """
    if time.perf_counter() >= deadline:  # not even a root LP: nothing proved, nothing found
        return BranchCutOutcome("STOPPED", None, upper, -math.inf, 0, 0, ["no time left"])
    lower = fixed_one.astype(float)
    upper_b = np.ones(len(ei))
    if lp is None:
        lp = SubtourLP(n_nodes, ei, ej, cost, lower, upper_b, slack_cost(upper))
    best, best_edges = upper, None
    x, root, r_lo, _ = node_lp(lp, lower, upper_b, deadline)
    log = [f"root LP with {lp.cut_count} cuts: real bound {root:.9f}"]
    if time.perf_counter() < deadline:  # past it, the search below ends at once
        lp.purge()

    # a call that finds nothing doubles the nodes to the next one (on random:1000:1, whose
    # first route was already optimal, the calls every 10 nodes took 30 % of the search)
    every = {"gap": HEURISTIC_EVERY, "next": HEURISTIC_EVERY, "spent": 0.0}
    started = time.perf_counter()

    def try_heuristic(xv):
        nonlocal best, best_edges
        t0 = time.perf_counter()
        if heuristic is None or every["spent"] > HEURISTIC_SHARE * (t0 - started):
            every["next"] += every["gap"]
            return
        found = heuristic(xv)
        if found is not None and found < best:
            best, best_edges = found, None
            every["gap"] = HEURISTIC_EVERY
        else:
            every["spent"] += time.perf_counter() - t0
            every["gap"] *= 2
        every["next"] += every["gap"]

    if time.perf_counter() < deadline:
        try_heuristic(x)
    base = (lower, upper_b)
    # open nodes hold only their bound changes and the LP solution's support (memory: a few
    # kB a node, not 4 arrays over every edge); reduced-cost fixing is applied when a node is
    # made, against the best route then
    lo0, hi0 = _fix_by_reduced_cost(lower, upper_b, root, r_lo, best - prune_tol)
    heap = [(root, 0, _pack(lo0, hi0, x, base, Decisions()))]
    orbital_depth = orbital_count = 0
    pc = Pseudocosts(len(ei))
    counter, nodes = 1, 0
    closed_bound = math.inf  # smallest bound among leaves closed (pruned or a tour)
    while heap:
        bound = min(heap[0][0], closed_bound)
        if on_progress is not None:
            on_progress(best, bound)
        if time.perf_counter() > deadline or (stop_gap > 0 and best - bound <= stop_gap):
            break
        node_bound, _, packed = heapq.heappop(heap)
        nodes += 1
        if node_bound >= best - prune_tol:
            closed_bound = min(closed_bound, node_bound)
            continue
        lo, hi, x, decided = _unpack(packed, base)
        if nodes >= every["next"]:
            try_heuristic(x)
            if time.perf_counter() > deadline:  # the node stays open, with its bound
                heapq.heappush(heap, (node_bound, counter, packed))
                break
        tour = _is_tour(n_nodes, ei, ej, x)
        e = None
        if tour is not None:
            length = math.fsum(cost[np.nonzero(x > 0.5)[0]].tolist())
            if length < best:
                best, best_edges = length, tour
            e = None if node_bound >= best - prune_tol else _tie_edge(lp, lo, hi, x, deadline)
            if e is None:
                closed_bound = min(closed_bound, node_bound)
                continue
        if nodes % PURGE_EVERY == 0:
            lp.purge()
        if e is None:
            e = choose_edge(lp, x, lo, hi, pc, node_bound, deadline)
            zeros, orbital = _branch_sets(symmetry, decided, e)
            orbital_depth = max(orbital_depth, decided.orbital + int(orbital))
            orbital_count += int(orbital)
        else:  # a tie edge: a plain branching
            zeros, orbital = np.array([e], dtype=np.int64), False
        for val in (1.0, 0.0):
            clo, chi = lo.copy(), hi.copy()
            edges = np.array([e], dtype=np.int64) if val == 1.0 else zeros
            clo[edges] = chi[edges] = val
            cdec = decided.child(val, edges, orbital and val == 0.0)
            if time.perf_counter() > deadline:
                # no LP past the deadline: the child stays open with its parent's bound
                heapq.heappush(heap, (node_bound, counter, _pack(clo, chi, x, base, cdec)))
                counter += 1
                continue
            full = nodes <= FULL_SEPARATION_NODES
            cx, cb, cr, _ = node_lp(lp, clo, chi, deadline, min_cut=full)
            if lp.optimal and not (orbital and val == 0.0):  # an orbit's rise is not e's
                pc.record(e, val, float(x[e]), cb - node_bound)
            # the parent's bound holds for the child too: an LP stopped by the deadline gives a
            # weak bound, which as an open node's would become the search's final bound
            cb = max(cb, node_bound)
            if cb >= best - prune_tol:
                closed_bound = min(closed_bound, cb)
                continue
            clo, chi = _fix_by_reduced_cost(clo, chi, cb, cr, best - prune_tol)
            heapq.heappush(heap, (cb, counter, _pack(clo, chi, cx, base, cdec)))
            counter += 1
    open_bound = heap[0][0] if heap else math.inf
    # Reduced-cost fixing keeps only what can beat best - prune_tol, so leaf bounds speak for
    # those tours alone: the bound proved is at most best - prune_tol.
    bound = min(open_bound, closed_bound, best - prune_tol)
    margin = 0.0
    if orbital_depth and symmetry is not None:
        # each orbital branching on a path may have traded a route for its twin, longer by up
        # to N * eps (rounding of the permuted costs)
        margin = orbital_depth * n_nodes * symmetry.eps
        bound = math.nextafter(bound - margin, -math.inf)
    status = "OPTIMAL" if not heap else "STOPPED"
    log.append(f"branch-and-cut: {nodes} nodes, {lp.cut_count} cuts, {status.lower()}")
    return BranchCutOutcome(
        status, best_edges, best, bound, nodes, lp.cut_count, log, orbital_count, margin
    )
