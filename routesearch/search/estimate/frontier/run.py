"""One run of the frontier method: the steps of :mod:`.kernel` over the plan's vertex order.

At step ``i`` the vertex ``order[i]`` enters its slot, the edges to its processed neighbours
are decided (:func:`.kernel.edge_pass`), the vertices whose edges are all decided leave
(:func:`.kernel.depart_pass`), states that cannot become a route are dropped
(:func:`.kernel.prune`), equal states are merged, and the set is thinned to the budget
(:func:`.kernel.thin`, guided by :mod:`.guide`).
"""

from __future__ import annotations

import math
import time

import numpy as np

from routesearch.search.estimate.frontier.kernel import (
    DEG0,
    UNUSED,
    defensive,
    depart_pass,
    edge_pass,
    log_guide,
    merge,
    prune,
    state_hash,
    thin,
)
from routesearch.search.estimate.frontier.plan import FrontierPlan, PairDistances
from routesearch.search.estimate.result import BatchResult
from routesearch.search.estimate.target import HamiltonTarget

__all__ = ["INTEGER_WEIGHTS", "run_frontier"]

#: Weights stay unscaled integers (so that an unthinned run is an exact count) below this.
INTEGER_WEIGHTS = 2.0**52


class _NeedsThinning(Exception):  # noqa: N818 - a signal inside this module, never raised out
    """A step has more states than the budget (``exact_only`` runs stop there)."""


class _Run:
    """The states of one run and what it has counted so far."""

    def __init__(self, plan: FrontierPlan, budget: int, rng, guide, recorder, exact_only):
        self.plan, self.budget, self.rng = plan, budget, rng
        self.guide, self.recorder, self.exact_only = guide, recorder, exact_only
        self.codes = np.full((1, plan.slots), UNUSED, dtype=np.int16)
        self.ends = np.zeros(1, dtype=np.int8)
        self.w = np.ones(1)
        self.log_scale, self.log_done, self.done_total = 0.0, -math.inf, 0.0
        self.min_ess, self.thinned, self.stages = 1.0, 0, 0
        self.required_later = int(plan.required.sum())
        self.slot_vertex = np.full(plan.slots, -1, dtype=np.int64)
        self.pairs = PairDistances(plan) if recorder is not None or guide is not None else None

    def step(self, i: int) -> bool:
        """Step ``i``; False when no state is left (no route can be completed)."""
        self.stages = i + 1
        self._enter(i)
        self._count(self._decide(i))
        if len(self.w):
            self._prune(i)
        if len(self.w) == 0:
            self._record_empty()
            return False
        h = state_hash(self.codes, self.ends)
        self.codes, self.ends, self.w, where = merge(
            self.codes, self.ends, self.w, h, np.argsort(h, kind="stable")
        )
        if self.exact_only and len(self.w) > self.budget:
            raise _NeedsThinning
        self._thin(i, where)
        return True

    def _enter(self, i: int) -> None:
        v = self.plan.order[i]
        s = self.plan.slot[v]
        self.codes[:, s] = DEG0
        self.slot_vertex[s] = v
        self.required_later -= int(self.plan.required[v])
        if self.pairs is not None:
            self.pairs.enter(i)
        self.src = np.arange(len(self.w))
        self.done_by = np.zeros(len(self.w), dtype=np.int64)

    def _decide(self, i: int) -> float:
        """Decide the new vertex's edges, then let the finished vertices leave; routes done."""
        plan, required = self.plan, self.plan.required
        v = plan.order[i]
        s, final = plan.slot[v], i == plan.order.size - 1
        done = 0.0
        for a in plan.back[i]:
            u = self.slot_vertex[a]
            states = (self.codes, self.ends, self.w, self.src)
            self.codes, self.ends, self.w, self.src, d = edge_pass(
                states, a, s, required[u], required[v], final, self.done_by
            )
            done += d
        for x in plan.leaving[i]:
            states = (self.codes, self.ends, self.w, self.src)
            keep, d = depart_pass(states, plan.slot[x], required[x], final, self.done_by)
            done += d
            self._keep(keep)
            self.slot_vertex[plan.slot[x]] = -1
        return done

    def _keep(self, keep: np.ndarray) -> None:
        self.codes, self.ends, self.w, self.src = (
            self.codes[keep], self.ends[keep], self.w[keep], self.src[keep]
        )  # fmt: skip

    def _count(self, done: float) -> None:
        if done > 0:
            self.log_done = float(np.logaddexp(self.log_done, math.log(done) + self.log_scale))
            self.done_total += done

    def _prune(self, i: int) -> None:
        req_slots = np.zeros(self.plan.slots, dtype=np.bool_)
        live = self.slot_vertex >= 0
        req_slots[live] = self.plan.required[self.slot_vertex[live]]
        self._keep(prune(self.codes, self.ends, self.plan.remaining[i], req_slots,
                         self.required_later))  # fmt: skip

    def _record_empty(self) -> None:
        if self.recorder is not None:
            empty = np.zeros((0, self.plan.slots), dtype=np.int16)
            none = np.zeros(0, dtype=np.int64)
            self.recorder.append(
                (empty, none.astype(np.int8), self.src, none, empty, none, self.done_by, None)
            )

    def _thin(self, i: int, where: np.ndarray) -> None:
        states = len(self.w)
        over = states > self.budget
        buckets = None
        if self.recorder is not None or (self.guide is not None and over):
            buckets = self.pairs.buckets()  # type: ignore[union-attr]
        g = None
        if self.guide is not None and over:
            table, by_ends, by_pair = self.guide[i]
            lg = log_guide(self.codes, self.ends, table, by_ends, by_pair, buckets)
            g = defensive(np.exp(np.maximum(lg - lg.max(), -700.0)), self.w)
        idx, self.w = thin(self.w, self.budget, self.rng, g)
        if self.recorder is not None:
            self.recorder.append(
                (self.codes[idx], self.ends[idx], self.src, where, self.codes, self.ends,
                 self.done_by, buckets)
            )  # fmt: skip
        self.codes, self.ends = self.codes[idx], self.ends[idx]
        if over:
            self.thinned += 1
            v_ = self.w if g is None else self.w * g[idx]
            self.min_ess = min(self.min_ess, float(v_.sum() ** 2 / (v_ @ v_)) / self.budget)
        top = float(self.w.max())
        if self.thinned or top > INTEGER_WEIGHTS:  # else keep integer weights: an exact count
            self.w = self.w / top
            self.log_scale += math.log(top)

    def result(self) -> BatchResult:
        factor = 2 if self.plan.free_ends else 1
        exact = self.thinned == 0 and self.log_scale == 0.0 and self.done_total < INTEGER_WEIGHTS
        log_done = self.log_done
        if log_done > -math.inf:
            log_done += math.log(factor)
        return BatchResult(
            log_done, self.min_ess, 1.0, self.thinned, int(log_done > -math.inf), self.stages,
            factor * round(self.done_total) if exact else None,
        )  # fmt: skip


