"""The metrics' names and their check, below every module that measures with them.

:mod:`routesearch.core.metrics` measures (and re-exports these); the k-d trees of
:mod:`routesearch.core.neighbours`, which :mod:`routesearch.core.point_groups` queries, check a
metric's name too, and importing it from :mod:`~routesearch.core.metrics` (which imports the
point groups) would make a cycle.
"""

from __future__ import annotations

from routesearch.errors import InvalidInputError, shown

__all__ = ["METRICS", "check_metric"]

METRICS: tuple[str, ...] = ("quotient", "paper")


def check_metric(metric: str) -> str:
    """Return ``metric`` if it is one of :data:`METRICS`, else raise a clear error.

    Examples
    --------
    >>> check_metric("paper")
    'paper'
    """
    if metric not in METRICS:
        raise InvalidInputError(
            f"unknown metric {shown(metric)}; accepted: {', '.join(METRICS)}", param="metric"
        )
    return metric
