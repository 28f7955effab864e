r"""A twisted proposal: moves scored by a fitted guess of how many completions follow them.

The estimator of :mod:`.smc` weights a particle by ``S(x_t) / g(x_t)`` at every stage, where
``g(x_t)`` is the score of the move that made the partial route ``x_t`` and ``S(x_t)`` the sum
of the scores of its kept moves; for *any* positive scores the weight of a finished route is
Knuth's ``1 / P(route)``, and the resampled population stays unbiased (the argument in
:mod:`.smc` does not depend on the scores). So the scores are free to choose, and the best
choice is the number of completions ``h(x)`` of the route a move makes: then ``S(x_t) =
h(x_t)``, every weight factor is 1 and the estimate is exact. Resampling on ``w`` then selects on
``w * S(x_t)``, i.e. on ``w * ĥ(x_t)``: the look-ahead ("twisted") target.

Here ``log ĥ(x) = θ_t · φ(x)`` for a route of ``t`` vertices, with ``φ(x)`` the number of
unvisited vertices having ``d = 0 .. D`` unvisited neighbours (``D``: the largest degree) and a
one-hot of the head's unvisited neighbours (computed for every move in
:func:`.pruning.children`). The coefficients ``θ_t`` are fitted on a *pilot* population (its own
seed stream, independent of the batches) backwards over the stages, as in fitted dynamic
programming: ``θ_n = 0`` (a finished route, ``ĥ = 1``) and ``θ_t`` is the least-squares fit of
``log Σ_c exp(θ_{t+1} · φ(c))`` (``c`` the kept moves of ``x``) on ``φ(x)`` over the pilot's
routes of ``t`` vertices, which makes the weight factors ``S / g`` as even as the features allow.

The batches are unbiased *given* the fitted ``θ`` (any ``θ`` gives an unbiased estimator), and
independent of each other given ``θ``, so the ``t`` interval over them keeps its meaning; ``θ``
itself is a deterministic function of the seed, so runs stay reproducible and independent of
the number of workers.
"""

from __future__ import annotations

import math
import time

import numpy as np
from threadpoolctl import threadpool_limits

from routesearch.search.estimate.smc.population import run_population
from routesearch.search.estimate.target import HamiltonTarget

__all__ = ["PILOT_POPULATION", "fit_twist", "route_features"]

#: Particles of each pilot population.
PILOT_POPULATION = 1000


def route_features(visited: np.ndarray, rdeg: np.ndarray, heads: np.ndarray, d1: int) -> np.ndarray:
    """``φ`` of every route of a population (the features :func:`.pruning.children` scores).

    Parameters
    ----------
    visited : bool (P, n); rdeg : int (P, n); heads : int (P,)
        The routes: visited vertices, unvisited neighbours of every vertex, heads (>= 0).
    d1 : int
        Largest degree + 1.

    Returns
    -------
    ndarray, shape (P, 2 * d1)

    Examples
    --------
    >>> vis = np.array([[True, False, False]]); rd = np.array([[1, 1, 1]])
    >>> route_features(vis, rd, np.array([0]), 3).tolist()  # path 0-1-2 after visiting 0
    [[0, 2, 0, 0, 1, 0]]
    """
    p = visited.shape[0]
    rows, cols = np.nonzero(~visited)
    hist = np.bincount(rows * d1 + rdeg[rows, cols], minlength=p * d1).reshape(p, d1)
    head = np.zeros((p, d1), dtype=np.int64)
    head[np.arange(p), rdeg[np.arange(p), heads]] = 1
    return np.concatenate([hist, head], axis=1)


class _Record:
    """Per stage: the features of the routes and of their kept moves."""

    def __init__(self, d1: int):
        self.d1 = d1
        self.states: dict[int, np.ndarray] = {}
        self.moves: dict[int, tuple[np.ndarray, np.ndarray]] = {}

    def __call__(self, stage, visited, rdeg, heads, feats, k):
        if stage == 0:
            return
        self.states[stage] = route_features(visited, rdeg, heads, self.d1).astype(np.int16)
        w = int(k.max()) if k.size else 0
        self.moves[stage] = (feats[:, :w].copy(), k.copy())


def _fit_backwards(rec: _Record, n: int, nf: int, ridge: float) -> np.ndarray:
    coef = np.zeros((n + 1, nf))
    for t in range(n - 1, 0, -1):
        if t not in rec.states:
            coef[t] = coef[t + 1]
            continue
        feats, k = rec.moves[t]
        ls = feats @ coef[t + 1]
        mask = np.arange(feats.shape[1])[None, :] < k[:, None]
        ls = np.where(mask, ls, -np.inf)
        alive = k > 0
        if alive.sum() < 2:
            coef[t] = coef[t + 1]
            continue
        top = ls[alive].max(axis=1, keepdims=True)
        y = (np.log(np.exp(ls[alive] - top).sum(axis=1)) + top[:, 0]).astype(np.float64)
        x = rec.states[t][alive].astype(np.float64)
        x = np.concatenate([np.ones((len(x), 1)), x - x.mean(axis=0)], axis=1)
        a = x.T @ x + ridge * len(x) * np.diag([0.0] + [1.0] * nf)
        theta = np.linalg.solve(a, x.T @ (y - y.mean()))
        coef[t] = theta[1:]
    return coef


def fit_twist(
    target: HamiltonTarget,
    seed_sequence: np.random.SeedSequence,
    *,
    particles: int = PILOT_POPULATION,
    rounds: int = 2,
    ridge: float = 1e-3,
    threshold: float = 0.5,
    alpha: float = 1.0,
    lookahead: bool = False,
    deadline: float | None = None,
) -> np.ndarray | None:
    """Fit the twist ``θ`` on pilot populations (round ``r`` proposes with round ``r - 1``'s fit).

    Parameters
    ----------
    target : HamiltonTarget
    seed_sequence : numpy.random.SeedSequence
        The pilot's own randomness (independent of the batches').
    particles : int
        Particles of each pilot population.
    rounds : int
        Pilot populations run (the first proposes with the degree score).
    ridge : float
        Ridge penalty (relative to the number of rows) on the standardised fit.
    threshold, alpha, lookahead
        Resampling threshold, selection exponent and lookahead of the pilot
        (:func:`.smc.run_population`).
    deadline : float, optional
        ``time.time()`` after which the fit stops and returns None.

    Returns
    -------
    ndarray of shape (n + 1, F), or None if the deadline passed first.

    Examples
    --------
    >>> from routesearch.search.estimate.target import hamilton_target
    >>> k4 = np.ones((4, 4), dtype=bool) & ~np.eye(4, dtype=bool)
    >>> fit_twist(hamilton_target(k4), np.random.SeedSequence(0), particles=20).shape
    (5, 8)
    """
    d1 = int(target.degrees.max()) + 1
    nf = 2 * d1
    coef = None
    for rng in (np.random.default_rng(s) for s in seed_sequence.spawn(rounds)):
        rec = _Record(d1)
        res = run_population(
            target, particles, rng, threshold=threshold, alpha=alpha, lookahead=lookahead,
            coef=coef, recorder=rec, deadline=deadline,
        )  # fmt: skip
        if res is None:
            return None
        if res.log_estimate == -math.inf and coef is not None:
            break  # keep the previous fit when a pilot dies out
        # small dense solves: OpenBLAS's spinning threads only slow them on shared cores
        with threadpool_limits(1, user_api="blas"):
            coef = _fit_backwards(rec, target.n, nf, ridge)
    if deadline is not None and time.time() >= deadline:
        return None
    return coef
