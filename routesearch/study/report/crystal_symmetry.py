"""Report section: routes under a crystal symmetry, against the plain route and the zone.

Two examples, 200 Haar-random orientations each
(:func:`routesearch.core.grids.random_orientations`, seeded): a cubic crystal (proper group
432) and a hexagonal one (622). Each is routed three ways, every route proved optimal for what
it solves:

* *plain*: the orientations as given, no symmetry (what a router without symmetry returns);
* *fundamental zone*: each orientation first reduced to its equivalent nearest the identity
  (:func:`~routesearch.core.point_groups.fundamental_representatives`, the zone orix and MTEX
  reduce into), then routed without symmetry;
* *symmetric*: the misorientation distance (``RouteProblem(..., symmetry=...)``).

The lengths compared are the rotation the body makes along each route (degrees).
"""

from __future__ import annotations

import math

import pandas as pd

from routesearch.core.grids import random_orientations
from routesearch.core.point_groups import fundamental_representatives
from routesearch.search.problem import RouteProblem
from routesearch.search.solve import shortest_route
from routesearch.study.report.context import BuildContext
from routesearch.study.report.markup import frame_markdown

__all__ = ["CASES", "TITLE", "build", "symmetry_rows"]

TITLE = "Routes under a crystal symmetry"

#: (name, proper point group, orientations, seed).
CASES = (("cubic", "432", 200, 1), ("hexagonal", "622", 200, 2))
#: Seconds each solve may take (each proves in a few seconds on an idle machine).
TIME_LIMIT = 300.0
#: Orientations per case in a fast build.
FAST_SIZE = 60


def _solve(problem: RouteProblem) -> tuple[float, str]:
    r = shortest_route(problem, time_limit=TIME_LIMIT)
    return math.degrees(r.total_rotation), r.status


def symmetry_rows(size: int | None = None) -> list[dict]:
    """One row per case: the three routes' total rotations (degrees) and their statuses;
    ``size`` orientations per case instead of the case's own (a fast build)."""
    rows = []
    for name, group, full, seed in CASES:
        n = full if size is None else size
        q = random_orientations(n, seed)
        plain, s0 = _solve(RouteProblem(q))
        zone, s1 = _solve(RouteProblem(fundamental_representatives(q, group)))
        sym, s2 = _solve(RouteProblem(q, symmetry=group))
        rows.append(
            {
                "case": name,
                "group": group,
                "orientations": n,
                "seed": seed,
                "plain_deg": round(plain, 4),
                "fundamental_zone_deg": round(zone, 4),
                "symmetric_deg": round(sym, 4),
                "plain_over_symmetric_pct": round(100.0 * (plain / sym - 1.0), 2),
                "zone_over_symmetric_pct": round(100.0 * (zone / sym - 1.0), 2),
                "status": "/".join(sorted({s0, s1, s2})),
            }
        )
    return rows


def build(ctx: BuildContext) -> str:
    """The table of the two examples and what it shows."""
    rows = symmetry_rows(FAST_SIZE if ctx.fast else None)
    frame = pd.DataFrame(rows)
    ctx.writer.csv("data/crystal_symmetry_routes.csv", frame)
    ctx.data["crystal_symmetry"] = rows
    shown = pd.DataFrame(
        {
            "crystal": [f"{r['case']} ({r['group']})" for r in rows],
            "orientations": [r["orientations"] for r in rows],
            "plain route": [f"{r['plain_deg']:.1f}°" for r in rows],
            "fundamental zone, plain": [f"{r['fundamental_zone_deg']:.1f}°" for r in rows],
            "symmetric route": [f"{r['symmetric_deg']:.1f}°" for r in rows],
            "plain / symmetric": [f"+{r['plain_over_symmetric_pct']:.1f} %" for r in rows],
            "zone / symmetric": [f"+{r['zone_over_symmetric_pct']:.1f} %" for r in rows],
            "status": [r["status"] for r in rows],
        }
    )
    cubic, hexagonal = rows
    zone_c, zone_h = cubic["zone_over_symmetric_pct"], hexagonal["zone_over_symmetric_pct"]
    return f"""A crystal looks the same after the rotations of its point group, so orientations
related by one are one orientation, and the distance between two is the *misorientation*: the
smallest rotation from one to any equivalent of the other. `--symmetry GROUP` (or
`RouteProblem(..., symmetry=GROUP)`) routes under it; every search (proofs, counts, listings,
estimates) then works on the misorientation.

Each case below is {cubic["orientations"]} Haar-random orientations (seeded), routed three
ways, each route proved optimal for the distance it solves: as given without symmetry; reduced
first to the fundamental zone (each orientation's equivalent nearest the identity) and then
routed without symmetry; and under the symmetry. The figures are the rotation the body makes
along the route.

{frame_markdown(shown)}

Without symmetry the route is {cubic["plain_over_symmetric_pct"]:.0f} % (cubic) and
{hexagonal["plain_over_symmetric_pct"]:.0f} % (hexagonal) longer than it need be. Reducing to
the fundamental zone first recovers most of that but not all: the zone's representatives of
two neighbours can lie on opposite faces of the zone, so the route still crosses it the long
way, {zone_c:.1f} % (cubic) and {zone_h:.1f} % (hexagonal) longer than the symmetric optimum.

Data: [`data/crystal_symmetry_routes.csv`](data/crystal_symmetry_routes.csv).
""" + (f"\n*Fast build: {FAST_SIZE} orientations per case.*\n" if ctx.fast else "")
