"""One population of sequential Monte Carlo with adaptive resampling: an unbiased path count.

The method (sequential importance sampling with resampling, a Feynman-Kac particle system; for
counting self-avoiding walks and Hamiltonian paths it is the fixed-population form of
go-with-the-winners / pruned-enriched sampling):

* ``P`` particles start as the empty route with weight 1. At every stage each particle lists its
  kept moves (:mod:`.pruning`) with scores ``g``, of sum ``S``; its weight is multiplied by
  ``S / g_prev`` (``g_prev``: the score of the move that made it, 1 for the empty route), and
  it moves to one kept move drawn with probability ``g / S``. Without resampling the weight of a
  finished particle is Knuth's ``1 / P(route)``, and a particle with no kept move gets weight 0.
* When the effective sample size ``(Σw)² / Σw²`` falls below ``threshold * P`` (dead particles
  and uneven weights), the population is resampled: the running factor is multiplied by the
  mean weight, ``P`` particles are drawn with probabilities proportional to the weights
  (systematic resampling) and all get weight 1.
* The estimate is the product of the factors times the final mean weight.

Why it is unbiased: let ``h(x)`` be the expected final weight of a particle started at ``x``
with weight 1 (the number of completions of ``x`` it estimates). ``(factors) * mean(w * h)`` is a
martingale over the stages: a move keeps ``E[w h]``, and resampling (every particle ``i`` has
``P w_i / Σw`` offspring in expectation under systematic resampling) keeps
``mean(w h)`` in expectation, whatever the rule that decides to resample, as long as it looks
only at the past (Whiteley, Lee & Heine 2016, *Bernoulli* 22, Thm. 1, covers adaptive
resampling of this kind). At the start it equals the number of paths; at the end ``h = 1``.

Resampling at every stage would also be unbiased, but on the 600-cell it multiplies the
spread of the estimate by about ten: the stage factors ``S / g_prev`` are noisy and cancel
along a path, so selecting on one of them selects on noise. Resampling only when the weights
degenerate keeps the good cancellation and still rescues the population where most probes
die (the 120-cell). A population whose particles all die estimates 0 (still unbiased).
Randomness comes from one ``numpy.random.Generator`` per population.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from routesearch.search.estimate.smc.pruning import SPARSE_DEGREE, advance, children
from routesearch.search.estimate.target import HamiltonTarget

__all__ = ["PopulationResult", "run_population", "systematic_resample"]


@dataclass(frozen=True)
class PopulationResult:
    """One population's estimate and diagnostics.

    Attributes
    ----------
    log_estimate : float
        Natural log of the estimate (``-inf`` when every particle died).
    min_ess_fraction : float
        Smallest effective sample size of the weights over the stages, divided by ``P``.
    final_ess_fraction : float
        Effective sample size of the final weights, divided by ``P``.
    resamplings : int
        Stages at which the population was resampled.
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


def systematic_resample(weights: np.ndarray, size: int, rng: np.random.Generator) -> np.ndarray:
    """Indices of ``size`` draws, index ``i`` about ``size * w_i / Σw`` times (systematic).

    Examples
    --------
    >>> systematic_resample(np.array([0.0, 3.0, 1.0]), 4, np.random.default_rng(0)).tolist()
    [1, 1, 1, 2]
    """
    cum = np.cumsum(weights)
    cum /= cum[-1]
    points = (rng.random() + np.arange(size)) / size
    return np.minimum(np.searchsorted(cum, points, side="right"), len(weights) - 1)


def _ess(logw: np.ndarray) -> tuple[float, np.ndarray]:
    top = logw.max()
    if top == -math.inf:
        return 0.0, np.zeros_like(logw)
    w = np.exp(logw - top)
    return float(w.sum() ** 2 / (w @ w)), w


