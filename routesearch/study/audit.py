"""Claim-by-claim audit of what the paper says about routes, steps and vertex counts.

Each claim is recomputed from first principles (closed-form vertices, the paper's own
representatives and its printed Table 1, exact counting by :mod:`routesearch.search.counting`) and
given a verdict:

``holds``
    The number is right under the paper's own conventions (stated with the claim).
``does not hold``
    The number is wrong; the true figure is given.
``misprint``
    A typographical slip whose intended reading is clear from the paper itself and is right.

Conventions used for the paper's 24-cell claims: its twelve representatives λ(1)..λ(12) (with
the misprinted λ(3) corrected, see :func:`routesearch.study.paper.vertex_list_findings`), its
Table 1 metric ``arccos(λ(i)·λ(j))`` (the ``paper`` metric; the printed table agrees cell by cell),
routes starting at λ(1) as the paper's route does. The quotient metric ``arccos|λ(i)·λ(j)|`` is
reported alongside.

Examples
--------
>>> claims = audit_claims()
>>> sorted({c.verdict for c in claims}) == sorted(VERDICTS)
True
"""

from __future__ import annotations

import copy
import math
from dataclasses import asdict, dataclass, field
from functools import lru_cache

import numpy as np

from routesearch.core.angles import symbolic_angle
from routesearch.core.metrics import angle_matrix
from routesearch.core.orientations import orientation_set
from routesearch.core.polytopes import POLYTOPES, polytope_vertices
from routesearch.core.rotations import step_rotations
from routesearch.search.counting import count_optimal_routes
from routesearch.search.listing import iter_optimal_routes, route_orbits
from routesearch.search.tables import path_tables
from routesearch.study.paper import (
    paper_claims,
    printed_table1,
    vertex_list_findings,
)
from routesearch.study.readings import printed_table_angles, table_problem, twelve_readings

__all__ = [
    "VERDICTS",
    "Claim",
    "audit_claims",
    "audit_text",
]

VERDICTS = ("holds", "does not hold", "misprint")


@dataclass
class Claim:
    """One numeric claim of the paper and what the computation says about it."""

    id: str
    claim: str
    quote: str
    paper_value: object
    computed: object
    verdict: str
    explanation: str
    numbers: dict = field(default_factory=dict)

    def to_dict(self) -> dict:
        """JSON-ready dictionary."""
        return asdict(self)


def _sym(x: float) -> str:
    return symbolic_angle(float(x), max_denominator=60, tol=1e-8) or f"{float(x):.9g}"


# ------------------------------------------------------------------------------- the audit
def audit_claims() -> list[Claim]:
    """Recompute every numeric claim the paper makes about routes and steps.

    Returns
    -------
    list of Claim
        In the order the claims appear in the paper.

    Examples
    --------
    >>> {c.id: c.verdict for c in audit_claims()}["routes_total"]
    'holds'
    """
    return copy.deepcopy(list(_audit()))


def _claims_vertex_counts(pc: dict) -> list[Claim]:
    """Claims: vertex counts of the five polytopes (section 1)."""
    claims: list[Claim] = []
    printed = [
        ("тессеракт", 16, "tesseract"),
        ("шестнадцатичейник", 8, "16-cell"),
        ("двадцатичетырехчейник", 24, "24-cell"),
        ("двадцатичетырехчейник", 600, "24-cell"),
        ("шестисотичейник", 120, "600-cell"),
    ]
    true = {name: len(polytope_vertices(name)) for name in POLYTOPES}
    by_count = {v: k for k, v in true.items()}
    rows = []
    wrong_names = []
    for word, count, meant in printed:
        ok_name = true[meant] == count
        rows.append(
            {
                "printed_name": word,
                "printed_count": count,
                "named_polytope": meant,
                "its_vertices": true[meant],
                "polytope_with_that_count": by_count.get(count),
            }
        )
        if not ok_name:
            wrong_names.append((word, count, by_count.get(count)))
    counts_ok = sorted(c for _, c, _ in printed) == sorted(true.values())
    claims.append(
        Claim(
            id="vertex_counts",
            claim="The five centrally symmetric regular 4-polytopes have 16, 8, 24, 600 and 120 "
            "vertices",
            quote=pc["vertex_counts"]["quote"],
            paper_value=[c for _, c, _ in printed],
            computed=true,
            verdict="misprint"
            if counts_ok and wrong_names
            else ("holds" if counts_ok else "does not hold"),
            explanation=(
                "The five counts are right (computed from the closed-form vertices: "
                + ", ".join(f"{k} {v}" for k, v in true.items())
                + "). "
                + "".join(
                    f"The name printed with {c} vertices, «{w}» (24-cell), is a slip for the "
                    f"{p} («стодвадцатиячейник»), as the list of names later in the same "
                    "section shows. "
                    for w, c, p in wrong_names
                )
            ).strip(),
            numbers={"rows": rows},
        )
    )
    return claims


