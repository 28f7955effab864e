"""The estimator's use of symmetry (``estimate/transitivity.py``,
``estimate/frontier_setup.py`` and their use in ``estimate/api.py``, ``parallel.py`` and the CLI).

References written here, sharing nothing with the code under test or the other test files:
Hamiltonian path counts by a subset recursion over (visited set, last vertex), vertex
transitivity by enumerating all n! permutations (n <= 7, every graph of networkx's atlas),
networkx's named graphs with shuffled labels, hand-built Cayley graphs, and semi-symmetric /
generalized Petersen graphs whose transitivity is known.
"""

from __future__ import annotations

import itertools
import json
import math
import time

import networkx as nx
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from routesearch.cli.main import main
from routesearch.errors import InvalidInputError
from routesearch.search.estimate import estimate_path_count, hamilton_target
from routesearch.search.estimate.frontier.guide import fit_guide
from routesearch.search.estimate.frontier.plan import frontier_plan
from routesearch.search.estimate.frontier.run import run_frontier
from routesearch.search.estimate.frontier.setup import run_frontier_batch
from routesearch.search.estimate.frontier.transitivity import (
    end_candidates,
    is_automorphism,
    orbit,
    reduce_free_start,
    transitive_automorphisms,
)

# --------------------------------------------------------------------------------------------
# independent references


def paths_by_end(adj, start: int | None = None) -> np.ndarray:
    """Directed Hamiltonian paths (from ``start``) ending at each vertex: subset recursion."""
    a = np.asarray(adj, dtype=bool)
    n = len(a)
    if n == 1:
        return np.ones(1, dtype=np.int64)
    dp = np.zeros((1 << n, n), dtype=np.int64)
    for v in range(n) if start is None else [start]:
        dp[1 << v, v] = 1
    masks = np.arange(1 << n, dtype=np.int64)
    pop = np.array([bin(m).count("1") for m in range(1 << n)])
    for k in range(1, n):
        layer = masks[pop == k]
        for v in range(n):
            vals = dp[layer, v]
            nz = vals != 0
            ms, vs = layer[nz], vals[nz]
            for u in np.flatnonzero(a[v]):
                free = ((ms >> u) & 1) == 0
                dp[ms[free] | (1 << int(u)), u] += vs[free]
    return dp[(1 << n) - 1].copy()


def count_paths(adj, start: int | None = None, end: int | None = None) -> int:
    """Directed Hamiltonian paths (from ``start``, to ``end``)."""
    by_end = paths_by_end(adj, start)
    return int(by_end.sum() if end is None else by_end[end])


def count_cycles_from(adj, s: int) -> int:
    """Directed Hamiltonian cycles listed from ``s`` (one per direction)."""
    return sum(count_paths(adj, s, int(t)) for t in np.flatnonzero(np.asarray(adj)[s]))


def all_automorphisms(adj) -> np.ndarray:
    """Every automorphism, by trying all n! permutations at once (n <= 7)."""
    a = np.asarray(adj, dtype=bool)
    n = len(a)
    perms = np.array(list(itertools.permutations(range(n))), dtype=np.int64)
    ok = (a[perms[:, :, None], perms[:, None, :]] == a[None]).all(axis=(1, 2))
    return perms[ok]


def brute_transitive(adj) -> bool:
    # perm maps i to perm[i] if adj[perm][:, perm] == adj means perm is an automorphism
    # either way (the inverse of one is one), so the images of 0 are the images of 0
    autos = all_automorphisms(adj)
    n = len(adj)
    images = set(autos[:, 0].tolist()) | {int(np.flatnonzero(p == 0)[0]) for p in autos}
    return len(images) == n


def dense(g: nx.Graph, shuffle: int | None = None) -> np.ndarray:
    g = nx.convert_node_labels_to_integers(g)
    a = nx.to_numpy_array(g, nodelist=range(len(g))).astype(bool)
    if shuffle is not None:
        p = np.random.default_rng(shuffle).permutation(len(a))
        a = a[np.ix_(p, p)]
    return a


def csr(a):
    t = hamilton_target(a)
    return t.indptr, t.indices


def gen_petersen(n: int, k: int) -> nx.Graph:
    g = nx.Graph()
    for i in range(n):
        g.add_edges_from([(i, (i + 1) % n), (i, n + i), (n + i, n + (i + k) % n)])
    return g


