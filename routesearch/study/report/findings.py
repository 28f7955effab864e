"""The summary of findings: the notes sections left, the audit's verdicts replacing them."""

from __future__ import annotations

from routesearch.study.report.context import BuildContext

__all__ = ["TITLE", "build"]

TITLE = "Summary of findings"


def build(ctx: BuildContext) -> str:
    """The findings as a list (built after every section; placed after the introduction)."""
    merged = dict(ctx.notes)
    if ctx.audit_notes:
        # The audit's verdicts supersede the report's own remarks on the same claims.
        merged = {k: v for k, v in merged.items() if k not in ctx.audit_claim_ids}
        merged.update(ctx.audit_notes)
    if not merged:
        return ""
    return "\n".join([f"## {TITLE}\n", *(f"- {n}" for n in merged.values())]) + "\n"
