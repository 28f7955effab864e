"""The cutting-plane loop of one LP: separate, add the cuts, solve again, keep the best bound.

Separators, cheapest first, each only when the ones before found nothing: the cuts of the
pool that ``x`` violates (rows :meth:`.lp.SubtourLP.purge` took out of the LP); the connected
components of the support graph (each a violated subtour constraint); blossoms with handles
from the fractional components (:func:`.blossoms.fast_blossoms`); at the root only, subtour
constraints from minimum cuts (Gusfield's maximum flows, :func:`subtour_cuts`), then the exact
odd-cut blossom separation (:func:`.blossoms.exact_blossoms`, its :data:`EXACT_CUTS` most
violated cuts) and, in the same round, combs with node-set teeth from the graph shrunk on the
tight subtour sets (:func:`.combs.find_combs`, as many), both within :data:`EXACT_SHARE` of the
time left. The loop stops when no cut is
found, when the LP value has risen by less than :data:`TAIL` (relative) over the last
:data:`TAIL_ROUNDS` rounds (tailing off), or at the deadline.

The bound is computed from the last LP's duals and, when HiGHS stopped that LP by the time
limit, from the last LP solved to optimality as well (its multipliers, with zeros on the rows
added since, are still multipliers of the current LP), and the better one kept: an LP stopped
mid-way gives a valid but weak bound.
"""

from __future__ import annotations

import math
import time

import numpy as np

from routesearch.search.solve.exact.blossoms import exact_blossoms, fast_blossoms, row_violation
from routesearch.search.solve.exact.combs import find_combs
from routesearch.search.solve.exact.components import components

__all__ = [
    "EXACT_CUTS",
    "EXACT_SHARE",
    "MAX_ROUNDS",
    "NODE_TAIL_ROUNDS",
    "ROOT_ROUNDS",
    "TAIL",
    "TAIL_ROUNDS",
    "node_lp",
    "subtour_cuts",
]

#: Most separation rounds of a branch-and-bound node's LP (the root: :data:`ROOT_ROUNDS`).
MAX_ROUNDS = 30
#: Most separation rounds of the root LP (each pricing round's).
ROOT_ROUNDS = 30
#: Tailing off: stop when the LP value rose by less than this share over the last rounds...
TAIL = 1e-6
#: ... counted over this many rounds at the root (degenerate LPs of sets with many equal
#: distances stay flat for several rounds of new cuts before they rise), and at other nodes.
TAIL_ROUNDS = 8
NODE_TAIL_ROUNDS = 4
#: Share of the time left that the exact blossom separation may take at the root.
EXACT_SHARE = 0.2
#: Most blossoms from one exact separation that enter the LP (the most violated).
EXACT_CUTS = 10


def subtour_cuts(n, ei, ej, x, *, min_cut: bool, eps=1e-6, deadline=math.inf) -> list[np.ndarray]:
    """Node sets whose subtour constraint ``x`` violates by more than ``eps``.

    Connected components of the support graph first; if it is connected and ``min_cut``, the
    minimum cut between node 0 and every other node (Gusfield's n - 1 maximum flows, in
    scipy's C code on capacities scaled to integers); every cut found is checked against ``x``
    itself, and any node set gives a valid constraint, so the scaling costs nothing in rigour.
    """
    from scipy.sparse import csr_matrix
    from scipy.sparse.csgraph import breadth_first_order, maximum_flow

    sup = x > 1e-9
    a, b, w = ei[sup], ej[sup], x[sup]
    k, label = components(n, a, b)
    if k > 1:
        return [label == c for c in range(k)]
    if not min_cut:
        return []
    # Shrink the edges at 1 (Padberg & Rinaldi): a cut through none of them is found on the
    # smaller graph; the cut sets are node sets all the same, checked against x below.
    one = w >= 1.0 - 1e-9
    ng, group = components(n, a[one], b[one])
    if ng <= 2:
        return (
            [group == 0] if ng == 2 and float(x[(group[ei] != group[ej])].sum()) < 2 - eps else []
        )
    ga, gb = group[a], group[b]
    cross = ga != gb
    ga, gb, w = ga[cross], gb[cross], w[cross]
    cap = np.floor(w * 1e6).astype(np.int32)
    graph = csr_matrix(
        (np.concatenate([cap, cap]), (np.concatenate([ga, gb]), np.concatenate([gb, ga]))),
        shape=(ng, ng),
    )
    graph.sum_duplicates()
    found, seen = [], set()
    sink_side_done = np.zeros(ng, dtype=bool)
    for t in range(1, ng):
        if sink_side_done[t]:
            continue
        if time.perf_counter() > deadline:
            break
        res = maximum_flow(graph, 0, t)
        if res.flow_value >= (2.0 - eps) * 1e6:
            continue
        resid = graph - res.flow
        resid.data = (resid.data > 0).astype(np.int8)
        resid.eliminate_zeros()
        gside = np.zeros(ng, dtype=bool)
        gside[breadth_first_order(resid, 0, directed=True, return_predecessors=False)] = True
        sink_side_done |= ~gside
        side = gside[group]
        cut = float(x[side[ei] != side[ej]].sum())
        key = side.tobytes()
        if cut < 2.0 - eps and key not in seen:
            seen.add(key)
            found.append(side)
    return found


