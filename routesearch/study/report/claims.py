"""Report section: the paper's claims, one by one (the audit), and the two readings of "twelve"."""

from __future__ import annotations

import pandas as pd

from routesearch.study.audit import VERDICTS, audit_claims
from routesearch.study.readings import twelve_readings
from routesearch.study.report.context import BuildContext
from routesearch.study.report.markup import fmt_fixed, fmt_int, frame_markdown

__all__ = ["TITLE", "build"]

TITLE = "The paper's claims, one by one"


def _short(value) -> str:
    """A claim's paper/computed value in one table cell."""
    if isinstance(value, (list, tuple)) and value and all(v == value[0] for v in value):
        return f"{value[0]} (all {len(value)})" if len(value) > 1 else str(value[0])
    if isinstance(value, float):
        return fmt_fixed(value)
    if isinstance(value, int):
        return fmt_int(value)
    text = str(value)
    return text if len(text) <= 60 else "see below"


def _ranking(ctx: BuildContext) -> str:
    """How many routes from λ(1) are best under each ranking criterion, and the paper's place."""
    rows = ctx.data.get("motion_ranking", {}).get("paper_routes")
    if not rows:
        return "The ranking of the optima was not computed in this build."
    table = pd.DataFrame(
        [
            [
                f"{r['criterion']} ({r['unit']})",
                fmt_int(r["best_count"]),
                "yes" if r["paper"]["rank"] == 1 else f"no (rank {fmt_int(r['paper']['rank'])})",
            ]
            for r in rows
        ],
        columns=[
            "criterion",
            "routes from λ(1) at the best value",
            "the paper's route among them?",
        ],
    )
    twelve = [r["criterion"] for r in rows if r["best_count"] == 12]
    if twelve:
        ranks = {r["criterion"]: r["paper"]["rank"] for r in rows}
        among = [c for c in twelve if ranks[c] == 1]
        where = (
            "the paper's route is among them"
            if among
            else "the paper's route is not among them (rank "
            + ", ".join(fmt_int(ranks[c]) for c in twelve)
            + ")"
        )
        ctx.notes["twelve_by_criterion"] = (
            f'"Twelve shortest", read as "twelve can be picked out": ranked by '
            f"{', '.join(twelve)}, exactly 12 of the {fmt_int(rows[0]['count'])} shortest routes "
            f"from λ(1) are best; {where} ({ctx.section_ref('claims')})."
        )
    return (
        f"Ranked by the criteria of {ctx.section_ref('ranking')} (smaller is better):\n\n"
        + frame_markdown(table)
        + "\n\n"
        + (
            f"Exactly twelve are best under: {', '.join(twelve)}."
            if twelve
            else "No criterion singles out exactly twelve."
        )
    )


def _twelve(ctx: BuildContext, claim) -> str:
    """The sentence about "twelve shortest", its two readings, and the ranking's place."""
    readings = claim.numbers.get("sentence_readings", [])
    table = frame_markdown(
        pd.DataFrame(
            [
                [f"({chr(97 + k)})", r["reading"], f"**{r['verdict']}**", r["why"]]
                for k, r in enumerate(readings)
            ],
            columns=["", "reading", "verdict", "why"],
        )
    )
    rr = twelve_readings()
    ctx.writer.csv("data/twelve_readings.csv", pd.DataFrame(rr))
    hits = [r for r in rr if 12 in (r["directed"], r["undirected"], r["orbits"])]
    n = claim.computed
    return f"""### "Twelve shortest": two readings

> {claim.quote}

("Out of the 39,916,800 routes joining the twelve chosen vertices of the 24-cell, twelve shortest
can be picked out.") The sentence reads two ways, and they get different verdicts:

{table}

Every reading of the count that was tried ({len(rr)} combinations of vertex list, metric and
route variant, each counted directed, undirected and up to symmetry) is in
[`data/twelve_readings.csv`](data/twelve_readings.csv); {len(hits)} of them give 12.

**Which twelve?** Reading (b) needs a criterion that prefers some of the {fmt_int(n)} equal-length
routes to others. {_ranking(ctx)}
"""


def build(ctx: BuildContext) -> str:
    """Every claim with its verdict, quote and explanation; the readings of "twelve shortest"."""
    if ctx.fast:
        return "*Fast build: the audit was skipped (`--fast`); run the full build.*\n"
    claims = audit_claims()
    ctx.audit_claim_ids = {c.id for c in claims}
    ctx.data["audit"] = [c.to_dict() for c in claims]
    tally = ", ".join(f"{sum(c.verdict == v for c in claims)} {v}" for v in VERDICTS)
    table = pd.DataFrame(
        [
            [k, c.claim, _short(c.paper_value), _short(c.computed), f"**{c.verdict}**"]
            for k, c in enumerate(claims, 1)
        ],
        columns=["#", "claim", "paper says", "computed", "verdict"],
    )
    blocks = []
    for k, c in enumerate(claims, 1):
        quote = c.quote.replace("\n", " ")
        blocks.append(
            f"**{k}. {c.claim}** — **{c.verdict}** (`{c.id}`)\n\n> {quote}\n\n{c.explanation}\n"
        )
        if c.verdict != "holds":
            ctx.audit_notes[c.id] = f'Claim "{c.claim}": **{c.verdict}**. {c.explanation}'
    twelve = next((c for c in claims if c.id == "shortest_count"), None)
    readings = "" if twelve is None else "\n" + _twelve(ctx, twelve)
    return f"""`routesearch.audit_claims` recomputes every numeric claim the paper makes about the
polytopes, the routes and the steps, under the paper's own conventions (its representatives, its
Table 1 metric, routes from λ(1)), with the quotient metric alongside. Verdicts: {tally}.

{frame_markdown(table)}

{chr(10).join(blocks)}{readings}"""
