"""Non-stop motion: sampling against scipy's RotationSpline, retiming against toppra.

Row 1: build the motion and take 10⁶ samples of q(t) and ω(t) along the paper's route. Ours is
:class:`routesearch.motion.nonstop.NonstopMotion` (great arcs and corner blends, or the retimed
spline, the faster, under ω_max = 1 rad/s, α_max = 10 rad/s²); the baseline is scipy
``RotationSpline`` (C² cubic in rotation vectors) through the same nodes at the same node times,
sampled at the same times for q and angular rate. Different curves: the row compares the cost.

Row 2: the time-optimal retiming of the C² spline through the paper's route (the non-stop
motion's spline candidate, :mod:`routesearch.motion.spline_timing`). toppra (TOPP-RA, Pham &
Pham 2018) takes the path as a one-degree-of-freedom path p(s) = s with the second-order
constraint α = J'(s) ṡ² + J(s) s̈ inside a polyhedral inner approximation of the ball
|α| <= α_max (:data:`FACETS` face normals, scaled so the polyhedron lies inside the ball) and the
speed limit as a varying velocity bound |ṡ| <= ω_max / |J(s)|. Ours treats the ball exactly.
Both on the same grid; the row notes both motion times.

Row 3: the non-stop motion through the 36,864 orientations of the Hopf grid r = 3 in a greedy
nearest-neighbour order (:mod:`bench.route_order`; any order serves to time the motion) with
10⁶ samples, against scipy's RotationSpline through the same nodes at our node times. The
rest-to-rest laws against ruckig are :mod:`bench.case_laws`.
"""

from __future__ import annotations

import numpy as np

from bench.harness import measure, row, side, skipped_side
from routesearch.core.quaternions import angular_velocity_from_quaternion
from routesearch.motion.nonstop import NonstopMotion
from routesearch.motion.path import QuaternionSpline
from routesearch.motion.spline_timing import SplineTiming
from routesearch.study.paper import paper_vertices

__all__ = ["run"]

PAPER_ROUTE = [1, 12, 11, 3, 8, 10, 2, 7, 9, 6, 5, 4]
OMEGA_MAX, ALPHA_MAX = 1.0, 10.0
FACETS = 200


def _route() -> np.ndarray:
    return paper_vertices()[[k - 1 for k in PAPER_ROUTE]]


def _ours(q, t):
    m = NonstopMotion(q, shortest=False, omega_max=OMEGA_MAX, alpha_max=ALPHA_MAX)
    qt, qd, _ = m.quaternion_derivatives(t)
    return qt, angular_velocity_from_quaternion(qt, qd)


def _scipy(q, node_times, t):
    from scipy.spatial.transform import Rotation, RotationSpline

    sp = RotationSpline(node_times, Rotation.from_quat(q, scalar_first=True))
    return sp(t).as_quat(scalar_first=True), sp(t, 1)


def _ball_facets(k: int) -> tuple[np.ndarray, float]:
    """k Fibonacci face normals and the factor r/α putting {d·w <= r} inside the unit ball."""
    i = np.arange(k) + 0.5
    z = 1 - 2 * i / k
    phi = np.pi * (1 + 5**0.5) * i
    d = np.column_stack([np.sqrt(1 - z * z) * np.cos(phi), np.sqrt(1 - z * z) * np.sin(phi), z])
    probe = np.random.default_rng(0).normal(size=(200_000, 3))
    probe /= np.linalg.norm(probe, axis=1, keepdims=True)
    gap = np.arccos(np.clip((probe @ d.T).max(axis=1), -1, 1)).max()
    return d, float(np.cos(gap * 1.05))  # 5% margin on the sampled covering angle


def _toppra_time(q, grid_per_step: int):
    import toppra as ta
    import toppra.algorithm as algo
    import toppra.constraint as constraint
    from toppra.interpolator import AbstractGeometricPath

    sp = QuaternionSpline(q)
    length = float(sp.length[0])

    def jac(s):
        s = np.clip(np.atleast_1d(np.asarray(s, dtype=float)), 0.0, length)
        qq, dq, ddq = sp.evaluate(s, route=0)
        return (
            angular_velocity_from_quaternion(qq, dq),
            angular_velocity_from_quaternion(qq, ddq),
        )

    class Path(AbstractGeometricPath):
        def __call__(self, ss, order=0):
            ss = np.atleast_1d(np.asarray(ss, dtype=float))
            out = ss[:, None] if order == 0 else np.full((len(ss), 1), 1.0 if order == 1 else 0.0)
            return out

        @property
        def dof(self):
            return 1

        @property
        def path_interval(self):
            return np.array([0.0, length])

    def inv_dyn(p, v, a):
        j, dj = jac(p[0])
        return dj[0] * v[0] ** 2 + j[0] * a[0]

    d, factor = _ball_facets(FACETS)
    acc = constraint.SecondOrderConstraint(
        inv_dyn, lambda p: d, lambda p: np.full(len(d), ALPHA_MAX * factor), dof=1
    )

    def vlim(s):
        w = OMEGA_MAX / np.linalg.norm(jac(s)[0][0])
        return np.array([[-w, w]])

    vel = constraint.JointVelocityConstraintVarying(vlim)
    grid = np.linspace(0.0, length, (len(q) - 1) * grid_per_step + 1)
    inst = algo.TOPPRA([vel, acc], Path(), gridpoints=grid, parametrizer="ParametrizeConstAccel")
    traj = inst.compute_trajectory(0, 0)
    ta.setup_logging("WARNING")
    # toppra enforces the constraints at its grid points only: measure them between
    t = np.linspace(0.0, traj.duration, 20_001)
    s, sd, sdd = (np.asarray(traj(t, k))[:, 0] for k in (0, 1, 2))
    j, dj = jac(s)
    w = np.linalg.norm(j, axis=1) * np.abs(sd)
    a = np.linalg.norm(dj * (sd * sd)[:, None] + j * sdd[:, None], axis=1)
    return float(traj.duration), float(w.max() / OMEGA_MAX), float(a.max() / ALPHA_MAX)


