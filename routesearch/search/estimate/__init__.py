"""Estimating the number of optimal routes where exact counting cannot reach.

Two methods, chosen by ``method=`` of :func:`estimate_route_count` (default ``"auto"``:
``"frontier"`` on graphs of smallest steps with at most 6 neighbours per vertex, else ``"smc"``):
``"frontier"``, frontier dynamic programming over a vertex order, thinned to a budget of states
by unbiased resampling with a fitted guide (:mod:`.frontier`; exact when nothing is thinned);
``"smc"``, sequential Monte Carlo over partial routes with pruning (:mod:`.smc`). Both run as
independent batches on this process, on worker processes or on a Dask cluster
(:mod:`.parallel`), with a Student t interval over the batches (:mod:`.stats`).

Examples
--------
>>> from routesearch import orientation_set
>>> r = estimate_route_count(orientation_set("tesseract"), "paper", samples=400)
>>> r.ci_low <= 144 <= r.ci_high, r.exists
(True, True)
"""

from routesearch.search.estimate.api import (
    DEFAULT_SAMPLES,
    METHODS,
    estimate_path_count,
    estimate_route_count,
)
from routesearch.search.estimate.result import FRONTIER_METHOD, SMC_METHOD, EstimateResult
from routesearch.search.estimate.target import HamiltonTarget, hamilton_target

__all__ = [
    "DEFAULT_SAMPLES",
    "FRONTIER_METHOD",
    "METHODS",
    "SMC_METHOD",
    "HamiltonTarget",
    "EstimateResult",
    "estimate_path_count",
    "estimate_route_count",
    "hamilton_target",
]
