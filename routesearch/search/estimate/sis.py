"""Unbiased estimates of the number of optimal routes where exact counting cannot reach.

What is estimated
    The number of directed routes (same conventions as
    :func:`routesearch.search.counting.count_optimal_routes`) whose every step has the *smallest*
    distance between two orientations: the Hamiltonian paths (or cycles) of the nearest-neighbour
    graph. If at least one such route exists, these are exactly the optimal routes (no route can
    be shorter). A single completed probe proves that one exists; if no probe completes, the
    estimate is 0 and says nothing about whether such a route exists.

How (sequential importance sampling, Knuth's estimator generalised)
    A probe grows a route one step at a time, choosing the next orientation among the unvisited
    nearest neighbours with probability ``p``; its weight is the product of ``1/p`` over the steps
    (times the number of possible first orientations), or 0 if it gets stuck. Every route is
    produced with positive probability equal to the product of its choice probabilities, so the
    mean weight is an unbiased estimate of the number of routes. Two things make probes succeed
    far more often without biasing the estimate:

    * **pruning** of moves that provably cannot be completed: after the move, an unvisited
      orientation with no unvisited neighbour left is unreachable, and one with a single
      neighbour must be the last, so two such orientations (or one that is not the required
      end) kill the move; so does stepping onto the fixed end too early;
    * a **degree proposal** (``proposal="degree"``, Warnsdorff's rule made random): the next
      orientation is chosen with probability proportional to ``d**-beta``, ``d`` its number of
      unvisited neighbours, which visits hard-to-reach orientations first. ``"uniform"`` is
      Knuth's original choice.

Confidence interval
    The normal interval ``mean ± z * sd / sqrt(samples)`` from the sample variance of the
    weights. The weights are heavy-tailed (a few probes can carry most of the total), so the
    interval can be too narrow when the sample is small compared with the tail; the result
    reports the effective sample size ``(Σw)²/Σw²`` and the share of the largest weight to judge
    that. All probes are independent, seeded with ``numpy.random.default_rng(seed)``.

Examples
--------
>>> from routesearch import orientation_set
>>> r = estimate_route_count(orientation_set("24-cell"), start=1, samples=2000, seed=1)
>>> r.ci_low <= 1257984 <= r.ci_high
True
"""

from __future__ import annotations

import math
import time
from dataclasses import asdict, dataclass

import numpy as np

from routesearch.core.angles import symbolic_angle
from routesearch.core.metrics import angle_matrix, check_metric, distance_levels
from routesearch.core.orientations import as_orientation_set
from routesearch.errors import InvalidInputError
from routesearch.search.problem import check_route_ends

__all__ = ["PROPOSALS", "EstimateResult", "estimate_route_count"]

#: Proposals accepted by ``proposal=``.
PROPOSALS = ("degree", "uniform")
#: Largest number of probes in one sample request.
MAX_SAMPLES = 10_000_000


