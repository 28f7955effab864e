"""Setting the frontier method up: the exact-count probe, the guide's pilot, the symmetry race.

:func:`setup_frontier` runs what happens once per estimate before the batches:

1. one run with the batches' budget that stops as soon as a step would have to thin; if it
   never does, that run *is* the exact count (on the routes from vertex 0 too, when symmetry
   proves those are ``1/n`` of them, :mod:`.transitivity`);
2. otherwise the guide's pilot (:mod:`.guide`);
3. on a graph shown vertex-transitive, a second pilot for the routes from vertex 0 to a drawn
   last vertex (:func:`.transitivity.draw_end`), and a race of :data:`RACE_BATCHES` batches
   of each way on their own seeds: free ends are kept only if their log estimates spread
   clearly less (:data:`RACE_MARGIN`). Neither way wins everywhere
   (``bench/study_frontier_symmetry.py``): fixing the ends narrows the 120-cell's batch spread
   and widens the dodecahedron's at a budget of 30 states. The race's batches are not reused,
   so the choice does not bias the estimate.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, replace

import numpy as np

from routesearch.search.estimate.frontier.guide import fit_guide
from routesearch.search.estimate.frontier.plan import FrontierPlan, frontier_plan
from routesearch.search.estimate.frontier.run import run_frontier
from routesearch.search.estimate.frontier.transitivity import (
    StartReduction,
    draw_end,
    end_candidates,
    reduce_free_start,
)
from routesearch.search.estimate.result import BatchResult
from routesearch.search.estimate.target import HamiltonTarget

__all__ = [
    "RACE_BATCHES",
    "RACE_MARGIN",
    "SYMMETRY_SHARE",
    "FrontierSetup",
    "SetupRequest",
    "run_frontier_batch",
    "setup_frontier",
]

#: Batches of each way the symmetry race runs.
RACE_BATCHES = 10
#: Free ends are kept only if their log estimates spread less than this share of the fixed
#: ends' spread: where fixing the ends helps, it lightens a heavy right tail that a short race
#: sees too little of (120-cell, pilot seeds 11..14, 40 runs each: log10 sd 0.24 .. 0.41 with
#: the ends fixed, 0.37 .. 0.43 free, and free ends' means 0.1 .. 0.3 lower), and where it
#: hurts it hurts by far more than this margin (the dodecahedron at 30 states: 0.61 against
#: 0.026 relative variance).
RACE_MARGIN = 0.75
#: Largest share of the time left (and of the batches asked for) the second pilot and the
#: race may take; they are not tried when a guess of their cost does not fit.
SYMMETRY_SHARE = 0.6
#: Child key of the start-fixed pilot's seed.
START_PILOT = 1


@dataclass(frozen=True)
class SetupRequest:
    """What the set-up may spend, and on which seeds.

    Attributes
    ----------
    budget, pilot_budget : int
        States kept per step by the batches and by the pilot runs.
    pilot_seed, race_seed : numpy.random.SeedSequence
        The pilots' and the race's own randomness (independent of the batches').
    deadline : float, optional
        ``time.time()`` by which the pilots must be done.
    ends_at : float, optional
        ``time.time()`` when the whole estimate must end.
    batches : int, optional
        Batches asked for, if a number was.
    use_symmetry : bool
        Try fixing the ends on a graph shown vertex-transitive.

    ``ends_at`` and ``batches`` bound the symmetry race to :data:`SYMMETRY_SHARE` of what is
    left, so that it never takes the batches' time.
    """

    budget: int
    pilot_budget: int
    pilot_seed: np.random.SeedSequence
    race_seed: np.random.SeedSequence
    deadline: float | None = None
    ends_at: float | None = None
    batches: int | None = None
    use_symmetry: bool = True


@dataclass(frozen=True)
class FrontierSetup:
    """What the batches of the frontier method run, decided once.

    Attributes
    ----------
    target, plan, guide
        The counting target, its frontier plan and fitted guide (None for an exact count).
    factor : int
        Routes of the request per route counted (``n`` with the start fixed by symmetry).
    end_candidates : ndarray or None
        Last vertices each batch draws from (:func:`.transitivity.draw_end`), or None.
    exact : BatchResult or None
        The run that is the exact count, when nothing had to be thinned.
    symmetry : str
        How symmetry was used, or why not, in words ("" when the graph was not shown
        vertex-transitive); ``factor > 1`` says whether it was used.
    """

    target: HamiltonTarget
    plan: FrontierPlan
    guide: list | None
    factor: int = 1
    end_candidates: np.ndarray | None = None
    exact: BatchResult | None = None
    symmetry: str = ""


def run_frontier_batch(
    target: HamiltonTarget,
    plan: FrontierPlan,
    budget: int,
    rng: np.random.Generator,
    *,
    guide=None,
    end_candidates: np.ndarray | None = None,
    deadline: float | None = None,
) -> BatchResult | None:
    """One frontier batch: to a last vertex drawn from ``end_candidates`` if given."""
    if end_candidates is None:
        return run_frontier(target, plan, budget, rng, guide=guide, deadline=deadline)
    if end_candidates.size == 0:  # parity leaves no last vertex: no route at all
        return BatchResult(-math.inf, 0.0, 0.0, 0, 0, 0)
    drawn, log_weight = draw_end(plan, end_candidates, rng)
    res = run_frontier(target, drawn, budget, rng, guide=guide, deadline=deadline)
    if res is None:
        return None
    return replace(res, log_estimate=res.log_estimate + log_weight, exact_count=None)


def _spread(logs: list[float]) -> float:
    """Standard deviation of the log estimates (infinite if a batch found nothing)."""
    a = np.array(logs)
    return float(a.std(ddof=1)) if np.all(np.isfinite(a)) else math.inf


def _race(ways, budget, race_ss, deadline) -> list[float] | None:
    """Spread of each way's log estimates over :data:`RACE_BATCHES` batches; None if the
    projected end of the race (measured after each pair of batches) passes ``deadline``."""
    logs: list[list[float]] = [[] for _ in ways]
    t0 = time.time()
    for b in range(RACE_BATCHES):
        for k, (target, plan, guide, ends) in enumerate(ways):
            key = (*race_ss.spawn_key, k, b)
            rng = np.random.default_rng(np.random.SeedSequence(race_ss.entropy, spawn_key=key))
            res = run_frontier_batch(
                target, plan, budget, rng, guide=guide, end_candidates=ends, deadline=deadline
            )
            if res is None:
                return None
            logs[k].append(res.log_estimate)
        pair = (time.time() - t0) / (b + 1)
        if deadline is not None and time.time() + pair * (RACE_BATCHES - b - 1) > deadline:
            return None
    return [_spread(x) for x in logs]


def _log10_spread(x: float) -> str:
    return f"{x / math.log(10):.3g}" if math.isfinite(x) else "infinite (a batch found no route)"


def _seed(ss: np.random.SeedSequence, *key: int) -> np.random.SeedSequence:
    """A fresh copy (or child) of ``ss``: spawning from it leaves the caller's untouched."""
    return np.random.SeedSequence(ss.entropy, spawn_key=(*ss.spawn_key, *key))


def _symmetry_deadline(t_pilot: float, req: SetupRequest) -> tuple[float | None, str]:
    """When the second pilot and the race must be done by, or why they are not tried.

    They may take :data:`SYMMETRY_SHARE` of the time left (a batch guessed from the pilot:
    half of it per round, scaled by the budget) and of the batches asked for.
    """
    if req.batches is not None and SYMMETRY_SHARE * req.batches < 2 * RACE_BATCHES:
        return None, (
            f"vertex-transitive, but {req.batches} batches are too few to race "
            f"{RACE_BATCHES} of each way first (ask for more samples or a time limit)"
        )
    end = req.deadline
    if req.ends_at is not None:
        end = time.time() + SYMMETRY_SHARE * max(req.ends_at - time.time(), 0.0)
        end = end if req.deadline is None else min(end, req.deadline)
    batch = 0.5 * t_pilot * max(1.0, req.budget / req.pilot_budget)
    if end is not None and time.time() + t_pilot + 2 * batch > end:
        return None, "vertex-transitive, but the time limit leaves no room to race it"
    return end, ""


def _probe(target: HamiltonTarget, plan: FrontierPlan, budget: int) -> BatchResult | None:
    """The exact count if ``budget`` states per step never have to be thinned, else None."""
    return run_frontier(target, plan, budget, np.random.default_rng(0), exact_only=True)


def setup_frontier(
    target: HamiltonTarget, plan: FrontierPlan, req: SetupRequest
) -> FrontierSetup | None:
    """Probe, pilot and (on a vertex-transitive graph) race; None if ``req.deadline`` came
    first.

    Examples
    --------
    >>> from routesearch.search.estimate.target import hamilton_target
    >>> k5 = np.ones((5, 5), dtype=bool) & ~np.eye(5, dtype=bool)
    >>> t = hamilton_target(k5)
    >>> seeds = np.random.SeedSequence(1), np.random.SeedSequence(2)
    >>> s = setup_frontier(t, frontier_plan(t), SetupRequest(100, 50, *seeds))
    >>> s.exact.exact_count, s.factor  # nothing to thin: the probe is the exact count
    (120, 1)
    """
    probe = _probe(target, plan, req.budget)
    if probe is not None:
        return FrontierSetup(target, plan, None, exact=probe)
    reduced = reduce_free_start(target, deadline=req.deadline) if req.use_symmetry else None
    if reduced is not None:
        start_plan = frontier_plan(reduced.target)
        probe = _probe(reduced.target, start_plan, req.budget)
        if probe is not None:  # the routes from vertex 0 are few enough to count exactly
            return FrontierSetup(
                reduced.target, start_plan, None, reduced.factor, exact=probe,
                symmetry=reduced.text(),
            )  # fmt: skip
    t_pilot = time.time()
    # the free-ends pilot draws from pilot_seed exactly as without symmetry (use_symmetry=False
    # gives the estimates of the method without it); the start-fixed one from a child
    guide = fit_guide(
        target, plan, _seed(req.pilot_seed), budget=req.pilot_budget, deadline=req.deadline
    )
    if guide is None:
        return None
    free = FrontierSetup(target, plan, guide)
    if reduced is None:
        return free
    return _symmetric(free, reduced, start_plan, time.time() - t_pilot, req)


def _symmetric(
    free: FrontierSetup,
    reduced: StartReduction,
    start_plan: FrontierPlan,
    t_pilot: float,
    req: SetupRequest,
) -> FrontierSetup:
    """The second pilot and the race on a vertex-transitive graph: free ends, or both fixed."""
    end, why = _symmetry_deadline(t_pilot, req)
    if why:
        return replace(free, symmetry=why)
    start_guide = fit_guide(
        reduced.target, start_plan, _seed(req.pilot_seed, START_PILOT),
        budget=req.pilot_budget, deadline=end,
    )  # fmt: skip
    if start_guide is None:
        return replace(free, symmetry="vertex-transitive, but no time was left to try it")
    ends = end_candidates(reduced.target)
    ways = [
        (free.target, free.plan, free.guide, None),
        (reduced.target, start_plan, start_guide, ends),
    ]
    spreads = _race(ways, req.budget, req.race_seed, end)
    if spreads is None:
        return replace(free, symmetry="vertex-transitive, but no time was left to race it")
    race = (
        f"a race of {RACE_BATCHES} batches each gave a log10 spread of "
        f"{_log10_spread(spreads[1])} with both ends fixed against "
        f"{_log10_spread(spreads[0])} with free ends, kept only below {RACE_MARGIN:g} "
        "times the other"
    )
    if spreads[0] < RACE_MARGIN * spreads[1]:
        return replace(free, symmetry=f"vertex-transitive, but free ends kept: {race}")
    text = (
        f"{reduced.text()}; each batch counts the routes from it to a last vertex drawn "
        f"uniformly from {ends.size} possible ones, times {ends.size} ({race})"
    )
    return FrontierSetup(
        reduced.target, start_plan, start_guide, reduced.factor, ends, symmetry=text
    )
