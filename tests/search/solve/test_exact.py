"""The exact solver for general orientation sets (routesearch.search.solve.exact).

Ground truth from independent methods: Held-Karp dynamic programming on small sets (the shared
reference in tests/helpers.py), CP-SAT on the
complete graph (another formulation) on sets of ~40, and properties of every answer (a
permutation, the stated length, ends respected, bound <= length).
"""

import itertools
import math
import time

import numpy as np
import pytest
from helpers import distances
from helpers import held_karp as held_karp_dp
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from bench.families import clusters
from routesearch.core.grids import group_orientations, hopf_grid, random_orientations
from routesearch.search.solve.exact import LENGTH_TOL, budgets, solve_exact
from routesearch.search.solve.exact.branchcut import branch_and_cut
from routesearch.search.solve.exact.costs import DENSE_LIMIT, tour_costs
from routesearch.search.solve.exact.ils import ils_tour
from routesearch.search.solve.exact.onetree import held_karp, one_tree
from routesearch.search.solve.exact.primal import two_opt_tour


def arcs(q, metric="quotient"):
    return distances(q, metric)


def route_length(order, a, closed):
    steps = list(zip(order[:-1], order[1:], strict=True))
    if closed:
        steps.append((order[-1], order[0]))
    return math.fsum(a[i, j] for i, j in steps)


def check_answer(out, a, *, closed, start=None, end=None):
    n = len(a)
    assert sorted(out.order) == list(range(n))
    assert out.length == pytest.approx(route_length(out.order, a, closed), abs=1e-12)
    assert out.lower_bound <= out.length + 1e-12
    if start is not None:
        assert out.order[0] == start
    if end is not None:
        assert out.order[-1] == end


@pytest.mark.parametrize("n", [3, 6, 9, 10])
@pytest.mark.parametrize(
    ("closed", "start", "end"),
    [(False, None, None), (True, None, None), (False, 1, None), (False, None, 2), (False, 0, 2)],
)
def test_matches_dynamic_programming(n, closed, start, end):
    q = random_orientations(n, seed=100 + n)
    a = arcs(q)
    out = solve_exact(q, closed=closed, start=start, end=end, time_limit=20)
    check_answer(out, a, closed=closed, start=start, end=end)
    assert out.status == "OPTIMAL"
    assert abs(out.length - held_karp_dp(a, closed=closed, start=start, end=end)) <= LENGTH_TOL


def test_paper_metric_matches_dynamic_programming():
    q = random_orientations(9, seed=3)
    a = arcs(q, "paper")
    out = solve_exact(q, metric="paper", time_limit=20)
    assert out.status == "OPTIMAL"
    assert abs(out.length - held_karp_dp(a, closed=False)) <= LENGTH_TOL


def complete_graph_cpsat(a, closed, scale=10**6):
    """CP-SAT AddCircuit on the complete graph with costs round(scale * arc): another model."""
    from ortools.sat.python import cp_model

    n = len(a)
    model = cp_model.CpModel()
    arcs_, cost = [], []
    for i, j in itertools.permutations(range(n), 2):
        x = model.new_bool_var("")
        arcs_.append((i, j, x))
        cost.append(int(round(scale * a[i, j])) * x)
    if not closed:
        for i in range(n):
            arcs_ += [(n, i, model.new_bool_var("")), (i, n, model.new_bool_var(""))]
    model.add_circuit(arcs_)
    model.minimize(sum(cost))
    solver = cp_model.CpSolver()
    solver.parameters.max_time_in_seconds = 60
    solver.parameters.num_workers = 1
    solver.parameters.linearization_level = 2
    assert solver.solve(model) == cp_model.OPTIMAL
    k = n if closed else n - 1
    return (solver.objective_value - 0.5 * k) / scale  # rounding moves a route by <= k/2 units


