"""Comb inequalities with node-set teeth (routesearch.search.solve.exact.combs, lp.add_comb).

Independent references written here: every Hamiltonian cycle of K_n, enumerated (a valid comb
holds for each); the comb's coefficients counted set by set in Python loops; the textbook comb
structure (two odd cycles at 1/2 joined by paths at 1, the classical violated comb with teeth of
three or more nodes); Held-Karp dynamic programming and the complete-graph CP-SAT model
(tests/helpers.py) for the optimum the solver must still reach once combs are in its LPs.
"""

from __future__ import annotations

import itertools
import math
import time

import numpy as np
import pytest
from helpers import distances
from helpers import held_karp as held_karp_dp
from hypothesis import given, settings
from hypothesis import strategies as st

from bench.families import clusters
from routesearch.core.grids import hopf_grid, random_orientations
from routesearch.search.solve.exact import LENGTH_TOL, solve_exact
from routesearch.search.solve.exact.branchcut import slack_cost
from routesearch.search.solve.exact.combs import comb_violation, find_combs, tight_levels
from routesearch.search.solve.exact.costs import candidate_edges, tour_costs
from routesearch.search.solve.exact.ils import neighbour_lists
from routesearch.search.solve.exact.lp import SubtourLP
from routesearch.search.solve.exact.primal import distinct_share
from routesearch.search.solve.exact.root import root_lp
from routesearch.search.solve.exact.solver import LATTICE_DISTINCT


def _complete(n):
    ei, ej = np.triu_indices(n, 1)
    return ei.astype(np.int64), ej.astype(np.int64)


def _tours(n):
    """Edge vectors of every Hamiltonian cycle of K_n (node 0 first, one direction)."""
    ei, ej = _complete(n)
    index = {(int(a), int(b)): k for k, (a, b) in enumerate(zip(ei, ej, strict=True))}
    for rest in itertools.permutations(range(1, n)):
        if rest[0] > rest[-1]:
            continue
        cyc = (0, *rest)
        x = np.zeros(len(ei))
        for u, v in zip(cyc, cyc[1:] + cyc[:1], strict=True):
            x[index[min(u, v), max(u, v)]] = 1.0
        yield x


def _coefficient(u, v, handle, teeth):
    """How many of the handle and the teeth hold both u and v (a loop, set by set)."""
    count = int(handle[u] and handle[v])
    for t in teeth:
        count += int(t[u] and t[v])
    return count


