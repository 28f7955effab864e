"""Count of optimal routes of the 24-cell, both metrics, against listing-and-counting in networkx.

Variants: from λ(1) (the paper's start) and free ends (directed sequences). The baseline is
``networkx.all_simple_paths`` on the smallest-level subgraph (see :mod:`baselines`). Where it
finishes within its time limit it is measured and its count cross-checks routesearch's; where it
does not, its rate of Hamiltonian paths per second is extrapolated to routesearch's exact count
(and the row says so).
"""

from __future__ import annotations

import time

from bench.baselines import nx_hamiltonian_paths, smallest_level_subgraph
from bench.harness import measure, row, side, skipped_side
from routesearch import orientation_set

__all__ = ["VARIANTS", "run"]

#: (metric, start) pairs; start None = free ends.
VARIANTS = (("paper", 1), ("paper", None), ("quotient", 1), ("quotient", None))


def _ours_name(metric: str, start) -> str:
    s = f", start={start}" if start else ""
    cli = f" --start {start}" if start else ""
    return (
        f'count_optimal_routes(orientation_set("24-cell"), metric="{metric}"{s}); '
        f"CLI: routesearch enumerate --polytope 24-cell --metric {metric}{cli} --count-only"
    )


def run(ctx) -> list[dict]:
    try:
        from routesearch.search.counting import count_optimal_routes
    except ImportError as exc:
        count_optimal_routes = None
        missing = f"routesearch.search.counting not importable ({exc})"
    nx_limit = 2.0 if ctx.quick else 10.0
    oset = orientation_set("24-cell")
    rows = []
    for metric, start in VARIANTS:
        where = "from λ(1)" if start else "free ends, directed"
        work = f"count optimal routes, 24-cell, {metric} metric, {where}"
        # --- routesearch ---
        exact = None
        if count_optimal_routes is None:
            ours = skipped_side(_ours_name(metric, start), missing)
        else:
            t = measure(
                lambda m=metric, s=start: count_optimal_routes(oset, metric=m, start=s),
                runs=3 if ctx.quick else 5,
                warmup=1,
            )
            exact = t.result.count
            ours = side(
                _ours_name(metric, start),
                t,
                short="enumerate --count-only",
                proved_optimal="exact count",
                count=exact,
                note=f"{exact:,} optimal routes",
            )
        # --- networkx ---
        h = smallest_level_subgraph("24-cell", metric)
        sources = [start] if start else None
        name = (
            "networkx.all_simple_paths(H, s, others, cutoff=11) on the smallest-level subgraph, "
            + ("s = λ(1)" if start else "every s")
            + ", counting 12-node paths"
        )
        first = nx_hamiltonian_paths(h, sources, deadline=time.perf_counter() + nx_limit)
        if first["completed"]:
            t = measure(
                lambda h=h, s=sources: nx_hamiltonian_paths(h, s),
                runs=1 if ctx.quick else 3,
                max_seconds=3 * nx_limit,
            )
            t.times.insert(0, first["seconds"])
            found = t.result["found"]
            base = side(
                name,
                t,
                short="networkx.all_simple_paths",
                proved_optimal="exact count (complete listing)",
                note=f"ran to completion: {found:,} paths ({t.result['explored']:,} simple paths "
                "explored)",
                count=found,
            )
            if exact is not None and found != exact:
                base["note"] += f" — DISAGREES with routesearch ({exact:,})!"
        else:
            rate = first["found"] / first["seconds"]
            if exact is None:
                base = skipped_side(
                    name, f"did not finish in {nx_limit:g} s and no exact count to extrapolate to"
                )
            else:
                base = side(
                    name,
                    short="networkx.all_simple_paths",
                    median_s=exact / rate,
                    runs=1,
                    proved_optimal="would be exact; extrapolated",
                    extrapolated=True,
                    note=(
                        f"EXTRAPOLATED: stopped after {first['seconds']:.1f} s with "
                        f"{first['found']:,} of {exact:,} paths ({rate:,.0f} paths/s); "
                        f"time = {exact:,} / rate"
                    ),
                    paths_per_second=rate,
                    found_before_limit=first["found"],
                )
        rows.append(row("count", work, ours, base))
        ctx.facts.setdefault("optimal_route_counts_24cell", {})[f"{metric}, {where}"] = exact
    return rows
