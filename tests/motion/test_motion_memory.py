"""Memory of a motion grows linearly with its nodes: no n x n structure between route and samples.

Measured with tracemalloc (numpy's arrays are traced) on a route of 4,000 nodes, where one
n x n float64 table would take 128 MB: the whole motion, planned and sampled, stays under a
linear ceiling well below that.
"""

from __future__ import annotations

import tracemalloc

import pytest
from helpers import random_walk_route

from routesearch.motion.nonstop import NonstopMotion
from routesearch.motion.rest import RouteMotion

N = 4000
#: Bytes per node allowed (the non-stop plan holds a few dozen candidate states per node).
PER_NODE = 24_000


@pytest.mark.parametrize("make", [NonstopMotion, RouteMotion])
def test_a_motion_holds_memory_linear_in_its_nodes(make):
    q = random_walk_route(3, N, 0.06)
    make(q[:20], shortest=True, omega_max=1.0, alpha_max=5.0)  # compiled kernels, imports
    tracemalloc.start()
    try:
        m = make(q, shortest=True, omega_max=1.0, alpha_max=5.0)
        m.sample(2001, at_nodes=True)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak < PER_NODE * N < 8 * N * N, f"{peak / 1e6:.1f} MB"