@dataclass
class EstimateResult:
    """An estimate of the number of all-smallest-step routes with its confidence interval.

    Attributes
    ----------
    estimate : float
        Mean probe weight: unbiased for the number of directed routes.
    ci_low, ci_high : float
        Normal confidence interval at ``confidence`` (low clipped at 0).
    std_error : float
        ``sd / sqrt(samples)``.
    successes : int
        Probes that completed a route (each one proves that such routes exist).
    success_rate : float
    ess : float
        Effective sample size ``(Σw)²/Σw²`` (small means heavy tails: trust the CI less).
    max_weight_share : float
        Largest single weight divided by the sum of the weights.
    log10_estimate : float or None
        ``log10(estimate)`` (None if the estimate is 0).
    exists : bool
        Some probe completed: routes with every step at the smallest distance exist, so they
        are the optimal routes.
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
    samples: int
    successes: int
    success_rate: float
    ess: float
    max_weight_share: float
    log10_estimate: float | None
    exists: bool
    smallest_step: float
    smallest_step_symbol: str | None
    neighbours_per_orientation: list[int]
    proposal: str
    beta: float
    seed: int | None
    seconds: float
    steps_needed: int = 0
    mean_steps_reached: float = 0.0
    max_steps_reached: int = 0
    exact: bool = False
    method: str = "sequential importance sampling (Knuth) with dead-end pruning"
    counts: str = (
        "directed routes whose every step has the smallest distance (the optimal routes, if "
        "any exists); same conventions as enumerate --count-only"
    )

    def to_dict(self) -> dict:
        """JSON-ready dictionary."""
        return asdict(self)

    def summary(self) -> str:
        """One paragraph in plain words."""
        if not self.exists:
            return (
                f"{self.name} ({self.metric}): none of {self.samples} probes completed a route "
                f"with every step {self.smallest_step_symbol or f'{self.smallest_step:.6g}'}; the "
                "estimate is 0, which does NOT show that no such route exists (the probes "
                f"reached {self.mean_steps_reached:.1f} of {self.steps_needed} steps on average, "
                f"{self.max_steps_reached} at most)."
            )
        pct = int(round(100 * self.confidence))
        return (
            f"{self.name} ({self.metric}): about {self.estimate:.4g} routes "
            f"({pct}% CI {self.ci_low:.4g} .. {self.ci_high:.4g}, relative standard error "
            f"{self.std_error / self.estimate:.2g}); {self.successes} of {self.samples} probes "
            f"completed ({100 * self.success_rate:.3g}%), effective sample size "
            f"{self.ess:.3g}, largest weight {100 * self.max_weight_share:.2g}% of the total."
        )


def _z(confidence: float) -> float:
    from statistics import NormalDist

    return NormalDist().inv_cdf(0.5 + confidence / 2)


def _probe_batch(adj, deg0, m, start, end, closed, proposal, beta, rng):
    """Run ``m`` probes at once, vectorised over the probes.

    Returns ``(logw, steps)``: each probe's log-weight (-inf if it got stuck) and the number of
    steps it made before it completed or got stuck.
    """
    n = len(adj)
    steps = np.zeros(m, dtype=np.int64)
    rows = np.arange(m)
    logw = np.zeros(m)
    if start is None:
        cur = rng.integers(0, n, size=m)
        logw += math.log(n)
    else:
        cur = np.full(m, start)
    visited = np.zeros((m, n), dtype=bool)
    visited[rows, cur] = True
    remdeg = np.broadcast_to(deg0, (m, n)).astype(np.int64) - adj[cur]
    alive = np.ones(m, dtype=bool)
    # For closed tours the last orientation must neighbour the start.
    end_ok = adj[start] if closed else None
    for step in range(1, n):
        left_after = n - step - 1  # unvisited orientations after this move
        unv = ~visited
        cand = adj[cur] & unv
        if left_after > 0:
            dead0 = unv & (remdeg == 0)
            one = unv & (remdeg == 1)
            zeros = dead0.sum(axis=1)
            if end is not None:
                bad_one = one.copy()
                bad_one[:, end] = False
                ones = bad_one.sum(axis=1)
                limit = 0
            elif closed:
                ones = one.sum(axis=1)
                bad = (one & ~end_ok).sum(axis=1)
                limit = 1
            else:
                ones = one.sum(axis=1)
                limit = 1
            # After moving to u, u leaves the unvisited set: discount its own contribution.
            z_u = zeros[:, None] - dead0
            o_u = ones[:, None] - (one if end is None else bad_one)
            ok = cand & (z_u == 0) & (o_u <= limit) & (remdeg >= 1)
            if closed:
                ok &= (bad[:, None] - (one & ~end_ok)) == 0
                # some neighbour of the start must stay unvisited to close the tour
                ok &= ((unv & end_ok).sum(axis=1)[:, None] - end_ok[None, :]) >= 1
            if end is not None:
                ok[:, end] = False
        else:
            ok = cand
            if end is not None:
                ok = ok & (np.arange(n) == end)
            if closed:
                ok = ok & end_ok
        ok &= alive[:, None]
        k = ok.sum(axis=1)
        alive &= k > 0
        steps += alive
        if not alive.any():
            break
        if proposal == "uniform":
            pw = ok.astype(np.float64)
        else:
            pw = np.where(ok, np.maximum(remdeg, 1).astype(np.float64) ** (-beta), 0.0)
        tot = pw.sum(axis=1)
        safe = np.where(alive, tot, 1.0)
        cum = np.cumsum(pw, axis=1)
        r = rng.random(m) * safe
        nxt = np.minimum((cum <= r[:, None]).sum(axis=1), n - 1)
        # guard against rounding past the last positive weight
        nxt = np.where(ok[rows, nxt], nxt, np.argmax(ok, axis=1))
        prob = pw[rows, nxt] / safe
        logw = np.where(alive, logw - np.log(np.where(alive, prob, 1.0)), -np.inf)
        a = np.flatnonzero(alive)
        u = nxt[a]
        visited[a, u] = True
        remdeg[a] -= adj[u]
        cur = np.where(alive, nxt, cur)
    return np.where(alive, logw, -np.inf), steps


def estimate_route_count(
    q,
    metric: str = "quotient",
    *,
    start=None,
    end=None,
    closed: bool = False,
    samples: int = 10_000,
    seed: int | None = 0,
    proposal: str = "degree",
    beta: float = 1.0,
    confidence: float = 0.95,
    batch: int | None = None,
) -> EstimateResult:
    """Estimate the number of optimal (all-smallest-step) routes by random probes.

    Parameters
    ----------
    q : OrientationSet or array_like, shape (n, 4)
        Unit quaternions ``(w, x, y, z)``, labels ``1..n``.
    metric : {"quotient", "paper"}
    start, end : int, optional
        1-based labels of the first / last orientation.
    closed : bool
        Closed tours, counted from ``start`` (label 1 by default) once per direction.
    samples : int
        Number of independent probes (the sample budget).
    seed : int or None
        Seed of ``numpy.random.default_rng``; the same seed gives the same result.
    proposal : {"degree", "uniform"}
    beta : float
        Exponent of the degree proposal.
    confidence : float
        Level of the normal confidence interval.
    batch : int, optional
        Probes run together as one numpy block (default: about 4 million cells per block).

    Returns
    -------
    EstimateResult

    Examples
    --------
    >>> from routesearch import orientation_set
    >>> r = estimate_route_count(orientation_set("tesseract"), samples=500, seed=0)
    >>> r.exists, r.ci_low <= 1152 <= r.ci_high
    (True, True)
    """
    t0 = time.perf_counter()
    s = as_orientation_set(q)
    check_metric(metric)
    if proposal not in PROPOSALS:
        raise InvalidInputError(f"unknown proposal {proposal!r}; accepted: {', '.join(PROPOSALS)}")
    if isinstance(samples, bool) or not isinstance(samples, (int, np.integer)):
        raise InvalidInputError(f"samples must be a positive integer, got {samples!r}")
    if not 1 <= samples <= MAX_SAMPLES:
        raise InvalidInputError(f"samples must be between 1 and {MAX_SAMPLES}, got {samples}")
    if not 0 < confidence < 1:
        raise InvalidInputError(f"confidence must be in (0, 1), got {confidence!r}")
    if not (math.isfinite(beta) and beta >= 0):
        raise InvalidInputError(f"beta must be a finite number >= 0, got {beta!r}")
    n = len(s)
    i0, i1 = check_route_ends(n, start, end, closed, name=s.name)
    if closed:
        i0 = 0 if i0 is None else i0
    shown = (None if i0 is None else i0 + 1, None if i1 is None else i1 + 1)
    if not closed and i0 is None and i1 is not None:
        # Routes ending at t are the reverses of routes starting at t: same number.
        i0, i1 = i1, None
    a = angle_matrix(s.quaternions, metric)
    values, level = distance_levels(a)
    adj = level == 0
    deg0 = adj.sum(axis=1)
    rng = np.random.default_rng(seed)
    if batch is None:
        batch = max(64, min(8192, 4_000_000 // max(n * n // 4, 1)))
    logs, depth = [], []
    done = 0
    while done < samples:
        m = min(batch, samples - done)
        if n == 1:
            logs.append(np.zeros(m))
            depth.append(np.zeros(m, dtype=np.int64))
        else:
            lw_b, st_b = _probe_batch(adj, deg0, m, i0, i1, closed, proposal, beta, rng)
            logs.append(lw_b)
            depth.append(st_b)
        done += m
    lw = np.concatenate(logs)
    depths = np.concatenate(depth)
    ok = np.isfinite(lw)
    successes = int(ok.sum())
    if successes:
        top = lw[ok].max()
        w = np.where(ok, np.exp(lw - top), 0.0)  # scaled weights, max 1
        mean_s = w.mean()
        sd_s = w.std(ddof=1) if samples > 1 else float("inf")
        scale = math.exp(top)
        est = mean_s * scale
        se = sd_s / math.sqrt(samples) * scale
        ess = float(w.sum() ** 2 / (w**2).sum())
        share = float(w.max() / w.sum())
        log10 = (math.log(mean_s) + top) / math.log(10)
    else:
        est = se = 0.0
        ess = 0.0
        share = 0.0
        log10 = None
    z = _z(confidence)
    smallest = float(values[0]) if len(values) else 0.0
    return EstimateResult(
        name=s.name,
        metric=metric,
        n=n,
        start=shown[0],
        end=shown[1],
        closed=bool(closed),
        estimate=float(est),
        # widened by 1e-9 relative: when every probe has the same weight the interval is a
        # point, and the weights are products of floats
        ci_low=float(max(0.0, est - z * se - 1e-9 * est)),
        ci_high=float(est + z * se + 1e-9 * est),
        confidence=confidence,
        std_error=float(se),
        samples=int(samples),
        successes=successes,
        success_rate=successes / samples,
        ess=ess,
        max_weight_share=share,
        log10_estimate=log10,
        exists=successes > 0,
        smallest_step=smallest,
        smallest_step_symbol=symbolic_angle(smallest),
        neighbours_per_orientation=sorted(set(deg0.tolist())),
        proposal=proposal,
        beta=float(beta),
        seed=seed,
        seconds=time.perf_counter() - t0,
        steps_needed=n - 1,
        mean_steps_reached=float(depths.mean()),
        max_steps_reached=int(depths.max()),
    )
