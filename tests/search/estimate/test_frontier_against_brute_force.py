"""The frontier estimator (``method="frontier"``) against brute force and closed forms.

Everything is checked against references written here: a depth-first listing of directed
Hamiltonian paths (free ends, fixed start, fixed end, both), of directed Hamiltonian cycles
listed from a start (one per direction), and closed-form counts (``n!`` on ``K_n``; a chain
of cliques sharing cut vertices, whose count is a product). Edge cases covered: start == end,
closed tours on n < 3, a guide that underflows, an exact 0, n = 1.
"""

from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
import pytest

from routesearch.errors import InvalidInputError
from routesearch.search.estimate import estimate_path_count, hamilton_target
from routesearch.search.estimate.frontier.guide import fit_guide
from routesearch.search.estimate.frontier.kernel import CATEGORIES, INNER, thin
from routesearch.search.estimate.frontier.plan import PAIR_BUCKETS, frontier_plan
from routesearch.search.estimate.frontier.run import run_frontier
from routesearch.search.estimate.zero import no_route_proof

# ---------------------------------------------------------------------------------------------
# references


def brute_paths(adj, start=None, end=None) -> int:
    """Directed Hamiltonian paths (from ``start``, to ``end``) by depth-first listing."""
    n = len(adj)
    nb = [np.flatnonzero(adj[v]).tolist() for v in range(n)]
    seen = [False] * n

    def go(v, k):
        if k == n:
            return int(end is None or v == end)
        total = 0
        for u in nb[v]:
            if not seen[u]:
                seen[u] = True
                total += go(u, k + 1)
                seen[u] = False
        return total

    total = 0
    for s in range(n) if start is None else [start]:
        seen[s] = True
        total += go(s, 1)
        seen[s] = False
    return total


def brute_cycles(adj, start) -> int:
    """Directed Hamiltonian cycles listed from ``start`` (each direction once)."""
    return sum(brute_paths(adj, start, int(v)) for v in np.flatnonzero(adj[start]))


def graph(n, edges):
    a = np.zeros((n, n), dtype=bool)
    for u, v in edges:
        a[u, v] = a[v, u] = True
    return a


def complete(n):
    return np.ones((n, n), dtype=bool) & ~np.eye(n, dtype=bool)


def path(n):
    return graph(n, [(i, i + 1) for i in range(n - 1)])


def cycle(n):
    return graph(n, [(i, (i + 1) % n) for i in range(n)])


def star(n):
    return graph(n, [(0, i) for i in range(1, n)])


def bipartite(m, k):
    return graph(m + k, [(i, m + j) for i in range(m) for j in range(k)])


def clique_chain(m, k):
    """``k`` copies of ``K_m``, consecutive ones sharing one (cut) vertex."""
    n = k * (m - 1) + 1
    a = np.zeros((n, n), dtype=bool)
    for b in range(k):
        vs = np.arange(b * (m - 1), b * (m - 1) + m)
        a[np.ix_(vs, vs)] = True
    return a & ~np.eye(n, dtype=bool)


def clique_chain_count(m, k) -> int:
    """Directed Hamiltonian paths of :func:`clique_chain` (k >= 2): the path runs from a free
    vertex of one end clique to one of the other, through every clique in turn."""
    return 2 * math.factorial(m - 1) ** 2 * math.factorial(m - 2) ** (k - 2)


