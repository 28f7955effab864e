"""What an estimate returns: one batch's figures, and the whole estimate with its interval."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from routesearch.core.angles import significant
from routesearch.results import Result

__all__ = ["HEAVY_TAIL", "BatchResult", "Counted", "EstimateResult"]

#: The summary warns when the batch ESS is below this fraction of the batches.
HEAVY_TAIL = 0.5
#: What a batch's size counts, by method (particles unless said here).
UNITS = {"frontier": "states"}


@dataclass(frozen=True)
class BatchResult:
    """One batch's estimate and diagnostics (a population of particles, or one frontier run).

    Attributes
    ----------
    log_estimate : float
        Natural log of the estimate (``-inf`` when every particle died).
    min_ess_fraction : float
        Smallest effective sample size of the weights over the stages, divided by the batch
        size.
    final_ess_fraction : float
        Effective sample size of the final weights, divided by the batch size.
    resamplings : int
        Stages at which the population was resampled (frontier: steps thinned).
    completed : int
        Particles that completed a route (positive final weight).
    stages : int
        Stages run (one per vertex; fewer if the population died).
    exact_count : int or None
        The exact count, when the run is one (the frontier method when no state was thinned
        and every weight stayed an integer below 2**52); else None.
    """

    log_estimate: float
    min_ess_fraction: float
    final_ess_fraction: float
    resamplings: int
    completed: int
    stages: int
    exact_count: int | None = None

    @property
    def estimate(self) -> float:
        """The estimate itself (may overflow to ``inf`` above about 1e308)."""
        return math.exp(self.log_estimate) if self.log_estimate > -math.inf else 0.0


@dataclass(frozen=True)
class Counted:
    """What an estimate counts: the set's name and metric, its size and the route's ends
    (1-based labels for a route problem, 0-based vertices for a graph)."""

    name: str
    metric: str
    n: int
    start: int | None
    end: int | None
    closed: bool


@dataclass(frozen=True)
class EstimateResult(Counted, Result):
    """An unbiased estimate of the number of all-smallest-step routes with its interval.

    The same for every method (``estimator`` names it, ``method`` describes it).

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
        Independent batches, particles (frontier: states per step) in each, and their product.
    ess : float
        Effective number of batches ``(ΣZ)² / ΣZ²`` (close to ``batches`` means the batch
        estimates agree; far below it, trust the interval less).
    mean_min_ess_fraction : float
        Mean over batches of the smallest within-batch effective sample size / batch size.
    batches_positive : int
        Batches that completed at least one route (each proves such routes exist).
    exists : bool
        Some batch completed a route: routes with every step at the smallest distance exist,
        so they are the optimal routes.
    proved_zero : bool
        No such route exists, proved before any sampling (``proof`` says how).
    proof : str
        Why no route exists, in words, when ``proved_zero`` (else empty).
    time_limited : bool
        The run stopped at ``time_limit``; ``batches`` says how many finished.
    batch_log10 : list of float
        log10 of every batch estimate, in batch order (None for 0).
    exact : bool
        ``estimate`` is the exact count (no frontier state had to be thinned, or a proof of 0).
    estimator : str
        ``"smc"`` or ``"frontier"``: what ``method="auto"`` chose, or what was asked for.
    method : str
        The estimator in words.
    note : str
        Why ``"auto"`` chose as it did, when that is not the rule by degree (else empty).
    symmetry : str
        In words: the symmetry reduction used and its proof (free ends on a vertex-transitive
        graph counted as ``n`` times the routes from the first vertex, each batch to a drawn
        last vertex), or why it was not used on a graph shown vertex-transitive; else empty.
    symmetry_factor : int
        Routes counted per route the batches count: ``n`` when the reduction was used, else 1.
    """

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
    method: str = ""
    note: str = ""
    symmetry: str = ""
    symmetry_factor: int = 1
    proof: str = ""
    counts: str = (
        "directed routes whose every step has the smallest distance (the optimal routes, if "
        "any exists); same conventions as enumerate --count-only"
    )

    @property
    def unit(self) -> str:
        """What ``population`` counts: particles, or frontier states kept per step."""
        return UNITS.get(self.estimator, "particles")

    def rows(self) -> list[dict]:
        """One row per batch for :meth:`to_frame`: index and log10 estimate (None for 0)."""
        return [{"batch": b, "log10_estimate": x} for b, x in enumerate(self.batch_log10)]

    def summary(self) -> str:
        """One paragraph in plain words."""
        head = f"{self.name} ({self.metric}): "
        if self.proved_zero:
            return head + self._proved_zero()
        if self.exact:
            return head + self._exact_count()
        if not self.exists:
            return head + (
                f"none of {self.batches} populations of {self.population} completed a route "
                f"with every step {self._step}; the estimate is 0, which does NOT show that no "
                "such route exists."
            )
        return head + self._interval() + self._remarks()

    @property
    def _step(self) -> str:
        # an S³ arc, said as such, with the rotation the body makes (twice the arc between
        # the nearer signs of the two quaternions)
        # (six decimals and two, or three significant figures where those would show fewer)
        arc = self.smallest_step_symbol or significant(self.smallest_step, 6)
        turn = math.degrees(2.0 * min(self.smallest_step, math.pi - self.smallest_step))
        return f"{arc} rad (S³ arc; a {significant(turn, 2)}° rotation)"

    def _proved_zero(self) -> str:
        step = f"; the smallest step is {self._step}" if self.smallest_step > 0 else ""
        return (
            f"{self.proof}{step}, so no route has every step at the smallest distance (proved, "
            "before any sampling)."
        )

    def _exact_count(self) -> str:
        return (
            f"exactly {round(self.estimate):,} routes with every step {self._step} (frontier "
            f"dynamic programming: no state had to be thinned with {self.population} states per "
            "step, so this is the exact count"
            + (", and none exists (proved)" if self.estimate == 0 else "")
            + ")."
            + (f" Symmetry: {self.symmetry}." if self.symmetry else "")
        )

    def _interval(self) -> str:
        pct = int(round(100 * self.confidence))
        limited = " (stopped at the time limit)" if self.time_limited else ""
        return (
            f"about {self.estimate:.4g} routes ({pct}% CI {self.ci_low:.4g} .. "
            f"{self.ci_high:.4g}, ±{100 * (self.relative_half_width or 0.0):.2g}%); "
            f"{self.batches} batches of {self.population} {self.unit}{limited}, "
            f"{self.batches_positive} completed routes, batch ESS {self.ess:.3g}."
        )

    def _remarks(self) -> str:
        text = ""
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
