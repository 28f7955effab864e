"""Estimating the number of optimal routes where exact counting cannot reach.

Four methods, chosen by ``method=`` of :func:`estimate_route_count` (default ``"auto"``:
``"frontier"`` on graphs of smallest steps with at most 6 neighbours per vertex, else ``"smc"``):
``"frontier"``, frontier dynamic programming over a vertex order, thinned to a budget of states
by unbiased resampling with a fitted guide (:mod:`.frontier`, :mod:`.frontier_guide`; exact when
nothing is thinned); ``"smc"``, sequential Monte Carlo over partial routes with pruning
(:mod:`.pruning`, :mod:`.forcing`, :mod:`.smc`); ``"twisted"``, smc with moves scored by a
fitted guess of their number of completions (:mod:`.twist`); ``"sis"``, the earlier sequential
importance sampling with independent probes (:mod:`.sis`). All but sis run as independent
batches on this process, on worker processes or on a Dask cluster (:mod:`.parallel`), with a
Student t interval over the batches (:mod:`.stats`).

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
from routesearch.search.estimate.result import (
    FRONTIER_METHOD,
    SMC_METHOD,
    TWISTED_METHOD,
    SMCEstimateResult,
)
from routesearch.search.estimate.sis import EstimateResult
from routesearch.search.estimate.target import HamiltonTarget, hamilton_target

__all__ = [
    "DEFAULT_SAMPLES",
    "FRONTIER_METHOD",
    "METHODS",
    "SMC_METHOD",
    "EstimateResult",
    "HamiltonTarget",
    "SMCEstimateResult",
    "TWISTED_METHOD",
    "estimate_path_count",
    "estimate_route_count",
    "hamilton_target",
]
