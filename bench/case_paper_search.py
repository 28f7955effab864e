"""The paper's search: shortest route from λ(1) through the twelve 24-cell orientations.

The paper says the shortest routes were picked out of 11! = 39,916,800 orderings, i.e. a brute
force over every ordering of λ(2)..λ(12) after λ(1), under its Table 1 metric (``paper``). Two
brute-force baselines do exactly that:

* **numpy**: all 11! orderings, evaluated in 110 vectorised chunks of 9! (the first two steps fixed
  per chunk). This is cheap enough to run in full, so it is *measured*, not extrapolated, and it
  gives an independent count of the shortest orderings.
* **plain Python**: ``for p in itertools.permutations(range(1, 12))`` summing a list-of-lists
  lookup. Timed on a fixed prefix of the orderings and **extrapolated** linearly to all 11!.

routesearch answers the same question with ``shortest_route`` (length + proof) and
``count_optimal_routes`` (how many orderings reach it).
"""

from __future__ import annotations

import itertools
import math
import time

import numpy as np

from bench.harness import measure, row, side, skipped_side
from routesearch import orientation_set
from routesearch.core.metrics import angle_matrix

__all__ = ["brute_force_numpy", "brute_force_python", "run"]

N_ORDERINGS = math.factorial(11)
TOL = 1e-9


def _paper_angles() -> np.ndarray:
    return angle_matrix(orientation_set("24-cell").quaternions, "paper")


def brute_force_numpy(a: np.ndarray, *, chunks: int | None = None) -> dict:
    """Shortest length and number of shortest orderings from node 0 over all (n-1)! orderings.

    ``chunks`` limits the work to the first that many (second, third) node pairs, for a quick
    run; the result then covers only those chunks.
    """
    n = len(a)
    others = list(range(1, n))
    tail = np.array(list(itertools.permutations(range(n - 3))), dtype=np.intp)
    best, count, done = np.inf, 0, 0
    pairs = [(b, c) for b in others for c in others if b != c]
    for b, c in pairs[:chunks]:
        rest = np.array([x for x in others if x not in (b, c)], dtype=np.intp)
        perms = rest[tail]
        total = a[0, b] + a[b, c] + a[c, perms[:, 0]]
        for k in range(perms.shape[1] - 1):
            total += a[perms[:, k], perms[:, k + 1]]
        m = float(total.min())
        if m < best - TOL:
            best, count = m, 0
        if m < best + TOL:
            count += int((total < best + TOL).sum())
        done += len(perms)
    return {"length": best, "count": count, "orderings": done}


def brute_force_python(a: np.ndarray, *, limit: int) -> dict:
    """The same search in plain Python over the first ``limit`` orderings of itertools."""
    n = len(a)
    al = a.tolist()
    best, count, done = math.inf, 0, 0
    for p in itertools.islice(itertools.permutations(range(1, n)), limit):
        length = al[0][p[0]]
        prev = p[0]
        for x in p[1:]:
            length += al[prev][x]
            prev = x
        if length < best - TOL:
            best, count = length, 1
        elif length < best + TOL:
            count += 1
        done += 1
    return {"length": best, "count": count, "orderings": done}


