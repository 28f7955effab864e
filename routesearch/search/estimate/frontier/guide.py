r"""A guide for the frontier estimator: a fitted guess of each state's number of completions.

:func:`.kernel.thin` keeps a state with probability ``min(1, w g / c)``; the estimate is
unbiased for any guide ``g > 0``, and its spread is smallest when ``g`` is proportional to the
state's number of completions. Here ``log g`` is linear in one-hot features of the state: for
every frontier slot its category (degree 0; degree 1 with the fragment's other end on the
frontier; degree 1 with that end already a route end; degree 2), and the number of route ends
fixed. All states of one step share the same frontier vertices, so a slot's coefficient is
that vertex's: how much a free vertex there, or an open fragment end, is worth for the rest.

The coefficients are fitted backwards over the steps on *pilot* runs (their own seeds, so the
batches stay independent of the fit), as fitted dynamic programming: the guide after the last
step is 1; for each state kept at step ``i``, ``y = log Σ g_{i+1}(child)`` over the states its
transitions at step ``i + 1`` produce (finished routes count 1); the coefficients at step ``i``
are the ridge least-squares fit of ``y`` on the features. Round ``r`` of the pilot thins with
round ``r - 1``'s fit.
"""

from __future__ import annotations

import time

import numpy as np
from numba import njit
from threadpoolctl import threadpool_limits

from routesearch.search.estimate.frontier.kernel import (
    CATEGORIES,
    DEG0,
    INNER,
    OUT,
    UNUSED,
    log_guide,
)
from routesearch.search.estimate.frontier.plan import PAIR_BUCKETS, FrontierPlan
from routesearch.search.estimate.frontier.run import run_frontier
from routesearch.search.estimate.target import HamiltonTarget

__all__ = ["PILOT_BUDGET", "features", "fit_guide"]

#: States kept per step by each pilot run.
PILOT_BUDGET = 2000


def features(codes: np.ndarray, ends: np.ndarray, buckets: np.ndarray) -> np.ndarray:
    """Features of states: ``slots * CATEGORIES`` one-hot slot categories, 3 end counts, then
    per distance bucket the number of fragments with both ends on the frontier that far apart.

    Examples
    --------
    >>> codes = np.array([[DEG0, -1], [1, 0]], dtype=np.int16)  # a free vertex; a fragment
    >>> buckets = np.zeros((2, 2), dtype=np.int64)  # the two slots are adjacent
    >>> x = features(codes, np.array([0, 1], dtype=np.int8), buckets).astype(int)
    >>> x[:, :11].tolist(), x[:, 11].tolist()
    ([[1, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0], [0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0]], [0, 1])
    """
    return _features(codes, ends.astype(np.int64), buckets.astype(np.int64))


@njit(cache=True)
def _features(codes, ends, buckets):
    n, width = codes.shape
    base = width * CATEGORIES + 3
    x = np.zeros((n, base + PAIR_BUCKETS))
    for i in range(n):
        x[i, width * CATEGORIES + ends[i]] = 1.0
        for j in range(width):
            c = codes[i, j]
            if c == UNUSED:
                continue
            cat = 0 if c == DEG0 else (3 if c == INNER else (2 if c == OUT else 1))
            x[i, j * CATEGORIES + cat] = 1.0
            if c > j:  # each fragment with both ends on the frontier once
                x[i, base + buckets[j, c]] += 1.0
    return x


def _fit(record: list, plan: FrontierPlan, ridge: float) -> list:
    n, width = plan.order.size, plan.slots
    zero = (np.zeros((width, CATEGORIES)), np.zeros(3), np.zeros(PAIR_BUCKETS))
    guide = [zero] * n
    base = width * CATEGORIES + 3
    occupant = plan.occupant
    for i in range(min(len(record), n) - 2, -1, -1):
        kept_codes, kept_ends, buckets = record[i][0], record[i][1], record[i][7]
        parent, where, states, ends, done_by, next_buckets = record[i + 1][2:8]
        lg = log_guide(states, ends, *guide[i + 1], next_buckets) if len(states) else np.zeros(0)
        top = float(lg.max()) if lg.size else 0.0
        total = np.zeros(len(kept_codes))
        if where.size:
            np.add.at(total, parent, np.exp(lg[where] - top))
        total += done_by * np.exp(-top)
        ok = total > 0
        if ok.sum() < 5:
            guide[i] = guide[i + 1]
            continue
        y = np.log(total[ok]) + top
        x = features(kept_codes[ok], kept_ends[ok], buckets)
        # shrink towards the next step's coefficients (a slot's, if it holds the same vertex
        # then), not towards 0: shrinking to 0 at every step would make an effect decay
        # geometrically over the steps, so that the guide forgets what the far future costs
        table, by_ends, by_pair = guide[i + 1]
        same = occupant[i] == occupant[i + 1]
        prior = np.concatenate([(table * same[:, None]).ravel(), by_ends, by_pair])
        # only the columns that vary take part (free slots and unseen categories keep the
        # prior): the system is then a third of the size on the 120-cell
        mx, my = x.mean(axis=0), y.mean()
        active = np.flatnonzero(x.std(axis=0) > 0)
        xc = x[:, active] - mx[active]
        lam = ridge * len(y)
        beta = prior.copy()
        beta[active] = np.linalg.solve(
            xc.T @ xc + lam * np.eye(active.size), xc.T @ (y - my) + lam * prior[active]
        )
        guide[i] = (
            beta[: width * CATEGORIES].reshape(width, CATEGORIES),
            beta[width * CATEGORIES : base],
            beta[base:],
        )
    return guide


def fit_guide(
    target: HamiltonTarget,
    plan: FrontierPlan,
    seed_sequence: np.random.SeedSequence,
    *,
    budget: int = PILOT_BUDGET,
    rounds: int = 2,
    ridge: float = 1e-3,
    deadline: float | None = None,
) -> list | None:
    """Fit the guide on ``rounds`` pilot runs; None if ``deadline`` passed first.

    Examples
    --------
    >>> from routesearch.search.estimate.frontier.plan import frontier_plan
    >>> from routesearch.search.estimate.target import hamilton_target
    >>> t = hamilton_target(np.ones((6, 6), dtype=bool) & ~np.eye(6, dtype=bool), start=2)
    >>> len(fit_guide(t, frontier_plan(t), np.random.SeedSequence(0), budget=3))  # one per step
    6
    """
    guide = None
    for ss in seed_sequence.spawn(rounds):
        record: list = []
        res = run_frontier(
            target, plan, budget, np.random.default_rng(ss), guide=guide, recorder=record,
            deadline=deadline,
        )  # fmt: skip
        if res is None:
            return None
        # small dense solves: OpenBLAS's spinning threads only slow them on shared cores
        with threadpool_limits(1, user_api="blas"):
            guide = _fit(record, plan, ridge)
    if deadline is not None and time.time() >= deadline:
        return None
    return guide
