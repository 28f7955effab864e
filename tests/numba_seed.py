"""Compile the numba functions of orix and of routesearch once, into ``NUMBA_CACHE_DIR``.

``make test`` runs this after installing, in two processes, so that the test workers start from a
warm copy (``conftest.py`` gives each worker its own cache directory, seeded from this one).
orix compiles about 26 s of numba code on its first import and routesearch's solver, estimator
and motion kernels about as much on their first calls; once here instead of once per worker.
It also keeps first-call compilation out of the tests that hold commands to their time limits
(a first run after an install compiles, as docs/contract.md says). Run as
``python tests/numba_seed.py [orix] [solve] [smc] [frontier] [motion]``.
"""

from __future__ import annotations

import numpy as np


def orix_kernels() -> None:
    """orix's conversions and products (compiled on import) and two compiled on first call."""
    import orix.io  # noqa: F401
    from orix.quaternion import Orientation, symmetry
    from orix.sampling import get_sample_fundamental

    sample = get_sample_fundamental(resolution=30, point_group=symmetry.O)
    orientations = Orientation(sample.data[:3], symmetry=symmetry.O)
    orientations.angle_with_outer(orientations)


def solve_kernels() -> None:
    """One small solve of each kind that runs compiled code: a stored matrix, a symmetry, and
    the arcs computed on demand, without and with a symmetry (the paths above ``DENSE_LIMIT``
    and the symmetric table's limit, forced here on small sets as their tests force them,
    since their functions compile for other argument types)."""
    import sys

    sys.modules["elkai"] = None  # LKH-3, where installed, would take the compiled search's place
    from routesearch import RouteProblem, random_orientations, shortest_route
    from routesearch.search.solve.exact import costs, solver

    shortest_route(RouteProblem(random_orientations(60, seed=1)), time_limit=20)
    shortest_route(RouteProblem(random_orientations(40, seed=2), symmetry="432"), time_limit=20)
    from routesearch.search.solve import dispatch

    limit, table = costs.DENSE_LIMIT, dispatch.SYMMETRIC_TABLE_MAX
    costs.DENSE_LIMIT = solver.DENSE_LIMIT = dispatch.DENSE_LIMIT = 0
    dispatch.SYMMETRIC_TABLE_MAX = 0  # misorientations on demand: the symmetric kernels
    try:
        shortest_route(RouteProblem(random_orientations(60, seed=3)), time_limit=20)
        p = RouteProblem(random_orientations(40, seed=4), symmetry="432")
        shortest_route(p, time_limit=20)
    finally:
        costs.DENSE_LIMIT = solver.DENSE_LIMIT = dispatch.DENSE_LIMIT = limit
        dispatch.SYMMETRIC_TABLE_MAX = table


def smc_kernels() -> None:
    """The sequential Monte Carlo estimator's kernels (the 600-cell's default method)."""
    from routesearch import RouteProblem, estimate_route_count

    estimate_route_count(RouteProblem("600-cell"), samples=200, seed=0)


def frontier_kernels() -> None:
    """The frontier estimator's kernels (the 120-cell's default method)."""
    from routesearch import RouteProblem, estimate_route_count

    estimate_route_count(RouteProblem("120-cell"), samples=200, seed=0)


def motion_kernels() -> None:
    """The non-stop motion's planning and sampling, with and without a jerk limit."""
    from routesearch import NonstopMotion, random_orientations

    q = random_orientations(30, seed=4)
    for jerk in (None, 100.0):
        motion = NonstopMotion(q, shortest=True, omega_max=1.0, alpha_max=5.0, jerk_max=jerk)
        motion.angular_velocity(np.linspace(0.0, motion.duration, 50))


if __name__ == "__main__":
    import sys

    # The parts are disjoint: make runs two processes side by side, one per core, with about
    # the same compile time each (measured alone: orix 26 s, solve 22 s, the estimators 23 s,
    # motion 9 s).
    parts = {
        "orix": orix_kernels,
        "solve": solve_kernels,
        "smc": smc_kernels,
        "frontier": frontier_kernels,
        "motion": motion_kernels,
    }
    for part in sys.argv[1:] or list(parts):
        parts[part]()
