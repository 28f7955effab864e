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

__all__ = ["RootLP", "full_costs", "price", "root_lp"]

#: Rows of the cost matrix priced at once (memory: this many rows of N floats, a few times).
BLOCK = 512
#: Reduced costs above ``-PRICE_TOL`` do not enter the LP (they still count in the bound).
PRICE_TOL = 1e-9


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


def full_costs(costs: TourCosts) -> np.ndarray:
    """``(N, N)`` costs of the tour problem, the special node last (``inf``: no edge, also on
    the diagonal). Dense costs only."""
    if costs.dense is None:
        raise ValueError("full_costs needs the stored cost matrix")
    m = costs.size - 1
    c = np.empty((m + 1, m + 1))
    c[:m, :m] = costs.dense
    c[m, :m] = c[:m, m] = costs.special
    np.fill_diagonal(c, math.inf)
    return c


def _cut_terms(lp: SubtourLP, y: np.ndarray) -> tuple:
    """The cut rows with a non-zero multiplier: subtour memberships ``M`` (N, k) with their
    multipliers, blossom handles ``H`` with theirs, and the sum of all their |y|."""
    sub: list = []
    ys: list = []
    hand: list = []
    yb: list = []
    for r, (kind, arg) in enumerate(lp.defs):
        if kind == "deg" or y[r] == 0.0:
            continue
        (sub if kind == "S" else hand).append(arg)
        (ys if kind == "S" else yb).append(y[r])
    n = lp.n

    def stack(masks):
        return np.column_stack(masks).astype(float) if masks else np.zeros((n, 0))

    total = float(np.sum(np.abs(ys)) + np.sum(np.abs(yb)))
    return stack(sub), np.asarray(ys, float), stack(hand), np.asarray(yb, float), total


def price(c: np.ndarray, lp: SubtourLP, y: np.ndarray, rows: slice) -> np.ndarray:
    """Reduced costs, rounded down, of the edges from the nodes ``rows`` to every node, for
    the sign-corrected multipliers ``y`` of ``lp``'s rows (``inf`` where there is no edge).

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
    block = c[rows]
    r = block - node[rows, None] - node[None, :] + 2.0 * cross - inside
    k = len(y_s) + len(y_b)
    mag = np.abs(block) + np.abs(yd[rows, None]) + np.abs(yd[None, :]) + 4.0 * total
    with np.errstate(invalid="ignore"):
        return np.where(np.isfinite(block), r - 2.0 * (k + 8) * UNIT_ROUNDOFF * mag, math.inf)


def _outside(lp: SubtourLP, n: int) -> np.ndarray:
    """Boolean ``(N, N)`` upper triangle of the edges not yet in the LP."""
    out = np.triu(np.ones((n, n), dtype=bool), 1)
    out[np.minimum(lp.ei, lp.ej), np.maximum(lp.ei, lp.ej)] = False
    return out


def outside_reduced_costs(c: np.ndarray, lp: SubtourLP, y: np.ndarray) -> np.ndarray:
    """Reduced costs (rounded down) of every edge not in the LP, ``inf`` elsewhere: upper
    triangle of an ``(N, N)`` array."""
    n = lp.n
    out = _outside(lp, n)
    r = np.full((n, n), math.inf)
    for i0 in range(0, n, BLOCK):
        rows = slice(i0, min(n, i0 + BLOCK))
        blk = price(c, lp, y, rows)
        r[rows] = np.where(out[rows], blk, math.inf)
    return r


def complete_bound(sparse: float, r_out: np.ndarray) -> float:
    """The bound on every tour of the complete graph: the LP columns' safe bound plus every
    outside edge's negative reduced cost (correctly rounded, less its rounding)."""
    neg = r_out[r_out < 0.0]
    if not len(neg):
        return sparse
    s = math.fsum(neg.tolist())
    total = sparse + s
    return total - 4.0 * UNIT_ROUNDOFF * (abs(sparse) + abs(s) + abs(total))


def root_lp(
    costs: TourCosts,
    edges: tuple[np.ndarray, np.ndarray],
    upper: float,
    deadline: float,
    *,
    per_round: int | None = None,
) -> RootLP:
    """The subtour/2-matching LP on the complete graph, by pricing from ``edges`` (node pairs;
    the forced end edges are added). Stops at ``deadline`` (the bound is then still valid:
    the reduced costs of every outside edge are counted)."""
    c = full_costs(costs)
    n = costs.size
    sp = n - 1
    ei, ej = (np.asarray(e, dtype=np.int64) for e in edges)
    forced = np.asarray(costs.forced, dtype=np.int64)
    ei, ej = np.concatenate([ei, np.full(len(forced), sp)]), np.concatenate([ej, forced])
    lo_e, hi_e = np.minimum(ei, ej), np.maximum(ei, ej)
    keep = (lo_e != hi_e) & np.isfinite(c[lo_e, hi_e])
    pairs = np.unique(np.stack([lo_e[keep], hi_e[keep]], axis=1), axis=0)
    ei, ej = pairs[:, 0], pairs[:, 1]
    fixed = (ej == sp) & np.isin(ei, forced) | (ei == sp) & np.isin(ej, forced)
    lp = SubtourLP(n, ei, ej, c[ei, ej], fixed.astype(float), np.ones(len(ei)), slack_cost(upper))
    per_round = per_round or max(100, n)
    rounds = priced = 0
    while True:
        lower = np.zeros(lp.m)
        lower[: len(fixed)] = fixed
        x, sparse, r_lo, y = node_lp(lp, lower, np.ones(lp.m), deadline)
        y = lp.signed_duals(y)
        r_out = outside_reduced_costs(c, lp, y)
        neg = np.nonzero(r_out < -PRICE_TOL)
        rounds += 1
        if not len(neg[0]) or time.perf_counter() > deadline:
            break
        worst = np.argsort(r_out[neg], kind="stable")[:per_round]
        ni, nj = neg[0][worst], neg[1][worst]
        lp.add_columns(ni, nj, c[ni, nj])
        priced += len(ni)
    bound = complete_bound(sparse, r_out)
    return RootLP(lp, bound, sparse, x, y, r_lo, rounds, priced, not len(neg[0]))


def add_survivors(
    root: RootLP, costs: TourCosts, upper: float, tol: float, limit: int | None = None
) -> float | None:
    """Add to the LP every outside edge that a route shorter than ``upper - tol`` can use
    (reduced cost below the gap); return the bound on every route through an edge left out.
    None, and nothing added, when more than ``limit`` edges would enter.

    A tour through an outside edge ``e`` is at least ``bound + max(r_e, 0)``: the term of
    ``e`` in the bound moves from ``min(0, r_e)`` to ``r_e``.
    """
    c = full_costs(costs)
    r_out = outside_reduced_costs(c, root.lp, root.y)
    slack = upper - tol - root.bound
    add = np.nonzero(r_out < slack)
    if limit is not None and len(add[0]) > limit:
        return None
    if len(add[0]):
        root.lp.add_columns(add[0], add[1], c[add])
        r_out[add] = math.inf
    left = r_out[np.isfinite(r_out)]
    if not len(left):
        return math.inf
    low = float(np.maximum(left.min(), 0.0))
    ex = root.bound + low
    return ex - 4.0 * UNIT_ROUNDOFF * (abs(root.bound) + low + abs(ex))
