"""routesearch: shortest smooth routes through uniform lattices of orientations on SO(3).

Quaternions are scalar-first ``(w, x, y, z)`` throughout, as in the paper.

The public names below are imported lazily (PEP 562), so ``import routesearch.interpolate``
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
    "POLYTOPES": "polytopes",
    "OrientationSet": "polytopes",
    "as_orientation_set": "polytopes",
    "antipode_quotient": "polytopes",
    "canonical_sign": "polytopes",
    "orientation_set": "polytopes",
    "polytope_vertices": "polytopes",
    "load_orientation_set": "quatfile",
    # metrics and graph
    "METRICS": "graph",
    "angle_matrix": "graph",
    "distance_levels": "graph",
    "quotient_graph": "graph",
    "rotation_angle_matrix": "graph",
    "symbolic_angle": "graph",
    "LENGTH_TOL": "graph",
    "check_route_ends": "ends",
    # the paper
    "paper_vertices": "paper",
    "verify_table1": "paper",
    # solving
    "SolveResult": "solve",
    "BaselineResult": "solve",
    "shortest_route": "solve",
    "solve_complete_cpsat": "solve",
    "solve_routing_heuristic": "solve",
    # enumeration and estimation
    "CountResult": "enumeration",
    "WriteResult": "enumeration",
    "EnumerationInterrupted": "enumeration",
    "count_optimal_routes": "enumeration",
    "iter_optimal_routes": "enumeration",
    "optimal_route_array": "enumeration",
    "write_optimal_routes": "enumeration",
    "automorphism_group": "enumeration",
    "route_orbits": "enumeration",
    "EstimateResult": "estimate",
    "estimate_route_count": "estimate",
    "Claim": "audit",
    "audit_claims": "audit",
    "audit_text": "audit",
    "step_rotations": "audit",
    "twelve_readings": "audit",
    # route files
    "Route": "routefile",
    "load_route": "routefile",
    "save_route": "routefile",
    "route_from_labels": "routefile",
    "validate_route": "routefile",
    # the report (matplotlib is imported only when a report is built)
    "build_report": "report",
    "ReportBuild": "report",
    # interpolation
    "RouteMotion": "interpolate",
    "matrix_from_quaternion": "interpolate",
    "closed_form_quaternions": "interpolate",
    "xyzw_from_wxyz": "interpolate",
    "wxyz_from_xyzw": "interpolate",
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
