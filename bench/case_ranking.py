"""Ranking the equal-length optima by turning: the n³ triple table against plain numpy.

Row 1: the same 2²⁰ directed 24-cell quotient optima (the first blocks of the listing) ranked by
turning. Ours is :func:`routesearch.search.ranking.rank_routes` (one gather per triple from an
n³ table of turning angles); the baseline is what a numpy user writes first: gather each
route's quaternions, align their signs along the route, form the incoming and outgoing tangents
at every interior node and sum the arccos of their dot products. Both report the best value
and how many routes attain it; the row notes whether they agree.

Row 2: all 15,095,808 directed 24-cell quotient optima, listed and ranked (the issue's target:
within 10 s). The baseline is row 1's baseline extrapolated linearly from 2²⁰ routes plus the
same listing time (marked extrapolated).
"""

from __future__ import annotations

import time

import numpy as np

from bench.harness import measure, row, side
from routesearch.core.orientations import orientation_set
from routesearch.search.listing import iter_route_blocks
from routesearch.search.problem import RouteProblem
from routesearch.search.ranking import rank_routes

__all__ = ["numpy_turning", "run"]

SUBSET = 1 << 20
TOL = 1e-9


def numpy_turning(q: np.ndarray, routes: np.ndarray) -> np.ndarray:
    """Turning of each route (0-based labels) computed directly on the gathered quaternions."""
    p = q[routes]  # (m, n, 4)
    dots = np.einsum("mij,mij->mi", p[:, :-1], p[:, 1:])
    sign = np.concatenate([np.ones((len(p), 1)), np.cumprod(np.where(dots < 0, -1.0, 1.0), 1)], 1)
    p = p * sign[..., None]
    a, b, c = p[:, :-2], p[:, 1:-1], p[:, 2:]
    t_in = b * np.einsum("mij,mij->mi", a, b)[..., None] - a
    t_out = c - np.einsum("mij,mij->mi", b, c)[..., None] * b
    t_in /= np.linalg.norm(t_in, axis=-1, keepdims=True)
    t_out /= np.linalg.norm(t_out, axis=-1, keepdims=True)
    cos = np.clip(np.einsum("mij,mij->mi", t_in, t_out), -1.0, 1.0)
    return np.arccos(cos).sum(axis=1)


def _baseline(q, blocks):
    values = np.concatenate([numpy_turning(q, b) for b in blocks])
    best = values.min()
    return float(best), int(np.count_nonzero(values <= best + TOL))


def _ours(problem, blocks):
    r = rank_routes(problem, blocks, base=0, top=1)
    return r.best_value, r.best_count


def _all(problem):
    r = rank_routes(problem)
    return r.count, r.best_value, r.best_count


def run(ctx) -> list[dict]:
    name = "tesseract" if ctx.quick else "24-cell"
    problem = RouteProblem(orientation_set(name), metric="quotient")
    q = problem.quaternions
    t0 = time.perf_counter()
    _, _, gen = iter_route_blocks(problem, limit=SUBSET)
    blocks = [reps for _, reps, _ in gen]
    list_s = time.perf_counter() - t0
    m = sum(len(b) for b in blocks)
    runs = 2 if ctx.quick else 3
    to = measure(lambda: _ours(problem, blocks), runs=runs, warmup=1)
    tb = measure(lambda: _baseline(q, blocks), runs=runs)
    ours = side("rank_routes(problem, blocks, base=0)", to, short="rank_routes")
    base = side("numpy: gather, align signs, tangents, arccos, sum", tb, short="plain numpy")
    agree = abs(to.result[0] - tb.result[0]) < 1e-9 and to.result[1] == tb.result[1]
    ours["note"] = f"best {to.result[0]:.12g} rad × {to.result[1]}; baseline agrees: {agree}"
    rows = [row("ranking", f"rank {m:,} {name} quotient optima by turning", ours, base)]

    ta = measure(lambda: _all(problem), runs=1 if ctx.quick else 2)
    count, best, best_count = ta.result
    ours = side(
        "rank_routes(problem): list and rank every optimum",
        ta,
        short="list + rank_routes",
        note=f"{count:,} routes; best {best:.12g} rad × {best_count}",
    )
    scale = count / m
    base = side(
        "plain numpy, extrapolated from the row above, plus the listing",
        median_s=tb.median * scale + list_s * scale,
        runs=tb.runs,
        extrapolated=True,
        short="plain numpy (extrapolated)",
    )
    ctx.facts["ranking_all_24cell_quotient_s"] = ta.median
    rows.append(row("ranking", f"list and rank all {count:,} {name} quotient optima", ours, base))
    return rows
