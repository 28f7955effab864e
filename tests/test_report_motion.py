"""The report section on ranking the optima and on non-stop motion, built in fast mode."""

from __future__ import annotations

import types
from pathlib import Path

import pytest

from routesearch.study.report.motion_ranking import motion_ranking_section


class _Writer:
    def __init__(self, root: Path):
        self.root = root
        self.files: dict[str, object] = {}

    def figure(self, rel, fig):
        import matplotlib.pyplot as plt

        path = self.root / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        fig.savefig(path)
        plt.close(fig)
        self.files[rel] = path

    def csv(self, rel, header, rows):
        self.files[rel] = (header, rows)


@pytest.mark.slow
def test_section_ranks_the_paper_routes_and_compares_the_motions(tmp_path):
    ctx = types.SimpleNamespace(fast=True, writer=_Writer(tmp_path), data={})
    md = motion_ranking_section(ctx)
    rows = {r["criterion"]: r for r in ctx.data["motion_ranking"]["paper_routes"]}
    assert rows["turning"]["count"] == 4848
    assert rows["turning"]["best"] <= rows["turning"]["paper"]["value"]
    assert 1 <= rows["turning"]["paper"]["rank"] <= 4848
    for c in ctx.data["motion_ranking"]["comparison"]:
        assert c["speedup"] >= 1.5
        assert c["nonstop"]["peak_omega"] <= 1.0 + 1e-6 and c["nonstop"]["peak_alpha"] <= 10 + 1e-5
        assert c["node_error"] < 1e-9
    assert "| turning (rad) | 4,848 |" in md and "×1.8" in md
    assert set(ctx.writer.files) == {
        "figures/ranking_distributions.png",
        "figures/nonstop_vs_rest.png",
        "data/ranking_paper_routes.csv",
    }
    assert (tmp_path / "figures/nonstop_vs_rest.png").read_bytes()[:4] == b"\x89PNG"
