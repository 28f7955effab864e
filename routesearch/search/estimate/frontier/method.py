"""The frontier method as the estimator runs it: its set-up, its batches and its description."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from routesearch.search.estimate.batches import (
    PILOT_KEY,
    RACE_KEY,
    DoesNotFit,
    Method,
    Prepared,
    Request,
    batch_rng,
    batch_sizes,
)
from routesearch.search.estimate.frontier.guide import PILOT_BUDGET
from routesearch.search.estimate.frontier.plan import FrontierPlan, frontier_plan
from routesearch.search.estimate.frontier.run import run_frontier
from routesearch.search.estimate.frontier.setup import (
    SetupRequest,
    run_frontier_batch,
    setup_frontier,
)
from routesearch.search.estimate.result import BatchResult
from routesearch.search.estimate.target import HamiltonTarget

__all__ = [
    "DESCRIPTION",
    "FRONTIER",
    "FRONTIER_BUDGET",
    "MAX_FRONTIER_SLOTS",
    "PILOT_MIN",
    "FrontierBatches",
]

#: How the estimate is made, stated in every result.
DESCRIPTION = (
    "frontier dynamic programming over a greedy vertex order (partial routes merged into "
    "frontier states), thinned to the budget by unbiased Fearnhead-Clifford resampling guided "
    "by a fitted guess of each state's completions; unbiased per batch; Student t interval "
    "over independent batches"
)
#: States kept per step by each batch unless ``population`` says otherwise.
FRONTIER_BUDGET = 2000
#: Fewest states per step of the pilot runs (a fit needs rows, even for tiny populations).
PILOT_MIN = 50
#: Largest frontier (slots) the method takes: each state holds one code per slot.
MAX_FRONTIER_SLOTS = 2000


@dataclass(frozen=True)
class FrontierBatches:
    """Batches of one frontier run each (to a drawn last vertex when ``end_candidates``)."""

    target: HamiltonTarget
    plan: FrontierPlan
    budget: int
    entropy: int
    guide: list | None
    end_candidates: np.ndarray | None = None

    def run(self, index: int, deadline: float | None) -> BatchResult | None:
        """Batch ``index``; None if ``deadline`` passed first."""
        return run_frontier_batch(
            self.target, self.plan, self.budget, batch_rng(self.entropy, index),
            guide=self.guide, end_candidates=self.end_candidates, deadline=deadline,
        )  # fmt: skip

    def warm(self) -> None:
        """Compile (or load) the kernels here."""
        run_frontier(self.target, self.plan, 2, np.random.default_rng(0), guide=self.guide)


def _plan(request: Request) -> FrontierPlan:
    plan = frontier_plan(request.target)
    if plan.slots > MAX_FRONTIER_SLOTS:
        raise DoesNotFit(
            f"the frontier method needs {plan.slots} frontier slots here (at most "
            f"{MAX_FRONTIER_SLOTS}); use method smc",
            f"auto chose smc: the frontier would need more than {MAX_FRONTIER_SLOTS} slots",
        )
    return plan


def prepare(request: Request) -> Prepared:
    """Plan, probe, pilot and race (:func:`.setup.setup_frontier`), then the batches.

    Under ``method="auto"`` the set-up takes at most half the time limit, keeping the rest for
    smc should it not fit.
    """
    o, clock = request.options, request.clock
    plan = _plan(request)
    population, count = batch_sizes(o, FRONTIER_BUDGET)
    setup = setup_frontier(
        request.target,
        plan,
        SetupRequest(
            budget=population,
            pilot_budget=max(PILOT_MIN, min(PILOT_BUDGET, o.population or FRONTIER_BUDGET)),
            pilot_seed=request.seed(PILOT_KEY),
            race_seed=request.seed(RACE_KEY),
            deadline=clock.deadline(0.5 if request.fallback else 1.0),
            ends_at=clock.ends_at,
            batches=None if o.budget is None else count,
            use_symmetry=o.use_symmetry,
        ),
    )
    if setup is None:
        raise DoesNotFit(
            f"the frontier method's pilot did not finish within {o.time_limit:.3g} s; give "
            "more time or use method smc",
            "auto chose smc: the frontier method's pilot did not fit in half the time limit",
            param="time_limit",
        )
    runner = None
    if setup.exact is None:
        runner = FrontierBatches(
            setup.target, setup.plan, population, request.entropy, setup.guide,
            setup.end_candidates,
        )  # fmt: skip
    return Prepared(
        "frontier", runner, population, count, setup.target, exact=setup.exact,
        factor=setup.factor, symmetry=setup.symmetry,
    )  # fmt: skip


#: The method as the registry lists it.
FRONTIER = Method("frontier", DESCRIPTION, FRONTIER_BUDGET, prepare)
