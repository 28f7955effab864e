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

from routesearch.search.estimate.result import BatchResult
from routesearch.search.estimate.smc.pruning import SPARSE_DEGREE, advance, children
from routesearch.search.estimate.target import HamiltonTarget

__all__ = ["SmcRule", "run_population", "systematic_resample"]


@dataclass(frozen=True)
class SmcRule:
    """How the particles move and when the population is resampled.

    Attributes
    ----------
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
    """

    beta: float = 1.0
    threshold: float = 0.5
    alpha: float = 0.0
    lookahead: bool = False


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


def _selection(logw: np.ndarray, w: np.ndarray, alpha: float) -> tuple[np.ndarray, float]:
    """Selection probabilities ``pi ~ w**alpha`` on the live particles and their ESS; an
    offspring of ``i`` carries ``w_i / (P pi_i)``, so the weighted sum is kept in expectation."""
    alive = w > 0
    lsel = np.where(alive, alpha * np.where(alive, logw, 0.0), -np.inf)
    pi = np.exp(lsel - lsel.max())
    sel_ess = float(pi.sum() ** 2 / (pi @ pi))
    return pi / pi.sum(), sel_ess


class _Particles:
    """The population's routes, weights and this stage's kept moves."""

    def __init__(self, t: HamiltonTarget):
        # stage 0 is the same for every particle: computed once, then copied
        self.visited = np.zeros((1, t.n), dtype=bool)
        self.rdeg = t.degrees[None, :].copy()
        self.heads = np.full(1, -1, dtype=np.int64)
        self.logw = np.zeros(1)
        self.lgprev = np.zeros(1)
        self.width = max(int(t.degrees.max()), t.roots.size)

    def list_moves(self, graph: tuple, m: int, rule: tuple) -> None:
        """Kept moves and scores of every particle; the weights take the stage factor."""
        p = len(self.heads)
        self.moves = (
            np.zeros((p, self.width), dtype=np.int64),
            np.zeros((p, self.width)),
            np.zeros(p, dtype=np.int64),
            np.zeros(p),
        )
        children(graph, (self.visited, self.rdeg, self.heads), m, rule, self.moves)
        with np.errstate(divide="ignore"):
            self.logw = self.logw + np.log(self.moves[3]) - self.lgprev

    def take(self, idx: np.ndarray) -> None:
        """Keep the particles ``idx`` (with repetitions: the offspring of a resampling)."""
        self.visited, self.rdeg, self.heads = self.visited[idx], self.rdeg[idx], self.heads[idx]
        self.moves = tuple(a[idx] for a in self.moves)

    def step(self, graph: tuple, rng: np.random.Generator) -> None:
        """Every particle to one of its kept moves, drawn in proportion to the scores."""
        size = len(self.heads)
        gprev = np.ones(size)
        advance(graph, (self.visited, self.rdeg, self.heads), self.moves, rng.random(size), gprev)
        self.lgprev = np.log(gprev)


def run_population(
    target: HamiltonTarget,
    particles: int,
    rng: np.random.Generator,
    rule: SmcRule = SmcRule(),
    *,
    deadline: float | None = None,
) -> BatchResult | None:
    """Run one population of ``particles`` through all the stages.

    Parameters
    ----------
    target : HamiltonTarget
    particles : int
        Population size ``P``.
    rng : numpy.random.Generator
    rule : SmcRule
        Proposal and resampling rule.
    deadline : float, optional
        ``time.time()`` after which the population stops and returns None.

    Returns
    -------
    BatchResult or None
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
    if not t.connected:
        return BatchResult(-math.inf, 0.0, 0.0, 0, 0, 0)
    graph = (t.indptr, t.indices, t.roots, t.end)
    kernel_rule = (float(rule.beta), bool(rule.lookahead), int(t.degrees.max()) <= SPARSE_DEGREE)
    pop = _Particles(t)
    log_z, min_ess, resamplings = 0.0, 1.0, 0
    for stage in range(t.n):
        if deadline is not None and time.time() >= deadline:
            return None
        pop.list_moves(graph, t.n - stage - 1, kernel_rule)
        ess, w = _ess(pop.logw)
        if ess == 0.0:
            return BatchResult(-math.inf, 0.0, 0.0, resamplings, 0, stage + 1)
        pi, sel_ess = _selection(pop.logw, w, rule.alpha)
        min_ess = min(min_ess, ess / len(pop.heads))
        if stage == 0:
            first = np.zeros(particles, dtype=np.int64)
            pop.take(first)
            pop.logw = pop.logw[first]
        elif sel_ess < rule.threshold * len(pop.heads):
            idx = systematic_resample(pi, particles, rng)
            resamplings += 1
            logw = pop.logw[idx] - np.log(particles * pi[idx])
            top = logw.max()
            log_z += top
            pop.take(idx)
            pop.logw = logw - top
        pop.step(graph, rng)
    logw = pop.logw - pop.lgprev
    ess, w = _ess(logw)
    log_z += math.log(w.mean()) + logw.max()
    survivors = int(np.isfinite(logw).sum())
    return BatchResult(float(log_z), float(min_ess), ess / particles, resamplings, survivors, t.n)
