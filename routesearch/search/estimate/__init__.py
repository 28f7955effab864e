"""Estimating the number of optimal routes where exact counting cannot reach.

:func:`estimate_route_count` takes a :class:`~routesearch.search.problem.RouteProblem` and an
:class:`EstimateOptions`, and returns an :class:`EstimateResult` whatever the method. Two
methods (:mod:`.methods` lists them), chosen by ``method=`` (default ``"auto"``: ``"frontier"``
on graphs of smallest steps with at most 6 neighbours per vertex, else ``"smc"``):

* ``"frontier"`` (:mod:`.frontier`): frontier dynamic programming over a vertex order, thinned
  to a budget of states by unbiased resampling with a fitted guide; exact when nothing is
  thinned;
* ``"smc"`` (:mod:`.smc`): sequential Monte Carlo over partial routes with pruning.

Both run as independent batches on this process, on worker processes or on a Dask cluster
(:mod:`.parallel`), with a Student t interval over the batches (:mod:`.stats`).

Examples
--------
>>> from routesearch import RouteProblem
>>> tesseract = RouteProblem("tesseract", metric="paper")
>>> r = estimate_route_count(tesseract, EstimateOptions(samples=400))
>>> r.ci_low <= 144 <= r.ci_high, r.exists
(True, True)
"""

from routesearch.search.estimate.api import estimate_path_count, estimate_route_count
from routesearch.search.estimate.methods import REGISTRY
from routesearch.search.estimate.options import DEFAULT_SAMPLES, METHODS, EstimateOptions
from routesearch.search.estimate.result import EstimateResult
from routesearch.search.estimate.target import HamiltonTarget, graph_target, hamilton_target

__all__ = [
    "DEFAULT_SAMPLES",
    "METHODS",
    "REGISTRY",
    "EstimateOptions",
    "EstimateResult",
    "HamiltonTarget",
    "estimate_path_count",
    "estimate_route_count",
    "graph_target",
    "hamilton_target",
]
