"""The population Monte Carlo estimator against exact counts and brute force."""

from __future__ import annotations

import itertools
import math
from dataclasses import replace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from routesearch import orientation_set
from routesearch.core.metrics import angle_matrix, distance_levels
from routesearch.search.counting import count_optimal_routes
from routesearch.search.estimate import (
    estimate_path_count,
    estimate_route_count,
    hamilton_target,
)
from routesearch.search.estimate.smc.population import systematic_resample
from routesearch.search.estimate.smc.proofs import completable
from routesearch.search.estimate.smc.pruning import children
from routesearch.search.estimate.stats import summarise_batches, t_quantile

# (polytope, metric, 1-based options): every case with an exact count, each kind of ends
CASES = [
    ("16-cell", "quotient", {}),
    ("16-cell", "paper", {"start": 2}),
    ("tesseract", "paper", {}),
    ("tesseract", "paper", {"closed": True}),
    ("tesseract", "quotient", {"start": 1, "end": 4}),  # no all-smallest route: count 0
    ("24-cell", "quotient", {}),
    ("24-cell", "quotient", {"start": 1, "end": 4}),
    ("24-cell", "quotient", {"closed": True}),
    ("24-cell", "paper", {"start": 1}),
    ("24-cell", "paper", {"end": 5}),
    ("24-cell", "paper", {"closed": True}),
]


def smallest_graph(name, metric):
    s = orientation_set(name)
    return distance_levels(angle_matrix(s.quaternions, metric))[1] == 0


def hamilton_paths_brute(adj, start=None, end=None, closed=False) -> int:
    """Directed Hamiltonian paths by trying every permutation (n <= 8)."""
    n = len(adj)
    total = 0
    for perm in itertools.permutations(range(n)):
        if closed and perm[0] != (start or 0):
            continue
        if not closed and start is not None and perm[0] != start:
            continue
        if end is not None and perm[-1] != end:
            continue
        steps = list(zip(perm[:-1], perm[1:], strict=True))
        if closed:
            steps.append((perm[-1], perm[0]))
        total += all(adj[a, b] for a, b in steps)
    return total


def hamilton_paths_dp(adj, start=None) -> int:
    """Directed Hamiltonian paths by the subset recursion over (visited set, last vertex)."""
    n = len(adj)
    f = np.zeros((1 << n, n), dtype=np.int64)
    for v in range(n) if start is None else [start]:
        f[1 << v, v] = 1
    masks = np.arange(1 << n)
    size = np.zeros(1 << n, dtype=np.int64)
    for b in range(n):
        size += (masks >> b) & 1
    for k in range(1, n):
        layer = masks[size == k]
        for v in range(n):
            src = layer[(layer >> v) & 1 == 1]
            for w in np.flatnonzero(adj[v]):
                ok = src[(src >> w) & 1 == 0]
                f[ok | (1 << w), w] += f[ok, v]  # distinct targets: no repeated index
    return int(f[(1 << n) - 1].sum())


def exact(name, metric, kw) -> int:
    c = count_optimal_routes(orientation_set(name), metric, **kw)
    return c.count if c.all_smallest else 0  # otherwise no all-smallest route exists


@pytest.mark.parametrize("name,metric,kw", CASES)
def test_exact_count_inside_ci_for_most_seeds(name, metric, kw):
    truth = exact(name, metric, kw)
    s = orientation_set(name)
    runs = [
        estimate_route_count(s, metric, method="smc", samples=600, seed=seed, **kw)
        for seed in range(10)
    ]
    if truth == 0:
        assert all(r.estimate == 0 and not r.exists for r in runs)
        return
    covered = sum(r.ci_low <= truth <= r.ci_high for r in runs)
    assert covered >= 8  # nominal 95 %; the coverage study measures it properly
    mean = np.mean([r.estimate for r in runs])
    se = math.sqrt(sum(r.std_error**2 for r in runs)) / len(runs)
    assert abs(mean - truth) <= 4 * se + 1e-9 * truth