def _claims_vertex_list(pc: dict) -> list[Claim]:
    """Claims: twelve orientations after discarding antipodes; the printed vertex list."""
    claims: list[Claim] = []
    s24 = orientation_set("24-cell")
    findings = vertex_list_findings()
    claims.append(
        Claim(
            id="orientations_24cell",
            claim="Discarding the antipodal vertices of the 24-cell leaves twelve orientations",
            quote="После отбрасывания зеркально симметричных вершин остаются двенадцать вершин",
            paper_value=12,
            computed=len(s24),
            verdict="holds" if len(s24) == 12 else "does not hold",
            explanation=f"The antipode-quotient of the 24 vertices has {len(s24)} orientations.",
        )
    )
    if findings:
        f = findings[0]
        claims.append(
            Claim(
                id="vertex_list",
                claim="The twelve printed quaternions λ(1)..λ(12) are the twelve orientations",
                quote="3 - λ(3) = (0, 0, 0, 1), 4 - λ(4) = (0, 0, 0, 1)",
                paper_value=list(f.printed),
                computed=list(f.corrected),
                verdict="misprint",
                explanation=(
                    f"{f.reason}. Everything below uses the corrected λ({f.label}); readings "
                    "with the list exactly as printed are included in the 'twelve shortest' "
                    "search."
                ),
            )
        )
    return claims


def _claims_routes_total(pc: dict) -> list[Claim]:
    """Claims: 39,916,800 routes."""
    claims: list[Claim] = []
    s24 = orientation_set("24-cell")
    n = len(s24)
    n = len(s24)
    total = pc["routes_total"]["value"]
    readings = {
        "orderings with fixed start λ(1), directed: 11!": math.factorial(n - 1),
        "directed closed tours (rotations identified): 11!": math.factorial(n - 1),
        "orderings with free ends, directed: 12!": math.factorial(n),
        "orderings with free ends, a route and its reverse once: 12!/2": math.factorial(n) // 2,
        "closed tours up to rotation and reflection: 11!/2": math.factorial(n - 1) // 2,
    }
    match = [k for k, v in readings.items() if v == total]
    claims.append(
        Claim(
            id="routes_total",
            claim="There are 39,916,800 routes through the twelve orientations",
            quote=pc["routes_total"]["quote"],
            paper_value=total,
            computed=math.factorial(n - 1),
            verdict="holds" if match else "does not hold",
            explanation=(
                f"39,916,800 = 11! = the number of orderings of the twelve orientations that "
                f"start at a fixed one (λ(1), as the paper's route does); 11! is also the number "
                f"of directed closed tours. With free ends there are 12! = {math.factorial(n):,} "
                f"directed orderings ({math.factorial(n) // 2:,} up to reversal)."
            ),
            numbers=readings,
        )
    )
    return claims


def _claims_twelve_shortest(pc: dict) -> list[Claim]:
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
    # The sentence has two readings; each gets its own verdict (issue 14).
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


def _claims_paper_route(pc: dict) -> list[Claim]:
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
    steps_paper = [_sym(a_paper[a - 1, b - 1]) for a, b in zip(route[:-1], route[1:], strict=True)]
    steps_quot = [_sym(a_quot[a - 1, b - 1]) for a, b in zip(route[:-1], route[1:], strict=True)]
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
            computed={"length": _sym(length), "optimal_length": c_paper.optimal_length_symbol},
            verdict=(
                "holds"
                if valid and abs(length - c_paper.optimal_length) < 1e-9 and in_listing
                else "does not hold"
            ),
            explanation=(
                f"Its length {_sym(length)} equals the minimum {c_paper.optimal_length_symbol} "
                "(11 steps of the smallest distance π/3: a certificate that no route is "
                "shorter, under either metric, with or without a fixed start), and it is among "
                f"the {c_paper.count:,} optimal routes listed from λ(1) "
                f"(one of the {count_optimal_routes(s24, 'paper', start=1, end=route[-1]).count}"
                f" that end at λ({route[-1]}))."
            ),
        )
    )
    return claims


