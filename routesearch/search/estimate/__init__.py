"""Estimating the number of optimal routes where exact counting cannot reach.

Sequential Monte Carlo over partial routes with pruning (:mod:`.pruning`, :mod:`.smc`), run as
independent batches on this process, on worker processes or on a Dask cluster
(:mod:`.parallel`), with a Student t interval over the batches (:mod:`.stats`).

Examples
--------
>>> from routesearch import orientation_set
>>> r = estimate_route_count(orientation_set("tesseract"), "paper", samples=400)
>>> r.ci_low <= 144 <= r.ci_high, r.exists
(True, True)
"""

from .api import DEFAULT_SAMPLES, METHODS, estimate_path_count, estimate_route_count
from .result import SMC_METHOD, SMCEstimateResult
from .target import HamiltonTarget, hamilton_target

__all__ = [
    "DEFAULT_SAMPLES",
    "METHODS",
    "SMC_METHOD",
    "HamiltonTarget",
    "SMCEstimateResult",
    "estimate_path_count",
    "estimate_route_count",
    "hamilton_target",
]
