"""Audit claims about counts: vertices, the printed vertex list, routes in all, the 120-cell,
the renumbering."""

from __future__ import annotations

import math

from routesearch.core.orientations import orientation_set
from routesearch.core.polytopes import POLYTOPES, polytope_vertices
from routesearch.study.audit.claim import Claim
from routesearch.study.paper import vertex_list_findings

__all__ = [
    "hundred_twenty_cell_claims",
    "renumbering_claims",
    "routes_total_claims",
    "vertex_count_claims",
    "vertex_list_claims",
]


def vertex_count_claims(pc: dict) -> list[Claim]:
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


def vertex_list_claims(pc: dict) -> list[Claim]:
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


def routes_total_claims(pc: dict) -> list[Claim]:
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


def hundred_twenty_cell_claims(pc: dict) -> list[Claim]:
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


def renumbering_claims(pc: dict) -> list[Claim]:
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