def run(ctx) -> list[dict]:
    a = _paper_angles()
    rows = []
    work = "shortest route from λ(1), 24-cell, paper metric (Table 1)"

    # --- baselines -------------------------------------------------------------------------
    chunks = 3 if ctx.quick else None
    t_np = measure(lambda: brute_force_numpy(a, chunks=chunks), runs=1 if ctx.quick else 3)
    bf = t_np.result
    full = bf["orderings"] == N_ORDERINGS
    scale = N_ORDERINGS / bf["orderings"]
    np_name = "numpy brute force over all 11! orderings (110 vectorised chunks of 9!)"
    np_side = side(
        np_name,
        short="numpy brute force, all 11! orderings",
        median_s=t_np.median * scale,
        runs=t_np.runs,
        proved_optimal="yes (exhaustive)" if full else "n/a (partial run)",
        extrapolated=not full,
        note=(
            f"ran in full: shortest {bf['length'] / np.pi:.6g}π, {bf['count']:,} shortest "
            "orderings (the paper says twelve)"
            if full
            else f"{bf['orderings']:,} orderings timed, extrapolated ×{scale:.0f}"
        ),
        times_s=[round(t, 6) for t in t_np.times],
        orderings_timed=bf["orderings"],
        shortest_length=bf["length"],
        shortest_count=bf["count"] if full else None,
    )
    limit = 20_000 if ctx.quick else 300_000
    t_py = measure(lambda: brute_force_python(a, limit=limit), runs=1 if ctx.quick else 3)
    py_scale = N_ORDERINGS / limit
    py_side = side(
        "plain Python: for p in itertools.permutations(range(1, 12)) with list lookups",
        short="plain-Python brute force (itertools)",
        median_s=t_py.median * py_scale,
        runs=t_py.runs,
        proved_optimal="would be exhaustive; extrapolated",
        extrapolated=True,
        note=(
            f"EXTRAPOLATED: first {limit:,} orderings of 11! timed "
            f"(median {t_py.median:.3g} s), scaled ×{py_scale:.1f}"
        ),
        times_s=[round(t, 6) for t in t_py.times],
        orderings_timed=limit,
    )
    ctx.facts["paper_search_brute_force"] = {
        "orderings": N_ORDERINGS,
        "numpy_full_run": full,
        "shortest_length_rad": bf["length"],
        "shortest_length_over_pi": bf["length"] / np.pi,
        "shortest_orderings": bf["count"] if full else None,
    }

    # --- routesearch -----------------------------------------------------------------------
    try:
        from routesearch.search.solve import shortest_route
    except ImportError as exc:
        ours = skipped_side("routesearch.search.solve.shortest_route", f"not importable ({exc})")
    else:
        t = measure(
            lambda: shortest_route("24-cell", metric="paper", start=1),
            runs=3 if ctx.quick else 5,
            warmup=1,
        )
        res = t.result
        ours = side(
            'shortest_route("24-cell", metric="paper", start=1); '
            "CLI: routesearch solve --polytope 24-cell --metric paper --start 1",
            t,
            short="solve",
            proved_optimal=res.status == "OPTIMAL",
            note=f"length {res.length / np.pi:.6g}π; proof: {res.proof}",
        )
        if full and abs(res.length - bf["length"]) > 1e-7:
            ours["note"] += " — DISAGREES with brute force!"
    rows.append(row("paper search", work + ": shortest length", ours, np_side))
    rows.append(row("paper search", work + ": shortest length", ours, py_side))

    try:
        from routesearch.search.counting import count_optimal_routes
    except ImportError as exc:
        ours_c = skipped_side(
            "routesearch.search.counting.count_optimal_routes", f"not importable ({exc})"
        )
    else:
        t = measure(
            lambda: count_optimal_routes(orientation_set("24-cell"), metric="paper", start=1),
            runs=3 if ctx.quick else 5,
            warmup=1,
        )
        cnt = t.result.count
        ours_c = side(
            'count_optimal_routes(orientation_set("24-cell"), metric="paper", start=1); '
            "CLI: routesearch enumerate --polytope 24-cell --metric paper --start 1 --count-only",
            t,
            short="enumerate --count-only",
            proved_optimal="exact count",
            note=f"{cnt} optimal routes from λ(1)",
            count=cnt,
        )
        if full and cnt != bf["count"]:
            ours_c["note"] += f" — DISAGREES with brute force ({bf['count']})!"
    rows.append(row("paper search", work + ": number of shortest orderings", ours_c, np_side))
    rows.append(row("paper search", work + ": number of shortest orderings", ours_c, py_side))
    return rows


if __name__ == "__main__":  # pragma: no cover - manual use
    t0 = time.perf_counter()
    print(brute_force_numpy(_paper_angles()), time.perf_counter() - t0)
