"""Smoke test of the benchmark harness: a quick run writes well-formed reports.

No timing is asserted: the machine is shared and timings belong in reports/benchmarks.md.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


#: The module shares one costly fixture: its tests run on one process (pytest-xdist).
pytestmark = pytest.mark.xdist_group("bench")


@pytest.fixture(scope="module")
def quick_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("bench")
    proc = subprocess.run(
        [sys.executable, "-m", "bench", "--quick", "--only", "paper_search", "--out", str(out)],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=120,
    )
    return out, proc


def test_quick_run_writes_both_reports_and_figure(quick_run):
    out, proc = quick_run
    assert proc.returncode == 0, proc.stderr
    assert (out / "benchmarks.md").stat().st_size > 0
    assert (out / "figures" / "scaling.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_every_row_names_both_sides_and_their_runs_or_why_not(quick_run):
    out, _ = quick_run
    result = json.loads((out / "benchmarks.json").read_text(encoding="utf-8"))
    assert result["schema"] == "routesearch.benchmarks/1"
    assert result["machine"]["cpu_model"] and result["machine"]["python"]
    assert result["rows"]
    for r in result["rows"]:
        for key in ("routesearch", "baseline"):
            s = r[key]
            assert s["name"]
            if s["ran"]:
                assert s["median_s"] > 0 and s["runs"] >= 1
            else:
                assert s["note"].startswith("could not run:") and s["reason"]
        if r["routesearch"]["ran"] and r["baseline"]["ran"]:
            assert r["ratio"] == pytest.approx(
                r["baseline"]["median_s"] / r["routesearch"]["median_s"]
            )
        else:
            assert r["ratio"] is None


def test_brute_force_agrees_with_dynamic_programming_on_a_small_instance():
    """The numpy and Python brute forces against an independent Held-Karp count on 7 nodes."""
    import numpy as np

    from bench.case_paper_search import brute_force_numpy, brute_force_python

    rng = np.random.default_rng(5)
    a = rng.integers(1, 4, size=(7, 7)).astype(float)
    a = np.triu(a, 1) + np.triu(a, 1).T
    # Held-Karp with path counts from node 0 over subsets.
    n = len(a)
    best = {(1 << 0, 0): (0.0, 1)}
    for mask in range(1, 1 << n):
        for last in range(n):
            if (mask, last) not in best:
                continue
            length, cnt = best[mask, last]
            for nxt in range(n):
                if mask >> nxt & 1:
                    continue
                key = (mask | 1 << nxt, nxt)
                cand = length + a[last, nxt]
                old = best.get(key)
                if old is None or cand < old[0] - 1e-9:
                    best[key] = (cand, cnt)
                elif abs(cand - old[0]) <= 1e-9:
                    best[key] = (old[0], old[1] + cnt)
    full = (1 << n) - 1
    m = min(best[full, v][0] for v in range(1, n))
    count = sum(best[full, v][1] for v in range(1, n) if abs(best[full, v][0] - m) <= 1e-9)
    for res in (brute_force_numpy(a), brute_force_python(a, limit=10**6)):
        assert res["length"] == pytest.approx(m)
        assert res["count"] == count
        assert res["orderings"] == 720
