"""Independent references shared by the tests: brute force, Held-Karp, path counters, random sets.

None of these use routesearch's own search code: they are the ground truth the library is checked
against. Distances are computed here from the quaternions (``arccos |q_i . q_j|`` for the quotient
metric, ``arccos (q_i . q_j)`` for the paper metric).
"""

from __future__ import annotations

import itertools
from functools import cache
from pathlib import Path

import numpy as np

#: Two route lengths closer than this are equal (the library's LENGTH_TOL, restated).
TOL = 1e-9

#: The searches of the public API: each takes a RouteProblem first (the one way in).
SEARCHES = (
    "shortest_route",
    "count_optimal_routes",
    "iter_optimal_routes",
    "route_orbits",
    "rank_routes",
    "least_turning_route",
    "write_optimal_routes",
    "estimate_route_count",
)


def random_quaternions(n: int, seed: int) -> np.ndarray:
    """``n`` Haar-random unit quaternions ``(w, x, y, z)`` (normalised Gaussians), seeded."""
    return random_unit(np.random.default_rng(seed), n)


def random_unit(rng: np.random.Generator, n: int) -> np.ndarray:
    """``n`` Haar-random unit quaternions from the generator ``rng``."""
    q = rng.standard_normal((n, 4))
    return q / np.linalg.norm(q, axis=1)[:, None]


def close_pairs(n: int, seed: int, arc: float, symmetry: str | None) -> np.ndarray:
    """``n`` random orientations and, beside each, one turned by ``arc`` (S^3 arc) and then by
    a random rotation of the point group ``symmetry`` (body side, by scipy): pairs whose
    misorientation comes from the chord (|dot| near 1), not from arccos, through a group
    product's rounding."""
    from scipy.spatial.transform import Rotation

    from routesearch.core.point_groups import point_group

    rng = np.random.default_rng(seed)
    q = random_quaternions(n, seed)
    axis = rng.normal(size=(n, 3))
    axis /= np.linalg.norm(axis, axis=1, keepdims=True)
    turn = np.hstack([np.full((n, 1), np.cos(arc)), np.sin(arc) * axis])
    group = point_group(symmetry or "1").quaternions
    g = group[rng.integers(0, len(group), n)]
    xyzw = [1, 2, 3, 0]
    r = Rotation.from_quat(q[:, xyzw]) * Rotation.from_quat(turn[:, xyzw])
    moved = (r * Rotation.from_quat(g[:, xyzw])).as_quat()[:, [3, 0, 1, 2]]
    return np.vstack([q, moved])


def distances(q, metric: str) -> np.ndarray:
    """Pairwise arcs under ``metric``, from the quaternions alone."""
    d = np.clip(np.asarray(q) @ np.asarray(q).T, -1, 1)
    return np.arccos(np.abs(d) if metric == "quotient" else d)


def optimal_routes_brute_force(q, metric, start=None, end=None, closed=False):
    """All optimal routes (1-based tuples) and the optimum, by trying every permutation.

    ``start``/``end`` are 1-based; a closed tour is listed from ``start`` (default label 1).
    """
    w = distances(q, metric)
    n = len(w)
    perms = np.array(list(itertools.permutations(range(n))), dtype=np.int64)
    if closed:
        s = 0 if start is None else start - 1
        perms = perms[perms[:, 0] == s]
    if start is not None:
        perms = perms[perms[:, 0] == start - 1]
    if end is not None:
        perms = perms[perms[:, -1] == end - 1]
    length = w[perms[:, :-1], perms[:, 1:]].sum(axis=1)
    if closed:
        length = length + w[perms[:, -1], perms[:, 0]]
    best = length.min()
    opt = perms[length <= best + TOL] + 1
    return {tuple(r) for r in opt.tolist()}, float(best)


def shortest_length_brute_force(a, *, start=None, end=None, closed=False) -> float:
    """Shortest Hamiltonian path/tour length over every permutation (0-based ends)."""
    n = len(a)
    best = np.inf
    for p in itertools.permutations(range(n)):
        if (start is not None and p[0] != start) or (end is not None and p[-1] != end):
            continue
        p = np.array(p)
        nxt = np.roll(p, -1) if closed else p[1:]
        cur = p if closed else p[:-1]
        best = min(best, float(a[cur, nxt].sum()))
    return best


def held_karp(a, *, start=None, end=None, closed=False) -> float:
    """Shortest Hamiltonian path/tour length by dynamic programming over subsets (0-based)."""
    n = len(a)
    if closed:
        start, end = 0, None  # a tour may be rotated to begin anywhere
    full = (1 << n) - 1
    dp = np.full((1 << n, n), np.inf)
    for i in range(n):
        if start is None or i == start:
            dp[1 << i, i] = 0.0
    bits = 1 << np.arange(n)
    for mask in range(1, 1 << n):
        row = dp[mask]
        if not np.isfinite(row).any():
            continue
        # extend the best path ending at i by the step i -> j, for every j not yet visited
        cand = (row[:, None] + a).min(axis=0)
        for j in np.flatnonzero((mask & bits) == 0):
            m2 = mask | (1 << int(j))
            if cand[j] < dp[m2, j]:
                dp[m2, j] = cand[j]
    last = dp[full]
    if closed:
        return float((last + a[:, 0]).min())
    if end is not None:
        return float(last[end])
    return float(last.min())


