"""Compile the numba functions of orix and of routesearch once, into ``NUMBA_CACHE_DIR``.

``make test`` runs this after installing, in one process, so that the test workers start from a
warm copy (``conftest.py`` gives each worker its own cache directory, seeded from this one).
orix compiles about 26 s of numba code on its first import and routesearch's solver, estimator
and motion kernels about as much on their first calls; once here instead of once per worker.
It also keeps first-call compilation out of the tests that hold commands to their time limits
(a first run after an install compiles, as docs/contract.md says). Run as
``python tests/numba_seed.py [orix] [routesearch]``.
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


def routesearch_kernels() -> None:
    """One small call of each search and motion that runs compiled code."""
    from routesearch import (
        NonstopMotion,
        RouteProblem,
        estimate_route_count,
        random_orientations,
        shortest_route,
    )

    plain = RouteProblem(random_orientations(60, seed=1))
    route = shortest_route(plain, time_limit=20)
    shortest_route(RouteProblem(random_orientations(40, seed=2), symmetry="432"), time_limit=20)
    for name in ("600-cell", "120-cell"):  # smc and frontier
        estimate_route_count(RouteProblem(name), samples=200, seed=0)
    for jerk in (None, 100.0):
        motion = NonstopMotion(
            route.quaternions, shortest=True, omega_max=1.0, alpha_max=5.0, jerk_max=jerk
        )
        motion.angular_velocity(np.linspace(0.0, motion.duration, 50))


if __name__ == "__main__":
    import sys

    # The two sets of functions are disjoint: make runs them side by side, one per core.
    parts = {"orix": orix_kernels, "routesearch": routesearch_kernels}
    for part in sys.argv[1:] or list(parts):
        parts[part]()