def gray_graph() -> nx.Graph:
    """Semi-symmetric cubic graph on 54 vertices (edge- but not vertex-transitive): points of
    a 3x3x3 grid against the axis-parallel lines, girth 8, so every vertex has the same 2-step
    profile and only a search can refuse it."""
    g = nx.Graph()
    for p in itertools.product(range(3), repeat=3):
        for ax in range(3):
            g.add_edge(("P", *p), ("L", ax, *(p[i] for i in range(3) if i != ax)))
    return g


def cayley(elements, mul, gens) -> np.ndarray:
    """Cayley graph: x ~ x*g for g in a generating set closed under inverses."""
    idx = {e: i for i, e in enumerate(elements)}
    a = np.zeros((len(elements), len(elements)), dtype=bool)
    for x in elements:
        for s in gens:
            y = mul(x, s)
            if y != x:
                a[idx[x], idx[y]] = a[idx[y], idx[x]] = True
    return a


def dihedral(m: int):
    """D_m as pairs (r, f): rotation r, flip f; (r1,f1)(r2,f2) = (r1 + (-1)^f1 r2, f1 ^ f2)."""
    els = [(r, f) for f in (0, 1) for r in range(m)]

    def mul(x, y):
        return ((x[0] + (-1) ** x[1] * y[0]) % m, x[1] ^ y[1])

    return els, mul


VT_GRAPHS = {
    "petersen": nx.petersen_graph(),
    "dodecahedron": nx.dodecahedral_graph(),
    "Q3": nx.hypercube_graph(3),
    "Q4": nx.hypercube_graph(4),
    "heawood": nx.heawood_graph(),
    "desargues": nx.desargues_graph(),
    "pappus": nx.pappus_graph(),
    "moebius-kantor": nx.moebius_kantor_graph(),
    "K7": nx.complete_graph(7),
    "K5,5": nx.complete_bipartite_graph(5, 5),
    "prism7": nx.circular_ladder_graph(7),
    "prism8": nx.circular_ladder_graph(8),
    "moebius-ladder8": nx.circulant_graph(8, [1, 4]),
    "torus4x5": nx.grid_2d_graph(4, 5, periodic=True),
    "circulant13": nx.circulant_graph(13, [1, 5]),
    "truncated-tetrahedron": nx.truncated_tetrahedron_graph(),
    "line-petersen": nx.line_graph(nx.petersen_graph()),
    "nauru": gen_petersen(12, 5),
}
NOT_VT = {
    "gray": gray_graph(),  # semi-symmetric: passes regularity and the 2-step profile
    "GP(7,2)": gen_petersen(7, 2),  # girth 5: equal 2-step profiles, not vertex-transitive
    "GP(9,2)": gen_petersen(9, 2),
    "frucht": nx.frucht_graph(),
    "tutte": nx.tutte_graph(),
    "GP(11,2)": gen_petersen(11, 2),
    "folkman-like K5 double": None,  # built below
    "path": nx.path_graph(6),
    "2 triangles": nx.disjoint_union(nx.cycle_graph(3), nx.cycle_graph(3)),  # VT, disconnected
}


def folkman() -> nx.Graph:
    """Folkman graph: both copies of each K5 vertex joined to the K5 edges at it (4-regular,
    semi-symmetric)."""
    g = nx.Graph()
    for u, v in itertools.combinations(range(5), 2):
        for w in (u, v):
            for c in (0, 1):
                g.add_edge(("e", u, v), ("v", w, c))
    return g


NOT_VT["folkman-like K5 double"] = folkman()


# --------------------------------------------------------------------------------------------
# proofs of transitivity


def test_every_atlas_graph_up_to_7_vertices_against_all_permutations():
    # automorphisms preserve degrees, so only connected regular graphs need the n! check; the
    # function must say None for every other graph (it promises nothing for disconnected ones)
    checked, outcomes = 0, set()
    for g in nx.graph_atlas_g()[2:]:  # atlas 0, 1: the graphs on 0 and 1 vertices
        a = dense(g)
        n = len(a)
        gens = transitive_automorphisms(*csr(a))
        degrees = a.sum(axis=1)
        if not nx.is_connected(g) or degrees.min() != degrees.max():
            assert gens is None
            continue
        checked += 1
        assert (gens is not None) == brute_transitive(a), nx.to_dict_of_lists(g)
        outcomes.add(gens is not None)
        if gens is not None:
            for p in gens:
                assert np.array_equal(a[np.ix_(p, p)], a)  # a genuine automorphism
            assert orbit(n, gens).size == n
    assert checked == 15 and outcomes == {True, False}  # all 15 connected regular ones


