"""One million samples of q(t) and R(t) along the paper's route, against scipy's Slerp.

Both sides get the same route (the paper's 1 → 12 → … → 4 on its representatives, whose
consecutive dot products are all cos(π/3) > 0, so the shorter arc and the route's own signs agree),
the same uniform node times on [0, T] and the same sample times. The baseline is scipy ``Slerp``
evaluated at times warped by the quintic law inside each step
(:func:`baselines.scipy_slerp_warped`). Both produce quaternions and rotation matrices; the row
notes the largest difference between the two sides' matrices.
"""

from __future__ import annotations

import numpy as np

from bench.baselines import scipy_slerp_warped
from bench.harness import measure, row, side, skipped_side
from routesearch import orientation_set
from routesearch.study.paper import paper_claims

__all__ = ["paper_route_quaternions", "run"]

DURATION = 11.0  # one time unit per step


def paper_route_quaternions() -> tuple[list[int], np.ndarray]:
    route = [int(x) for x in paper_claims()["route"]["labels"]]
    s = orientation_set("24-cell")
    return route, s.quaternions[[s.index(lab) for lab in route]]


def _ours(q: np.ndarray, times: np.ndarray):
    """A callable t -> (q(t), R(t)) from routesearch.motion.interpolate, or raise ImportError."""
    from routesearch.core.quaternions import matrix_from_quaternion
    from routesearch.motion.interpolate import RouteMotion

    def f(t):
        # Construction is inside the timing, as Slerp's is on the scipy side.
        qt = RouteMotion(q, shortest=False, times=times).quaternions(t)
        return qt, matrix_from_quaternion(qt)

    return f


def run(ctx) -> list[dict]:
    route, q = paper_route_quaternions()
    times = np.linspace(0.0, DURATION, len(q))
    n_main = 20_000 if ctx.quick else 1_000_000
    runs = 3 if ctx.quick else 7
    t_main = np.linspace(0.0, DURATION, n_main)
    base_name = (
        "scipy Slerp(times, Rotation.from_quat(q, scalar_first=True))(quintic-warped t)"
        " → as_quat, as_matrix"
    )
    tb = measure(lambda: scipy_slerp_warped(q, times, t_main), runs=runs, warmup=1)
    base = side(
        base_name, tb, proved_optimal=None, samples=n_main, short="scipy Slerp + quintic warp"
    )
    try:
        fn = _ours(q, times)
        fn(t_main[:10])
    except (ImportError, AttributeError) as exc:
        ours = skipped_side("routesearch.motion.interpolate", f"not available ({exc})")
        fn = None
    else:
        to = measure(lambda: fn(t_main), runs=runs, warmup=1)
        ours = side(OURS_NAME, to, proved_optimal=None, samples=n_main, short="interpolate")
        q_ours, r_ours = to.result
        q_sc, r_sc = tb.result
        diff = float(np.max(np.abs(np.asarray(r_ours) - r_sc)))
        norm_err = float(np.max(np.abs(np.linalg.norm(q_ours, axis=1) - 1.0)))
        ours["note"] = (
            f"max |R_routesearch - R_scipy| = {diff:.2e}; max | |q| - 1 | = {norm_err:.2e}"
        )
        ctx.facts["interpolation_vs_scipy_max_matrix_difference"] = diff
    rows = [row("interpolate", f"{n_main:,} samples of q(t) and R(t), paper route", ours, base)]

    # --- scaling: time against the number of samples ---
    sizes = (
        [1_000, 10_000, 100_000] if ctx.quick else [1_000, 10_000, 100_000, 1_000_000, 3_000_000]
    )
    sc = {"samples": sizes, "routesearch_s": [], "scipy_s": []}
    for n in sizes:
        tt = np.linspace(0.0, DURATION, n)
        r = 3 if n <= 1_000_000 else 1
        sc["scipy_s"].append(measure(lambda tt=tt: scipy_slerp_warped(q, times, tt), runs=r).median)
        sc["routesearch_s"].append(
            measure(lambda tt=tt: fn(tt), runs=r).median if fn is not None else None
        )
    ctx.scaling["interpolation"] = sc
    return rows


OURS_NAME = "RouteMotion(q, shortest=False, times=times).quaternions(t) → matrix_from_quaternion"
