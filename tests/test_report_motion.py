"""The report section on ranking the optima and on non-stop motion, built in fast mode."""

from __future__ import annotations

import pytest

from routesearch.study.report import motion_ranking
from routesearch.study.report.context import BuildContext, ReportWriter


@pytest.mark.slow
def test_section_ranks_the_paper_routes_and_compares_the_motions(tmp_path):
    ctx = BuildContext(fast=True, writer=ReportWriter(tmp_path, tmp_path, force=False, own=set()))
    md = motion_ranking.build(ctx)
    rows = {r["criterion"]: r for r in ctx.data["motion_ranking"]["paper_routes"]}
    assert rows["turning"]["count"] == 4848
    assert rows["turning"]["best"] <= rows["turning"]["paper"]["value"]
    assert 1 <= rows["turning"]["paper"]["rank"] <= 4848
    for c in ctx.data["motion_ranking"]["comparison"]:
        assert c["speedup"] >= 1.5
        assert c["nonstop"]["peak_omega"] <= 1.0 + 1e-6 and c["nonstop"]["peak_alpha"] <= 10 + 1e-5
        assert c["node_error"] < 1e-9
    assert "| turning (rad) | 4,848 |" in md and "×1.8" in md
    assert [f.rel for f in ctx.figures] == [
        "figures/ranking_distributions.svg",
        "figures/nonstop_vs_rest.svg",
    ]
    assert "**Figure 1.**" in md and "**Figure 2.**" in md
    assert set(ctx.writer.written) == {
        "figures/ranking_distributions.svg",
        "figures/nonstop_vs_rest.svg",
        "data/ranking_paper_routes.csv",
    }
    csv = (tmp_path / "data/ranking_paper_routes.csv").read_text().splitlines()
    assert csv[0].startswith("criterion,unit,best,best_count") and len(csv) == 3
    assert motion_ranking.TITLE
