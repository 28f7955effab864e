"""Shortest routes: one entry point (:func:`shortest_route`) over the solvers of this package.

* :mod:`~routesearch.search.solve.dispatch` -- :func:`shortest_route`, which picks the solver;
* :mod:`~routesearch.search.solve.levels` -- the level method (certificate + CP-SAT on the
  distance levels), with its parts :mod:`~routesearch.search.solve.cpsat`,
  :mod:`~routesearch.search.solve.bounds`, :mod:`~routesearch.search.solve.rounding` and
  :mod:`~routesearch.search.solve.context`;
* :mod:`~routesearch.search.solve.result` -- :class:`SolveResult`, what every solver returns;
* :mod:`~routesearch.search.solve.exact` -- the exact solver for general sets (Held-Karp bound,
  alpha-nearness elimination, branch-and-cut with real-arithmetic bounds).
"""

from routesearch.search.solve.dispatch import METHODS, shortest_route
from routesearch.search.solve.result import SolveResult

__all__ = [
    "METHODS",
    "SolveResult",
    "shortest_route",
]
