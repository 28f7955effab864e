"""Exactness of an integer-scaled CP-SAT optimum in real arithmetic.

CP-SAT optimises integer costs ``round(scale * a_ij)`` (``scale``: :data:`.cpsat.SCALE`).
Rounding can reorder routes whose real lengths differ by less than ``k / scale``, so an integer
optimum is called optimal only after one of three checks in real arithmetic
(:func:`inside_bound`): over every combination of level counts (each level bounded by its real
minimum distance and its largest integer cost); else by listing every route inside the
rounding window; else by solving again with integer costs fine enough that rounding moves a
route by less than ``LENGTH_TOL``.

Examples
--------
>>> _compositions(2, 2).tolist()
[[0, 2], [1, 1], [2, 0]]
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from math import comb

import numpy as np

from routesearch.core.metrics import LENGTH_TOL
from routesearch.search.solve.bounds import route_length
from routesearch.search.solve.cpsat import solve_subgraph, window_routes

__all__ = ["MAX_COUNT_VECTORS", "InsideBound", "inside_bound"]

#: At most this many combinations of level counts are compared in the exactness check.
MAX_COUNT_VECTORS = 100_000


def _compositions(total: int, parts: int) -> np.ndarray:
    """All vectors of ``parts`` non-negative integers summing to ``total``, shape (m, parts)."""
    cur = np.zeros((1, 0), dtype=np.int64)
    rem = np.array([total], dtype=np.int64)
    for _ in range(parts - 1):
        reps = rem + 1  # the next count takes each value 0..rem
        idx = np.repeat(np.arange(len(cur)), reps)
        offs = np.arange(int(reps.sum())) - np.repeat(np.cumsum(reps) - reps, reps)
        cur = np.hstack([cur[idx], offs[:, None]])
        rem = rem[idx] - offs
    return np.hstack([cur, rem[:, None]])


@dataclass
class InsideBound:
    """A proved lower bound on the routes of a subgraph, and whether it settles the subgraph."""

    value: float  # proved lower bound on every route of the subgraph (real radians)
    exact: bool  # value is within LENGTH_TOL of the subgraph's real optimum (route known)
    order: list[int] | None = None  # a route found by the exactness check (maybe shorter)


def inside_bound(
    sub, allowed, cost, level, lv, k, s, e, closed, a, seed, workers, deadline, where, *, scale
):
    """Real lower bound on the routes of the subgraph ``allowed`` and whether it is exact.

    ``cost`` holds each pair's ``round(scale * a_ij)``; the rounding error is measured against
    the real distances of the subgraph, never against a level's representative value.
    """
    # Every route costs at least the proved integer bound; round up (costs are integers).
    c_lb = int(math.ceil(sub.bound - 1e-6)) if sub.bound is not None else 0
    err = float(np.max(np.abs(cost[allowed] - scale * a[allowed])))  # <= 0.5 per step
    rounding_lb = (c_lb - k * err) / scale
    sub_len = route_length(sub.order, a, closed)
    scaled = (
        f"CP-SAT {sub.status} on the {where}, with integer costs round({scale}·angle): "
        f"objective {sub.objective}, bound {c_lb}"
    )
    if sub.status != "OPTIMAL":
        return InsideBound(rounding_lb, False), (
            f"{scaled}; stopped before its optimum, so only the rounded bound "
            f"(bound - k·{err:.3f})/S = {rounding_lb:.9f} holds"
        )
    best_lb = rounding_lb
    failed: list[str] = []
    nvec = comb(k + len(lv) - 1, len(lv) - 1)
    if nvec <= MAX_COUNT_VECTORS:
        # A route with c_l steps at level l costs at most sum c_l·(max cost at l) and is at
        # least sum c_l·(min angle at l) long; every route of the subgraph costs >= c_lb.
        vmin = np.array([a[allowed & (level == x)].min() for x in lv])
        cmax = np.array([cost[allowed & (level == x)].max() for x in lv])
        counts = _compositions(k, len(lv))
        ok = counts @ cmax >= c_lb
        m = float((counts[ok] @ vmin).min()) if ok.any() else math.inf
        if m >= sub_len - LENGTH_TOL:
            return InsideBound(m, True), (
                f"{scaled} (== objective); exact in real lengths: of the {nvec} combinations "
                f"of level counts, those whose integer cost can reach {c_lb} are all at least "
                f"{m:.9f} long (within {LENGTH_TOL:g} rad of the route found)"
            )
        best_lb = max(best_lb, m)
        failed.append(f"the level counts bound only to {m:.9f}")
    else:
        failed.append(f"{nvec} combinations of level counts are too many to compare")
    # Enumerate every route whose integer cost could hide a shorter real length (exact), with
    # a small share of the time: it is quick when the window holds few routes.
    cap = int(math.floor(scale * sub_len + k * err + 1e-6))
    remaining = deadline - time.perf_counter()
    orders = None
    if remaining > 0:
        orders = window_routes(
            allowed, cost, s, e, closed, cap, time_limit=min(0.25 * remaining, 5.0), seed=seed
        )
    if orders:
        lens = [route_length(o, a, closed) for o in orders]
        i = int(np.argmin(lens))
        return InsideBound(lens[i], True, orders[i]), (
            f"{scaled} (== objective); exact in real lengths: the {len(orders)} route(s) of "
            f"integer cost <= {cap} (which include every route shorter than {sub_len:.9f}) "
            f"were enumerated and compared in real arithmetic, the shortest being {lens[i]:.9f}"
        )
    failed.append(
        f"the rounding window (integer cost <= {cap}) held too many routes to list in time"
    )
    # Solve again with integer costs so fine that rounding moves a route's length by less than
    # the tolerance at which route lengths are compared.
    fine_scale = int(math.ceil(4 * k / LENGTH_TOL))
    # Every route has exactly k steps, so costs may be offset by the subgraph's shortest step:
    # small integers keep CP-SAT's LP relaxation precise (huge ones differing in their last
    # digits do not), and the offset adds back exactly as k · base.
    base = float(a[allowed].min())
    shifted = (a - base) * fine_scale
    fine = np.where(allowed, np.round(shifted), 0).astype(np.int64)
    remaining = deadline - time.perf_counter()
    if remaining > 0:
        sub_f = solve_subgraph(
            allowed,
            fine,
            s,
            e,
            closed,
            hint=sub.order,
            time_limit=remaining,
            seed=seed,
            workers=workers,
        )
        if sub_f.bound is not None:
            err_f = float(np.max(np.abs(fine[allowed] - shifted[allowed])))
            lb_f = (math.ceil(sub_f.bound - 1e-6) - k * err_f) / fine_scale + k * base
            len_f = route_length(sub_f.order, a, closed)
            best_lb = max(best_lb, lb_f)
            if sub_f.status == "OPTIMAL" and len_f <= lb_f + LENGTH_TOL:
                return InsideBound(lb_f, True, sub_f.order), (
                    f"re-solved on the {where} with integer costs "
                    f"round({fine_scale}·(angle - {base:.12f})), fine enough for "
                    f"{LENGTH_TOL:g} rad: CP-SAT OPTIMAL (objective {sub_f.objective} == "
                    f"bound), so every route there has length >= (bound - k·{err_f:.2f})/S + "
                    f"k·{base:.12f} = {lb_f:.12f}, within {len_f - lb_f:.1e} rad of the route "
                    "found"
                )
            return InsideBound(best_lb, False, sub_f.order), (
                f"{scaled}; " + "; ".join(failed) + "; a re-solve with integer costs "
                f"round({fine_scale}·(angle - {base:.12f})) ended {sub_f.status} with a gap: "
                f"proved bound {best_lb:.12f}"
            )
        failed.append("a re-solve with finer integer costs found no route in the time left")
    else:
        failed.append("no time was left for a re-solve with finer integer costs")
    return InsideBound(best_lb, False), (
        f"{scaled}; no exact argument held: " + "; ".join(failed) + f"; proved bound {best_lb:.9f}"
    )
