"""Audit claims about routes: the twelve shortest routes, the paper's route, its step rotations."""

from __future__ import annotations

import math

import numpy as np

from routesearch.core.metrics import angle_matrix
from routesearch.core.orientations import orientation_set
from routesearch.core.rotations import step_rotations
from routesearch.search.counting import count_optimal_routes
from routesearch.search.listing import iter_optimal_routes, route_orbits
from routesearch.search.tables import path_tables
from routesearch.study.audit.claim import Claim, angle_symbol
from routesearch.study.paper import printed_table1
from routesearch.study.readings import printed_table_angles, table_problem, twelve_readings

__all__ = ["paper_route_claims", "step_rotation_claims", "twelve_shortest_claims"]


def twelve_shortest_claims(pc: dict) -> list[Claim]:
    """Claims: twelve shortest."""
    claims: list[Claim] = []
    s24 = orientation_set("24-cell")
    c_paper = count_optimal_routes(s24, "paper", start=1)
    c_quot = count_optimal_routes(s24, "quotient", start=1)
    w_table = printed_table_angles()
    t_table = path_tables(table_problem(w_table, "24-cell (printed Table 1)", 1, None, False))
    rows = twelve_readings()
    values = sorted({v for r in rows for v in (r["directed"], r["undirected"], r["orbits"])})
    twelve = [r for r in rows if 12 in (r["directed"], r["undirected"], r["orbits"])]
    o_paper = route_orbits(s24, "paper", start=1)
    # The sentence has two readings; each gets its own verdict.
    sentence = f"{pc['routes_total']['quote']}, {pc['shortest_count']['quote']}."
    no_twelve = (
        f"across {len(rows)} readings of the count (printed or corrected vertex list; paper or "
        "quotient metric; free ends, every fixed start, start λ(1) with every fixed end, closed "
        "tours; each counted directed, undirected and up to symmetry) the counts take "
        f"{len(values)} distinct values from {values[0]:,} to {values[-1]:,}, none of them 12"
        if not twelve
        else "readings giving 12: "
        + "; ".join(f"{r['vertices']}, {r['metric']}, {r['variant']}" for r in twelve)
    )
    readings = [
        {
            "reading": "the shortest routes are twelve (exactly twelve attain the minimum)",
            "verdict": "does not hold" if c_paper.count != 12 else "holds",
            "why": f"{c_paper.count:,} routes from λ(1) attain the minimum under the paper's "
            f"conventions ({c_quot.count:,} under the quotient metric); {no_twelve}",
        },
        {
            "reading": "twelve of the shortest routes can be picked out",
            "verdict": "holds" if c_paper.count >= 12 else "does not hold",
            "why": f"trivially: any 12 of the {c_paper.count:,} shortest routes; the sentence "
            "does not say which twelve or by what criterion",
        },
    ]
    claims.append(
        Claim(
            id="shortest_count",
            claim="Twelve shortest routes, read as: exactly twelve routes are shortest",
            quote=sentence,
            paper_value=pc["shortest_count"]["value"],
            computed=c_paper.count,
            verdict=readings[0]["verdict"],
            explanation=(
                "The sentence has two readings. (a) "
                f'"{readings[0]["reading"]}": {readings[0]["verdict"]}. (b) '
                f'"{readings[1]["reading"]}": {readings[1]["verdict"]}, {readings[1]["why"]}. '
                f"The verdict above is for (a). Under the paper's conventions (its "
                f"representatives, Table 1 metric, start at λ(1)) the minimum length is "
                f"{c_paper.optimal_length_symbol} (all 11 steps {c_paper.smallest_step_symbol}, "
                f"the smallest distance, so nothing is shorter) and {c_paper.count:,} routes "
                f"attain it (the printed Table 1 read cell by cell gives the same "
                f"{t_table.count:,}). Up to the {o_paper.group_order} symmetries of that "
                f"weighted graph they form {o_paper.orbits} classes. Under the quotient metric "
                f"{c_quot.count:,} routes from λ(1) are shortest. No reading gives 12: "
                f"{no_twelve}."
                if not twelve
                else f"Readings giving 12: {no_twelve}."
            ),
            numbers={
                "paper_metric_from_1": c_paper.count,
                "paper_metric_from_1_up_to_symmetry": o_paper.orbits,
                "printed_table1_from_1": t_table.count,
                "quotient_metric_from_1": c_quot.count,
                "readings_checked": len(rows),
                "readings_giving_12": twelve,
                "distinct_values": values[:50],
                "sentence_readings": readings,
            },
        )
    )
    return claims


