"""The Python examples of the README and the docs run and say what they claim, checked
independently; the documentation site builds without a warning."""

import math
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from helpers import distances, held_karp, smallest_step_paths

ROOT = Path(__file__).resolve().parents[2]
README = ROOT / "README.md"
PAGES = [README, *sorted((ROOT / "docs").glob("*.md"))]


def _blocks(pages=PAGES) -> list[str]:
    text = "\n".join(p.read_text(encoding="utf-8") for p in pages)
    return re.findall(r"```python\n(.*?)```", text, re.S)


def _run(code: str) -> dict:
    ns: dict = {}
    exec(compile(code, "example", "exec"), ns)
    return ns


@pytest.mark.parametrize("index", range(len(_blocks())))
def test_python_examples_run(index):
    _run(_blocks()[index])


def test_readme_example_says_what_its_comments_claim():
    (code,) = _blocks([README])
    ns = _run(code)
    problem, r, m, w, c = ns["problem"], ns["r"], ns["m"], ns["w"], ns["c"]
    # r: proved optimal through all 100, and no shorter than an independent bound allows
    assert r.status == "OPTIMAL" and sorted(r.labels) == list(range(1, 101))
    assert r.length == pytest.approx(31.515853, abs=5e-7) and r.lower_bound <= r.length
    steps = np.arccos(
        np.clip(np.abs(np.einsum("ij,ij->i", r.quaternions[:-1], r.quaternions[1:])), 0, 1)
    )
    assert math.fsum(steps) == pytest.approx(r.length, abs=1e-9)
    assert problem.n == 100
    # the motion keeps its speed limit on the samples and lasts what the comment says
    assert np.max(np.linalg.norm(w, axis=1)) <= 1.0 + 1e-6
    assert m.duration == pytest.approx(69.511, abs=5e-4)
    # c: 4848 routes from label 1, the Hamiltonian paths of the π/3 graph (independent count)
    q = ns["paper"].quaternions
    assert c.exact and c.count == 4848 == smallest_step_paths(distances(q, "paper"), start=0)
    assert c.optimal_length_symbol == "11π/3"


def test_api_page_example_says_what_its_comments_claim():
    (code,) = [b for b in _blocks() if "iter_optimal_routes(p)" in b]
    ns = _run(code)
    p, r, c, q, best = ns["p"], ns["r"], ns["c"], ns["q"], ns["best"]
    w = distances(p.quaternions, "paper")
    assert c.exact and c.count == 4848 == smallest_step_paths(w, start=0)
    labels = np.asarray(r.labels)
    assert r.status == "OPTIMAL" and labels[0] == 1
    np.testing.assert_allclose(w[labels[:-1] - 1, labels[1:] - 1], math.pi / 3, atol=1e-12)
    assert abs(r.length - held_karp(w, start=0)) < 1e-9
    assert best.count == 4848 and len(best.top_routes) == 3
    assert q.shape == (3, 4)
    np.testing.assert_allclose(q[0], p.quaternions[labels[0] - 1], atol=1e-15)


def test_readme_names_the_two_commands_and_stays_short():
    text = README.read_text(encoding="utf-8")
    assert "make reports" in text and "make test" in text
    assert len(text.splitlines()) <= 150


def test_the_documentation_site_builds_without_warnings(tmp_path):
    out = subprocess.run(
        [sys.executable, "-m", "mkdocs", "build", "--strict", "-q", "-d", str(tmp_path / "site")],
        cwd=ROOT,
        capture_output=True,
        text=True,
    )
    assert out.returncode == 0, out.stderr
    assert (tmp_path / "site" / "index.html").exists()