def _round(lp, x, *, root: bool, deadline: float, exact_until: float) -> bool:
    """One round of separation on ``x``, cheapest separator first; whether a cut entered."""
    n, ei, ej = lp.n, lp.ei, lp.ej
    if lp.restore_violated(x):
        return True
    if any([lp.add_cut(s) for s in subtour_cuts(n, ei, ej, x, min_cut=False)]):
        return True
    if any([lp.add_blossom(h, t) for h, t in fast_blossoms(n, ei, ej, x)]):
        return True
    if not root:
        return False
    if any([lp.add_cut(s) for s in subtour_cuts(n, ei, ej, x, min_cut=True, deadline=deadline)]):
        return True
    if time.perf_counter() >= exact_until:
        return False
    found = exact_blossoms(n, ei, ej, x, deadline=exact_until)
    # the most violated few: the cut tree gives one candidate per tree edge, and the large
    # handles among them make dense rows that slow every later LP more than they lift it
    found.sort(key=lambda ht: -row_violation(ht[0], ht[1], ei, ej, x))
    added = any([lp.add_blossom(h, t) for h, t in found[:EXACT_CUTS]])
    if not lp.combs:
        return added
    # in the same round as the blossoms, not instead of them: on the orientation grids
    # (orix's 10-degree sample under 432) combs taking the blossoms' rounds left the root LP
    # lower (48.2855 against 48.2949), and after them they never came (clustered sets)
    combs_found = find_combs(
        n, ei, ej, x, lp.subtour_sets(), enough=EXACT_CUTS, deadline=exact_until
    )
    return any([lp.add_comb(h, t) for h, t in combs_found[:EXACT_CUTS]]) or added


def _padded(lp, y) -> np.ndarray:
    """Multipliers ``y`` of the rows so far, 0 on the rows added after them."""
    full = np.zeros(len(lp.defs))
    full[: len(y)] = y
    return full


def node_lp(lp, lower, upper, deadline, *, min_cut=True):
    """Solve a node's LP with cut rounds (``min_cut``: the root's, with every separator);
    returns ``(x, safe bound, reduced costs rounded down, duals)``.

    The bound is the best of the last LP's, its duals refined at the root
    (:meth:`.lp.SubtourLP.refined_duals`) and, when HiGHS stopped the last LP by the time
    limit, the last LP solved to optimality (its multipliers, 0 on the rows added since).
    """
    lp.set_bounds(lower, upper)
    x, y = lp.solve(deadline)
    kept = (x, y) if lp.optimal else None
    values = [lp.objective()]
    exact_until = time.perf_counter() + EXACT_SHARE * max(deadline - time.perf_counter(), 0.0)
    window = TAIL_ROUNDS if min_cut else NODE_TAIL_ROUNDS
    for _ in range(ROOT_ROUNDS if min_cut else MAX_ROUNDS):
        # the bounds below take time too (at the root 15-20 ms at 200 orientations): no round
        # starts once the time left is less than they took at their longest
        if time.perf_counter() + lp.finish_seconds > deadline or not lp.optimal:
            break
        if not _round(lp, x, root=min_cut, deadline=deadline, exact_until=exact_until):
            break
        x, y = lp.solve(deadline)
        if not lp.optimal:
            break
        kept = (x, y)
        values.append(lp.objective())
        if len(values) > window and values[-1] - values[-1 - window] < TAIL * max(
            abs(values[-1]), 1.0
        ):
            break
    best = None
    started = time.perf_counter()
    tried = [(x, y)] + ([kept] if kept is not None and kept[1] is not y else [])
    if min_cut and lp.optimal:  # the root's basis is current: its duals refined as well
        tried.append((x, lp.refined_duals(y)))
    for cx, cy in tried:
        full = _padded(lp, cy)
        bound, r_lo = lp.safe_bound(full, lower, upper, exact=min_cut)
        if best is None or bound > best[1]:
            best = (cx, bound, r_lo, full)
    lp.finish_seconds = max(lp.finish_seconds, time.perf_counter() - started)
    return best
