"""Every reading of the paper's "twelve shortest routes", counted exactly.

The sentence «Из 39 916 800 маршрутов … можно отобрать двенадцать кратчайших» leaves open which
routes are counted: which vertex list, which metric, which ends, directed or not, up to symmetry
or not. :func:`twelve_readings` counts every combination; the audit quotes the result.
"""

from __future__ import annotations

import copy
from functools import lru_cache

import numpy as np

from routesearch.core.angles import parse_angle_symbol
from routesearch.core.orientations import OrientationSet, orientation_set
from routesearch.search.counting import count_optimal_routes
from routesearch.search.listing import route_orbits
from routesearch.search.problem import RouteProblem
from routesearch.study.paper import paper_vertices, printed_table1

__all__ = ["printed_table_angles", "table_problem", "twelve_readings"]


def table_problem(w: np.ndarray, name: str, start, end, closed) -> RouteProblem:
    """A counting problem on an explicit distance matrix (the printed Table 1)."""
    return RouteProblem.from_angles(w, name, "paper", start=start, end=end, closed=closed)


def printed_table_angles() -> np.ndarray:
    """The printed Table 1 as radians (12 x 12), read cell by cell from its symbols."""
    grid = printed_table1()
    return np.array([[parse_angle_symbol(c) for c in row] for row in grid])


def twelve_readings() -> list[dict]:
    """Every count of shortest 24-cell routes under the readings one might give the paper.

    Vertex lists: the paper's representatives (corrected) and the list exactly as printed
    (λ(3) = λ(4)); metrics: ``paper`` (Table 1) and ``quotient``; routes: free ends, fixed
    start λ(s) for every s, start λ(1) with every end, closed tours; counted as directed
    sequences, undirected (reverse once) and up to the symmetries of the weighted graph.

    Returns
    -------
    list of dict
        ``vertices``, ``metric``, ``variant``, ``directed``, ``undirected``, ``orbits``,
        ``optimal_length``.

    Examples
    --------
    >>> rows = twelve_readings()
    >>> any(12 in (r["directed"], r["undirected"], r["orbits"]) for r in rows)
    False
    """
    return copy.deepcopy(_twelve_readings())


@lru_cache(maxsize=1)
def _twelve_readings() -> list[dict]:
    # about 6 s on this machine; cached because the audit, its CLI and its tests all need it
    sets = {
        "paper representatives (λ(3) corrected)": orientation_set("24-cell"),
        "vertex list as printed (λ(3) = λ(4))": OrientationSet(
            "24-cell (as printed)", paper_vertices(corrected=False), "printed list"
        ),
    }
    variants: list[tuple[str, dict]] = [("free ends", {}), ("closed tours", {"closed": True})]
    variants += [(f"start λ({s})", {"start": s}) for s in range(1, 13)]
    variants += [(f"start λ(1), end λ({t})", {"start": 1, "end": t}) for t in range(2, 13)]
    rows = []
    for vname, s in sets.items():
        for metric in ("paper", "quotient"):
            for label, kw in variants:
                c = count_optimal_routes(s, metric, **kw)
                o = route_orbits(s, metric, **kw)
                rows.append(
                    {
                        "vertices": vname,
                        "metric": metric,
                        "variant": label,
                        "directed": c.count,
                        "undirected": c.count_undirected,
                        "orbits": o.orbits,
                        "symmetries": o.group_order,
                        "optimal_length": c.optimal_length_symbol or c.optimal_length,
                        "all_steps_smallest": c.all_smallest,
                    }
                )
    return rows
