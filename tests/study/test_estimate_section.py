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
    ):
        study = stored_study(name)
        assert study is not None, f"{name} is missing from bench/data"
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


def test_frontier_section_renders_records_and_compares():
    from routesearch.study.report.estimates_frontier import build

    ctx = SimpleNamespace(fast=True, data={})
    text = build(ctx)
    assert "### Estimates by frontier dynamic programming" in text
    d = ctx.data["estimates_frontier"]
    assert d["live_exact"]["exact"] and d["live_exact"]["count"] == d["live_exact"]["truth"]
    assert "the exact count inside the interval" in text or "OUTSIDE" in text
    assert build(SimpleNamespace(fast=True, data={})) == text  # reproducible
    for name in ("estimate_large_frontier.json", "estimate_coverage_frontier.json"):
        study = stored_study(name)
        assert study is not None and study["rows"], name


def test_comparison_says_plainly_when_two_estimates_disagree():
    from routesearch.study.report.estimates_frontier import compare_rows

    smc = {"estimate": 2e54, "ci_low": 6e53, "ci_high": 3.4e54, "command": "routesearch x"}
    frontier = {"estimate": 4e55, "ci_low": 3.4e55, "ci_high": 4.7e55}
    text = compare_rows(smc, frontier)
    assert "disagree" in text and "20 times as many" in text and "do not overlap" in text
    close = {"estimate": 3e54, "ci_low": 2e54, "ci_high": 4e54}
    assert "agrees" in compare_rows(smc, close)


def test_spread_note_is_computed_from_the_batches():
    from routesearch.study.report.estimates_frontier import spread_note

    row = {"case": "x", "ess": 1.2, "batches": 3, "batch_log10": [10.0, 10.0, 12.0]}
    note = spread_note(row)
    # 10^12 / (2 * 10^10 + 10^12) = 98.0 %, median 1e10.00
    assert "span 1e10.00 .. 1e12.00" in note and "median 1e10.00" in note
    assert "carries 98.0%" in note and "right-skewed" in note


def test_smc_rows_the_frontier_estimate_contradicts_are_marked_withdrawn():
    smc = stored_study("estimate_large.json")
    frontier = stored_study("estimate_large_frontier.json")
    assert smc is not None and frontier is not None
    (check,) = [r for r in frontier["rows"] if r["case"] == "120-cell quotient, free ends"]
    (row,) = [r for r in smc["rows"] if r["case"] == check["case"]]
    ctx = SimpleNamespace(fast=True, data={})
    text = estimate_section(ctx)

    def fig(r: dict) -> str:
        return f"{r['estimate']:.4g} (95% CI {r['ci_low']:.4g} .. {r['ci_high']:.4g})"

    # Next to the row in the table, and in words under it, with both figures from the files.
    (line,) = [t for t in text.splitlines() if t.startswith(f"| {row['case']} — ")]
    assert f"**withdrawn**: contradicted by the frontier estimate {fig(check)}" in line
    assert f"| {row['estimate']:.4g} | {row['ci_low']:.4g} .. {row['ci_high']:.4g} |" in line
    ratio = check["estimate"] / row["estimate"]
    assert (
        f"**Withdrawn:** {row['case']}: this figure, {fig(row)}, is contradicted by the frontier "
        f"estimate of the same count, {fig(check)} from `{check['command']}`, {ratio:.3g} times"
    ) in text
    assert ctx.data["estimates_smc"]["withdrawn"][row["case"]]["estimate"] == check["estimate"]
    # The 600-cell rows, which no frontier row checks, are not marked.
    assert all(not r["case"].startswith("600-cell") for r in smc["rows"]
               if r["case"] in ctx.data["estimates_smc"]["withdrawn"])  # fmt: skip


def test_withdrawn_needs_the_same_case_and_disjoint_intervals():
    from routesearch.study.report.estimates_smc import large_table, withdrawn

    check = {"case": "c", "estimate": 40.0, "ci_low": 30.0, "ci_high": 50.0}
    rows = [
        {"case": "c", "estimate": 2.0, "ci_low": 1.0, "ci_high": 3.0},
        {"case": "c (1 worker)", "estimate": 2.0, "ci_low": 1.0, "ci_high": 3.0},
        {"case": "c", "estimate": 20.0, "ci_low": 10.0, "ci_high": 31.0},  # overlaps
        {"case": "cd", "estimate": 2.0, "ci_low": 1.0, "ci_high": 3.0},  # another case
    ]
    marks = withdrawn(rows, [check])
    assert set(marks) == {"c", "c (1 worker)"} and marks["c"] is check
    assert withdrawn(rows[2:3], [check]) == {}
    row = {**rows[3], "case": "c", "relative_half_width": 0.5, "batches": 2, "population": 3,
           "seconds": 1.0, "command": "x"}  # fmt: skip
    assert "| c — **withdrawn**: contradicted by the frontier estimate 40 (95% CI 30 .. 50) |" in (
        large_table([row], marks=marks)
    )


def test_symmetry_section_renders_records_and_quotes_its_studies():
    from routesearch.study.report.estimates_symmetry import build

    ctx = SimpleNamespace(fast=True, data={})
    text = build(ctx)
    assert "### Fixing the ends by symmetry" in text
    live = ctx.data["estimates_symmetry"]["live"]
    assert live["truth"] == 15095808  # the enumerating counter's 24-cell (quotient) count
    inside = live["ci"][0] <= live["truth"] <= live["ci"][1]
    assert ("15,095,808, inside the interval" in text) == inside
    assert f"Symmetry: {live['symmetry'] or 'not used'}." in text
    assert build(SimpleNamespace(fast=True, data={})) == text  # reproducible
    for name in ("estimate_large_symmetry.json", "frontier_symmetry.json"):
        study = stored_study(name)
        assert study is not None and study["rows"], name
    large = stored_study("estimate_large_symmetry.json")["rows"][0]
    assert f"Symmetry: {large['symmetry']}." in text


def test_the_spread_table_marks_the_lowest_variance_of_each_graph():
    from routesearch.study.report.estimates_symmetry import spread_table

    rows = [
        {"case": "g", "n": 5, "budget": 3, "runs": 9, "way": w, "log10_mean": 1.0,
         "relative_variance": v, "sd_log10": 0.1, "zero_runs": 0}
        for w, v in (("free ends", 0.5), ("start fixed", 0.25), ("both ends fixed", 0.75))
    ]  # fmt: skip
    lines = spread_table({"rows": rows}).splitlines()
    assert "| g | 5 | 3 | 9 | start fixed | 1.000 | **0.25** | 0.100 | 0 |" in lines
    assert "| g | 5 | 3 | 9 | free ends | 1.000 | 0.5 | 0.100 | 0 |" in lines


def test_the_stored_studies_live_in_the_benchmarks_folder_not_in_the_package():
    from pathlib import Path

    import routesearch
    from routesearch.study.report.estimates_smc import STUDIES

    package_data = Path(routesearch.__file__).parent / "study" / "data"
    assert sorted(p.name for p in package_data.iterdir() if p.suffix in (".json", ".md", ".csv"))
    assert all(
        p.name.startswith("paper_") or p.name == "README.md"
        for p in package_data.iterdir()
        if p.suffix in (".json", ".md", ".csv")
    )
    assert STUDIES.name == "data" and STUDIES.parent.name == "bench"
    stored = sorted(p.name for p in STUDIES.glob("*.json"))
    assert "estimate_large.json" in stored and "frontier_symmetry.json" in stored
    assert all(stored_study(name) is not None for name in stored)