@pytest.mark.parametrize("closed", [False, True])
def test_agrees_with_complete_graph_cpsat(closed):
    q = random_orientations(40, seed=8)
    a = arcs(q)
    out = solve_exact(q, closed=closed, time_limit=30)
    check_answer(out, a, closed=closed)
    assert out.status == "OPTIMAL"
    # the CP-SAT optimum bounds every route from below (after its rounding): ours is within it
    cp_bound = complete_graph_cpsat(a, closed)
    assert cp_bound - 1e-9 <= out.length <= cp_bound + 40 * 1e-6 + 1e-9


def jittered(q, scale, seed):
    rng = np.random.default_rng(seed)
    kick = Rotation.from_rotvec(rng.normal(size=(len(q), 3)) * scale)
    r = kick * Rotation.from_quat(q[:, [1, 2, 3, 0]])
    return r.as_quat()[:, [3, 0, 1, 2]]


@settings(max_examples=6, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    group=st.sampled_from(["T", "O"]),
    scale=st.floats(1e-6, 1e-4),
    seed=st.integers(0, 2**16),
    closed=st.booleans(),
)
def test_near_ties_proved_against_an_exact_subset_dp(group, scale, seed, closed):
    # A rotation group jittered by 1e-6..1e-4 rad: many routes within the jitter of each
    # other, where integer scalings and certificates break. The answer must equal the DP
    # optimum (T: 12 orientations) or be no longer than CP-SAT's (O: 24).
    q = jittered(group_orientations(group), scale, seed)
    a = arcs(q)
    out = solve_exact(q, closed=closed, time_limit=30)
    check_answer(out, a, closed=closed)
    assert out.status == "OPTIMAL"
    if group == "T":
        assert abs(out.length - held_karp_dp(a, closed=closed)) <= LENGTH_TOL
    else:
        assert out.length <= complete_graph_cpsat(a, closed, scale=10**9) + len(q) * 1e-9


def test_hopf_r0_proved():
    q = hopf_grid(0)
    out = solve_exact(q, time_limit=60)
    check_answer(out, arcs(q), closed=False)
    assert out.status == "OPTIMAL" and out.length - out.lower_bound <= LENGTH_TOL


def test_one_tree_bound_never_exceeds_the_optimum():
    # For arbitrary penalties the 1-tree value is a lower bound on every tour (DP optimum).
    q = random_orientations(9, seed=21)
    a = arcs(q)
    c = tour_costs(n=9, closed=True, start=None, end=None, angles=a)
    rng = np.random.default_rng(1)
    opt = held_karp_dp(a, closed=True)
    for _ in range(20):
        pi = rng.normal(scale=0.3, size=c.size - 1)
        t = one_tree(c, pi)
        assert t.value <= opt + 1e-12


def test_branch_and_cut_bound_is_a_lower_bound():
    q = random_orientations(30, seed=4)
    a = arcs(q)
    c = tour_costs(n=30, closed=True, start=None, end=None, angles=a)
    iu, ju = np.triu_indices(c.size, 1)
    cost = c.edge_cost(iu, ju)
    out = branch_and_cut(
        c.size,
        iu,
        ju,
        cost,
        fixed_one=np.zeros(len(iu), bool),
        upper=1e3,
        prune_tol=0.0,
        deadline=math.inf,
    )
    ref = solve_exact(q, closed=True, time_limit=30)
    assert out.status == "OPTIMAL"
    assert out.bound <= ref.length + 1e-12
    assert abs(out.tour_length - ref.length) <= LENGTH_TOL


def test_time_limit_gives_a_feasible_route_with_a_proved_gap():
    q = random_orientations(300, seed=2)
    out = solve_exact(q, time_limit=1.0)
    check_answer(out, arcs(q), closed=False)
    assert out.status in ("OPTIMAL", "FEASIBLE")
    hk = held_karp(
        tour_costs(n=300, closed=False, start=None, end=None, q=q), out.length, deadline=0
    )
    assert out.lower_bound >= hk.bound - 1e-9  # at least the zero-penalty 1-tree bound