FAMILIES = {
    "K2": complete(2),
    "K3": complete(3),
    "K4": complete(4),
    "K6": complete(6),
    "P2": path(2),
    "P3": path(3),
    "P6": path(6),
    "C3": cycle(3),
    "C4": cycle(4),
    "C7": cycle(7),
    "star3": star(3),
    "star5": star(5),
    "K2,3": bipartite(2, 3),
    "K3,3": bipartite(3, 3),
    "K3,4": bipartite(3, 4),
    # K4 with one and with two pendant vertices (the route must end at the pendants)
    "K4+pendant": graph(5, [(0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3), (3, 4)]),
    "K4+2pendants": graph(6, [(0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3), (3, 4), (0, 5)]),
    "lollipop": graph(5, [(0, 1), (1, 2), (2, 0), (2, 3), (3, 4)]),
    "bowtie": graph(5, [(0, 1), (1, 2), (2, 0), (2, 3), (3, 4), (4, 2)]),
    "theta": graph(6, [(0, 1), (1, 2), (2, 3), (0, 4), (4, 3), (0, 5), (5, 3)]),
    "cube": graph(8, [(i, i ^ b) for i in range(8) for b in (1, 2, 4) if i < i ^ b]),
    "wheel6": graph(6, [(0, i) for i in range(1, 6)] + [(i, i % 5 + 1) for i in range(1, 6)]),
    "grid2x3": graph(6, [(0, 1), (1, 2), (3, 4), (4, 5), (0, 3), (1, 4), (2, 5)]),
    "clique-chain": clique_chain(4, 3),
    "disconnected": graph(4, [(0, 1), (2, 3)]),
    "isolated-vertex": graph(4, [(0, 1), (1, 2)]),
}


def variants(adj):
    """Every (keywords, exact count) of the target conventions on ``adj`` (start != end)."""
    n = len(adj)
    out = [({}, brute_paths(adj))]
    for s in range(n):
        out.append(({"start": s}, brute_paths(adj, s)))
        out.append(({"end": s}, brute_paths(adj, None, s)))
        if n >= 3:
            out.append(({"start": s, "closed": True}, brute_cycles(adj, s)))
        for e in range(n):
            if e != s:
                out.append(({"start": s, "end": e}, brute_paths(adj, s, e)))
    return out


def truth_of(adj, kw) -> int:
    if kw.get("closed"):
        return brute_cycles(adj, kw.get("start", 0))
    return brute_paths(adj, kw.get("start"), kw.get("end"))


def frontier_run(adj, budget=10**6, seed=0, guide=None, **kw):
    t = hamilton_target(adj, **kw)
    return run_frontier(t, frontier_plan(t), budget, np.random.default_rng(seed), guide=guide)


# ---------------------------------------------------------------------------------------------
# 1. exact without thinning


def test_references_agree_with_closed_forms():
    assert brute_paths(complete(5)) == math.factorial(5)
    assert brute_cycles(complete(3), 0) == 2
    assert brute_cycles(complete(4), 0) == 6
    assert brute_cycles(cycle(6), 2) == 2
    for m, k in [(4, 2), (4, 3), (5, 3), (3, 4)]:
        assert brute_paths(clique_chain(m, k)) == clique_chain_count(m, k)


@pytest.mark.parametrize("name", list(FAMILIES))
def test_unthinned_count_is_exact_for_every_end_convention(name):
    adj = FAMILIES[name]
    for kw, truth in variants(adj):
        r = frontier_run(adj, **kw)
        assert r.resamplings == 0
        assert r.estimate == pytest.approx(truth, rel=1e-12, abs=1e-12), kw
        if hamilton_target(adj, **kw).connected:
            assert r.exact_count == truth, kw


def test_random_graphs_are_counted_exactly():
    rng = np.random.default_rng(20261213)
    for _ in range(150):
        n = int(rng.integers(2, 10))
        a = np.triu(rng.random((n, n)) < rng.uniform(0.2, 0.9), 1)
        a = a | a.T
        for kw, truth in (
            [({}, brute_paths(a)), ({"start": 0}, brute_paths(a, 0))]
            + ([({"start": 1, "end": n - 1}, brute_paths(a, 1, n - 1))] if n > 2 else [])
            + ([({"start": n - 1, "closed": True}, brute_cycles(a, n - 1))] if n >= 3 else [])
        ):
            r = frontier_run(a, **kw)
            assert r.estimate == pytest.approx(truth, rel=1e-12, abs=1e-12), (a.tolist(), kw)