def run_population(
    target: HamiltonTarget,
    particles: int,
    rng: np.random.Generator,
    *,
    beta: float = 1.0,
    threshold: float = 0.5,
    alpha: float = 0.0,
    lookahead: bool = False,
    deadline: float | None = None,
) -> PopulationResult | None:
    """Run one population of ``particles`` through all the stages.

    Parameters
    ----------
    target : HamiltonTarget
    particles : int
        Population size ``P``.
    rng : numpy.random.Generator
    beta : float
        Exponent of the degree score (0: uniform among kept moves).
    threshold : float
        Resample when the effective sample size falls below ``threshold * P`` (0: never, which
        is sequential importance sampling with pruning; 1: at every stage).
    alpha : float
        Selection exponent: resample the live particles with probabilities ``w**alpha``
        (0: uniformly, replacing the dead only; 1: proportionally to the weights).
    lookahead : bool
        Drop moves after which no move is kept, and score moves by their number of onward
        moves (two-step lookahead; slower, rarely worth it on the polytopes).
    deadline : float, optional
        ``time.time()`` after which the population stops and returns None.

    Returns
    -------
    PopulationResult or None
        None if ``deadline`` passed first.

    Examples
    --------
    >>> from routesearch.search.estimate.target import hamilton_target
    >>> k4 = np.ones((4, 4), dtype=bool) & ~np.eye(4, dtype=bool)
    >>> r = run_population(hamilton_target(k4), 50, np.random.default_rng(0))
    >>> round(r.estimate, 6)  # 4! directed Hamiltonian paths, every particle has the same weight
    24.0
    """
    t = target
    n = t.n
    if not t.connected:
        return PopulationResult(-math.inf, 0.0, 0.0, 0, 0, 0)
    width = max(int(t.degrees.max()), t.roots.size)
    # stage 0 is the same for every particle: compute it once, then copy
    visited = np.zeros((1, n), dtype=bool)
    rdeg = t.degrees[None, :].copy()
    heads = np.full(1, -1, dtype=np.int64)
    lgprev = np.zeros(1)
    graph = (t.indptr, t.indices, t.roots, t.end)
    rule = (float(beta), bool(lookahead), int(t.degrees.max()) <= SPARSE_DEGREE)
    logw = np.zeros(1)
    log_z = 0.0
    min_ess = 1.0
    resamplings = 0
    for stage in range(n):
        if deadline is not None and time.time() >= deadline:
            return None
        p_now = len(heads)
        cand = np.zeros((p_now, width), dtype=np.int64)
        score = np.zeros((p_now, width))
        k = np.zeros(p_now, dtype=np.int64)
        total = np.zeros(p_now)
        children(graph, (visited, rdeg, heads), n - stage - 1, rule, (cand, score, k, total))
        with np.errstate(divide="ignore"):
            logw = logw + np.log(total) - lgprev
        ess, w = _ess(logw)
        if ess == 0.0:
            return PopulationResult(-math.inf, 0.0, 0.0, resamplings, 0, stage + 1)
        alive = w > 0
        # selection probabilities pi ~ w**alpha on the live particles; an offspring of i
        # carries w_i / (P pi_i), so the weighted sum is kept in expectation
        lsel = np.where(alive, alpha * np.where(alive, logw, 0.0), -np.inf)
        pi = np.exp(lsel - lsel.max())
        sel_ess = float(pi.sum() ** 2 / (pi @ pi))
        pi /= pi.sum()
        min_ess = min(min_ess, ess / p_now)
        if stage == 0:
            idx = np.zeros(particles, dtype=np.int64)
        elif sel_ess < threshold * p_now:
            idx = systematic_resample(pi, particles, rng)
            resamplings += 1
            logw = logw[idx] - np.log(particles * pi[idx])
            top = logw.max()
            log_z += top
            logw -= top
        else:
            idx = None
        if idx is not None:
            visited, rdeg, heads = visited[idx], rdeg[idx], heads[idx]
            cand, score, k, total = cand[idx], score[idx], k[idx], total[idx]
            if stage == 0:
                logw = logw[idx]
        gprev = np.ones(particles)
        uniforms = rng.random(particles)
        advance(graph, (visited, rdeg, heads), (cand, score, k, total), uniforms, gprev)
        lgprev = np.log(gprev)
    logw = logw - lgprev
    ess, w = _ess(logw)
    log_z += math.log(w.mean()) + logw.max()
    survivors = int(np.isfinite(logw).sum())
    return PopulationResult(
        float(log_z), float(min_ess), ess / particles, resamplings, survivors, n
    )
