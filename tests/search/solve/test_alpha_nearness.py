"""Alpha-nearness (the candidates of LKH) against its definition on the tree itself, and the
first route's second runs on the lists it widens."""

from __future__ import annotations

import time

import networkx as nx
import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from routesearch.core.grids import random_orientations
from routesearch.search.solve.exact.costs import candidate_edges, tour_costs
from routesearch.search.solve.exact.ils import neighbour_lists
from routesearch.search.solve.exact.onetree import alpha_nearest, held_karp, one_tree
from routesearch.search.solve.exact.primal import ALPHA_NEIGHBOURS, first_tour, widened_runs


def _alpha_by_paths(costs, tree, pi) -> np.ndarray:
    """``c'_ij`` less the largest modified cost on the tree path from ``i`` to ``j``, the path
    found by networkx in the tree's own edges (no Kruskal order)."""
    m = costs.size - 1
    g = nx.Graph()
    for v in range(m):
        if tree.parent[v] >= 0:
            g.add_edge(v, int(tree.parent[v]), w=float(tree.weight[v]))
    c = costs.dense + pi[:, None] + pi[None, :]
    alpha = np.full((m, m), np.inf)
    for i in range(m):
        for j, path in nx.single_source_shortest_path(g, i).items():
            if j != i:
                beta = max(g.edges[a, b]["w"] for a, b in zip(path, path[1:], strict=False))
                alpha[i, j] = c[i, j] - beta
    return alpha


@settings(max_examples=15, deadline=None)
@given(
    n=st.integers(5, 24),
    seed=st.integers(0, 10_000),
    closed=st.booleans(),
    k=st.integers(1, 6),
    spread=st.floats(0.0, 0.3),
)
def test_alpha_nearest_are_the_k_smallest_alphas_of_the_definition(n, seed, closed, k, spread):
    q = random_orientations(n, seed)
    costs = tour_costs(n=n, closed=closed, start=None, end=None, q=q)
    pi = np.random.default_rng(seed).uniform(-spread, spread, costs.size - 1)
    tree = one_tree(costs, pi)
    alpha = _alpha_by_paths(costs, tree, pi)
    assert np.all(alpha[np.isfinite(alpha)] >= -1e-12)  # the tree is minimum: no edge below it
    i, j = alpha_nearest(costs, tree, pi, k)
    m = costs.size - 1
    k = min(k, m - 1)
    got = alpha[i, j].reshape(m, k)
    kth = np.sort(alpha, axis=1)[:, k - 1]
    assert np.all(i != j)
    assert np.all(got <= kth[:, None] + 1e-12)  # each is among the k smallest (ties either way)
    assert all(len(set(row)) == k for row in j.reshape(m, k).tolist())


def _clusters(k: int, size: int, seed: int) -> np.ndarray:
    """``k`` tight clusters of ``size`` orientations: the nearest others of each are its own
    cluster's, so the nearest-neighbour move lists hold no edge between clusters."""
    from scipy.spatial.transform import Rotation

    rng = np.random.default_rng(seed)
    centres = Rotation.random(k, random_state=seed)
    small = Rotation.from_rotvec(rng.normal(scale=0.01, size=(k * size, 3)))
    r = centres[np.repeat(np.arange(k), size)] * small
    xyzw = r.as_quat()
    return np.column_stack([xyzw[:, 3], xyzw[:, :3]])


def test_widened_runs_add_the_alpha_nearest_to_the_lists_and_never_lengthen_the_route():
    q = _clusters(8, 6, seed=3)
    costs = tour_costs(n=len(q), closed=True, start=None, end=None, q=q)
    keep: dict = {"nbr": neighbour_lists(costs, 5)}
    cluster = np.arange(costs.size) // 6
    whole = 7 * 6  # the clusters without the special node (the last orientation)

    def leave_cluster(lists) -> bool:
        """Whether a list of the first seven clusters holds an orientation of another."""
        rows = np.repeat(np.arange(whole), lists.shape[1])
        out = lists[:whole].ravel()
        return bool(np.any((cluster[rows] != cluster[out]) & (out >= 0)))

    assert not leave_cluster(keep["nbr"])
    tour, _ = first_tour(costs, budget=5, seed=0, keep=keep, nbr=keep["nbr"], use_lkh=False)
    upper = costs.tour_length(tour)
    cand = candidate_edges(costs, 5, list(zip(tour, tour[1:] + tour[:1], strict=True)))
    hk = held_karp(costs, upper, deadline=time.perf_counter() + 10, candidates=cand)
    assert hk.tree is not None
    better, what = widened_runs(
        costs, tour, hk, deadline=time.perf_counter() + 10, seed=0, keep=keep
    )
    assert sorted(better) == list(range(costs.size))
    assert costs.tour_length(better) <= upper + 1e-12
    i, j = alpha_nearest(costs, hk.tree, hk.pi, ALPHA_NEIGHBOURS)
    lists = keep["nbr"]
    assert all(int(b) in lists[a].tolist() for a, b in zip(i, j, strict=True))
    assert leave_cluster(lists)
    assert "alpha-nearest" in what