@pytest.mark.parametrize("name", sorted(VT_GRAPHS))
@pytest.mark.parametrize("shuffle", [0, 1])
def test_shuffled_vertex_transitive_graphs_are_proved(name, shuffle):
    a = dense(VT_GRAPHS[name], shuffle)
    n = len(a)
    gens = transitive_automorphisms(*csr(a))
    assert gens is not None
    for p in gens:
        assert np.array_equal(a[np.ix_(p, p)], a)
    # the orbit by a plain closure written here, not orbit()
    seen, todo = {0}, [0]
    while todo:
        v = todo.pop()
        for p in gens:
            if int(p[v]) not in seen:
                seen.add(int(p[v]))
                todo.append(int(p[v]))
    assert len(seen) == n


@pytest.mark.parametrize("name", sorted(NOT_VT))
def test_graphs_known_not_vertex_transitive_are_refused(name):
    a = dense(NOT_VT[name], shuffle=3)
    assert transitive_automorphisms(*csr(a)) is None
    assert reduce_free_start(hamilton_target(a)) is None


@settings(max_examples=40, deadline=None)
@given(st.integers(3, 7), st.data())
def test_cayley_graphs_of_dihedral_groups_are_proved_and_reduce_exactly(m, data):
    els, mul = dihedral(m)
    pool = [e for e in els if e != (0, 0)]
    gens = data.draw(st.lists(st.sampled_from(pool), min_size=1, max_size=3, unique=True))
    inv = {x: next(y for y in els if mul(x, y) == (0, 0)) for x in els}
    a = cayley(els, mul, set(gens) | {inv[g] for g in gens})
    p = np.random.default_rng(m).permutation(len(a))
    a = a[np.ix_(p, p)]
    connected = nx.is_connected(nx.from_numpy_array(a.astype(int)))
    r = reduce_free_start(hamilton_target(a))
    assert (r is not None) == connected
    if r is not None:
        assert r.factor == len(a) and r.target.roots.tolist() == [0] and r.target.end == -1
        assert r.factor * count_paths(a, start=0) == count_paths(a)


def test_is_automorphism_refuses_non_permutations_and_non_automorphisms():
    a = dense(nx.petersen_graph())
    ip, ix = csr(a)
    assert not is_automorphism(ip, ix, np.arange(9))  # wrong length
    assert not is_automorphism(ip, ix, np.r_[np.arange(9), 0])  # not a permutation
    assert not is_automorphism(ip, ix, np.r_[1, 0, np.arange(2, 10)])  # a transposition
    for p in all_automorphisms(dense(nx.cycle_graph(6))):
        assert is_automorphism(*csr(dense(nx.cycle_graph(6))), p)


def test_a_passed_deadline_gives_none_never_a_wrong_proof():
    a = dense(nx.dodecahedral_graph())
    assert transitive_automorphisms(*csr(a), deadline=time.time() - 1) is None
    assert transitive_automorphisms(*csr(dense(nx.empty_graph(1)))) == []


# --------------------------------------------------------------------------------------------
# only free ends are reduced; parity keeps every route


@pytest.mark.parametrize("kw", [{"start": 0}, {"start": 3}, {"end": 2}, {"start": 1, "end": 5},
                                {"closed": True}, {"closed": True, "start": 4}])  # fmt: skip
def test_fixed_ends_and_tours_are_never_reduced(kw):
    a = dense(nx.petersen_graph())
    assert reduce_free_start(hamilton_target(a, **kw)) is None
    r = estimate_path_count(a, method="frontier", population=2, samples=2 * 6, seed=1, **kw)
    assert r.symmetry == ""


@pytest.mark.parametrize(
    "name", ["Q3", "Q4", "heawood", "pappus", "moebius-kantor", "K5,5", "prism8"]
)
def test_parity_drops_only_last_vertices_without_routes(name):
    a = dense(VT_GRAPHS[name], shuffle=5)
    n = len(a)
    t = hamilton_target(a, start=0)
    ends = set(end_candidates(t).tolist())
    side = nx.bipartite.color(nx.from_numpy_array(a.astype(int)))
    assert ends == {v for v in range(1, n) if side[v] != side[0]}  # n even: opposite side
    per_end = paths_by_end(a, start=0)
    assert all(per_end[v] == 0 for v in range(1, n) if v not in ends)
    assert sum(per_end[v] for v in ends) == per_end.sum() > 0


