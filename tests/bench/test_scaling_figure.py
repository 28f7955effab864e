"""The scaling figure and the large-set case's measurements (bench/plot_scaling.py,
bench/case_scale.py).

References: numpy's least-squares polynomial fit for the slopes; for peak memory, children that
allocate known amounts (each child's own peak, not the largest of all so far).
"""

from __future__ import annotations

import json
import sys

import numpy as np
import pytest

from bench import plot_scaling as plot_module
from bench.case_scale import _child
from bench.plot_scaling import fitted_slope, plot_scaling

PNG = b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_fitted_slope_is_the_least_squares_line_in_logs(seed):
    rng = np.random.default_rng(seed)
    x = np.sort(rng.uniform(1e3, 1e5, 6))
    y = rng.uniform(0.1, 10.0) * x ** rng.uniform(0.5, 2.0) * rng.uniform(0.8, 1.25, 6)
    expected = np.polyfit(np.log(x), np.log(y), 1)[0]
    assert fitted_slope(x.tolist(), y.tolist()) == pytest.approx(expected, rel=1e-9)


def test_the_figure_draws_with_and_without_the_large_set_rows(tmp_path):
    scale = {
        "grids": ["random:4000:1", "random:8000:1", "random:16000:1"],
        "orientations": [4000, 8000, 16000],
        "seconds": [2.1, 3.4, 6.6],
        "limit_s": [1.5, 3, 6],
        "peak_mib": [180.0, 230.0, 330.0],
    }
    for scaling in ({"scale": scale}, {}):
        out = plot_scaling(scaling, tmp_path / "scaling.png")
        assert out.read_bytes()[:8] == PNG


def test_redrawing_merges_results_later_files_first(tmp_path, monkeypatch):
    seen = []
    monkeypatch.setattr(plot_module, "plot_scaling", lambda s, p: seen.append(s) or p)
    old = tmp_path / "old.json"
    new = tmp_path / "new.json"
    old.write_text(json.dumps({"scaling": {"solve": {"a": 1}, "scale": {"b": 1}}}))
    new.write_text(json.dumps({"scaling": {"scale": {"b": 2}}}))
    assert plot_module.main([str(tmp_path / "f.png"), str(old), str(new)]) == 0
    assert seen == [{"solve": {"a": 1}, "scale": {"b": 2}}]


def test_each_child_reports_its_own_peak_memory():
    big = [sys.executable, "-c", "import numpy as np; a = np.ones(50_000_000); print(a.sum())"]
    small = [sys.executable, "-c", "print(1)"]
    out, _, code, wall, peak_big = _child(big)
    assert code == 0 and out.strip() == "50000000.0" and wall > 0
    _, _, _, _, peak_small = _child(small)
    assert peak_big > 380  # 400 MB of ones, in MiB
    assert peak_small < 100  # not the largest child's peak