def induced(name, size, seed):
    """A connected induced subgraph grown from one vertex, always adding a vertex with the
    most neighbours inside (so that it has cycles and, usually, Hamiltonian paths)."""
    adj = smallest_graph(name, "quotient")
    rng = np.random.default_rng(seed)
    keep = [int(rng.integers(len(adj)))]
    while len(keep) < size:
        inside = np.isin(np.arange(len(adj)), keep)
        links = adj[:, inside].sum(axis=1) * ~inside
        keep.append(int(rng.choice(np.flatnonzero(links == links.max()))))
    return adj[np.ix_(keep, keep)]


# (set, vertices, seed): exact counts 222..27 million on the 600-cell, 4..64 on the 120-cell
SUBGRAPHS = [("600-cell", 12, 1), ("600-cell", 16, 0), ("120-cell", 14, 0), ("120-cell", 14, 1),
             ("120-cell", 18, 1)]  # fmt: skip


@pytest.mark.parametrize("name,size,seed", SUBGRAPHS)
def test_unbiased_on_induced_subgraphs(name, size, seed):
    adj = induced(name, size, seed)
    truth = hamilton_paths_dp(adj)
    assert truth > 0
    r = estimate_path_count(adj, method="smc", samples=4000, seed=seed)
    assert abs(r.estimate - truth) <= 4 * r.std_error + 1e-9 * truth


def test_subgraph_dp_agrees_with_the_exact_counter_on_orientations():
    # the same subgraph counted from its quaternions by count_optimal_routes
    s = orientation_set("600-cell")
    adj = smallest_graph("600-cell", "quotient")
    keep = [0, *np.flatnonzero(adj[0])[:9]]
    c = count_optimal_routes(s.quaternions[keep], "quotient")
    assert c.all_smallest
    assert c.count == hamilton_paths_dp(adj[np.ix_(keep, keep)])


graphs = st.integers(3, 7).flatmap(
    lambda n: st.tuples(st.just(n), st.lists(st.booleans(), min_size=n * n, max_size=n * n))
)


@settings(max_examples=60, deadline=None)
@given(
    g=graphs,
    ends=st.sampled_from(["free", "start", "both", "closed"]),
    seed=st.integers(0, 99),
    sparse=st.booleans(),
)
def test_pruning_keeps_every_move_that_can_be_completed(g, ends, seed, sparse):
    # sparse: the tests of graphs of low degree (overload, forced edges, the block test early)
    n, bits = g
    a = np.array(bits).reshape(n, n)
    adj = (a | a.T) & ~np.eye(n, dtype=bool)
    start = None if ends == "free" else 0
    end = n - 1 if ends == "both" else None
    closed = ends == "closed"
    t = hamilton_target(adj, start=start, end=end, closed=closed)
    rng = np.random.default_rng(seed)
    # walk a random prefix, then compare the kept moves with brute-force completability
    big = np.zeros((t.n, t.n), dtype=bool)
    for v in range(t.n):
        big[v, t.indices[t.indptr[v] : t.indptr[v + 1]]] = True
    path = []
    for stage in range(t.n):
        vis = np.zeros((1, t.n), dtype=bool)
        vis[0, path] = True
        rdeg = (big & ~vis[0][None, :]).sum(axis=1).astype(np.int32)[None, :]
        heads = np.array([path[-1] if path else -1], dtype=np.int64)
        cand = np.zeros((1, t.n), dtype=np.int64)
        score = np.zeros((1, t.n))
        k = np.zeros(1, dtype=np.int64)
        tot = np.zeros(1)
        m = t.n - stage - 1
        graph = (t.indptr, t.indices, t.roots, t.end)
        children(graph, (vis, rdeg, heads), m, (1.0, False, sparse), (cand, score, k, tot))
        kept = set(cand[0, : k[0]].tolist())
        options = t.roots.tolist() if not path else np.flatnonzero(big[path[-1]]).tolist()
        for u in options:
            if u in path:
                continue
            if _completable(big, [*path, u], t.end):
                assert u in kept, (path, u)
        if not kept:
            break
        path.append(int(rng.choice(sorted(kept))))


sparse_graphs = st.integers(7, 10).flatmap(
    lambda n: st.tuples(
        st.just(n),
        st.lists(st.tuples(st.integers(0, n - 1), st.integers(0, n - 1)), min_size=n,
                 max_size=2 * n),
    )
)  # fmt: skip


