"""The result of a population Monte Carlo count: estimate, interval, diagnostics, per batch."""

from __future__ import annotations

from dataclasses import dataclass, field

from routesearch.results import Result

__all__ = ["FRONTIER_METHOD", "HEAVY_TAIL", "SMC_METHOD", "EstimateResult"]

#: The summary warns when the batch ESS is below this fraction of the batches.
HEAVY_TAIL = 0.5

#: How the estimate is made, stated in every result.
SMC_METHOD = (
    "sequential Monte Carlo with adaptive resampling (a population of partial routes, "
    "Warnsdorff-degree proposal, pruning by degree, block-cut-tree, overload and forced-edge "
    "conditions); unbiased per batch; Student t interval over independent batches"
)
#: The frontier method (``--method frontier``).
FRONTIER_METHOD = (
    "frontier dynamic programming over a greedy vertex order (partial routes merged into "
    "frontier states), thinned to the budget by unbiased Fearnhead-Clifford resampling guided "
    "by a fitted guess of each state's completions; unbiased per batch; Student t interval "
    "over independent batches"
)


@dataclass
class EstimateResult(Result):
    """An unbiased estimate of the number of all-smallest-step routes with its interval.

    Attributes
    ----------
    estimate : float
        Mean of the batch estimates: unbiased for the number of directed routes.
    ci_low, ci_high : float
        Student t interval at ``confidence`` over the batches (low clipped at 0).
    std_error : float
        Standard deviation of the batch estimates over ``sqrt(batches)``.
    relative_half_width : float or None
        ``(ci_high - ci_low) / 2 / estimate``.
    batches, population, samples : int
        Independent populations, particles in each, and their product.
    ess : float
        Effective number of batches ``(ΣZ)² / ΣZ²`` (close to ``batches`` means the batch
        estimates agree; far below it, trust the interval less).
    mean_min_ess_fraction : float
        Mean over batches of the smallest within-population effective sample size / P.
    batches_positive : int
        Batches that completed at least one route (each proves such routes exist).
    exists : bool
        Some batch completed a route: routes with every step at the smallest distance exist,
        so they are the optimal routes.
    proved_zero : bool
        The smallest-step graph is disconnected, so no such route exists (a proof).
    time_limited : bool
        The run stopped at ``time_limit``; ``batches`` says how many finished.
    batch_log10 : list of float
        log10 of every batch estimate, in batch order (None for 0).
    estimator : str
        ``"smc"`` or ``"frontier"`` (``method`` describes it in words); what
        ``method="auto"`` chose.
    note : str
        Why ``"auto"`` chose as it did, when that is not the rule by degree (else empty).
    symmetry : str
        In words: the symmetry reduction used and its proof (free ends on a vertex-transitive
        graph counted as ``n`` times the routes from the first vertex, each batch to a drawn
        last vertex), or why it was not used on a graph shown vertex-transitive; else empty.
    symmetry_factor : int
        Routes counted per route the batches count: ``n`` when the reduction was used, else 1.
    """

    name: str
    metric: str
    n: int
    start: int | None
    end: int | None
    closed: bool
    estimate: float
    ci_low: float
    ci_high: float
    confidence: float
    std_error: float
    relative_half_width: float | None
    log10_estimate: float | None
    batches: int
    population: int
    samples: int
    ess: float
    mean_min_ess_fraction: float
    batches_positive: int
    exists: bool
    proved_zero: bool
    seed: int | None
    entropy: int
    workers: int
    scheduler: str | None
    seconds: float
    samples_per_second: float
    time_limit: float | None
    time_limited: bool
    beta: float
    threshold: float
    alpha: float
    smallest_step: float = 0.0
    smallest_step_symbol: str | None = None
    neighbours_per_orientation: list[int] = field(default_factory=list)
    batch_log10: list = field(default_factory=list)
    exact: bool = False
    estimator: str = "smc"
    method: str = SMC_METHOD
    note: str = ""
    symmetry: str = ""
    symmetry_factor: int = 1
    counts: str = (
        "directed routes whose every step has the smallest distance (the optimal routes, if "
        "any exists); same conventions as enumerate --count-only"
    )

    @property
    def unit(self) -> str:
        """What ``population`` counts: particles, or frontier states kept per step."""
        return "states" if self.estimator == "frontier" else "particles"

    def rows(self) -> list[dict]:
        """One row per batch for :meth:`to_frame`: index and log10 estimate (None for 0)."""
        return [{"batch": b, "log10_estimate": x} for b, x in enumerate(self.batch_log10)]

    def summary(self) -> str:
        """One paragraph in plain words."""
        step = self.smallest_step_symbol or f"{self.smallest_step:.6g}"
        if self.proved_zero:
            return (
                f"{self.name} ({self.metric}): the graph of smallest steps ({step}) is "
                "disconnected, so no route has every step at the smallest distance (proved)."
            )
        if self.exact:
            return (
                f"{self.name} ({self.metric}): exactly {round(self.estimate):,} routes with every "
                f"step {step} (frontier dynamic programming: no state had to be thinned with "
                f"{self.population} states per step, so this is the exact count"
                + (", and none exists (proved)" if self.estimate == 0 else "")
                + ")."
                + (f" Symmetry: {self.symmetry}." if self.symmetry else "")
            )
        if not self.exists:
            return (
                f"{self.name} ({self.metric}): none of {self.batches} populations of "
                f"{self.population} completed a route with every step {step}; the estimate is 0, "
                "which does NOT show that no such route exists."
            )
        pct = int(round(100 * self.confidence))
        limited = " (stopped at the time limit)" if self.time_limited else ""
        text = (
            f"{self.name} ({self.metric}): about {self.estimate:.4g} routes ({pct}% CI "
            f"{self.ci_low:.4g} .. {self.ci_high:.4g}, ±{100 * self.relative_half_width:.2g}%); "  # type: ignore[operator]
            f"{self.batches} batches of {self.population} {self.unit}{limited}, "
            f"{self.batches_positive} completed routes, batch ESS {self.ess:.3g}."
        )
        if self.ess < HEAVY_TAIL * self.batches:
            text += (
                " WARNING: the batch estimates are heavy-tailed (a few batches carry most of the "
                "sum), so the interval is unreliable and the estimate is more likely too low "
                "than too high; run longer or with larger populations."
            )
        if self.note:
            text += f" Note: {self.note}."
        if self.symmetry:
            text += f" Symmetry: {self.symmetry}."
        return text
