"""Motion along a route, in one import: rest-to-rest, its samples, its time law and formula (1).

The concepts live in their own modules, re-exported here for the callers of one entry point:

* :mod:`routesearch.motion.rest`: :class:`RouteMotion`, slerp per step with the quintic law;
* :mod:`routesearch.motion.timelaw`: :func:`time_law` and its peaks;
* :mod:`routesearch.motion.sampling`: :class:`MotionSamples`, :data:`COLUMNS`, :data:`UNITS`;
* :mod:`routesearch.motion.formula1`: the paper's closed form (1) and its findings;
* :mod:`routesearch.motion.nonstop`: :class:`NonstopMotion`, through the nodes without stopping.

Sample files are written by :mod:`routesearch.io.samples`. Everything here imports only numpy,
numba and the standard library.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from routesearch.motion.formula1 import (
    FORMULA_1_FINDINGS,
    algebraic_heaviside,
    closed_form_quaternions,
)
from routesearch.motion.rest import RouteMotion
from routesearch.motion.sampling import (
    BYTES_PER_SAMPLE,
    COLUMNS,
    UNITS,
    MotionSamples,
    estimate_sample_bytes,
)
from routesearch.motion.timelaw import time_law

if TYPE_CHECKING:
    from routesearch.motion.nonstop import NonstopMotion


def __getattr__(name: str):
    # the non-stop motion compiles numba kernels: imported only when asked for
    if name == "NonstopMotion":
        from routesearch.motion.nonstop import NonstopMotion

        return NonstopMotion
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = [
    "BYTES_PER_SAMPLE",
    "COLUMNS",
    "FORMULA_1_FINDINGS",
    "UNITS",
    "MotionSamples",
    "NonstopMotion",
    "RouteMotion",
    "algebraic_heaviside",
    "closed_form_quaternions",
    "estimate_sample_bytes",
    "time_law",
]