@settings(max_examples=150, deadline=None)
@given(g=sparse_graphs, ends=st.sampled_from(["free", "start", "both"]), seed=st.integers(0, 99))
def test_forcing_and_overload_tests_keep_every_completable_move(g, ends, seed):
    # sparse graphs (a Hamiltonian cycle plus a few chords: degrees 2..4) are where vertices
    # with two edges left, forced edges and overloaded vertices occur
    n, chords = g
    adj = np.zeros((n, n), dtype=bool)
    for v in range(n):
        adj[v, (v + 1) % n] = adj[(v + 1) % n, v] = True
    for a, b in chords[: n // 2]:
        if a != b:
            adj[a, b] = adj[b, a] = True
    perm = np.random.default_rng(seed).permutation(n)
    adj = adj[np.ix_(perm, perm)]
    start = None if ends == "free" else 0
    end = n - 1 if ends == "both" else None
    t = hamilton_target(adj, start=start, end=end)
    rng = np.random.default_rng(seed)
    path: list[int] = []
    for stage in range(n):
        vis = np.zeros((1, n), dtype=bool)
        vis[0, path] = True
        rdeg = (adj & ~vis[0][None, :]).sum(axis=1).astype(np.int32)[None, :]
        heads = np.array([path[-1] if path else -1], dtype=np.int64)
        cand = np.zeros((1, n), dtype=np.int64)
        k = np.zeros(1, dtype=np.int64)
        graph = (t.indptr, t.indices, t.roots, t.end)
        moves = (cand, np.zeros((1, n)), k, np.zeros(1))
        children(graph, (vis, rdeg, heads), n - stage - 1, (1.0, False, True), moves)
        kept = set(cand[0, : k[0]].tolist())
        options = t.roots.tolist() if not path else np.flatnonzero(adj[path[-1]]).tolist()
        good = [u for u in options if u not in path and _completable_dfs(adj, [*path, u], t.end)]
        assert set(good) <= kept, (path, good, kept)
        if not kept:
            break
        path.append(int(rng.choice(sorted(good or kept))))


def _completable_dfs(adj, path, end) -> bool:
    n = len(adj)
    if len(path) == n:
        return end < 0 or path[-1] == end
    seen = set(path)
    return any(
        _completable_dfs(adj, [*path, int(w)], end)
        for w in np.flatnonzero(adj[path[-1]])
        if int(w) not in seen
    )


def test_completable_proves_dead_ends_and_finds_completions():
    # the path 0-1-2-3-4 with the chord 1-3: from 0 the path itself, from 2 nothing
    adj = np.zeros((5, 5), dtype=bool)
    for a, b in [(0, 1), (1, 2), (2, 3), (3, 4), (1, 3)]:
        adj[a, b] = adj[b, a] = True
    t = hamilton_target(adj)
    for head, expected in [(0, 1), (2, 0)]:
        vis = np.arange(5) == head
        rd = (adj & ~vis[None, :]).sum(axis=1).astype(np.int32)
        got = completable(head, vis, rd, 4, (t.indptr, t.indices, t.roots, -1), 1000)
        assert got == expected == int(_completable_dfs(adj, [head], -1))
        assert (vis == (np.arange(5) == head)).all()  # restored
        assert (rd == (adj & ~vis[None, :]).sum(axis=1)).all()


def _completable(adj, path, end) -> bool:
    n = len(adj)
    rest = [v for v in range(n) if v not in path]
    for perm in itertools.permutations(rest):
        seq = [*path, *perm]
        if end >= 0 and seq[-1] != end:
            continue
        if all(adj[a, b] for a, b in zip(seq[:-1], seq[1:], strict=True)):
            return True
    return False


@settings(max_examples=30, deadline=None)
@given(g=graphs, seed=st.integers(0, 99))
def test_a_positive_estimate_means_a_route_exists_and_zero_paths_give_zero(g, seed):
    n, bits = g
    a = np.array(bits).reshape(n, n)
    adj = (a | a.T) & ~np.eye(n, dtype=bool)
    truth = hamilton_paths_brute(adj)
    r = estimate_path_count(adj, method="smc", samples=100, seed=seed)
    assert (r.estimate > 0) <= (truth > 0)
    if truth == 0:
        assert r.estimate == 0 and not r.exists


def test_closed_tours_match_brute_force():
    adj = induced("600-cell", 8, 0)
    truth = hamilton_paths_brute(adj, start=0, closed=True)
    r = estimate_path_count(adj, method="smc", closed=True, samples=3000, seed=0)
    assert truth > 0
    assert abs(r.estimate - truth) <= 4 * r.std_error + 1e-9 * truth


def test_disconnected_graph_is_a_proof_of_zero():
    adj = np.zeros((4, 4), dtype=bool)
    adj[0, 1] = adj[1, 0] = adj[2, 3] = adj[3, 2] = True
    r = estimate_path_count(adj, method="smc", samples=50)
    assert r.proved_zero and r.estimate == 0 and "proved" in r.summary()


def test_same_estimate_for_any_number_of_workers():
    s = orientation_set("24-cell")
    one = estimate_route_count(s, "paper", start=1, method="smc", samples=2000, seed=5)
    two = estimate_route_count(s, "paper", start=1, method="smc", samples=2000, seed=5, workers=2)
    assert one.estimate == two.estimate and one.ci_high == two.ci_high
    other = estimate_route_count(s, "paper", start=1, method="smc", samples=2000, seed=6)
    assert other.estimate != one.estimate


@pytest.mark.slow
def test_dask_local_cluster_gives_the_same_estimate():
    pytest.importorskip("distributed")
    s = orientation_set("24-cell")
    one = estimate_route_count(s, method="smc", samples=1000, seed=2)
    d = estimate_route_count(s, method="smc", samples=1000, seed=2, workers=2, scheduler="local")
    assert d.estimate == one.estimate and d.scheduler == "local"


def test_time_limit_is_kept():
    s = orientation_set("600-cell")
    r = estimate_route_count(s, method="smc", time_limit=1.5, population=50, seed=1)
    assert r.time_limited and r.batches >= 2
    assert r.seconds <= 1.5 + 0.5


def test_t_quantile_against_scipy():
    stats = pytest.importorskip("scipy.stats")
    for df in (1, 2, 3, 5, 9, 19, 39, 200):
        for p in (0.95, 0.975, 0.995):
            assert t_quantile(p, df) == pytest.approx(stats.t.ppf(p, df), rel=1e-9)


def test_batch_summary_matches_the_plain_formula():
    z = np.array([3.0, 5.0, 4.0, 8.0, 0.0])
    s = summarise_batches(np.log(np.where(z > 0, z, 1)) + np.where(z > 0, 0, -np.inf), 0.9)
    se = z.std(ddof=1) / math.sqrt(len(z))
    assert s.estimate == pytest.approx(z.mean())
    assert s.std_error == pytest.approx(se)
    half = t_quantile(0.95, 4) * se
    assert s.ci_high == pytest.approx(z.mean() + half, rel=1e-8)


def test_systematic_resampling_draws_in_proportion():
    w = np.array([0.5, 0.0, 2.0, 1.5])
    rng = np.random.default_rng(0)
    counts = np.zeros(4)
    for _ in range(2000):
        counts += np.bincount(systematic_resample(w, 8, rng), minlength=4)
    assert counts[1] == 0
    assert np.allclose(counts / 2000, 8 * w / w.sum(), atol=0.02)


def test_result_presents_itself():
    r = estimate_route_count(orientation_set("24-cell"), method="smc", samples=400, seed=0)
    d = r.to_dict()
    assert d["estimate"] == r.estimate and d["batches"] == r.batches == 20
    f = r.to_frame()
    assert len(f) == r.batches and list(f.columns) == ["batch", "log10_estimate"]
    assert str(r) == r.summary()
    assert "routes" in r.summary() and "batches" in r.summary()


def test_summary_warns_about_heavy_tails():
    r = estimate_route_count(orientation_set("24-cell"), method="smc", samples=400, seed=0)
    assert "WARNING" not in r.summary()
    assert "heavy-tailed" in replace(r, ess=0.1 * r.batches).summary()