def run(ctx) -> list[dict]:
    q = _route()
    n = 20_000 if ctx.quick else 1_000_000
    runs = 2 if ctx.quick else 3
    m = NonstopMotion(q, shortest=False, omega_max=OMEGA_MAX, alpha_max=ALPHA_MAX)
    t = np.linspace(0.0, m.duration, n)
    to = measure(lambda: _ours(q, t), runs=runs, warmup=1)
    ours = side(
        "NonstopMotion(q, shortest=False, omega_max=1, alpha_max=10) → quaternions(t), "
        "angular_velocity(t)",
        to,
        samples=n,
        short="NonstopMotion",
    )
    try:
        tb = measure(lambda: _scipy(q, m.times, t), runs=runs, warmup=1)
    except ImportError as exc:
        base = skipped_side("scipy RotationSpline", str(exc))
    else:
        base = side(
            "RotationSpline(node_times, Rotation.from_quat(q, scalar_first=True))"
            " → sp(t), sp(t, 1)",
            tb,
            samples=n,
            short="scipy RotationSpline",
        )
        peak = float(np.linalg.norm(tb.result[1], axis=1).max())
        base["note"] = f"not limit-aware: peak |ω| {peak:.3f} rad/s at our node times"
    rows = [row("nonstop", f"{n:,} samples of q(t) and ω(t), paper route", ours, base)]

    grid = 16 if ctx.quick else 64
    ct = measure(
        lambda: (
            SplineTiming(
                q, closed=False, omega_max=OMEGA_MAX, alpha_max=ALPHA_MAX, resolution=grid
            ).end
        ),
        runs=3,
    )
    ours = side(
        f"SplineTiming(q, omega_max=1, alpha_max=10, resolution={grid}).end (exact ball "
        "|α| <= α_max)",
        ct,
        short="spline retiming",
        motion_time_s=ct.result,
        note=f"the non-stop motion itself ({m.method}) takes {m.duration:.4f} s",
    )
    try:
        tt = measure(lambda: _toppra_time(q, grid), runs=1 if ctx.quick else 3)
    except ImportError as exc:
        base = skipped_side("toppra TOPPRA", f"toppra not installed ({exc})")
    else:
        base = side(
            f"toppra TOPPRA, 1-dof path, {FACETS}-facet inner polyhedron of the α ball",
            tt,
            short="toppra",
        )
        dur, rw, ra = tt.result
        base["motion_time_s"] = dur
        base["note"] = (
            f"motion time {dur:.4f} s vs ours {ct.result:.4f} s; on 20,001 samples toppra's "
            f"peak |ω|/ω_max = {rw:.6f}, |α|/α_max = {ra:.6f} (ours are <= 1 by construction)"
        )
        ctx.facts["nonstop_time_ours_s"] = ct.result
        ctx.facts["nonstop_time_toppra_s"] = dur
    rows.append(
        row(
            "nonstop", f"time-optimal retiming, paper route, {grid} grid steps per step", ours, base
        )
    )
    rows.append(_scale_row(ctx))
    return rows


def _scale_row(ctx) -> dict:
    """The non-stop motion through a Hopf grid in a nearest-neighbour order, 10⁶ samples."""
    from bench.route_order import nearest_neighbour_order
    from routesearch.core.grids import hopf_grid

    level, n = (2, 100_000) if ctx.quick else (3, 1_000_000)
    grid = hopf_grid(level)
    q = grid[nearest_neighbour_order(grid)]

    def ours_run():
        m = NonstopMotion(q, shortest=True, omega_max=OMEGA_MAX, alpha_max=ALPHA_MAX)
        t = np.linspace(0.0, m.duration, n)
        qt, qd, _ = m.quaternion_derivatives(t)
        return m, angular_velocity_from_quaternion(qt, qd)

    to = measure(ours_run, runs=1)
    m = to.result[0]
    ours = side(
        f"NonstopMotion(hopf:{level} in a nearest-neighbour order, omega_max=1, alpha_max=10) "
        f"→ {n:,} samples of q(t), ω(t)",
        to,
        samples=n,
        short="NonstopMotion",
        motion_time_s=m.duration,
        note=f"{len(q):,} nodes, {m.method}, stops at {len(m.stops):,}; lower bound "
        f"{m.report()['lower_bound_s']:.1f} s",
    )
    t = np.linspace(0.0, m.duration, n)
    try:
        tb = measure(lambda: _scipy(np.asarray(m.nodes), m.times, t), runs=1)
    except ImportError as exc:
        base = skipped_side("scipy RotationSpline", str(exc))
    else:
        base = side(
            "RotationSpline(node_times, ...) → sp(t), sp(t, 1) at our node times",
            tb,
            samples=n,
            short="scipy RotationSpline",
            note="not limit-aware",
        )
    return row("nonstop", f"{len(q):,} nodes (Hopf r = {level}), {n:,} samples", ours, base)
