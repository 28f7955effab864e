"""Vertex-transitivity shown by checked automorphisms, and the estimator's start reduction.

Independent references: transitivity by brute force over all permutations (n <= 7), dense
adjacency checks of every returned permutation, networkx's named vertex-transitive and
asymmetric graphs, and exact path counts by the subset recursion of ``test_smc.py``.
"""

from __future__ import annotations

import itertools
import math

import networkx as nx
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from routesearch import orientation_set
from routesearch.search.estimate import estimate_path_count, estimate_route_count, hamilton_target
from routesearch.search.estimate.frontier.plan import frontier_plan
from routesearch.search.estimate.frontier.setup import (
    SetupRequest,
    run_frontier_batch,
    setup_frontier,
)
from routesearch.search.estimate.frontier.transitivity import (
    end_candidates,
    is_automorphism,
    orbit,
    reduce_free_start,
    transitive_automorphisms,
)
from tests.search.estimate.test_frontier import frontier_count, graphs, paths_between
from tests.search.estimate.test_smc import hamilton_paths_dp


def csr(adj):
    t = hamilton_target(adj)
    return t.indptr, t.indices


def dense_automorphism(adj, perm) -> bool:
    return bool(np.array_equal(adj[np.ix_(perm, perm)], adj))


def brute_force_transitive(adj) -> bool:
    """Every vertex is the image of vertex 0 under some automorphism (all n! permutations)."""
    n = len(adj)
    images = set()
    for perm in itertools.permutations(range(n)):
        p = np.array(perm)
        if dense_automorphism(adj, p):
            images.add(int(p[0]))
    return len(images) == n


def circulant(n, jumps):
    a = np.zeros((n, n), dtype=bool)
    for v in range(n):
        for j in jumps:
            a[v, (v + j) % n] = a[(v + j) % n, v] = True
    np.fill_diagonal(a, False)
    return a


def from_networkx(g):
    return nx.to_numpy_array(g, nodelist=sorted(g.nodes)).astype(bool)


@settings(max_examples=120, deadline=None)
@given(graphs(max_n=7), st.randoms(use_true_random=False))
def test_is_automorphism_agrees_with_the_dense_check(adj, rnd):
    n = len(adj)
    perm = np.array(rnd.sample(range(n), n))
    ip, ix = csr(adj)
    assert is_automorphism(ip, ix, perm) == dense_automorphism(adj, perm)
    assert is_automorphism(ip, ix, np.arange(n))
    assert not is_automorphism(ip, ix, np.zeros(n, dtype=np.int64) if n > 1 else np.array([1]))


@settings(max_examples=150, deadline=None)
@given(graphs(max_n=7))
def test_transitivity_is_shown_exactly_when_brute_force_finds_it(adj):
    # the cheap invariants are necessary conditions and VF2++ is a complete search, so without
    # a deadline the answer is None exactly for the graphs that are not vertex-transitive
    n = len(adj)
    ip, ix = csr(adj)
    gens = transitive_automorphisms(ip, ix)
    connected = nx.is_connected(nx.from_numpy_array(adj.astype(int)))
    assert (gens is not None) == (connected and brute_force_transitive(adj))
    if gens is not None:
        assert all(dense_automorphism(adj, g) for g in gens)
        assert orbit(n, gens).size == n


@settings(max_examples=60, deadline=None)
@given(st.integers(3, 40), st.sets(st.integers(1, 20), min_size=1, max_size=4))
def test_circulant_graphs_are_shown_transitive(n, jumps):
    adj = circulant(n, [j for j in jumps if j % n])
    ip, ix = csr(adj)
    gens = transitive_automorphisms(ip, ix)
    connected = adj.any() and nx.is_connected(nx.from_numpy_array(adj.astype(int)))
    assert (gens is not None) == bool(connected)
    if gens is not None:
        assert all(dense_automorphism(adj, g) for g in gens) and orbit(n, gens).size == n


@pytest.mark.parametrize(
    "graph,transitive",
    [
        (nx.petersen_graph(), True),
        (nx.dodecahedral_graph(), True),
        (nx.hypercube_graph(4), True),
        (nx.moebius_kantor_graph(), True),
        (nx.frucht_graph(), False),  # 3-regular with no automorphism but the identity
        (nx.random_regular_graph(3, 16, seed=1), False),
        (nx.path_graph(5), False),
    ],
)
def test_named_graphs(graph, transitive):
    g = nx.convert_node_labels_to_integers(graph, ordering="sorted")
    adj = from_networkx(g)
    gens = transitive_automorphisms(*csr(adj))
    assert (gens is not None) == transitive
    if transitive:
        assert nx.is_isomorphic(g, g)  # sanity of the fixture
        assert all(dense_automorphism(adj, p) for p in gens)


def test_the_polytopes_quotient_graphs_are_transitive_and_the_paper_metric_breaks_it():
    from routesearch.search.problem import RouteProblem

    for name in ("16-cell", "tesseract", "24-cell", "600-cell", "120-cell"):
        p = RouteProblem(orientation_set(name), metric="quotient")
        adj = p.levels == 0
        r = reduce_free_start(hamilton_target(adj))
        assert r is not None and r.factor == len(adj)
        assert r.target.roots.tolist() == [0] and r.target.end == -1
    # the paper's representatives: arccos(q_i . q_j) tells q from -q, and 24-cell vertices differ
    p = RouteProblem(orientation_set("24-cell"), metric="paper")
    assert reduce_free_start(hamilton_target(p.levels == 0)) is None


