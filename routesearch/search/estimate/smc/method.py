"""The smc method as the estimator runs it: its batches (one population each) and description."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from routesearch.search.estimate.batches import (
    Method,
    Prepared,
    Request,
    batch_rng,
    batch_sizes,
)
from routesearch.search.estimate.result import BatchResult
from routesearch.search.estimate.smc.population import SmcRule, run_population
from routesearch.search.estimate.target import HamiltonTarget

__all__ = ["DESCRIPTION", "MAX_POPULATION", "SMC", "SmcBatches"]

#: How the estimate is made, stated in every result.
DESCRIPTION = (
    "sequential Monte Carlo with adaptive resampling (a population of partial routes, "
    "Warnsdorff-degree proposal, pruning by degree, block-cut-tree, overload and forced-edge "
    "conditions); unbiased per batch; Student t interval over independent batches"
)
#: Most particles per batch chosen automatically.
MAX_POPULATION = 1000


@dataclass(frozen=True)
class SmcBatches:
    """Batches of ``population`` particles on ``target`` (see :mod:`.batches` for the seeds)."""

    target: HamiltonTarget
    population: int
    entropy: int
    rule: SmcRule

    def run(self, index: int, deadline: float | None) -> BatchResult | None:
        """Batch ``index``; None if ``deadline`` passed first."""
        rng = batch_rng(self.entropy, index)
        return run_population(self.target, self.population, rng, self.rule, deadline=deadline)

    def warm(self) -> None:
        """Compile (or load) the kernels here."""
        run_population(self.target, 2, np.random.default_rng(0), self.rule)


def prepare(request: Request) -> Prepared:
    """The batches of an smc estimate (nothing to set up: every batch is one population)."""
    o = request.options
    population, count = batch_sizes(o, MAX_POPULATION)
    rule = SmcRule(o.beta, o.threshold, o.alpha, o.lookahead)
    runner = SmcBatches(request.target, population, request.entropy, rule)
    return Prepared("smc", runner, population, count, request.target)


#: The method as the registry lists it.
SMC = Method("smc", DESCRIPTION, MAX_POPULATION, prepare)
