"""The root LP on the complete graph by pricing: a bound that needs no subgradient to behave.

The subtour LP with 2-matching cuts (:mod:`.lp`) starts on a sparse set of edges (nearest
neighbours, the route, the 1-tree). Its duals ``y`` price every edge of the complete graph:
``r_ij = c_ij - A_ij^T y`` (degree rows, subtour rows the edge crosses, blossom handles it lies
in). Edges with a negative reduced cost enter the LP, which is solved again with new cuts,
until none is left. Then ``b.y + sum_e min(0, r_e)`` over *every* edge, the LP's own columns
included, is a lower bound on every tour (Neumaier & Shcherbina's safe bound, reduced costs
widened by a rigorous bound on their rounding error), and a tour through an edge outside the
LP is at least that bound plus the edge's reduced cost: an edge whose reduced cost reaches the
gap to the best route is in no shorter route.

On clustered sets, where a few long edges join tight clusters and the Held-Karp ascent
converges badly, this LP gives the subtour bound (which the ascent only approaches) plus what
the 2-matching cuts add, in a few HiGHS solves.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from routesearch.search.solve.exact.branchcut import slack_cost
from routesearch.search.solve.exact.costs import TourCosts
from routesearch.search.solve.exact.cutloop import node_lp
from routesearch.search.solve.exact.lp import UNIT_ROUNDOFF, SubtourLP

__all__ = [
    "Priced",
    "RootLP",
    "add_survivors",
    "cost_block",
    "full_costs",
    "outside_reduced_costs",
    "price",
    "root_lp",
    "scan_outside",
    "tour_edge_costs",
]

#: Rows of the cost matrix priced at once (memory: this many rows of N floats, a few times).
BLOCK = 512
#: Reduced costs above ``-PRICE_TOL`` do not enter the LP (they still count in the bound).
PRICE_TOL = 1e-9
#: Seconds per pair of tour nodes of one pricing pass over every pair, which the bound needs
#: after the last LP (hopf:2: 1.7 s for 21 million pairs with the other core busy; doubled).
SCAN_SECONDS_PER_PAIR = 1.6e-7


@dataclass
class RootLP:
    """The priced root LP and what it proves for the complete graph."""

    lp: SubtourLP
    bound: float  # proved lower bound on every tour of the complete graph
    sparse_bound: float  # proved on the tours through the LP's columns alone
    x: np.ndarray  # LP solution over the LP's columns
    y: np.ndarray  # sign-corrected duals the bound rests on
    r_lo: np.ndarray  # reduced costs of the LP's columns, rounded down
    rounds: int  # pricing rounds
    priced: int  # columns added by pricing
    complete: bool  # pricing found no negative reduced cost outside (else stopped by time)
    scan_seconds: float = 0.0  # the longest scan of every pair (:func:`scan_outside`) it made


def cost_block(costs: TourCosts, lo: int, hi: int) -> np.ndarray:
    """Rows ``lo .. hi - 1`` of the ``(N, N)`` costs of the tour problem, the special node
    last (``inf``: no edge, also on the diagonal), computed on demand: with or without a
    stored matrix, memory ``(hi - lo) N``."""
    m = costs.size - 1
    out = np.empty((hi - lo, m + 1))
    top = min(hi, m)
    if top > lo:
        out[: top - lo, :m] = costs.rows(np.arange(lo, top))
        out[: top - lo, m] = costs.special[lo:top]
    if hi > m:
        out[m - lo, :m] = costs.special
        out[m - lo, m] = math.inf
    out[np.arange(hi - lo), np.arange(lo, hi)] = math.inf
    return out


def full_costs(costs: TourCosts) -> np.ndarray:
    """The ``(N, N)`` costs of the tour problem (:func:`cost_block` of every row): for small
    sets."""
    return cost_block(costs, 0, costs.size)


def tour_edge_costs(costs: TourCosts, i: np.ndarray, j: np.ndarray) -> np.ndarray:
    """Costs of the node pairs ``(i, j)`` of the tour problem (``inf`` for ``i == j``)."""
    out = costs.edge_cost(i, j)
    out[np.asarray(i) == np.asarray(j)] = math.inf
    return out


def _cut_terms(lp: SubtourLP, y: np.ndarray) -> tuple:
    """The cut rows with a non-zero multiplier: subtour memberships ``M`` (N, k) with their
    multipliers, blossom handles and comb handles and teeth ``H`` with theirs (an edge's
    coefficient is the number of them it lies inside), and the sum of all their |y|."""
    sub: list = []
    ys: list = []
    hand: list = []
    yb: list = []
    for r, (kind, arg) in enumerate(lp.defs):
        if kind == "deg" or y[r] == 0.0:
            continue
        if kind == "C":  # a comb: inside its handle and inside each tooth, one term each
            handle, teeth = arg
            hand.extend([handle, *teeth])
            yb.extend([y[r]] * (1 + len(teeth)))
            continue
        (sub if kind == "S" else hand).append(arg)
        (ys if kind == "S" else yb).append(y[r])
    n = lp.n

    def stack(masks):
        return np.column_stack(masks).astype(float) if masks else np.zeros((n, 0))

    total = float(np.sum(np.abs(ys)) + np.sum(np.abs(yb)))
    return stack(sub), np.asarray(ys, float), stack(hand), np.asarray(yb, float), total


def price(block: np.ndarray, lp: SubtourLP, y: np.ndarray, rows: slice) -> np.ndarray:
    """Reduced costs, rounded down, of the edges from the nodes ``rows`` to every node, for
    the sign-corrected multipliers ``y`` of ``lp``'s rows (``inf`` where there is no edge);
    ``block`` holds those rows' costs (:func:`cost_block`).

    ``r_ij = c_ij - y_i - y_j - sum_S y_S [ij crosses S] - sum_B y_B [ij inside H_B]``, with
    ``[ij crosses S] = M_iS + M_jS - 2 M_iS M_jS``, so the sums are two matrix products. Every
    term's rounding error is at most ``(k + 8) u`` times the sum of the magnitudes, ``k`` the
    number of cuts: the widening below is twice that, with the magnitudes bounded from above.
    """
    n = lp.n
    yd = y[:n]  # the degree rows come first, node by node
    m_s, y_s, h_b, y_b, total = _cut_terms(lp, y)
    a = m_s @ y_s
    node = yd + a
    cross = (m_s[rows] * y_s) @ m_s.T
    inside = (h_b[rows] * y_b) @ h_b.T
    r = block - node[rows, None] - node[None, :] + 2.0 * cross - inside
    k = len(y_s) + len(y_b)
    mag = np.abs(block) + np.abs(yd[rows, None]) + np.abs(yd[None, :]) + 4.0 * total
    with np.errstate(invalid="ignore"):
        return np.where(np.isfinite(block), r - 2.0 * (k + 8) * UNIT_ROUNDOFF * mag, math.inf)


@dataclass
class Priced:
    """What pricing found among the edges outside the LP (upper triangle, ``i < j``)."""

    i: np.ndarray  # the edges whose reduced cost is below the threshold asked
    j: np.ndarray
    r: np.ndarray  # their reduced costs, rounded down
    negative_sum: float  # sum of min(0, r) over every outside edge, rounded down
    rest_min: float  # smallest reduced cost of the outside edges not listed (inf: none)


def scan_outside(
    costs: TourCosts,
    lp: SubtourLP,
    y: np.ndarray,
    below: float,
    *,
    most: int | None = None,
    limit: int | None = None,
) -> Priced | None:
    """Price every edge outside the LP, :data:`BLOCK` rows of costs at a time (memory
    ``BLOCK x N``, never ``N x N``): the edges with reduced cost below ``below`` (only the
    ``most`` smallest when given; None as soon as more than ``limit`` are found), the sum of
    the negative reduced costs and the smallest of the others.

    The negative sum is a sum of per-block correctly rounded sums of terms of one sign, so it
    is within ``2 u`` (relative) of the exact sum, which :func:`complete_bound` allows for.
    """
    n = lp.n
    a, b = np.minimum(lp.ei, lp.ej), np.maximum(lp.ei, lp.ej)
    cols = np.arange(n)
    found: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = []
    count, parts, rest = 0, [], math.inf
    for lo in range(0, n, BLOCK):
        hi = min(n, lo + BLOCK)
        r = price(cost_block(costs, lo, hi), lp, y, slice(lo, hi))
        r[cols[None, :] <= cols[lo:hi, None]] = math.inf  # each edge once, as i < j
        mine = (a >= lo) & (a < hi)
        r[a[mine] - lo, b[mine]] = math.inf  # the LP's own columns
        parts.append(math.fsum(r[r < 0.0].tolist()))
        hit = r < below
        ri, rj = np.nonzero(hit)
        found.append((ri + lo, rj, r[ri, rj]))
        count += len(ri)
        if limit is not None and count > limit:
            return None
        r[hit] = math.inf
        rest = min(rest, float(r.min(initial=math.inf)))
        if most is not None and count > most:
            fi, fj, fr = (np.concatenate(v) for v in zip(*found, strict=True))
            keep = np.argsort(fr, kind="stable")[:most]
            rest = min(rest, float(np.delete(fr, keep).min(initial=math.inf)))
            found, count = [(fi[keep], fj[keep], fr[keep])], most
    fi, fj, fr = (np.concatenate(v) for v in zip(*found, strict=True))
    order = np.lexsort((fj, fi, fr))  # by reduced cost, ties by the pair: deterministic
    total = math.fsum(parts)
    return Priced(fi[order], fj[order], fr[order], total, rest)


def outside_reduced_costs(costs: TourCosts, lp: SubtourLP, y: np.ndarray) -> np.ndarray:
    """Reduced costs (rounded down) of every edge not in the LP, ``inf`` elsewhere, as the
    upper triangle of an ``(N, N)`` array: for small sets (:func:`scan_outside` prices any
    size without it)."""
    out = scan_outside(costs, lp, y, math.inf)
    assert out is not None  # no limit
    r = np.full((lp.n, lp.n), math.inf)
    r[out.i, out.j] = out.r
    return r


def complete_bound(sparse: float, negative_sum: float) -> float:
    """The bound on every tour of the complete graph: the LP columns' safe bound plus every
    outside edge's negative reduced cost (their sum, less its rounding)."""
    if negative_sum == 0.0:
        return sparse
    total = sparse + negative_sum
    return total - 4.0 * UNIT_ROUNDOFF * (abs(sparse) + abs(negative_sum) + abs(total))


