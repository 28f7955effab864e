"""The tour problem's costs are the problem's distances, also between close orientations, with
a stored matrix or computed on demand."""

from __future__ import annotations

import numpy as np
import pytest

import routesearch.search.solve.exact.costs as costs_mod
from routesearch.core.grids import random_orientations
from routesearch.core.metrics import angle_matrix
from routesearch.search.solve.exact.costs import arc_rows, tour_costs


def _with_close_pairs(seed: int) -> np.ndarray:
    """Random orientations and copies of some of them turned by 1e-6 .. 1e-3 rad (and given
    with the other sign), where arccos of the dot product loses most of its digits."""
    q = random_orientations(12, seed)
    rng = np.random.default_rng(seed)
    axis = rng.normal(size=(6, 3))
    axis /= np.linalg.norm(axis, axis=1, keepdims=True)
    half = np.array([1e-6, 3e-6, 1e-5, 1e-4, 1e-3, 2e-2])[:, None] / 2
    turn = np.column_stack([np.cos(half[:, 0]), np.sin(half) * axis])
    w, v = turn[:, :1], turn[:, 1:]
    p = q[:6]
    near = np.column_stack(
        [w[:, 0] * p[:, 0] - np.einsum("ij,ij->i", v, p[:, 1:]),
         w * p[:, 1:] + p[:, :1] * v + np.cross(v, p[:, 1:])]
    )  # fmt: skip
    near[::2] *= -1.0
    return np.vstack([q, near / np.linalg.norm(near, axis=1, keepdims=True)])


@pytest.mark.parametrize("metric", ["quotient", "paper"])
@pytest.mark.parametrize("seed", [1, 2])
def test_arcs_on_demand_are_the_problem_s_distances_and_symmetric(metric, seed):
    q = _with_close_pairs(seed)
    n = len(q)
    want = angle_matrix(q, metric)
    got = arc_rows(q, np.arange(n), metric)
    np.fill_diagonal(got, 0.0)
    assert np.array_equal(got, got.T)  # one number per pair, whichever end comes first
    assert np.allclose(got, want, rtol=1e-12, atol=1e-15)
    # the close pairs to 1e-6 relative (arccos alone is off by 1e-4 relative at 1e-6 rad)
    close = (want > 0) & (want < 1e-3)
    assert close.any() and np.allclose(got[close], want[close], rtol=1e-9, atol=0)


@pytest.mark.parametrize("closed", [False, True])
def test_edge_costs_without_a_stored_matrix_equal_those_with_one(closed):
    q = _with_close_pairs(3)
    n = len(q)
    dense = tour_costs(n=n, closed=closed, start=None, end=None, q=q)
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(costs_mod, "DENSE_LIMIT", 0)
        sparse = tour_costs(n=n, closed=closed, start=None, end=None, q=q)
    assert dense.dense is not None and sparse.dense is None
    i, j = np.triu_indices(dense.size, 1)
    assert np.array_equal(dense.edge_cost(i, j), sparse.edge_cost(i, j))
