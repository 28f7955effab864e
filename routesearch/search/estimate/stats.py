"""Confidence intervals from independent batch estimates, computed in log space.

Each batch (one population) gives an unbiased estimate ``Z_b`` of the count. The batches are
independent and identically distributed, so their mean is unbiased and the Student ``t``
interval ``mean ± t_{B-1} * sd / sqrt(B)`` has asymptotically the stated coverage; its coverage
at the batch counts used here is measured, not assumed (``bench/study_estimate_coverage.py``).
The estimates can be far above 1e308 for large sets, so everything is scaled by the largest
batch log-estimate first.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from routesearch.core.quaternions import TOL

__all__ = ["BatchSummary", "summarise_batches", "t_quantile"]


def _t_central(t: float, df: int) -> float:
    """P(|T| <= t) for Student's t with integer ``df`` (Abramowitz & Stegun 26.7.3-4)."""
    theta = math.atan(t / math.sqrt(df))
    c2 = math.cos(theta) ** 2
    if df % 2:
        term, total = 1.0, 1.0
        for k in range(1, (df - 1) // 2):
            term *= c2 * (2 * k) / (2 * k + 1)
            total += term
        series = math.sin(theta) * math.cos(theta) * total if df > 1 else 0.0
        return 2 / math.pi * (theta + series)
    term, total = 1.0, 1.0
    for k in range(1, df // 2):
        term *= c2 * (2 * k - 1) / (2 * k)
        total += term
    return math.sin(theta) * total


def t_quantile(p: float, df: int) -> float:
    """Quantile of Student's t with integer ``df`` degrees of freedom, for ``p >= 0.5``.

    Bisection on the closed-form distribution function (so no scipy at run time).

    Examples
    --------
    >>> round(t_quantile(0.975, 9), 3), round(t_quantile(0.975, 1), 3)
    (2.262, 12.706)
    """
    if df < 1 or not 0.5 <= p < 1:
        raise ValueError(f"need df >= 1 and 0.5 <= p < 1, got df={df}, p={p}")
    target = 2 * p - 1
    lo, hi = 0.0, 1.0
    while _t_central(hi, df) < target:
        hi *= 2
    for _ in range(200):
        mid = (lo + hi) / 2
        if _t_central(mid, df) < target:
            lo = mid
        else:
            hi = mid
        if hi - lo <= 1e-12 * hi:
            break
    return (lo + hi) / 2


@dataclass(frozen=True)
class BatchSummary:
    """Mean of the batch estimates with its standard error and ``t`` interval."""

    estimate: float
    std_error: float
    ci_low: float
    ci_high: float
    log10_estimate: float | None
    relative_half_width: float | None
    ess: float


def summarise_batches(log_estimates, confidence: float) -> BatchSummary:
    """Mean, standard error and ``t`` interval of ``exp(log_estimates)``.

    Parameters
    ----------
    log_estimates : array_like
        Natural logs of the batch estimates (``-inf`` for a batch that estimated 0).
    confidence : float
        Level of the interval, in (0, 1).

    Returns
    -------
    BatchSummary
        With ``ess = (ΣZ)² / ΣZ²``, the effective number of batches.

    Examples
    --------
    >>> s = summarise_batches(np.log([90.0, 110.0, 100.0, 100.0]), 0.95)
    >>> round(s.estimate, 9), round(s.std_error, 3)
    (100.0, 4.082)
    """
    lz = np.asarray(log_estimates, dtype=np.float64)
    b = lz.size
    top = lz.max() if b else -math.inf
    if top == -math.inf:
        return BatchSummary(0.0, 0.0, 0.0, 0.0, None, None, 0.0)
    w = np.exp(lz - top)
    mean_s = float(w.mean())
    sd_s = float(w.std(ddof=1)) if b > 1 else math.inf
    scale = math.exp(top) if top < 709 else math.inf
    se_s = sd_s / math.sqrt(b)
    t = t_quantile(0.5 + confidence / 2, b - 1) if b > 1 else math.inf
    half = t * se_s
    # widened by TOL relative: equal batch estimates give a point, and they are float products
    lo = max(0.0, mean_s - half - TOL * mean_s)
    hi = mean_s + half + TOL * mean_s
    return BatchSummary(
        estimate=mean_s * scale,
        std_error=se_s * scale,
        ci_low=lo * scale,
        ci_high=hi * scale,
        log10_estimate=(math.log(mean_s) + top) / math.log(10),
        relative_half_width=half / mean_s,
        ess=float(w.sum() ** 2 / (w @ w)),
    )