def test_only_free_ends_are_reduced():
    adj = circulant(8, [1, 3])
    assert reduce_free_start(hamilton_target(adj, start=2)) is None
    assert reduce_free_start(hamilton_target(adj, start=1, end=4)) is None
    assert reduce_free_start(hamilton_target(adj, closed=True)) is None


@settings(max_examples=40, deadline=None)
@given(st.integers(3, 10), st.sets(st.integers(1, 5), min_size=1, max_size=3))
def test_the_reduced_count_is_the_exact_count(n, jumps):
    adj = circulant(n, [j for j in jumps if j % n])
    r = reduce_free_start(hamilton_target(adj))
    if r is None:  # disconnected (a circulant is vertex-transitive otherwise)
        assert not nx.is_connected(nx.from_numpy_array(adj.astype(int)))
        return
    assert r.factor * frontier_count(adj, start=0) == pytest.approx(hamilton_paths_dp(adj))
    assert "automorphisms" in r.text()


@settings(max_examples=120, deadline=None)
@given(graphs(max_n=8))
def test_the_possible_last_vertices_carry_every_route(adj):
    # parity leaves out only last vertices no Hamiltonian path from 0 can end at
    t = hamilton_target(adj, start=0)
    ends = end_candidates(t)
    assert 0 not in ends.tolist() and len(set(ends.tolist())) == ends.size
    assert sum(paths_between(adj, 0, int(e)) for e in ends) == paths_between(adj, 0)


def test_the_drawn_last_vertex_is_uniform_and_weighted_by_the_number_of_candidates():
    adj = from_networkx(
        nx.convert_node_labels_to_integers(nx.hypercube_graph(3), ordering="sorted")
    )
    t = hamilton_target(adj, start=0)
    plan = frontier_plan(t)
    ends = end_candidates(t)
    assert ends.tolist() == [1, 2, 4, 7]  # the odd-weight corners of the cube
    runs = [run_frontier_batch(t, plan, 10**6, np.random.default_rng(s), end_candidates=ends)
            for s in range(400)]  # fmt: skip
    drawn = [round(r.estimate / ends.size) for r in runs]
    exact = {int(e): paths_between(adj, 0, int(e)) for e in ends}
    assert set(drawn) <= set(exact.values())
    assert np.mean([r.estimate for r in runs]) == pytest.approx(paths_between(adj, 0), rel=0.15)


@pytest.mark.parametrize("graph", [nx.hypercube_graph(4), nx.moebius_kantor_graph()])
def test_the_estimate_is_unbiased_whichever_way_the_race_goes(graph):
    # population 3 thins at nearly every step: the batch mean must still be the exact count
    adj = from_networkx(nx.convert_node_labels_to_integers(graph, ordering="sorted"))
    truth = hamilton_paths_dp(adj)
    r = estimate_path_count(adj, method="frontier", population=3, samples=3 * 300, seed=5)
    assert not r.exact and r.std_error > 0 and "race of 10 batches" in r.symmetry
    assert abs(r.estimate - truth) <= 4 * r.std_error
    assert r.to_dict()["symmetry"] == r.symmetry
    off = estimate_path_count(adj, method="frontier", population=3, samples=3 * 300, seed=5,
                              use_symmetry=False)  # fmt: skip
    assert off.symmetry == "" and abs(off.estimate - truth) <= 4 * off.std_error


def test_the_race_picks_the_fixed_ends_on_the_120_cell():
    from routesearch.search.problem import RouteProblem

    p = RouteProblem(orientation_set("120-cell"), metric="quotient")
    adj = p.levels == 0
    t = hamilton_target(adj)
    seeds = np.random.SeedSequence(1), np.random.SeedSequence(2)
    s = setup_frontier(t, frontier_plan(t), SetupRequest(60, 60, *seeds))
    assert s.factor == 300 and s.end_candidates.size == 299 and s.guide is not None
    assert s.symmetry.startswith("free ends counted exactly as 300 x")


def test_an_exact_count_needs_no_symmetry():
    r = estimate_route_count(orientation_set("tesseract"), "quotient", method="frontier")
    assert r.exact and r.symmetry == "" and math.isfinite(r.estimate)


def test_the_race_is_skipped_when_too_few_batches_are_asked_for():
    adj = from_networkx(
        nx.convert_node_labels_to_integers(nx.moebius_kantor_graph(), ordering="sorted")
    )
    few = estimate_path_count(adj, method="frontier", population=3, samples=3 * 30, seed=1)
    assert few.symmetry.startswith("vertex-transitive, but 30 batches are too few")
    assert few.symmetry_factor == 1
    many = estimate_path_count(adj, method="frontier", population=3, samples=3 * 40, seed=1)
    assert "race of 10 batches" in many.symmetry
    assert many.symmetry_factor == (16 if many.symmetry.startswith("free ends counted") else 1)