def test_small_closed_tours():
    # directed Hamiltonian cycles listed from the start, one per direction
    assert frontier_run(complete(3), closed=True).exact_count == 2
    assert frontier_run(complete(4), start=2, closed=True).exact_count == 6
    assert frontier_run(complete(5), closed=True).exact_count == 24
    assert frontier_run(cycle(5), start=3, closed=True).exact_count == 2
    assert frontier_run(path(4), closed=True).exact_count == 0
    assert frontier_run(FAMILIES["K4+pendant"], start=4, closed=True).exact_count == 0
    assert frontier_run(bipartite(3, 3), closed=True).exact_count == brute_cycles(
        bipartite(3, 3), 0
    )


def test_pendant_ends():
    lol = FAMILIES["lollipop"]  # triangle 0-1-2 with the tail 2-3-4
    assert frontier_run(lol, start=4).exact_count == 2  # 4-3-2-{0,1}-{1,0}
    assert frontier_run(lol, start=0).exact_count == 1
    assert frontier_run(lol, start=2).exact_count == 0
    assert frontier_run(lol, start=4, end=0).exact_count == 1
    assert frontier_run(star(3), start=1, end=2).exact_count == 1
    assert frontier_run(star(4)).exact_count == 0
    assert frontier_run(star(4), start=0).exact_count == 0


def test_the_public_api_reports_exact_counts():
    for adj, kw, truth in [
        (complete(2), {}, 2),
        (complete(3), {"closed": True}, 2),
        (complete(6), {}, 720),
        (complete(6), {"start": 1, "end": 4}, 24),
        (FAMILIES["cube"], {"closed": True}, brute_cycles(FAMILIES["cube"], 0)),
        (FAMILIES["K4+2pendants"], {}, brute_paths(FAMILIES["K4+2pendants"])),
        (star(4), {}, 0),
    ]:
        r = estimate_path_count(adj, method="frontier", samples=200, population=100, **kw)
        assert r.exact, kw
        assert r.estimate == r.ci_low == r.ci_high == truth, kw
        assert r.std_error == 0.0


def test_a_disconnected_graph_is_a_proved_zero():
    r = estimate_path_count(FAMILIES["isolated-vertex"], method="frontier", samples=100)
    assert r.proved_zero and r.estimate == r.ci_high == 0.0 and not r.exists


def test_one_vertex_counts_one_route():
    for kw in ({}, {"start": 0}):
        assert frontier_run(complete(1), **kw).estimate == 1.0
        r = estimate_path_count(complete(1), method="frontier", samples=100, **kw)
        assert r.estimate == pytest.approx(1.0)


def test_one_vertex_is_reported_exact():
    r = estimate_path_count(complete(1), method="frontier", samples=100)
    assert r.exact and r.estimate == r.ci_low == r.ci_high == 1


@pytest.mark.parametrize("adj", [complete(2), complete(4), path(3)], ids=["K2", "K4", "P3"])
def test_start_equal_to_end_is_refused(adj):
    with pytest.raises(InvalidInputError):
        estimate_path_count(adj, method="frontier", start=0, end=0, samples=100)


@pytest.mark.parametrize("n", [1, 2])
def test_closed_tour_on_fewer_than_three_vertices_is_refused(n):
    with pytest.raises(InvalidInputError):
        estimate_path_count(complete(n), method="frontier", closed=True, samples=100)


#: No check before sampling proves it (routesearch.search.estimate.zero), yet it has no
#: Hamiltonian path: its ends must be the leaves 2 and 5, and a path from 1 to 3 between them
#: takes 0 or 4, not both.
NO_PATH_UNPROVED = graph(6, [(0, 1), (0, 3), (1, 2), (1, 3), (1, 4), (3, 4), (3, 5)])


