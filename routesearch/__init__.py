"""routesearch: shortest smooth routes through uniform lattices of orientations on SO(3).

Quaternions are scalar-first ``(w, x, y, z)`` throughout, as in the paper.
"""

from .errors import (
    InfeasibleRouteError,
    InvalidInputError,
    OutputExistsError,
    RouteFileError,
    RouteSearchError,
    TooLargeError,
)
from .graph import (
    METRICS,
    angle_matrix,
    distance_levels,
    quotient_graph,
    rotation_angle_matrix,
    symbolic_angle,
)
from .paper import paper_vertices, verify_table1
from .polytopes import (
    POLYTOPES,
    OrientationSet,
    antipode_quotient,
    canonical_sign,
    orientation_set,
    polytope_vertices,
)

__version__ = "0.1.0"

__all__ = [
    "METRICS",
    "POLYTOPES",
    "InfeasibleRouteError",
    "InvalidInputError",
    "OrientationSet",
    "OutputExistsError",
    "RouteFileError",
    "RouteSearchError",
    "TooLargeError",
    "angle_matrix",
    "antipode_quotient",
    "canonical_sign",
    "distance_levels",
    "orientation_set",
    "paper_vertices",
    "polytope_vertices",
    "quotient_graph",
    "rotation_angle_matrix",
    "symbolic_angle",
    "verify_table1",
]
