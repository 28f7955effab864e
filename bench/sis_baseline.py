"""Sequential importance sampling with dead-end pruning: a baseline for the route-count estimate.

Independent probes grow a route one step at a time (Knuth's estimator generalised): each step
picks an unvisited nearest neighbour with probability proportional to ``d**-beta`` (``d`` its
number of unvisited neighbours, Warnsdorff's rule made random), after pruning moves that leave an
unvisited orientation with no unvisited neighbour, or more than one with a single neighbour
(two with free ends), or that step onto a fixed end too early. A probe's weight is the product
of ``1/p`` over its steps (times ``n`` for a random start), 0 if it gets stuck: an unbiased
estimate of the number of all-smallest-step routes, with a normal interval over the probes.

This was routesearch's estimator before the population methods (``smc``, ``frontier``); the
benchmark keeps it as the baseline they are measured against. Vectorised with numpy over the
probes, dense ``(probes, n)`` arrays: for the polytopes only.
"""

from __future__ import annotations

import math
import time
from statistics import NormalDist

import numpy as np

from routesearch.search.problem import RouteProblem

__all__ = ["sis_estimate"]


def _choice_ok(adj, visited, remdeg, cur, step, end, closed, start):
    """Kept moves of every probe at ``step`` (the pruning of the module docstring)."""
    n = len(adj)
    left_after = n - step - 1
    unv = ~visited
    cand = adj[cur] & unv
    end_ok = adj[start] if closed else None
    if left_after == 0:
        ok = cand
        if end is not None:
            ok = ok & (np.arange(n) == end)
        return ok & end_ok if closed else ok
    dead0 = unv & (remdeg == 0)
    one = unv & (remdeg == 1)
    zeros = dead0.sum(axis=1)
    bad_one = one.copy()
    if end is not None:
        bad_one[:, end] = False
    ones = bad_one.sum(axis=1)
    limit = 0 if end is not None else 1
    # after moving to u, u leaves the unvisited set: discount its own contribution
    z_u = zeros[:, None] - dead0
    o_u = ones[:, None] - bad_one
    ok = cand & (z_u == 0) & (o_u <= limit) & (remdeg >= 1)
    if closed:
        bad = (one & ~end_ok).sum(axis=1)
        ok &= (bad[:, None] - (one & ~end_ok)) == 0
        # some neighbour of the start must stay unvisited to close the tour
        ok &= ((unv & end_ok).sum(axis=1)[:, None] - end_ok[None, :]) >= 1
    if end is not None:
        ok[:, end] = False
    return ok


def _probes(adj, m, start, end, closed, beta, rng) -> np.ndarray:
    """Log-weights of ``m`` probes (-inf for a probe that got stuck)."""
    n = len(adj)
    rows = np.arange(m)
    logw = np.zeros(m)
    if start is None:
        cur = rng.integers(0, n, size=m)
        logw += math.log(n)
    else:
        cur = np.full(m, start)
    visited = np.zeros((m, n), dtype=bool)
    visited[rows, cur] = True
    remdeg = adj.sum(axis=1)[None, :].astype(np.int64) - adj[cur]
    alive = np.ones(m, dtype=bool)
    for step in range(1, n):
        ok = _choice_ok(adj, visited, remdeg, cur, step, end, closed, start) & alive[:, None]
        alive &= ok.any(axis=1)
        if not alive.any():
            break
        pw = np.where(ok, np.maximum(remdeg, 1).astype(np.float64) ** (-beta), 0.0)
        safe = np.where(alive, pw.sum(axis=1), 1.0)
        r = rng.random(m) * safe
        nxt = np.minimum((np.cumsum(pw, axis=1) <= r[:, None]).sum(axis=1), n - 1)
        nxt = np.where(ok[rows, nxt], nxt, np.argmax(ok, axis=1))  # rounding past the last
        prob = pw[rows, nxt] / safe
        logw = np.where(alive, logw - np.log(np.where(alive, prob, 1.0)), -np.inf)
        a = np.flatnonzero(alive)
        visited[a, nxt[a]] = True
        remdeg[a] -= adj[nxt[a]]
        cur = np.where(alive, nxt, cur)
    return np.where(alive, logw, -np.inf)


def sis_estimate(
    problem: RouteProblem,
    *,
    samples: int,
    seed: int,
    beta: float = 1.0,
    batch: int | None = None,
) -> dict:
    """Estimate the all-smallest-step routes of ``problem`` from ``samples`` independent probes.

    Returns the estimate, its 95% normal interval (``ci_low``, ``ci_high``), the effective
    sample size ``(Σw)²/Σw²``, the completed probes and the time. ``batch`` probes run as one
    numpy block (default: about a million cells of the ``(probes, n)`` arrays).

    Examples
    --------
    >>> r = sis_estimate(RouteProblem("24-cell", metric="paper", start=1), samples=2000, seed=0)
    >>> r["ci_low"] <= 4848 <= r["ci_high"]  # the exact count (enumerate --count-only)
    True
    """
    t0 = time.perf_counter()
    adj = problem.levels == 0
    start, end, closed = problem.start, problem.end, problem.closed
    if closed and start is None:
        start = 0
    if not closed and start is None and end is not None:
        start, end = end, None  # the routes ending at t are the reverses of those from t
    if batch is None:
        batch = max(64, min(8192, 4_000_000 // max(problem.n**2 // 4, 1)))
    rng = np.random.default_rng(seed)
    parts, done = [], 0
    while done < samples:
        m = min(batch, samples - done)
        parts.append(_probes(adj, m, start, end, closed, beta, rng))
        done += m
    lw = np.concatenate(parts)
    ok = np.isfinite(lw)
    est = se = ess = 0.0
    if ok.any():
        top = lw[ok].max()
        w = np.where(ok, np.exp(lw - top), 0.0)
        est = float(w.mean()) * math.exp(top)
        se = float(w.std(ddof=1)) / math.sqrt(samples) * math.exp(top)
        ess = float(w.sum() ** 2 / (w @ w))
    half = NormalDist().inv_cdf(0.975) * se
    return {
        "estimate": est,
        "ci_low": max(0.0, est - half),
        "ci_high": est + half,
        "ess": ess,
        "probes": samples,
        "completed_probes": int(ok.sum()),
        "seconds": time.perf_counter() - t0,
    }
