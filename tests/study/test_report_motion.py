"""The report section on ranking the optima and on non-stop motion, built in fast mode."""

from __future__ import annotations

import json

import pytest

from routesearch.study.report import motion_ranking
from routesearch.study.report.context import BuildContext, ReportWriter


@pytest.mark.slow
def test_section_ranks_the_paper_routes_and_compares_the_motions(tmp_path):
    ctx = BuildContext(fast=True, writer=ReportWriter(tmp_path, tmp_path, force=False, own=set()))
    ctx.sections = {"ranking": (7, motion_ranking.TITLE)}
    md = motion_ranking.build(ctx)
    # No measured time in the data that goes to the reproducible report.json.
    assert '"seconds"' not in json.dumps(ctx.data, default=str)
    rows = {r["criterion"]: r for r in ctx.data["motion_ranking"]["paper_routes"]}
    assert rows["turning"]["count"] == 4848
    assert rows["turning"]["best"] <= rows["turning"]["paper"]["value"]
    assert 1 <= rows["turning"]["paper"]["rank"] <= 4848
    for c in ctx.data["motion_ranking"]["comparison"]:
        assert c["speedup"] >= 1.5
        assert c["nonstop"]["time_s"] <= c["rest_optimal"]["time_s"]  # never slower than stops
        assert c["nonstop"]["peak_omega"] <= 1.0 + 1e-6 and c["nonstop"]["peak_alpha"] <= 10 + 1e-5
        assert c["rest_optimal"]["peak_alpha"] <= 10 + 1e-9
        assert c["node_error"] < 1e-9
        assert c["lower_bound_s"] <= c["nonstop"]["time_s"]
    for r in ctx.data["motion_ranking"]["across_alpha"]:
        assert r["lower_bound_s"] <= r["nonstop_s"] <= r["rest_s"]
    assert "| turning (rad) | 4,848 |" in md and "×1.8" in md
    assert set(ctx.writer.written) == {
        "figures/ranking_distributions.svg",
        "figures/nonstop_vs_rest.svg",
        "figures/nonstop_across_alpha.svg",
        "data/ranking_paper_routes.csv",
    }
    assert "<svg" in (tmp_path / "figures/nonstop_vs_rest.svg").read_text(encoding="utf-8")
    # The figures numbered and referenced from the text.
    assert [f.number for f in ctx.figures] == [1, 2, 3]
    assert all(f"[Figure {k}](#figure-{k})" in md for k in (1, 2, 3))