@st.composite
def combs_of(draw, n):
    """A handle and an odd number (>= 3) of pairwise disjoint teeth, each meeting the handle
    and its complement."""
    k = draw(st.sampled_from([3, 5] if n >= 10 else [3]))
    order = draw(st.permutations(list(range(n))))
    handle = np.zeros(n, dtype=bool)
    teeth, used = [], 0
    for _ in range(k):
        size = draw(st.integers(2, 2 + (n - 2 * k) // k))  # k teeth always fit
        t = np.zeros(n, dtype=bool)
        t[list(order[used : used + size])] = True
        inside = draw(st.integers(1, size - 1))
        handle[list(order[used : used + inside])] = True
        teeth.append(t)
        used += size
    extra = draw(st.lists(st.sampled_from(list(order[used:]) or [order[0]]), max_size=2))
    for v in extra:
        if not any(t[v] for t in teeth):
            handle[v] = True
    return handle, teeth


@settings(max_examples=25, deadline=None)
@given(data=st.data(), n=st.integers(7, 8))
def test_every_tour_satisfies_the_comb_row(data, n):
    handle, teeth = data.draw(combs_of(n))
    ei, ej = _complete(n)
    worst = max(comb_violation(handle, teeth, ei, ej, x) for x in _tours(n))
    # valid, and met by some tour: combs define facets of the tour polytope (Grotschel &
    # Padberg), so a right-hand side set too loose fails here as well
    assert worst == 0.0


@settings(max_examples=25, deadline=None)
@given(data=st.data(), n=st.integers(7, 11))
def test_the_lp_row_is_the_comb(data, n):
    handle, teeth = data.draw(combs_of(n))
    assert len(teeth) >= 3 and len(teeth) % 2 == 1
    ei, ej = _complete(n)
    cost = np.ones(len(ei))
    lp = SubtourLP(n, ei, ej, cost, np.zeros(len(ei)), np.ones(len(ei)), slack_cost(10.0))
    assert lp.add_comb(handle, teeth)
    assert not lp.add_comb(handle, list(reversed(teeth)))  # the same comb: not twice
    cols, lo, hi, coef = lp.rows[-1]
    want = {k: _coefficient(int(ei[k]), int(ej[k]), handle, teeth) for k in range(len(ei))}
    assert {int(c): float(v) for c, v in zip(cols, coef, strict=True)} == {
        k: float(v) for k, v in want.items() if v
    }
    rhs = handle.sum() + sum(t.sum() - 1 for t in teeth) - (len(teeth) + 1) // 2
    assert lo == -math.inf and hi == rhs
    # an edge added later gets its coefficient in the row as well
    lp2 = SubtourLP(n, ei[:1], ej[:1], cost[:1], np.zeros(1), np.ones(1), slack_cost(10.0))
    lp2.add_comb(handle, teeth)
    lp2.add_columns(ei[1:], ej[1:], cost[1:])
    cols2, _, _, coef2 = lp2.rows[-1]
    assert {int(c): float(v) for c, v in zip(cols2, coef2, strict=True)} == {
        k: float(v) for k, v in want.items() if v
    }


def _textbook_point(n_paths_nodes, rng):
    """Two triangles at 1/2 joined by three paths at 1 through ``n_paths_nodes`` more nodes
    (at least one path of two or more edges), nodes shuffled; its tight sets (the inner nodes
    of each path) and the node count."""
    n = 6 + n_paths_nodes
    perm = rng.permutation(n)
    inner = [[] for _ in range(3)]
    for k in range(n_paths_nodes):
        inner[k % 3].append(6 + k)
    edges = [(0, 1, 0.5), (1, 2, 0.5), (0, 2, 0.5), (3, 4, 0.5), (4, 5, 0.5), (3, 5, 0.5)]
    for p in range(3):
        path = [p, *inner[p], 3 + p]
        edges += [(u, v, 1.0) for u, v in zip(path[:-1], path[1:], strict=True)]
    ei, ej = _complete(n)
    x = np.zeros(len(ei))
    for u, v, val in edges:
        a, b = sorted((int(perm[u]), int(perm[v])))
        x[np.nonzero((ei == a) & (ej == b))[0][0]] = val
    sets = []
    for p in range(3):
        path = [p, *inner[p], 3 + p]
        for lo in range(len(path) - 1):  # every run of two or more nodes along the path
            for hi in range(lo + 2, len(path) + 1):
                if hi - lo < len(path):
                    s = np.zeros(n, dtype=bool)
                    s[perm[path[lo:hi]]] = True
                    sets.append(s)
    return n, ei, ej, x, sets


@pytest.mark.parametrize("inner, seed", [(3, 0), (3, 1), (4, 2), (5, 3), (6, 4)])
def test_finds_the_textbook_comb_and_every_one_found_is_a_violated_comb(inner, seed):
    n, ei, ej, x, sets = _textbook_point(inner, np.random.default_rng(seed))
    found = find_combs(n, ei, ej, x, sets)
    assert found
    tours = list(_tours(n)) if n <= 9 else []
    for handle, teeth in found:
        assert len(teeth) >= 3 and len(teeth) % 2 == 1
        assert not np.any(np.sum(teeth, axis=0) > 1)  # pairwise disjoint
        assert all((t & handle).any() and (t & ~handle).any() for t in teeth)
        assert any(t.sum() > 2 for t in teeth)  # not a blossom of the graph itself
        coef = [_coefficient(int(ei[k]), int(ej[k]), handle, teeth) for k in range(len(ei))]
        lhs = float(np.dot(coef, x))
        rhs = handle.sum() + sum(t.sum() - 1 for t in teeth) - (len(teeth) + 1) // 2
        assert lhs > rhs + 1e-6
        assert all(comb_violation(handle, teeth, ei, ej, t) <= 1e-12 for t in tours)


def test_tight_levels_shrink_nested_sets_and_skip_sets_that_are_not_tight():
    n = 12
    ei, ej = np.arange(n), (np.arange(n) + 1) % n  # a tour around 0..11 at 1
    x = np.ones(n)
    mask = [np.isin(np.arange(n), s) for s in ([1, 2], [1, 2, 3], [5, 6], [5, 7])]
    levels = tight_levels(n, ei, ej, x, mask)
    # {5, 7} is not tight (its cut is 4) and {1, 2} lies inside {1, 2, 3}
    assert [int(v.max()) + 1 for v in levels] == [10, 9]
    assert len(set(levels[1][[1, 2, 3]].tolist())) == 1 and levels[1][5] == levels[1][6]
    assert levels[1][5] != levels[1][7]


@pytest.mark.parametrize("closed", [False, True])
def test_clustered_sets_stay_optimal_with_combs(closed):
    q = clusters(3, 4, 8.0, seed=5)  # 12 orientations: Held-Karp is exact
    out = solve_exact(q, closed=closed, time_limit=60)
    a = distances(q, "quotient")
    want = held_karp_dp(a, closed=closed)
    assert out.status == "OPTIMAL"
    assert out.length == pytest.approx(want, abs=LENGTH_TOL)
    assert out.lower_bound <= want + 1e-12


def test_combs_lift_the_root_lp_of_a_clustered_set_and_stay_below_the_optimum():
    q = clusters(15, 4, 1.0, seed=3)  # 60 orientations in 15 tight clusters, open route
    c = tour_costs(n=len(q), closed=False, start=None, end=None, q=q)
    i, j, _ = candidate_edges(c, 4)
    plain = root_lp(c, (i, j), upper=100.0, deadline=time.perf_counter() + 60)
    with_combs = root_lp(c, (i, j), upper=100.0, deadline=time.perf_counter() + 60, combs=True)
    assert plain.lp.comb_count == 0 and with_combs.lp.comb_count > 0
    assert with_combs.bound > plain.bound + 1e-3  # a fractional 2-matching between clusters
    optimum = solve_exact(q, time_limit=120)
    assert optimum.status == "OPTIMAL"
    assert with_combs.bound <= optimum.length + 1e-12


def test_lattices_are_told_from_measured_sets_by_their_distinct_lengths():
    def share(q):
        c = tour_costs(n=len(q), closed=True, start=None, end=None, q=q)
        nbr = neighbour_lists(c)
        # the lengths counted here from the quaternions, pair by pair
        d = distances(q, "quotient")
        pairs = {(min(i, j), max(i, j)) for i in range(len(q)) for j in nbr[i] if 0 <= j < len(q)}
        lengths = [round(float(d[i, j]), 9) for i, j in pairs]
        return distinct_share(c, nbr), len(set(lengths)) / len(lengths)

    lattice, lattice_pairs = share(hopf_grid(1))
    measured, measured_pairs = share(clusters(10, 10, 3.0, seed=1))
    assert lattice < LATTICE_DISTINCT <= measured
    assert lattice_pairs < LATTICE_DISTINCT <= measured_pairs  # the same verdict, pair by pair
    assert share(random_orientations(150, seed=2))[0] >= LATTICE_DISTINCT
