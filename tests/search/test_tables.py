"""study.tables: the summaries the CLI and the report print, against closed forms."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from routesearch.study.paper import paper_vertices
from routesearch.study.tables import (
    markdown,
    markdown_table,
    metric_disagreements,
    polytope_summary,
)


def test_polytope_summary_matches_the_closed_forms():
    rows = {r["polytope"]: r for r in polytope_summary()}
    expected_arc = {
        "16-cell": math.pi / 2,
        "tesseract": math.pi / 3,
        "24-cell": math.pi / 3,
        "600-cell": math.pi / 5,
        # nearest 120-cell vertices: cos = (1 + 3√5) / 8
        "120-cell": math.acos((1 + 3 * math.sqrt(5)) / 8),
    }
    for name, arc in expected_arc.items():
        assert rows[name]["min_arc_rad"] == pytest.approx(arc, abs=1e-12)
        assert rows[name]["min_rotation_rad"] == pytest.approx(2 * arc, abs=1e-12)
        assert rows[name]["orientations"] * 2 == rows[name]["vertices"]


def test_metric_disagreements_are_exactly_the_negative_dot_products():
    v = paper_vertices()
    rows = metric_disagreements(v)
    dots = v @ v.T
    expected = {(i + 1, j + 1) for i in range(12) for j in range(i) if dots[i, j] < -1e-12}
    assert {(r["row"], r["col"]) for r in rows} == expected
    assert len(rows) == 16 and all(r["dot"] == pytest.approx(-0.5) for r in rows)


def test_markdown_renders_a_frame_with_empty_missing_cells():
    frame = pd.DataFrame({"a": [1, None, np.nan], "b": ["x", "y", "z"]}, dtype=object)
    assert markdown(frame).splitlines() == [
        "| a | b |",
        "| --- | --- |",
        "| 1 | x |",
        "|  | y |",
        "|  | z |",
    ]
    assert markdown_table(["a", "b"], [[1, None]]) == "| a | b |\n| --- | --- |\n| 1 |  |"