def paper_route_claims(pc: dict) -> list[Claim]:
    """Claims: the route: valid, every step π/3, optimal."""
    claims: list[Claim] = []
    s24 = orientation_set("24-cell")
    n = len(s24)
    c_paper = count_optimal_routes(s24, "paper", start=1)
    route = pc["route"]["labels"]
    q = s24.quaternions
    valid = sorted(route) == list(range(1, n + 1))
    grid = printed_table1()
    printed_steps = [grid[a - 1][b - 1] for a, b in zip(route[:-1], route[1:], strict=True)]
    a_paper = angle_matrix(q, "paper")
    a_quot = angle_matrix(q, "quotient")
    steps_paper = [
        angle_symbol(a_paper[a - 1, b - 1]) for a, b in zip(route[:-1], route[1:], strict=True)
    ]
    steps_quot = [
        angle_symbol(a_quot[a - 1, b - 1]) for a, b in zip(route[:-1], route[1:], strict=True)
    ]
    all_third = all(s == "π/3" for s in steps_paper + steps_quot + printed_steps)
    claims.append(
        Claim(
            id="route_steps",
            claim="Along the route 1→12→11→3→8→10→2→7→9→6→5→4 every step is π/3 (Table 1)",
            quote=pc["step_angle"]["quote"],
            paper_value=pc["step_angle"]["value"],
            computed={
                "table1_printed": printed_steps,
                "paper_metric": steps_paper,
                "quotient_metric": steps_quot,
            },
            verdict="holds" if valid and all_third else "does not hold",
            explanation=(
                f"The route visits each of the {n} orientations once: {valid}. Its {n - 1} steps "
                f"in the printed Table 1: {', '.join(printed_steps)}; recomputed from the "
                f"(corrected) representatives under the paper metric: "
                f"{', '.join(steps_paper)}; under the quotient metric: {', '.join(steps_quot)}."
            ),
        )
    )
    length = float(sum(a_paper[a - 1, b - 1] for a, b in zip(route[:-1], route[1:], strict=True)))
    in_listing = any(
        r == tuple(route) for r in iter_optimal_routes(s24, "paper", start=1, end=route[-1])
    )
    claims.append(
        Claim(
            id="route_optimal",
            claim="The route used is one of the shortest",
            quote=pc["route"]["quote"],
            paper_value=pc["route"]["labels"],
            computed={
                "length": angle_symbol(length),
                "optimal_length": c_paper.optimal_length_symbol,
            },
            verdict=(
                "holds"
                if valid and abs(length - c_paper.optimal_length) < 1e-9 and in_listing
                else "does not hold"
            ),
            explanation=(
                f"Its length {angle_symbol(length)} equals the minimum "
                f"{c_paper.optimal_length_symbol} "
                "(11 steps of the smallest distance π/3: a certificate that no route is "
                "shorter, under either metric, with or without a fixed start), and it is among "
                f"the {c_paper.count:,} optimal routes listed from λ(1) "
                f"(one of the {count_optimal_routes(s24, 'paper', start=1, end=route[-1]).count}"
                f" that end at λ({route[-1]}))."
            ),
        )
    )
    return claims


def step_rotation_claims(pc: dict) -> list[Claim]:
    """Claims: successive rotations by π/3 about equally inclined axes."""
    claims: list[Claim] = []
    s24 = orientation_set("24-cell")
    route = pc["route"]["labels"]
    q = s24.quaternions
    body = step_rotations(q, route, frame="body")
    space = step_rotations(q, route, frame="space")
    ang_deg = np.degrees(body.angle)
    equal = all(np.allclose(np.abs(r.axis), 1 / math.sqrt(3), atol=1e-9) for r in (body, space))
    claims.append(
        Claim(
            id="rotation_angle",
            claim="The motion is a sequence of rotations by π/3",
            quote=pc["rotation_angle"]["quote"],
            paper_value=pc["rotation_angle"]["value"],
            computed=[angle_symbol(x) for x in body.angle],
            verdict=(
                "holds" if np.allclose(body.angle, math.pi / 3, atol=1e-9) else "does not hold"
            ),
            explanation=(
                "Each step is an arc of π/3 on S^3 (λ(i)·λ(j) = 1/2), and a unit quaternion "
                "cos(θ/2) + sin(θ/2) n rotates by θ = 2·arccos(1/2) = 2π/3: every step of the "
                f"route turns the body by {', '.join(f'{d:.6g}°' for d in ang_deg[:3])}, ... "
                f"(all {len(ang_deg)} steps {angle_symbol(body.angle[0])} = 120°), in the body and "
                "the space frame alike. π/3 is the half-angle (the S^3 arc), not the rotation."
            ),
            numbers={
                "rotation_angles_deg": ang_deg.tolist(),
                "s3_arcs": [angle_symbol(x) for x in body.arc],
            },
        )
    )
    claims.append(
        Claim(
            id="rotation_axes",
            claim="The rotation axes are equally inclined to the axes of the global frame",
            quote=pc["rotation_angle"]["quote"],
            paper_value="|cos| = 1/√3 with x, y and z",
            computed={
                "body": body.axis.round(12).tolist(),
                "space": space.axis.round(12).tolist(),
            },
            verdict="holds" if equal else "does not hold",
            explanation=(
                "Every step's rotation axis, in the body frame (conj(λ_i) λ_j) and in the "
                "space frame (λ_j conj(λ_i)), is (±1, ±1, ±1)/√3: it makes 54.7356° or "
                "125.264° (|cos| = 1/√3) with each global axis. "
                + ("All 22 axes check." if equal else "Some do not.")
            ),
            numbers={
                "body_axis_angles_deg": body.axis_angles_deg.round(4).tolist(),
                "space_axis_angles_deg": space.axis_angles_deg.round(4).tolist(),
            },
        )
    )
    return claims
