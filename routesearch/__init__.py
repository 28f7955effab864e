"""routesearch: shortest smooth routes through sets of orientations on SO(3).

Quaternions are scalar-first ``(w, x, y, z)`` throughout, as in the paper.

The public names below are imported lazily (PEP 562), so ``import routesearch.motion``
needs numpy only, and ``import routesearch`` does not load OR-Tools until a solver is used.

Examples
--------
>>> from routesearch import orientation_set, shortest_route
>>> r = shortest_route(orientation_set("24-cell"), "paper", start=1)
>>> r.status, r.labels[0], len(r.labels)
('OPTIMAL', 1, 12)
"""

from __future__ import annotations

import importlib

__version__ = "0.1.0"

# public name -> defining module
_EXPORTS = {
    # errors
    "RouteSearchError": "errors",
    "InvalidInputError": "errors",
    "InfeasibleRouteError": "errors",
    "RouteFileError": "errors",
    "OutputExistsError": "errors",
    "TooLargeError": "errors",
    # orientation sets
    "POLYTOPES": "core.polytopes",
    "OrientationSet": "core.orientations",
    "as_orientation_set": "core.orientations",
    "antipode_quotient": "core.orientations",
    "canonical_sign": "core.quaternions",
    "orientation_set": "core.orientations",
    "polytope_vertices": "core.polytopes",
    "load_orientation_set": "io.orientation_files",
    "grid_orientations": "core.grids",
    "group_orientations": "core.grids",
    "hopf_grid": "core.grids",
    "random_orientations": "core.grids",
    # metrics and graph
    "METRICS": "core.metrics",
    "angle_matrix": "core.metrics",
    "distance_levels": "core.metrics",
    "quotient_graph": "core.graph",
    "rotation_angle_matrix": "core.metrics",
    "symbolic_angle": "core.angles",
    "LENGTH_TOL": "core.metrics",
    "check_route_ends": "search.problem",
    # the paper
    "paper_vertices": "study.paper",
    "verify_table1": "study.paper",
    # solving
    "SolveResult": "search.solve",
    "BaselineResult": "search.solve",
    "shortest_route": "search.solve",
    "solve_complete_cpsat": "search.solve",
    "solve_routing_heuristic": "search.solve",
    # enumeration and estimation
    "RouteProblem": "search.problem",
    "CountResult": "search.counting",
    "WriteResult": "io.listing_files",
    "EnumerationInterrupted": "errors",
    "count_optimal_routes": "search.counting",
    "iter_optimal_routes": "search.listing",
    "optimal_route_array": "search.listing",
    "write_optimal_routes": "io.listing_files",
    "automorphism_group": "search.symmetry",
    "route_orbits": "search.listing",
    "EstimateResult": "search.estimate",
    "estimate_route_count": "search.estimate",
    "Claim": "study.audit",
    "audit_claims": "study.audit",
    "audit_text": "study.audit",
    "step_rotations": "core.rotations",
    "twelve_readings": "study.readings",
    # route files
    "Route": "io.routefile",
    "load_route": "io.routefile",
    "save_route": "io.routefile",
    "route_from_labels": "io.routefile",
    "validate_route": "io.routefile",
    # the report (matplotlib is imported only when a report is built)
    "build_report": "study.report.build",
    "ReportBuild": "study.report.build",
    # interpolation
    "write_samples": "io.samples",
    "RouteMotion": "motion.interpolate",
    "NonstopMotion": "motion.nonstop",
    "rank_routes": "search.ranking",
    "least_turning_route": "search.lexicographic",
    "matrix_from_quaternion": "core.quaternions",
    "closed_form_quaternions": "motion.interpolate",
    "xyzw_from_wxyz": "core.quaternions",
    "wxyz_from_xyzw": "core.quaternions",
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
