"""The README's Python example runs and says what it claims, checked independently."""

import math
import re
from pathlib import Path

import numpy as np
from helpers import distances, smallest_step_paths

README = Path(__file__).resolve().parents[2] / "README.md"


def _blocks() -> list[str]:
    return re.findall(r"```python\n(.*?)```", README.read_text(encoding="utf-8"), re.S)


def test_readme_python_blocks_run():
    blocks = _blocks()
    assert blocks
    for code in blocks:
        exec(compile(code, "README.md", "exec"), {})


def test_readme_api_example_says_what_its_comments_claim():
    # The example the README shows (the block naming count_optimal_routes), with every value
    # it comments on recomputed here from the 24-cell quaternions, not taken from the library.
    (code,) = [b for b in _blocks() if "count_optimal_routes(" in b]
    ns: dict = {}
    exec(compile(code, "README.md", "exec"), ns)
    s, r, c, q = ns["s"], ns["r"], ns["c"], ns["q"]
    w = distances(s.quaternions, "paper")
    assert s.quaternions.shape == (12, 4)
    # c: 4848 routes from label 1, the Hamiltonian paths of the π/3 graph (independent count)
    assert c.exact and c.count == 4848 == smallest_step_paths(w, start=0)
    # r: proved optimal, from label 1 through all twelve, every step π/3
    labels = np.asarray(r.labels)
    assert r.status == "OPTIMAL" and labels[0] == 1
    assert sorted(labels.tolist()) == list(range(1, 13))
    np.testing.assert_allclose(w[labels[:-1] - 1, labels[1:] - 1], math.pi / 3, atol=1e-12)
    assert abs(r.length - 11 * math.pi / 3) < 1e-12
    # q: three unit quaternions; t = 0 is the first node of the route
    assert q.shape == (3, 4)
    np.testing.assert_allclose(np.linalg.norm(q, axis=1), 1.0, atol=1e-14)
    np.testing.assert_allclose(q[0], s.quaternions[labels[0] - 1], atol=1e-15)


def test_readme_names_the_two_commands():
    text = README.read_text(encoding="utf-8")
    assert "make reports" in text and "make test" in text