def run_frontier(
    target: HamiltonTarget,
    plan: FrontierPlan,
    budget: int,
    rng: np.random.Generator,
    *,
    guide=None,
    recorder: list | None = None,
    deadline: float | None = None,
    exact_only: bool = False,
) -> BatchResult | None:
    """One unbiased estimate of the number of directed Hamiltonian paths of ``target``.

    Parameters
    ----------
    target : HamiltonTarget
    plan : FrontierPlan
        From :func:`.plan.frontier_plan`.
    budget : int
        States kept per step (in expectation) once there are more.
    rng : numpy.random.Generator
    guide : sequence of (table, by_ends, by_pair), optional
        Per step, the log-linear guide of :func:`.kernel.log_guide` (:mod:`.guide`).
    recorder : list, optional
        Receives per step ``(kept codes, kept ends, parent, where, states, ends, done_by,
        buckets)`` for fitting the guide.
    deadline : float, optional
        ``time.time()`` after which the run stops and returns None.
    exact_only : bool
        Return None as soon as a step would have to thin (a cheap test of whether the budget
        gives the exact count).

    Returns
    -------
    BatchResult or None
        ``min_ess_fraction``: the smallest ``(Σ w g)² / Σ (w g)²`` over the thinned steps,
        over the budget; ``resamplings``: steps thinned; ``completed``: 1 if a route was found.

    Examples
    --------
    >>> from routesearch.search.estimate.frontier.plan import frontier_plan
    >>> from routesearch.search.estimate.target import hamilton_target
    >>> k5 = np.ones((5, 5), dtype=bool) & ~np.eye(5, dtype=bool)
    >>> t = hamilton_target(k5)
    >>> r = run_frontier(t, frontier_plan(t), 100, np.random.default_rng(0))
    >>> round(r.estimate)  # 5! directed paths, exact: 100 states are never thinned here
    120
    """
    if budget < 1:
        raise ValueError(f"budget must be at least 1 state, got {budget}")
    if not target.connected:
        return BatchResult(-math.inf, 0.0, 0.0, 0, 0, 0)
    if target.n == 1:
        return BatchResult(0.0, 1.0, 1.0, 0, 1, 1, 1)
    run = _Run(plan, budget, rng, guide, recorder, exact_only)
    for i in range(target.n):
        if deadline is not None and time.time() >= deadline:
            return None
        try:
            if not run.step(i):
                break
        except _NeedsThinning:
            return None
    return run.result()