def _claims_step_rotations(pc: dict) -> list[Claim]:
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
            computed=[_sym(x) for x in body.angle],
            verdict=(
                "holds" if np.allclose(body.angle, math.pi / 3, atol=1e-9) else "does not hold"
            ),
            explanation=(
                "Each step is an arc of π/3 on S^3 (λ(i)·λ(j) = 1/2), and a unit quaternion "
                "cos(θ/2) + sin(θ/2) n rotates by θ = 2·arccos(1/2) = 2π/3: every step of the "
                f"route turns the body by {', '.join(f'{d:.6g}°' for d in ang_deg[:3])}, ... "
                f"(all {len(ang_deg)} steps {_sym(body.angle[0])} = 120°), in the body and "
                "the space frame alike. π/3 is the half-angle (the S^3 arc), not the rotation."
            ),
            numbers={
                "rotation_angles_deg": ang_deg.tolist(),
                "s3_arcs": [_sym(x) for x in body.arc],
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


def _claims_hundred_twenty_cell(pc: dict) -> list[Claim]:
    """Claims: 120-cell: 300 orientations."""
    claims: list[Claim] = []
    s120 = orientation_set("120-cell")
    claims.append(
        Claim(
            id="orientations_120cell",
            claim="With the 120-cell the number of orientations rises to 300",
            quote=pc["orientations_120cell"]["quote"],
            paper_value=pc["orientations_120cell"]["value"],
            computed=len(s120),
            verdict="holds"
            if len(s120) == pc["orientations_120cell"]["value"]
            else "does not hold",
            explanation=(
                f"The 120-cell has {len(polytope_vertices('120-cell'))} vertices, "
                f"{len(s120)} antipodal pairs."
            ),
        )
    )
    return claims


def _claims_renumbering(pc: dict) -> list[Claim]:
    """Claims: the renumbering 1↔0, 12↔1, ... used in formula (1) follows the route."""
    claims: list[Claim] = []
    route = pc["route"]["labels"]
    renum = {1: 0, 12: 1, 11: 2, 3: 3, 8: 4, 10: 5, 2: 6, 7: 7, 9: 8, 6: 9, 5: 10, 4: 11}
    follows = all(renum[lab] == k for k, lab in enumerate(route))
    claims.append(
        Claim(
            id="renumbering",
            claim="The renumbering 1↔0, 12↔1, 11↔2, 3↔3, 8↔4, 10↔5, 2↔6, 7↔7, 9↔8, 6↔9, 5↔10, "
            "4↔11 puts the route in order",
            quote="1 ↔ 0, 12 ↔ 1, 11 ↔ 2, 3 ↔ 3, 8 ↔ 4, 10 ↔ 5, 2 ↔ 6, 7 ↔ 7, 9 ↔ 8, 6 ↔ 9, "
            "5 ↔ 10, 4 ↔ 11",
            paper_value=renum,
            computed={lab: k for k, lab in enumerate(route)},
            verdict="holds" if follows else "does not hold",
            explanation="Position k of the route is the orientation renumbered k, for all 12."
            if follows
            else "The renumbering does not follow the route.",
        )
    )
    return claims


# The claims in the order they appear in the paper, one function each.
_CLAIM_SECTIONS = (
    _claims_vertex_counts,
    _claims_vertex_list,
    _claims_routes_total,
    _claims_twelve_shortest,
    _claims_paper_route,
    _claims_step_rotations,
    _claims_hundred_twenty_cell,
    _claims_renumbering,
)


@lru_cache(maxsize=1)
def _audit() -> tuple[Claim, ...]:
    pc = paper_claims()
    return tuple(c for section in _CLAIM_SECTIONS for c in section(pc))


def audit_text(claims: list[Claim] | None = None) -> str:
    """Plain-text report: one block per claim with its verdict.

    Examples
    --------
    >>> "routes_total" in audit_text()
    True
    """
    claims = audit_claims() if claims is None else claims
    out = []
    for c in claims:
        out.append(f"[{c.verdict.upper()}] {c.id}: {c.claim}")
        out.append(f"    paper: {c.paper_value}")
        out.append(f"    {c.explanation}")
    tally = {v: sum(c.verdict == v for c in claims) for v in VERDICTS}
    out.append(", ".join(f"{k}: {v}" for k, v in tally.items()))
    return "\n".join(out)
