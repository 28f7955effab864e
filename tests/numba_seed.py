"""Compile the numba functions of orix and of routesearch once, into ``NUMBA_CACHE_DIR``.

``make test`` runs this after installing, in two processes, so that the test workers start from a
warm copy (``conftest.py`` gives each worker its own cache directory, seeded from this one).
orix compiles about 26 s of numba code on its first import and routesearch's solver, estimator
and motion kernels about as much on their first calls; once here instead of once per worker.
It also keeps first-call compilation out of the tests that hold commands to their time limits
(a first run after an install compiles, as docs/contract.md says). Run as
``python tests/numba_seed.py [orix] [solve] [smc] [frontier] [motion]``, and
``python tests/numba_seed.py beside-sources SEED`` to give the user's commands the same cache.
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
    _local_search_kernels()


def _local_search_kernels() -> None:
    """The iterated local search on each kind of costs, with kicks. The solves above reach the
    kicks only when their deadline leaves time after compiling, which a loaded machine does
    not (the kicks on costs under a symmetry, missed, cost a user's first large symmetric
    solve 7 s)."""
    from routesearch import random_orientations
    from routesearch.core.point_groups import point_group
    from routesearch.search.solve.exact import costs
    from routesearch.search.solve.exact.ils import ils_tour

    q = random_orientations(40, seed=5)
    g = point_group("432").quaternions
    for dense_limit, group in ((costs.DENSE_LIMIT, None), (0, None), (0, g)):
        limit, costs.DENSE_LIMIT = costs.DENSE_LIMIT, dense_limit
        try:
            c = costs.tour_costs(n=40, closed=False, start=None, end=None, q=q, group=group)
        finally:
            costs.DENSE_LIMIT = limit
        ils_tour(c, list(range(c.size)), kicks=32, deadline=float("inf"))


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


def copy_beside_sources(seed: str) -> int:
    """Copy a seed made in ``NUMBA_CACHE_DIR`` (``seed``) into the caches numba reads without
    it: ``__pycache__`` beside each compiled module, of routesearch and of orix. The files
    themselves (an index stamped with the module's source, and the machine code) are the same
    in both places, so copying them is compiling them; numba's own locator names the seed's
    folder of each module (a private function: if numba renames it, this fails loudly rather
    than copying nothing). Returns the number of files copied."""
    import importlib.util
    import shutil
    from pathlib import Path

    from numba.core.caching import _CacheLocator

    copied = 0
    for package in ("routesearch", "orix"):
        spec = importlib.util.find_spec(package)
        if spec is None or spec.origin is None:
            continue
        # one module of each folder: numba's folder name depends on the folder only
        for module in {p.parent: p for p in Path(spec.origin).parent.rglob("*.py")}.values():
            cached = Path(seed) / _CacheLocator.get_suitable_cache_subpath(str(module))
            if not cached.is_dir():
                continue
            target = module.parent / "__pycache__"
            target.mkdir(exist_ok=True)
            for f in cached.iterdir():
                shutil.copy2(f, target / f.name)
                copied += 1
    return copied


if __name__ == "__main__":
    import sys

    if sys.argv[1:2] == ["beside-sources"]:
        print(f"numba cache: {copy_beside_sources(sys.argv[2])} files beside the sources")
        sys.exit(0)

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