def test_an_exact_zero_is_reported_exact():
    assert brute_paths(NO_PATH_UNPROVED) == 0
    assert no_route_proof(hamilton_target(NO_PATH_UNPROVED)) is None
    r = estimate_path_count(NO_PATH_UNPROVED, method="frontier", samples=100)
    assert r.exact and r.estimate == r.ci_high == 0 and not r.exists and not r.proved_zero
    # the star K1,3 has three vertices of degree 1 for two ends: proved 0 before any batch
    star_r = estimate_path_count(star(4), method="frontier", samples=100)
    assert star_r.proved_zero and star_r.exact and star_r.batches == 0 and star_r.estimate == 0


def test_the_summary_of_an_exact_zero_says_it_is_exact():
    r = estimate_path_count(NO_PATH_UNPROVED, method="frontier", samples=100)
    assert r.exact
    assert "NOT show" not in r.summary() and "exact" in r.summary()


# ---------------------------------------------------------------------------------------------
# 3. large counts


def test_counts_just_below_the_integer_limit_are_exact():
    adj = clique_chain(6, 10)  # 3.17e15 directed paths: 1.58e15 undirected, below 2**52
    truth = clique_chain_count(6, 10)
    r = frontier_run(adj)
    assert r.exact_count == truth and r.resamplings == 0


@pytest.mark.parametrize("k", [11, 12, 13])
def test_counts_above_2_53_are_accurate_but_never_called_exact(k):
    adj = clique_chain(6, k)
    truth = clique_chain_count(6, k)
    assert truth > 2**53
    r = frontier_run(adj)
    assert r.exact_count is None
    assert r.log_estimate == pytest.approx(math.log(truth), abs=1e-12)
    api = estimate_path_count(adj, method="frontier", samples=200, population=100)
    assert not api.exact
    assert api.ci_low <= truth <= api.ci_high
    assert api.estimate == pytest.approx(truth, rel=1e-12)


def test_counts_beyond_float_range_keep_their_logarithm():
    adj = clique_chain(6, 230)  # ~1.4e319 directed paths
    log10_truth = math.log10(2) + 2 * math.log10(120) + 228 * math.log10(24)
    r = frontier_run(adj)
    assert r.exact_count is None and math.isfinite(r.log_estimate)
    assert r.log_estimate / math.log(10) == pytest.approx(log10_truth, abs=1e-10)
    api = estimate_path_count(adj, method="frontier", samples=200, population=100)
    assert not api.exact
    assert api.log10_estimate == pytest.approx(log10_truth, abs=1e-10)


@pytest.mark.parametrize("n", [10, 11])
def test_complete_graphs_exact_when_unthinned(n):
    assert frontier_run(complete(n)).exact_count == math.factorial(n)


def test_large_complete_graph_is_an_estimate_near_n_factorial():
    n = 20
    r = estimate_path_count(complete(n), method="frontier", population=300, samples=3000, seed=1)
    assert not r.exact and r.ci_low < r.ci_high
    assert 0.5 < r.estimate / math.factorial(n) < 2.0
    assert all(b is not None and math.isfinite(b) for b in r.batch_log10)


# ---------------------------------------------------------------------------------------------
# 2. unbiasedness when the budget binds


def _mean_and_se(t, plan, budget, seeds, guide=None):
    runs = np.array([
        run_frontier(t, plan, budget, np.random.default_rng(s), guide=guide).estimate
        for s in range(seeds)
    ])  # fmt: skip
    return runs.mean(), runs.std(ddof=1) / math.sqrt(runs.size), runs


UNBIASED = [
    ("K7", complete(7), {}, 1),
    ("K7", complete(7), {"start": 0}, 3),
    ("K7", complete(7), {"start": 0, "closed": True}, 2),
    ("cube", FAMILIES["cube"], {}, 2),
    ("cube", FAMILIES["cube"], {"start": 0, "end": 7}, 1),
    ("cube", FAMILIES["cube"], {"closed": True}, 3),
    ("K3,4", bipartite(3, 4), {"end": 2}, 2),
    ("K4+2pendants", FAMILIES["K4+2pendants"], {}, 1),
    ("clique-chain", clique_chain(4, 4), {}, 2),
]


