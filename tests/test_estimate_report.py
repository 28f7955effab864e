"""The estimate section of the report renders from a live check and the stored studies."""

from __future__ import annotations

from types import SimpleNamespace

from routesearch.study.report.estimates_smc import build as estimate_section
from routesearch.study.report.estimates_smc import stored_study


def test_section_renders_and_records_its_data():
    ctx = SimpleNamespace(fast=True, data={})
    text = estimate_section(ctx)
    assert "### Estimates by sequential Monte Carlo" in text
    live = ctx.data["estimates_smc"]["live"]
    assert live["exact"] == 4848 and "the exact count 4,848 is inside" in text
    assert estimate_section(SimpleNamespace(fast=True, data={})) == text  # reproducible


def test_stored_studies_have_the_fields_the_section_reads():
    for name, keys in (
        ("estimate_large.json", {"case", "estimate", "ci_low", "ci_high", "command"}),
        ("estimate_coverage.json", {"case", "exact", "coverage", "z", "relative_bias"}),
        ("estimate_coverage_twisted.json", {"case", "exact", "coverage", "z", "relative_bias"}),
    ):
        study = stored_study(name)
        assert study is not None, f"{name} is missing from routesearch/study/data"
        assert study["rows"] and all(keys <= set(r) for r in study["rows"])
    assert stored_study("no-such-study.json") is None


def test_tail_note_is_computed_from_the_batches():
    from routesearch.study.report.estimates_smc import tail_note

    row = {"case": "x", "ess": 1.5, "batch_log10": [10.0, 10.0, 11.0, None], "batches": 4,
           "batches_positive": 3}  # fmt: skip
    note = tail_note(row)
    # 10^11 / (10^10 + 10^10 + 10^11) = 83 %
    assert "span 1e10.00 .. 1e11.00" in note and "carries 83%" in note and "3 of the 4" in note
    assert tail_note({"case": "y", "ess": 1.0, "batch_log10": [3.0]}) == ""