# ------------------------------------------------------------------------ entry point and CLI
def test_shortest_route_sends_general_sets_to_the_exact_solver():
    from routesearch.search.solve import shortest_route

    q = random_orientations(40, seed=8)
    r = shortest_route(q, closed=True, start=5, time_limit=30)
    ref = solve_exact(q, closed=True, time_limit=30)
    assert r.status == "OPTIMAL" and "Held-Karp" in r.proof
    assert r.labels[0] == 5 and sorted(r.labels) == list(range(1, 41))
    assert abs(r.length - ref.length) <= LENGTH_TOL
    assert r.length == pytest.approx(float(np.sum(r.step_angles)), abs=1e-12)


def test_polytopes_keep_the_certificate():
    from routesearch.search.solve import shortest_route

    r = shortest_route("600-cell", "quotient")
    assert r.status == "OPTIMAL" and r.proof.startswith("certificate")


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"gap": -0.1}, "gap: must be"),
        ({"gap": "x"}, "not a number"),
        ({"method": "simplex"}, "method"),
        ({"method": "exact", "max_step": 1.0}, "max_step"),
        ({"time_limit": 0}, "time_limit"),
    ],
)
def test_shortest_route_refuses_bad_options(kwargs, match):
    from routesearch.errors import InvalidInputError
    from routesearch.search.solve import shortest_route

    with pytest.raises(InvalidInputError, match=match):
        shortest_route(random_orientations(12, seed=1), **kwargs)


def test_gap_stops_early_with_a_proved_bound():
    from routesearch.search.solve import shortest_route

    q = random_orientations(150, seed=9)
    r = shortest_route(q, gap=0.05, time_limit=30)
    assert r.lower_bound <= r.length
    assert r.status == "OPTIMAL" or (r.length - r.lower_bound) <= 0.05 * r.length


def test_cli_solve_grid(capsys):
    from routesearch.cli.main import main

    assert main(["solve", "--grid", "group:T", "--closed", "--quiet"]) == 0
    out = capsys.readouterr().out
    assert "group:T" in out and "status: OPTIMAL" in out and "route (12 orientations)" in out


@pytest.mark.parametrize(
    "argv",
    [
        ["solve", "--grid", "hopf:9"],
        ["solve", "--grid", "cube"],
        ["solve", "--grid", "hopf:0", "--gap", "2"],
        ["solve", "--grid", "hopf:0", "--quaternions", "x.csv"],
    ],
)
def test_cli_bad_grid_one_line_exit_2(capsys, argv):
    from routesearch.cli.main import main

    assert main(argv) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and "error" in err


def test_cli_json_is_clean_json_in_a_fresh_process(tmp_path):
    # HiGHS prints a banner on stdout at its first instance; --json must stay parseable.
    import json
    import subprocess
    import sys

    out = subprocess.run(
        [sys.executable, "-m", "routesearch", "solve", "--grid", "random:60:3", "--json"],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        timeout=120,
    )
    assert out.returncode == 0, out.stderr
    d = json.loads(out.stdout)
    assert d["status"] == "OPTIMAL" and len(d["labels"]) == 60


# --- the first route without LKH : iterated 2-opt/3-opt/Or-opt ----------------------------------


def _ils_case(n, closed, start, end, seed):
    q = random_orientations(n, seed=seed)
    return q, tour_costs(n=n, closed=closed, start=start, end=end, q=q)


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    n=st.integers(8, 60),
    ends=st.sampled_from(
        [(False, None, None), (True, None, None), (False, 0, None), (False, 1, 3)]
    ),
    seed=st.integers(0, 10_000),
)
def test_ils_tour_is_a_valid_route_never_longer_than_two_opt(n, ends, seed):
    closed, start, end = ends
    _, c = _ils_case(n, closed, start, end, seed)
    nn = two_opt_tour(c, deadline=time.perf_counter())  # nearest neighbour only
    two = two_opt_tour(c, deadline=time.perf_counter() + 60)
    t, done = ils_tour(c, nn, kicks=30 * c.size, deadline=time.perf_counter() + 60, seed=seed)
    assert done == 30 * c.size
    assert sorted(t) == list(range(c.size))
    sp = c.size - 1
    i = t.index(sp)
    for f in c.forced:  # a fixed end stays next to the dummy node
        assert f in (t[i - 1], t[(i + 1) % len(t)])
    assert c.tour_length(t) <= c.tour_length(two) + 1e-12
    if n <= 12:  # and never below the optimum of the subset dynamic programme
        a = arcs(random_orientations(n, seed=seed))
        opt = held_karp_dp(a, closed=closed, start=start, end=end)
        assert c.tour_length(t) >= opt - 1e-9


