"""The graph of smallest steps: the neighbour search agrees with the dense level table."""

from __future__ import annotations

import numpy as np
import pytest

from routesearch.core.grids import grid_orientations
from routesearch.search.estimate.steps import DENSE_STEPS, smallest_steps
from routesearch.search.problem import RouteProblem


def _tilted_pairs(n: int, seed: int) -> np.ndarray:
    """Random orientations with every second one a tiny rotation of the one before, and its
    sign flipped (an antipodal representative): many near ties, all at the smallest step."""
    rng = np.random.default_rng(seed)
    q = rng.normal(size=(n, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    turn = np.array([np.cos(0.01), np.sin(0.01), 0.0, 0.0])
    w0, x0, y0, z0 = q[0::2].T
    w1, x1 = turn[0], turn[1]
    q[1::2] = -np.stack([w0 * w1 - x0 * x1, w0 * x1 + x0 * w1, y0 * w1 - z0 * x1,
                         z0 * w1 + y0 * x1], axis=1)  # fmt: skip
    return q


CASES = {
    "600-cell": lambda: RouteProblem("600-cell"),
    "24-cell paper": lambda: RouteProblem("24-cell", metric="paper"),
    "tesseract": lambda: RouteProblem("tesseract"),
    "hopf:1": lambda: RouteProblem(grid_orientations("hopf:1")),
    "random 400": lambda: RouteProblem(grid_orientations("random:400:3")),
    "tilted pairs": lambda: RouteProblem(_tilted_pairs(300, 1)),
    "cubic symmetry": lambda: RouteProblem(grid_orientations("random:120:5"), symmetry="432"),
}


@pytest.mark.parametrize("name", sorted(CASES))
def test_the_neighbour_search_finds_exactly_the_smallest_level(name):
    dense = smallest_steps(CASES[name](), dense=True)
    near = smallest_steps(CASES[name](), dense=False)  # a fresh problem: no table behind it
    assert near.value == pytest.approx(dense.value, abs=1e-12)
    assert near.rows.tolist() == dense.rows.tolist() and near.cols.tolist() == dense.cols.tolist()
    assert dense.rows.size > 0


def test_a_large_set_builds_no_dense_table():
    p = RouteProblem(grid_orientations("random:2100:2"))
    assert p.n > DENSE_STEPS
    g = smallest_steps(p)
    assert "angles" not in vars(p) and "_level_table" not in vars(p)
    # against every pair, measured block by block: the smallest distance and its pairs
    least, pairs = np.inf, 0
    for r in range(0, p.n, 512):
        i, j = np.meshgrid(np.arange(r, min(r + 512, p.n)), np.arange(p.n), indexing="ij")
        d = np.where(i == j, np.inf, p.distance(i, j))
        least = min(least, float(d.min()))
        pairs += int(np.count_nonzero(d <= g.value + 1e-9))
    assert g.value == least and g.rows.size == pairs