def test_non_bipartite_graphs_keep_every_last_vertex():
    for name in ("petersen", "K7", "prism7", "circulant13", "line-petersen"):
        a = dense(VT_GRAPHS[name], shuffle=2)
        assert end_candidates(hamilton_target(a, start=0)).tolist() == list(range(1, len(a)))


@settings(max_examples=80, deadline=None)
@given(st.integers(2, 8), st.data())
def test_parity_on_arbitrary_graphs_keeps_every_route(n, data):
    # disconnected, isolated vertices, unequal bipartite sides, odd n: the candidates still
    # carry every route from vertex 0
    bits = data.draw(st.lists(st.booleans(), min_size=n * (n - 1) // 2, max_size=n * (n - 1) // 2))
    a = np.zeros((n, n), dtype=bool)
    a[np.triu_indices(n, 1)] = bits
    a |= a.T
    ends = end_candidates(hamilton_target(a, start=0))
    assert 0 not in ends.tolist()
    per_end = paths_by_end(a, start=0)
    assert sum(per_end[int(e)] for e in ends) == per_end.sum()


def test_no_possible_last_vertex_means_zero_routes_not_a_crash():
    a = dense(nx.star_graph(2))  # the path 1-0-2 with vertex 0 in the middle
    t = hamilton_target(a, start=0)
    ends = end_candidates(t)
    assert ends.size == 0 and count_paths(a, start=0) == 0
    r = run_frontier_batch(t, frontier_plan(t), 1, np.random.default_rng(0), end_candidates=ends)
    assert r is not None and r.log_estimate == -math.inf


# --------------------------------------------------------------------------------------------
# exactness and bias


@pytest.mark.parametrize("name", ["petersen", "Q4", "K5,5", "circulant13"])
def test_fixed_ends_batches_with_a_fitted_guide_are_unbiased(name):
    a = dense(VT_GRAPHS[name], shuffle=7)
    n = len(a)
    truth = count_paths(a)
    t = hamilton_target(a, start=0)
    plan = frontier_plan(t)
    ends = end_candidates(t)
    guide = fit_guide(t, plan, np.random.SeedSequence(4), budget=50)
    xs = []
    for s in range(600):
        rng = np.random.default_rng(s)
        r = run_frontier_batch(t, plan, 2, rng, guide=guide, end_candidates=ends)
        assert r is not None and r.exact_count is None  # one drawn end is never the total
        xs.append(n * math.exp(r.log_estimate) if r.log_estimate > -math.inf else 0.0)
    x = np.array(xs)
    se = x.std(ddof=1) / math.sqrt(x.size)
    assert se > 0 and abs(x.mean() - truth) <= 4 * se, (x.mean(), truth, se)


@pytest.mark.parametrize("name,pop", [("petersen", 2), ("K5,5", 3), ("moebius-kantor", 2)])
def test_whole_estimates_over_seeds_are_unbiased_whichever_way_the_race_goes(name, pop):
    a = dense(VT_GRAPHS[name])
    truth = count_paths(a)
    xs, ways = [], set()
    for s in range(30):  # both outcomes of the race within the first 30 seeds of each graph
        r = estimate_path_count(a, method="frontier", population=pop, samples=pop * 40, seed=s)
        assert not r.exact
        xs.append(r.estimate)
        ways.add(r.symmetry.split(":")[0])
    x = np.array(xs)
    se = x.std(ddof=1) / math.sqrt(x.size)
    assert abs(x.mean() - truth) <= 4 * se, (x.mean(), truth, se)
    assert len(ways) == 2  # both outcomes of the race were exercised


@settings(max_examples=50, deadline=None)
@given(st.integers(1, 8), st.integers(1, 4), st.data())
def test_exact_claims_are_true_on_arbitrary_graphs(n, pop, data):
    bits = data.draw(st.lists(st.booleans(), min_size=n * (n - 1) // 2, max_size=n * (n - 1) // 2))
    a = np.zeros((n, n), dtype=bool)
    a[np.triu_indices(n, 1)] = bits
    a |= a.T
    r = estimate_path_count(a, method="frontier", population=pop, samples=3 * pop, seed=n)
    truth = count_paths(a)
    if r.exact:
        assert r.estimate == truth
    if r.proved_zero:
        assert truth == 0
    if r.symmetry.startswith("free ends counted exactly"):
        assert nx.is_connected(nx.from_numpy_array(a.astype(int))) and brute_transitive(a)


EDGE = {
    "K1": nx.complete_graph(1),
    "K2": nx.complete_graph(2),
    "K3": nx.complete_graph(3),
    "P3": nx.path_graph(3),
    "2K1": nx.empty_graph(2),
    "K2+K1": nx.disjoint_union(nx.complete_graph(2), nx.empty_graph(1)),
    "C5+K1": nx.disjoint_union(nx.cycle_graph(5), nx.empty_graph(1)),
    "2C3": nx.disjoint_union(nx.cycle_graph(3), nx.cycle_graph(3)),
    "K1,3": nx.star_graph(3),
    "K2,3": nx.complete_bipartite_graph(2, 3),
    "K2,4": nx.complete_bipartite_graph(2, 4),
    "K3,4": nx.complete_bipartite_graph(3, 4),
    "K4": nx.complete_graph(4),
    "K6": nx.complete_graph(6),
    "C7": nx.cycle_graph(7),
    "K3,3": nx.complete_bipartite_graph(3, 3),
}


@pytest.mark.parametrize("name", sorted(EDGE))
def test_odd_inputs_give_true_answers_and_no_traceback(name):
    a = dense(EDGE[name])
    n = len(a)
    variants: list[dict] = [{}, {"start": 0}, {"end": n - 1}]
    if n > 1:
        variants.append({"start": 0, "end": n - 1})
    if n >= 3:
        variants.append({"closed": True})
    for kw in variants:
        if kw.get("closed"):
            truth = count_cycles_from(a, 0)
        else:
            s, e = kw.get("start"), kw.get("end")
            truth = count_paths(a, start=e if s is None else s, end=None if s is None else e)
        for method, pop in (("frontier", 1), ("frontier", 2), ("auto", 3)):
            r = estimate_path_count(a, method=method, population=pop, samples=4 * pop, seed=2, **kw)
            if r.exact:
                assert r.estimate == truth, (kw, method, pop)
            if r.proved_zero:
                assert truth == 0
            if kw:
                assert r.symmetry == ""
            assert math.isfinite(r.estimate) and r.estimate >= 0


# --------------------------------------------------------------------------------------------
# reproducibility across workers


def test_the_same_estimate_on_one_and_two_workers_with_both_ends_fixed():
    a = dense(VT_GRAPHS["moebius-kantor"])
    kw = {"method": "frontier", "population": 3, "samples": 3 * 40}
    seeds = {}
    for s in range(30):  # a seed whose race fixes the ends and one whose race keeps them free
        way = estimate_path_count(a, seed=s, **kw).symmetry.startswith("free ends counted")
        seeds.setdefault(way, s)
        if len(seeds) == 2:
            break
    assert len(seeds) == 2
    for s in seeds.values():
        one = estimate_path_count(a, seed=s, workers=1, **kw)
        two = estimate_path_count(a, seed=s, workers=2, **kw)
        assert one.estimate == two.estimate and one.batch_log10 == two.batch_log10
        assert one.symmetry == two.symmetry


def test_setup_frontier_is_a_function_of_its_seeds():
    import pickle

    from routesearch.search.estimate.frontier.setup import SetupRequest, setup_frontier

    a = dense(VT_GRAPHS["moebius-kantor"])
    t = hamilton_target(a)
    plan = frontier_plan(t)
    req = SetupRequest(3, 50, np.random.SeedSequence(5), np.random.SeedSequence(6))
    first = setup_frontier(t, plan, req)
    second = setup_frontier(t, plan, req)
    assert pickle.dumps(first.guide) == pickle.dumps(second.guide)
    assert first.symmetry == second.symmetry


# --------------------------------------------------------------------------------------------
# time limits: the second pilot and the race are charged to the estimate's own time


@pytest.fixture(scope="module")
def torus_timing():
    """Seconds of the free-ends pilot and of one guided batch on the 6x6 torus (4-regular,
    vertex-transitive, 36 vertices), measured here so the limits below scale with the machine."""
    a = dense(nx.grid_2d_graph(6, 6, periodic=True))
    t = hamilton_target(a)
    plan = frontier_plan(t)
    estimate_path_count(a, population=50, samples=100, seed=0)  # compile the kernels
    t0 = time.perf_counter()
    guide = fit_guide(t, plan, np.random.SeedSequence(1), budget=2000)
    pilot = time.perf_counter() - t0
    batch = {}
    for pop in (2000, 15000):
        t0 = time.perf_counter()
        run_frontier(t, plan, pop, np.random.default_rng(0), guide=guide)
        batch[pop] = time.perf_counter() - t0
    return a, pilot, batch


def _only_the_old_way_finishes(a, limits, **kw) -> float | None:
    """The first time limit at which use_symmetry=False finishes 2 or more batches and the
    default (the race) fails for too few, in each of :data:`ROUNDS` rounds; None if there is
    none. Both ways run side by side in every round: a batch that another process slows down
    (the test workers share two cores) can cost either way its second batch once, but a race
    that takes the batches' time does so every time."""
    for limit in limits:
        if all(_old_way_alone_finishes(a, limit, **kw) for _ in range(ROUNDS)):
            return limit
    return None


#: Rounds a time limit must fail the race in (and not the old way) to count as evidence.
ROUNDS = 3


def _old_way_alone_finishes(a, limit, **kw) -> bool:
    try:
        old = estimate_path_count(a, time_limit=limit, seed=1, use_symmetry=False, **kw)
    except InvalidInputError:
        return False  # too tight even without symmetry: no evidence either way
    try:
        estimate_path_count(a, time_limit=limit, seed=1, **kw)
    except InvalidInputError as exc:
        assert exc.param == "time_limit" and "finished within" in exc.message
        return old.batches >= 2
    return False


def test_method_frontier_under_a_time_limit_still_runs_its_batches(torus_timing):
    a, pilot, batch = torus_timing
    need = pilot + 2 * batch[2000]  # the old way: one pilot, two batches
    limits = [k * need + 0.2 for k in (2.0, 3.0)]
    found = _only_the_old_way_finishes(a, limits, method="frontier", population=2000)
    assert found is None, f"time_limit={found:.2f} s: the old way finishes, the race does not"


def test_auto_under_a_time_limit_is_not_left_with_too_few_batches(torus_timing):
    a, pilot, batch = torus_timing
    b = batch[15000]
    # the old way needs a pilot, the probe and 2 batches (< limit); with the race, half the
    # limit is left for batches (< 2 batches)
    limits = [pilot + f * b for f in (2.8, 3.6)]
    found = _only_the_old_way_finishes(a, limits, population=15000)
    assert found is None, f"time_limit={found:.2f} s: the old way finishes, the race does not"


def test_a_run_with_symmetry_keeps_its_time_limit(torus_timing):
    a, pilot, batch = torus_timing
    limit = 2 * pilot + 25 * batch[2000] + 0.5  # enough for the race and some batches
    r = estimate_path_count(a, population=2000, time_limit=limit, seed=1)
    assert r.batches >= 2 and r.seconds <= limit + batch[2000] + 0.5
    assert r.time_limited and r.symmetry and "race" in r.symmetry


# --------------------------------------------------------------------------------------------
# what the result and the command line say


def _cli_json(capsys, *extra):
    code = main(["estimate", "-p", "24-cell", "--metric", "quotient", "--method", "frontier",
                 "--population", "3", "--samples", "120", "--json", *extra])  # fmt: skip
    assert code == 0
    return json.loads(capsys.readouterr().out)


def test_cli_json_says_what_symmetry_did(capsys):
    d = _cli_json(capsys)
    assert d["symmetry"] and "race of 10 batches" in d["symmetry"]
    fixed = d["symmetry"].startswith("free ends counted exactly as 12 x")
    kept = d["symmetry"].startswith("vertex-transitive, but free ends kept")
    assert fixed != kept
    assert _cli_json(capsys, "--no-symmetry")["symmetry"] == ""
    assert _cli_json(capsys, "--start", "1")["symmetry"] == ""
    assert _cli_json(capsys, "--closed")["symmetry"] == ""


def test_summary_mentions_symmetry_exactly_when_the_field_is_set():
    a = dense(VT_GRAPHS["petersen"])
    for sym in (True, False):
        r = estimate_path_count(a, method="frontier", population=2, samples=8, seed=3,
                                use_symmetry=sym)  # fmt: skip
        assert ("Symmetry:" in r.summary()) == bool(r.symmetry) == sym
        assert r.to_dict()["symmetry"] == r.symmetry


def test_an_exact_count_from_the_start_fixed_probe_is_the_true_count():
    # C_n thins at population 1 with free ends but not from vertex 0: n x 2 routes, exactly
    for n in (5, 6, 9):
        a = dense(nx.cycle_graph(n))
        r = estimate_path_count(a, method="frontier", population=2, samples=4, seed=0)
        assert r.exact and r.estimate == 2 * n == count_paths(a)
        assert r.symmetry.startswith(f"free ends counted exactly as {n} x")
