"""The frontier estimator: exact without thinning, unbiased with it, reproducible, refused sizes.

Independent references: the subset recursion over (visited set, last vertex) of
``tests/search/estimate/test_smc.py`` for paths, and a plain recursion for fixed ends and cycles
written here; the polytopes' exact counts from the enumerating counter.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from routesearch import orientation_set
from routesearch.errors import InvalidInputError
from routesearch.search.counting import count_optimal_routes
from routesearch.search.estimate import estimate_path_count, estimate_route_count, hamilton_target
from routesearch.search.estimate.frontier.guide import fit_guide
from routesearch.search.estimate.frontier.kernel import thin
from routesearch.search.estimate.frontier.plan import frontier_plan, greedy_order
from routesearch.search.estimate.frontier.run import run_frontier
from tests.search.estimate.test_smc import hamilton_paths_dp, induced


def paths_between(adj, start, end=None) -> int:
    """Directed Hamiltonian paths from ``start`` (to ``end``), by depth-first listing."""
    n = len(adj)
    seen = [False] * n

    def go(v, k):
        if k == n:
            return 1 if end is None or v == end else 0
        total = 0
        for u in np.flatnonzero(adj[v]):
            if not seen[u]:
                seen[u] = True
                total += go(int(u), k + 1)
                seen[u] = False
        return total

    seen[start] = True
    return go(start, 1)


def cycles_from(adj, start) -> int:
    """Directed Hamiltonian cycles listed from ``start`` (one per direction)."""
    return sum(paths_between(adj, start, int(v)) for v in np.flatnonzero(adj[start]))


def graphs(max_n=8):
    @st.composite
    def build(draw):
        n = draw(st.integers(2, max_n))
        bits = draw(st.lists(st.booleans(), min_size=n * (n - 1) // 2, max_size=n * (n - 1) // 2))
        a = np.zeros((n, n), dtype=bool)
        a[np.triu_indices(n, 1)] = bits
        return a | a.T

    return build()


def frontier_count(adj, budget=10**6, seed=0, **kw) -> float:
    t = hamilton_target(adj, **kw)
    r = run_frontier(t, frontier_plan(t), budget, np.random.default_rng(seed))
    return r.estimate


@settings(max_examples=150, deadline=None)
@given(graphs(), st.data())
def test_without_thinning_the_count_is_exact(adj, data):
    n = len(adj)
    s = data.draw(st.integers(0, n - 1))
    e = data.draw(st.integers(0, n - 1).filter(lambda x: x != s))
    assert frontier_count(adj) == pytest.approx(hamilton_paths_dp(adj), abs=1e-9)
    assert frontier_count(adj, start=s) == pytest.approx(paths_between(adj, s), abs=1e-9)
    assert frontier_count(adj, start=s, end=e) == pytest.approx(paths_between(adj, s, e), abs=1e-9)
    assert frontier_count(adj, end=e) == pytest.approx(paths_between(adj, e), abs=1e-9)
    if n >= 3:
        assert frontier_count(adj, start=s, closed=True) == pytest.approx(
            cycles_from(adj, s), abs=1e-9
        )


@pytest.mark.parametrize("name,size,seed", [("600-cell", 14, 1), ("120-cell", 18, 1)])
@pytest.mark.parametrize("guided", [False, True])
def test_thinned_mean_is_the_exact_count_within_its_error(name, size, seed, guided):
    # a budget of 3 states thins at nearly every step: the mean over runs must still be exact
    adj = induced(name, size, seed)
    truth = hamilton_paths_dp(adj)
    t = hamilton_target(adj)
    plan = frontier_plan(t)
    guide = fit_guide(t, plan, np.random.SeedSequence(7), budget=40) if guided else None
    if guided:  # a real fit (a pilot under 5 states per step would leave it all zero)
        assert any(np.abs(table).max() > 0 for table, _, _ in guide)
    runs = np.array([
        run_frontier(t, plan, 3, np.random.default_rng(s), guide=guide).estimate
        for s in range(600)
    ])  # fmt: skip
    se = runs.std(ddof=1) / math.sqrt(runs.size)
    assert se > 0  # the budget did bind, so this is a test of the thinning
    assert abs(runs.mean() - truth) <= 4 * se


def test_thinning_keeps_every_weight_in_expectation():
    rng = np.random.default_rng(3)
    w = rng.exponential(size=40) ** 3
    g = rng.exponential(size=40)
    total = np.zeros(40)
    kept = np.zeros(40)
    counts = []
    trials = 4000
    for s in range(trials):
        idx, nw = thin(w, 10, np.random.default_rng(s), g)
        assert len(set(idx.tolist())) == idx.size  # no state twice
        assert np.all(nw >= w[idx] - 1e-12)  # a kept weight never shrinks
        total[idx] += nw
        kept[idx] += 1
        counts.append(idx.size)
    mean = total / trials
    # a state kept with probability p carries w / p: its mean has standard error
    # w sqrt((1 / p - 1) / trials); p is estimated by the frequency it was kept
    p = np.maximum(kept / trials, 1 / trials)
    se = w * np.sqrt((1 / p - 1) / trials)
    assert np.all(np.abs(mean - w) <= 5 * se + 1e-9 * w)
    assert 9.5 <= np.mean(counts) <= 10.5


def test_the_heaviest_states_are_kept_as_they_are():
    w = np.array([100.0, 50.0, 1.0, 1.0, 1.0, 1.0])
    idx, nw = thin(w, 3, np.random.default_rng(0))
    assert idx[:2].tolist() == [0, 1] and nw[:2].tolist() == [100.0, 50.0]
    assert nw[2] == pytest.approx(4.0)  # one of the four light states carries all four


def test_greedy_order_is_a_permutation_with_a_small_frontier():
    adj = induced("120-cell", 60, 0)
    t = hamilton_target(adj)
    order = greedy_order(t.indptr, t.indices)
    assert sorted(order.tolist()) == list(range(60))
    plan = frontier_plan(t)
    # every vertex's slot is free again once it has left: at most `slots` on the frontier
    assert plan.slots < 30


CASES = [
    ("tesseract", "paper", {}),
    ("24-cell", "quotient", {"start": 1, "end": 4}),
    ("24-cell", "paper", {"closed": True}),
]


@pytest.mark.parametrize("name,metric,kw", CASES)
def test_small_polytopes_are_counted_exactly(name, metric, kw):
    s = orientation_set(name)
    truth = count_optimal_routes(s, metric, **kw).count
    r = estimate_route_count(
        s, metric, method="frontier", population=50_000, samples=100_000, seed=1, **kw
    )
    assert r.estimator == "frontier" and "frontier" in r.method
    assert r.exact and "exactly" in r.summary()
    assert r.estimate == r.ci_low == r.ci_high == truth
    # a budget that binds gives an estimate, no longer called exact
    small = estimate_route_count(
        s, metric, method="frontier", population=3, samples=60, seed=1, **kw
    )
    assert not small.exact and small.ci_low < small.ci_high


def test_the_same_estimate_for_any_number_of_workers():
    adj = induced("120-cell", 40, 2)
    one = estimate_path_count(adj, method="frontier", population=20, samples=400, seed=5)
    two = estimate_path_count(adj, method="frontier", population=20, samples=400, seed=5, workers=2)
    assert one.estimate == two.estimate and one.ci_high == two.ci_high
    assert one.batches == 20 and one.population == 20


def test_a_disconnected_graph_is_proved_zero():
    adj = np.zeros((4, 4), dtype=bool)
    adj[0, 1] = adj[1, 0] = adj[2, 3] = adj[3, 2] = True
    r = estimate_path_count(adj, method="frontier", samples=100)
    assert r.proved_zero and r.estimate == 0


def test_an_unknown_method_is_refused_naming_the_accepted_ones():
    with pytest.raises(InvalidInputError, match="frontier"):
        estimate_path_count(np.ones((3, 3), dtype=bool) & ~np.eye(3, dtype=bool), method="x")


def test_auto_takes_the_frontier_method_on_sparse_graphs_and_smc_on_dense_ones():
    sparse = induced("120-cell", 30, 3)  # degree <= 4
    dense = np.ones((7, 7), dtype=bool) & ~np.eye(7, dtype=bool)  # degree 6 ... and 8 below
    denser = np.ones((9, 9), dtype=bool) & ~np.eye(9, dtype=bool)
    assert estimate_path_count(sparse, samples=200, seed=1).estimator == "frontier"
    assert estimate_path_count(dense, samples=200, seed=1).estimator == "frontier"
    r = estimate_path_count(denser, samples=200, seed=1)
    assert r.estimator == "smc" and r.estimate == pytest.approx(math.factorial(9))
    assert estimate_path_count(sparse, method="smc", samples=200).estimator == "smc"