def smallest_step_paths(w: np.ndarray, start=None, closed=False) -> int:
    """Directed Hamiltonian paths (or cycles from ``start``) of the smallest-distance graph of
    the distance matrix ``w``; ``start`` 0-based, a closed tour counted from 0 by default."""
    n = len(w)
    off = w[~np.eye(n, dtype=bool)]
    adj = np.abs(w - off.min()) < 1e-9
    np.fill_diagonal(adj, False)
    full = (1 << n) - 1
    s0 = 0 if (closed and start is None) else start

    @cache
    def count(mask, v):
        if mask == full:
            return 1 if not closed or adj[v, s0] else 0
        return sum(count(mask | 1 << u, u) for u in range(n) if not mask >> u & 1 and adj[v, u])

    starts = range(n) if s0 is None else [s0]
    return sum(count(1 << s, s) for s in starts)


def build_fast_report(out):
    """A fast report build (``fast=True``) into ``out``, with the committed benchmarks beside
    it so that their section and figure are built too; returns the ReportBuild."""
    import shutil

    from routesearch.study.report.build import build_report

    repo_reports = Path(__file__).resolve().parents[1] / "reports"
    (out / "figures").mkdir(parents=True, exist_ok=True)
    for rel in ("benchmarks.md", "benchmarks.json", "figures/scaling.png"):
        if (repo_reports / rel).is_file():
            shutil.copy(repo_reports / rel, out / rel)
    return build_report(out, fast=True, progress=False)


def random_walk_route(seed: int, n: int, step: float, *, flip_signs: bool = False) -> np.ndarray:
    """n unit quaternions, each a random rotation of S³ arc in [0.3, 1] · ``step`` from the last
    (random sign per node if ``flip_signs``): a route with random corners for motion tests."""
    from routesearch.core.quaternions import quaternion_multiply

    rng = np.random.default_rng(seed)
    q = [np.array([1.0, 0, 0, 0])]
    for _ in range(n - 1):
        axis = rng.normal(size=3)
        axis /= np.linalg.norm(axis)
        arc = step * rng.uniform(0.3, 1.0)
        r = np.concatenate([[np.cos(arc)], np.sin(arc) * axis])
        q.append(quaternion_multiply(q[-1], r) * (rng.choice([-1.0, 1.0]) if flip_signs else 1.0))
    return np.array(q)


def check_solve_result(p, r, optimum: float) -> None:
    """A shortest_route answer ``r`` to problem ``p`` against the true ``optimum``: a valid route
    (each orientation once, the fixed ends kept) whose length is its steps' sum on ``p.angles``,
    a lower bound no higher than the optimum, ``OPTIMAL`` only when the route is the optimum
    (all within :data:`TOL`), and the gap that goes with the status."""
    import math

    order = [k - 1 for k in r.labels]
    assert sorted(order) == list(range(p.n))
    if p.start is not None:
        assert order[0] == p.start
    if p.end is not None:
        assert order[-1] == p.end
    steps = list(zip(order[:-1], order[1:], strict=True))
    if p.closed:
        steps.append((order[-1], order[0]))
    assert abs(r.length - math.fsum(p.angles[i, j] for i, j in steps)) <= 1e-12
    assert r.lower_bound <= optimum + TOL
    assert r.length >= optimum - TOL
    assert r.status in ("OPTIMAL", "FEASIBLE")
    if r.status == "OPTIMAL":
        assert r.length <= optimum + TOL
        assert r.gap == 0.0
    else:
        assert abs(r.gap - (r.length - r.lower_bound)) <= 1e-12


def ruckig_duration(distance, w, a, j=None, va=0.0, vb=0.0) -> float:
    """ruckig's time-optimal duration of one degree of freedom over ``distance`` from speed
    ``va`` to ``vb`` under |v| <= w, |a| <= a (and |jerk| <= j), zero end accelerations: the
    reference for the motion's time laws (the test skips where ruckig is not installed)."""
    import pytest

    ruckig = pytest.importorskip("ruckig")
    inp = ruckig.InputParameter(1)
    inp.current_position, inp.current_velocity = [0.0], [float(va)]
    inp.target_position, inp.target_velocity = [float(distance)], [float(vb)]
    inp.max_velocity, inp.max_acceleration = [float(w)], [float(a)]
    inp.max_jerk = [float("inf") if j is None else float(j)]
    traj = ruckig.Trajectory(1)
    assert ruckig.Ruckig(1).calculate(inp, traj) == ruckig.Result.Working
    return traj.duration