def root_lp(
    costs: TourCosts,
    edges: tuple[np.ndarray, np.ndarray],
    upper: float,
    deadline: float,
    *,
    per_round: int | None = None,
    combs: bool = False,
) -> RootLP:
    """The subtour/2-matching LP on the complete graph, by pricing from ``edges`` (node pairs;
    the forced end edges are added), with combs of node-set teeth when ``combs``. Stops at
    ``deadline`` (the bound is then still valid: the reduced costs of every outside edge are
    counted)."""
    n = costs.size
    sp = n - 1
    ei, ej = (np.asarray(e, dtype=np.int64) for e in edges)
    forced = np.asarray(costs.forced, dtype=np.int64)
    ei, ej = np.concatenate([ei, np.full(len(forced), sp)]), np.concatenate([ej, forced])
    lo_e, hi_e = np.minimum(ei, ej), np.maximum(ei, ej)
    keep = (lo_e != hi_e) & np.isfinite(tour_edge_costs(costs, lo_e, hi_e))
    pairs = np.unique(np.stack([lo_e[keep], hi_e[keep]], axis=1), axis=0)
    ei, ej = pairs[:, 0], pairs[:, 1]
    fixed = (ej == sp) & np.isin(ei, forced) | (ei == sp) & np.isin(ej, forced)
    cost = tour_edge_costs(costs, ei, ej)
    lp = SubtourLP(n, ei, ej, cost, fixed.astype(float), np.ones(len(ei)), slack_cost(upper))
    lp.combs = combs
    per_round = per_round or max(100, n)
    rounds = priced = 0
    # the last scan comes after the last LP: a first guess of its time, then the longest
    # measured (with many cuts it is several times the guess: 30 ms at 200 orientations)
    scan = SCAN_SECONDS_PER_PAIR * n * n
    while True:
        lower = np.zeros(lp.m)
        lower[: len(fixed)] = fixed
        x, sparse, r_lo, y = node_lp(lp, lower, np.ones(lp.m), deadline - scan)
        y = lp.signed_duals(y)
        started = time.perf_counter()
        neg = scan_outside(costs, lp, y, -PRICE_TOL, most=per_round)
        assert neg is not None  # no limit
        scan = max(scan, time.perf_counter() - started)
        rounds += 1
        if not len(neg.i) or time.perf_counter() > deadline - scan:
            break
        # with combs, their dense rows left slack go to the pool and the next LPs are smaller
        # (clusters-50x10-1deg open at 30 s: 0.054 % with, 0.077 % without); without combs
        # the purge cost orix's 15-degree sample under 432 its proof in 60 s
        if lp.combs:
            lp.purge()
        lp.add_columns(neg.i, neg.j, tour_edge_costs(costs, neg.i, neg.j))
        priced += len(neg.i)
    bound = complete_bound(sparse, neg.negative_sum)
    return RootLP(lp, bound, sparse, x, y, r_lo, rounds, priced, not len(neg.i), scan)


def add_survivors(
    root: RootLP, costs: TourCosts, upper: float, tol: float, limit: int | None = None
) -> float | None:
    """Add to the LP every outside edge that a route shorter than ``upper - tol`` can use
    (reduced cost below the gap); return the bound on every route through an edge left out.
    None, and nothing added, when more than ``limit`` edges would enter.

    A tour through an outside edge ``e`` is at least ``bound + max(r_e, 0)``: the term of
    ``e`` in the bound moves from ``min(0, r_e)`` to ``r_e``.
    """
    slack = upper - tol - root.bound
    found = scan_outside(costs, root.lp, root.y, slack, limit=limit)
    if found is None:
        return None
    if len(found.i):
        root.lp.add_columns(found.i, found.j, tour_edge_costs(costs, found.i, found.j))
    if found.rest_min == math.inf:
        return math.inf
    low = max(found.rest_min, 0.0)
    ex = root.bound + low
    return ex - 4.0 * UNIT_ROUNDOFF * (abs(root.bound) + low + abs(ex))