def test_ils_tour_same_seed_same_tour():
    _, c = _ils_case(120, False, None, None, 7)
    nn = two_opt_tour(c, deadline=time.perf_counter())
    far = time.perf_counter() + 60
    assert ils_tour(c, nn, kicks=2000, deadline=far, seed=3) == ils_tour(
        c, nn, kicks=2000, deadline=far, seed=3
    )


def test_first_route_without_lkh_is_the_iterated_search():
    q = random_orientations(13, seed=5)
    a = arcs(q)
    out = solve_exact(q, closed=True, time_limit=20, first_route="local-search")
    assert "iterated 2-opt/3-opt/Or-opt" in out.stats["first_route"]
    assert out.proof.endswith("first route by " + out.stats["first_route"])
    check_answer(out, a, closed=True)
    assert out.status == "OPTIMAL"
    assert abs(out.length - held_karp_dp(a, closed=True)) <= LENGTH_TOL


def test_routes_from_the_lp_when_the_first_route_is_poor(monkeypatch):
    # no kicks in the first local search: the route built from the root LP's values and the
    # rounds of local search on the LP's neighbour lists must close the gap
    import routesearch.search.solve.exact.primal as primal

    monkeypatch.setattr(primal, "KICKS_PER_NODE", 0)
    q = clusters(6, 7, 2.0, seed=3)
    a = arcs(q)
    out = solve_exact(q, closed=True, time_limit=30, first_route="local-search")
    check_answer(out, a, closed=True)
    assert out.stats["lp_bound"] <= out.length + 1e-12
    # against a second model (CP-SAT on the complete graph, costs rounded to 1e-6 per step)
    cp = complete_graph_cpsat(a, closed=True)
    assert cp - 1e-9 <= out.length
    assert out.lower_bound <= cp + 42 * 1e-6 + 1e-9
    assert out.status == "OPTIMAL"


# --- large sets without an n x n table: neighbour lists, costs on the fly ---------------


def _without_matrix(c):
    """The same tour problem with its costs computed from the quaternions on the fly (as for
    sets above DENSE_LIMIT)."""
    import dataclasses

    return dataclasses.replace(c, dense=None)


@pytest.mark.parametrize("stored", [True, False])
@pytest.mark.parametrize("ends", [(False, None, None), (True, None, None), (False, 2, 5)])
def test_neighbour_lists_are_the_nearest_by_brute_force(stored, ends):
    from routesearch.search.solve.exact.ils import neighbour_lists

    closed, start, end = ends
    q, c = _ils_case(40, closed, start, end, 4)
    c = c if stored else _without_matrix(c)
    k = 6
    nbr = neighbour_lists(c, k)
    full = np.full((c.size, c.size), np.inf)  # every cost, from the quaternions (helpers)
    m = c.size - 1
    full[:m, :m] = arcs(q)[:m, :m]
    sp = np.where(np.isfinite(c.special), c.special, np.inf)
    if c.forced:  # only the fixed ends count as neighbours of the dummy
        sp = np.where(np.isin(np.arange(m), c.forced), 0.0, np.inf)
    full[m, :m] = full[:m, m] = sp
    np.fill_diagonal(full, np.inf)
    for v in range(m):
        row = [x for x in nbr[v].tolist() if x >= 0]
        costs = full[v, row]
        assert np.all(np.diff(costs) >= -1e-12)  # nearest first
        kth = np.sort(full[v, :m])[k - 1]  # the k nearest orientations are all there
        assert set(np.nonzero(full[v, :m] < kth - 1e-12)[0]) <= set(row)
        if full[v, m] <= kth - 1e-12:  # and the special node when it is nearer
            assert m in row


@settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    n=st.integers(8, 40),
    ends=st.sampled_from([(False, None, None), (True, None, None), (False, 1, 3)]),
    seed=st.integers(0, 10_000),
)
def test_ils_without_a_matrix_is_a_valid_route_at_least_the_optimum(n, ends, seed):
    closed, start, end = ends
    q, c = _ils_case(n, closed, start, end, seed)
    c = _without_matrix(c)
    nn = two_opt_tour(c, deadline=time.perf_counter())
    t, done = ils_tour(c, nn, kicks=30 * c.size, deadline=time.perf_counter() + 60, seed=seed)
    assert done == 30 * c.size and sorted(t) == list(range(c.size))
    i = t.index(c.size - 1)
    for f in c.forced:
        assert f in (t[i - 1], t[(i + 1) % len(t)])
    assert c.tour_length(t) <= c.tour_length(nn) + 1e-12
    if n <= 12:
        opt = held_karp_dp(arcs(q), closed=closed, start=start, end=end)
        assert c.tour_length(t) >= opt - 1e-9


def test_large_set_runs_without_an_n_by_n_table(monkeypatch):
    # DENSE_LIMIT lowered so that a small set takes the large-set path: no stored matrix,
    # no branch-and-cut, extra local-search rounds, the Held-Karp bound
    import routesearch.search.solve.exact.costs as costs_mod
    import routesearch.search.solve.exact.solver as solver

    monkeypatch.setattr(costs_mod, "DENSE_LIMIT", 30)
    monkeypatch.setattr(solver, "DENSE_LIMIT", 30)
    monkeypatch.setattr(solver, "BRANCH_CUT_MAX", 30)
    q = random_orientations(60, seed=2)
    a = arcs(q)
    seen = []
    real = solver.tour_costs
    monkeypatch.setattr(solver, "tour_costs", lambda **kw: seen.append(real(**kw)) or seen[-1])
    out = solve_exact(q, angles=a, time_limit=10)
    assert seen[0].dense is None
    check_answer(out, a, closed=False)
    cp = complete_graph_cpsat(a, closed=False)  # a second model: its optimum
    assert cp - 1e-9 <= out.length and out.lower_bound <= cp + 60 * 1e-6 + 1e-9
    assert out.stats["first_route"].startswith(("iterated", "LKH"))


# --- branching: reliability branching changes the search, never the answer -------


@pytest.mark.parametrize("strong", [0, 3])
@pytest.mark.parametrize(("n", "seed"), [(15, 3), (20, 4)])  # sets whose root LP is fractional
def test_branch_and_cut_from_no_route_finds_the_optimum(monkeypatch, strong, n, seed):
    # no incumbent (upper 1e3), the complete graph: the tour must come from the LP search
    import routesearch.search.solve.exact.branching as branching

    monkeypatch.setattr(branching, "STRONG_CANDIDATES", strong)
    a = arcs(random_orientations(n, seed=seed))
    c = tour_costs(n=n, closed=False, start=None, end=None, angles=a)
    iu, ju = np.triu_indices(c.size, 1)
    out = branch_and_cut(
        c.size,
        iu,
        ju,
        c.edge_cost(iu, ju),
        fixed_one=np.zeros(len(iu), bool),
        upper=1e3,
        prune_tol=0.0,
        deadline=math.inf,
    )
    assert out.status == "OPTIMAL" and out.nodes > 1  # it branched
    if n <= 15:  # the subset dynamic programme, else CP-SAT (costs rounded to 1e-6 per step)
        opt, tol = held_karp_dp(a, closed=False), LENGTH_TOL
    else:
        opt, tol = complete_graph_cpsat(a, closed=False), n * 1e-6
    assert abs(out.tour_length - opt) <= tol and out.bound <= opt + tol


