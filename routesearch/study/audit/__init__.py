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

The package: :mod:`.claim` (the record), :mod:`.counts` and :mod:`.routes` (one function per
claim, in the order of the paper), this module (the run and its text).

Examples
--------
>>> claims = audit_claims()
>>> sorted({c.verdict for c in claims}) == sorted(VERDICTS)
True
"""

from __future__ import annotations

import copy
from functools import lru_cache

from routesearch.study.audit.claim import VERDICTS, Claim
from routesearch.study.audit.counts import (
    hundred_twenty_cell_claims,
    renumbering_claims,
    routes_total_claims,
    vertex_count_claims,
    vertex_list_claims,
)
from routesearch.study.audit.routes import (
    paper_route_claims,
    step_rotation_claims,
    twelve_shortest_claims,
)
from routesearch.study.paper import paper_claims

__all__ = ["CLAIM_SECTIONS", "VERDICTS", "Claim", "audit_claims", "audit_text"]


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


# The claims in the order they appear in the paper, one function each.
CLAIM_SECTIONS = (
    vertex_count_claims,
    vertex_list_claims,
    routes_total_claims,
    twelve_shortest_claims,
    paper_route_claims,
    step_rotation_claims,
    hundred_twenty_cell_claims,
    renumbering_claims,
)


@lru_cache(maxsize=1)
def _audit() -> tuple[Claim, ...]:
    pc = paper_claims()
    return tuple(c for section in CLAIM_SECTIONS for c in section(pc))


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