@pytest.mark.parametrize(
    "name,adj,kw,budget", UNBIASED, ids=[f"{c[0]}-{c[2]}-{c[3]}" for c in UNBIASED]
)
def test_thinned_mean_matches_the_exact_count(name, adj, kw, budget):
    t = hamilton_target(adj, **kw)
    plan = frontier_plan(t)
    truth = truth_of(adj, kw)
    mean, se, runs = _mean_and_se(t, plan, budget, 500)
    if truth == 0:
        assert np.all(runs == 0)
        return
    assert se > 0  # the budget did bind
    assert abs(mean - truth) <= 4.5 * se, (mean, truth, se)


@pytest.mark.parametrize(
    "name,adj,kw,budget", UNBIASED[:6], ids=[f"{c[0]}-{c[2]}-{c[3]}" for c in UNBIASED[:6]]
)
def test_thinned_mean_with_a_fitted_guide(name, adj, kw, budget):
    # the pilot must keep at least 5 states per step, or the fit is all zeros (g = 1)
    t = hamilton_target(adj, **kw)
    plan = frontier_plan(t)
    guide = fit_guide(t, plan, np.random.SeedSequence(11), budget=40)
    assert max(np.abs(step[0]).max() for step in guide) > 0  # a real, non-trivial guide
    truth = truth_of(adj, kw)
    mean, se, _ = _mean_and_se(t, plan, budget, 500, guide)
    assert se > 0
    assert abs(mean - truth) <= 4.5 * se, (mean, truth, se)


def test_a_pilot_below_five_states_fits_no_guide_at_all():
    # a finding about the existing tests, not a failure: fit_guide(budget=3) returns all
    # zeros, so test_estimate_frontier's "guided" runs at budget 3 are the unguided ones
    t = hamilton_target(complete(7))
    plan = frontier_plan(t)
    guide = fit_guide(t, plan, np.random.SeedSequence(7), budget=3)
    assert all(np.abs(np.concatenate([x.ravel() for x in step])).max() == 0 for step in guide)


def _steep_guide(plan, n, coef):
    """A positive guide (g = exp(coef * #degree-2 slots)): legitimate, however steep."""
    guide = []
    for _ in range(n):
        table = np.zeros((plan.slots, CATEGORIES))
        table[:, 3] = coef  # category 3: degree 2 (INNER)
        guide.append((table, np.zeros(3), np.zeros(PAIR_BUCKETS)))
    return guide


def test_a_mild_hand_made_guide_keeps_the_estimate_unbiased():
    t = hamilton_target(complete(6))
    plan = frontier_plan(t)
    mean, se, _ = _mean_and_se(t, plan, 2, 600, _steep_guide(plan, t.n, 1.0))
    assert se > 0 and abs(mean - 720) <= 4.5 * se


def test_a_steep_positive_guide_keeps_the_estimate_unbiased():
    assert INNER == -3 and CATEGORIES == 4
    t = hamilton_target(complete(6))
    plan = frontier_plan(t)
    mean, se, runs = _mean_and_se(t, plan, 2, 200, _steep_guide(plan, t.n, 2000.0))
    assert abs(mean - 720) <= 4.5 * se + 1e-9


class _FixedU:
    """A stand-in generator whose one uniform draw is given."""

    def __init__(self, u):
        self.u = u

    def random(self):
        return self.u