def test_choose_edge_picks_a_free_fractional_edge():
    from routesearch.search.solve.exact.branching import Pseudocosts, choose_edge

    class NoLP:  # strong branching must not run when every candidate is reliable
        h = None

    pc = Pseudocosts(5)
    pc.count[:] = 1
    pc.total[:] = [[1, 2, 3, 4, 5], [5, 4, 3, 2, 1]]
    x = np.array([0.5, 1.0, 0.3, 0.5, 0.0])
    lo, hi = np.zeros(5), np.ones(5)
    lo[0] = hi[0] = 0.5  # edge 0 is fixed: never chosen
    e = choose_edge(NoLP(), x, lo, hi, pc, 0.0)
    # scores (down x, up 1 - x): edge 2: 3*0.3 * 3*0.7 = 1.89; edge 3: 4*0.5 * 2*0.5 = 2.0
    assert e == 3


@pytest.mark.parametrize("closed", [False, True])
def test_no_time_left_gives_a_route_and_a_proved_bound(closed):
    # a limit spent before the search: nearest-neighbour route, 1-tree bound without penalties
    q = random_orientations(12, seed=8)
    a = arcs(q)
    out = solve_exact(q, closed=closed, time_limit=1e-9)
    assert out.stats["first_route"] == "nearest neighbour"
    check_answer(out, a, closed=closed)
    assert out.lower_bound <= held_karp_dp(a, closed=closed) + 1e-12


@pytest.mark.parametrize("closed", [False, True])
def test_no_time_left_on_a_set_without_a_stored_matrix(closed):
    # above the dense limit: a greedy route on neighbour lists and the degree bound, checked
    # against the same bound from the dense matrix (half the sum of everyone's two shortest
    # steps; an open route's two ends have one)
    q = random_orientations(DENSE_LIMIT + 100, seed=8)
    out = solve_exact(q, closed=closed, time_limit=1e-9)
    assert out.stats["first_route"] == "greedy on neighbour lists"
    assert sorted(out.order) == list(range(len(q)))
    a = arcs(q)
    np.fill_diagonal(a, np.inf)
    two = np.sort(a, axis=1)[:, :2]
    expect = two.sum() - (0.0 if closed else np.sort(two[:, 1])[-2:].sum())
    assert out.lower_bound == pytest.approx(0.5 * expect, abs=1e-8)
    assert tour_costs(n=len(q), closed=closed, start=None, end=None, q=q).dense is None
    assert out.lower_bound <= out.length


@pytest.mark.parametrize("closed", [False, True])
def test_time_for_a_bound_but_not_the_search_gives_the_one_tree(monkeypatch, closed):
    # the search's set-up judged too long, a bound still in time: the route is the quick one and
    # the bound the 1-tree without penalties, here against scipy's minimum spanning tree of the
    # whole matrix (an open route's dummy node costs 0 to every end; a closed tour's special
    # node is the last orientation, joined by its two shortest steps)
    from scipy.sparse.csgraph import minimum_spanning_tree

    monkeypatch.setattr(budgets, "SECONDS_PER_NODE", 1e9)
    monkeypatch.setattr(budgets, "BOUND_SECONDS_PER_NODE", 0.0)
    q = random_orientations(DENSE_LIMIT + 50, seed=4)
    out = solve_exact(q, closed=closed, time_limit=60)
    assert out.stats["first_route"] == "greedy on neighbour lists"
    assert out.proof.startswith("1-tree bound") and sorted(out.order) == list(range(len(q)))
    a = arcs(q)
    rest = a[:-1, :-1] if closed else a
    mst = minimum_spanning_tree(rest + 1.0).sum() - (len(rest) - 1)  # +1: scipy drops zeros
    expect = mst + (np.sort(a[-1, :-1])[:2].sum() if closed else 0.0)
    assert out.lower_bound == pytest.approx(expect, abs=1e-7)
    assert out.lower_bound <= expect
