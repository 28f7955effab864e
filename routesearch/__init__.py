"""routesearch: shortest smooth routes through sets of orientations on SO(3).

Quaternions are scalar-first ``(w, x, y, z)`` throughout, as in the paper.

The public names below are imported lazily (PEP 562), so ``import routesearch.motion``
needs numpy only, and ``import routesearch`` does not load OR-Tools until a solver is used.

Everything a session needs is here: build a :class:`RouteProblem` from your orientations (or
a built-in set), hand it to a search, turn the route into motion, save it. The paper's study
(its data, the audit, the report) is under :mod:`routesearch.study`; lower-level pieces stay in
their modules (``routesearch.core``, ``routesearch.search``, ``routesearch.motion``,
``routesearch.io``).

Examples
--------
>>> from routesearch import RouteProblem, shortest_route
>>> r = shortest_route(RouteProblem("24-cell", metric="paper", start=1))
>>> r.status, r.labels[0], len(r.labels)
('OPTIMAL', 1, 12)
"""

from __future__ import annotations

import importlib

__version__ = "0.1.0"

# public name -> defining module: what a user needs, in the order a session uses it
_EXPORTS = {
    # the problem and where its orientations come from
    "RouteProblem": "search.problem",
    "OrientationSet": "core.orientations",
    "orientation_set": "core.orientations",
    "hopf_grid": "core.grids",
    "random_orientations": "core.grids",
    "load_orientation_set": "io.orientation_files",
    # searches, each taking the problem first
    "shortest_route": "search.solve",
    "count_optimal_routes": "search.counting",
    "iter_optimal_routes": "search.listing",
    "route_orbits": "search.listing",
    "rank_routes": "search.ranking",
    "least_turning_route": "search.lexicographic",
    "write_optimal_routes": "io.listing_files",
    "estimate_route_count": "search.estimate",
    # their results
    "SolveResult": "search.solve",
    "CountResult": "search.counting",
    "EstimateResult": "search.estimate",
    # motion
    "RouteMotion": "motion.interpolate",
    "NonstopMotion": "motion.nonstop",
    "write_samples": "io.samples",
    # route files
    "Route": "search.route",
    "route_from_labels": "search.route",
    "load_route": "io.routefile",
    "save_route": "io.routefile",
    "validate_route": "io.route_validation",
    # errors
    "RouteSearchError": "errors",
    "InvalidInputError": "errors",
    "InfeasibleRouteError": "errors",
    "RouteFileError": "errors",
    "OutputExistsError": "errors",
    "TooLargeError": "errors",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name: str):
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'routesearch' has no attribute {name!r}")
    value = getattr(importlib.import_module(f".{module}", __name__), name)
    globals()[name] = value  # cache: later lookups skip __getattr__
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))