@pytest.mark.parametrize(
    "w,g,budget",
    [
        ([1.0, 1.0, 1.0, 1.0, 1.0], None, 2),  # all tied
        ([4.0, 4.0, 1.0, 1.0], None, 3),  # ties at the top
        ([5.0, 1.0, 1.0, 1.0], None, 2),
        ([3.0, 3.0, 3.0, 1.0, 1.0, 1.0], [1.0, 2.0, 3.0, 1.0, 1.0, 1.0], 4),
        ([1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0], [7.0, 6.0, 5.0, 4.0, 3.0, 2.0, 1.0], 1),
        ([1.0, 0.01, 0.05, 2.0], [1.0, 10.0, 1.0, 0.1], 2),  # guide reverses the order
    ],
)
def test_thin_keeps_every_weight_in_expectation_exactly(w, g, budget):
    # average over a fine grid of the single uniform draw: the expectation, not a sample of it
    w = np.array(w)
    g = None if g is None else np.array(g)
    grid = 20000
    total = np.zeros(w.size)
    kept = []
    for j in range(grid):
        idx, nw = thin(w, budget, _FixedU((j + 0.5) / grid), g)
        assert np.all(np.isfinite(nw)) and np.all(nw > 0)
        np.add.at(total, idx, nw)
        kept.append(idx.size)
    assert total / grid == pytest.approx(w, rel=2e-3)
    assert np.mean(kept) == pytest.approx(budget, abs=2e-3 * budget + 1e-9)


# ---------------------------------------------------------------------------------------------
# 4. contract


@pytest.mark.parametrize(
    "kw",
    [
        {"population": 0},
        {"population": -5},
        {"population": 10**7},
        {"population": 2.5},
        {"population": True},
        {"method": "frontiers"},
        {"method": "sis"},
        {"samples": 3, "population": 2},
        {"start": 9},
        {"closed": True, "end": 1},
    ],
)
def test_bad_inputs_give_one_line_errors(kw):
    args = {"method": "frontier", "samples": 100, **kw}
    with pytest.raises(InvalidInputError) as err:
        estimate_path_count(complete(4), **args)
    text = str(err.value)
    assert text and "\n" not in text


def test_cli_refuses_population_zero_in_one_line():
    p = subprocess.run(
        [sys.executable, "-m", "routesearch", "estimate", "-p", "24-cell", "--method", "frontier",
         "--population", "0"],
        capture_output=True, text=True, timeout=60,
    )  # fmt: skip
    assert p.returncode == 2
    assert p.stdout == ""
    assert len(p.stderr.strip().splitlines()) == 1 and "population" in p.stderr


def test_cli_refuses_too_large_population_in_one_line():
    p = subprocess.run(
        [sys.executable, "-m", "routesearch", "estimate", "-p", "24-cell", "--method", "frontier",
         "--population", "10000000", "--quiet"],
        capture_output=True, text=True, timeout=60,
    )  # fmt: skip
    assert p.returncode == 2 and p.stdout == ""
    assert len(p.stderr.strip().splitlines()) == 1 and "population" in p.stderr


# ---------------------------------------------------------------------------------------------
# 5. reproducibility


def test_same_seed_same_result_and_other_seeds_differ():
    adj = clique_chain(4, 5)
    kw = dict(method="frontier", population=3, samples=120)
    a = estimate_path_count(adj, seed=3, **kw)
    b = estimate_path_count(adj, seed=3, **kw)
    c = estimate_path_count(adj, seed=4, **kw)
    assert not a.exact
    assert a.batch_log10 == b.batch_log10 and a.estimate == b.estimate
    assert a.batch_log10 != c.batch_log10


def test_workers_one_and_two_give_identical_guided_results():
    adj = FAMILIES["cube"]
    kw = dict(method="frontier", population=6, samples=120, seed=9, closed=True)
    one = estimate_path_count(adj, workers=1, **kw)
    two = estimate_path_count(adj, workers=2, **kw)
    assert not one.exact
    assert one.batch_log10 == two.batch_log10
    assert (one.estimate, one.ci_low, one.ci_high) == (two.estimate, two.ci_low, two.ci_high)


def test_a_fresh_seed_is_reproduced_from_the_reported_entropy():
    kw = dict(method="frontier", population=3, samples=60)
    a = estimate_path_count(complete(6), seed=None, **kw)
    b = estimate_path_count(complete(6), seed=a.entropy, **kw)
    assert not a.exact and a.batch_log10 == b.batch_log10
