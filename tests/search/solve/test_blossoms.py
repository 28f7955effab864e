"""2-matching (blossom) separation and the cutting-plane loop (routesearch.search.solve.exact).

Independent references written here: a brute force over every handle ``H`` and every odd set of
teeth ``T`` in ``delta(H)`` (graphs of <= 8 nodes); every Hamiltonian cycle of the graph,
enumerated (a valid cut holds for each); Held-Karp dynamic programming (tests/helpers.py) for
the optimum the branch-and-cut with the new loop must reach, open, closed and with fixed ends.
Fractional points are half-integral vertices of the fractional 2-matching polytope (odd cycles
at 1/2 joined by paths at 1), mixed with another one or with a tour.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from helpers import distances
from helpers import held_karp as held_karp_dp
from hypothesis import given, settings
from hypothesis import strategies as st

from routesearch.core.grids import random_orientations
from routesearch.search.solve.exact import LENGTH_TOL
from routesearch.search.solve.exact.blossoms import exact_blossoms, fast_blossoms, row_violation
from routesearch.search.solve.exact.branchcut import branch_and_cut, slack_cost
from routesearch.search.solve.exact.costs import tour_costs
from routesearch.search.solve.exact.lp import SubtourLP


def _complete(n):
    ei, ej = np.triu_indices(n, 1)
    return ei.astype(np.int64), ej.astype(np.int64)


def _edge_vector(n, edges, values):
    """Values on the edges of :func:`_complete` (None when an edge repeats)."""
    ei, ej = _complete(n)
    x = np.zeros(len(ei))
    for (u, v), val in zip(edges, values, strict=True):
        k = np.nonzero((ei == min(u, v)) & (ej == max(u, v)))[0][0]
        if x[k]:
            return None
        x[k] = val
    return x


def _half_vertex(n, rng):
    """A half-integral vertex of the fractional 2-matching polytope of K_n (n >= 6): two odd
    cycles at 1/2, their nodes joined in pairs by paths at 1 through the other nodes."""
    while True:
        nodes = rng.permutation(n).tolist()
        a = 5 if n >= 8 and rng.random() < 0.5 else 3
        cycles = [nodes[:a], nodes[a : a + 3]]
        ends = nodes[: a + 3]
        rng.shuffle(ends)
        paths = [[ends[2 * k]] for k in range(len(ends) // 2)]
        for v in nodes[a + 3 :]:
            paths[int(rng.integers(len(paths)))].append(v)
        edges, values = [], []
        for cyc in cycles:
            edges += list(zip(cyc, cyc[1:] + cyc[:1], strict=True))
            values += [0.5] * len(cyc)
        for k, p in enumerate(paths):
            p.append(ends[2 * k + 1])
            edges += list(zip(p[:-1], p[1:], strict=True))
            values += [1.0] * (len(p) - 1)
        x = _edge_vector(n, edges, values)
        if x is not None:
            return x


def _fractional_point(n, seed):
    """A half-integral vertex mixed with another one or with a random tour: degrees exactly 2,
    values in [0, 1], violated blossoms often, not always."""
    rng = np.random.default_rng(seed)
    ei, ej = _complete(n)
    cyc = rng.permutation(n).tolist()
    tour = _edge_vector(n, list(zip(cyc, cyc[1:] + cyc[:1], strict=True)), [1.0] * n)
    other = _half_vertex(n, rng) if rng.random() < 0.5 else tour
    lam = float(rng.choice([1.0, 0.8, 0.6]))
    return ei, ej, lam * _half_vertex(n, rng) + (1.0 - lam) * other


def _parity_lhs(handle, teeth, ei, ej, x):
    """``x(delta(H) \\ T) + sum_T (1 - x_e)`` (a blossom is violated when this is below 1)."""
    cross = handle[ei] != handle[ej]
    t = np.zeros(len(ei), bool)
    t[teeth] = True
    return float(x[cross & ~t].sum() + (1.0 - x[cross & t]).sum())


def _brute_most_violated(n, ei, ej, x):
    """The smallest parity left-hand side over every handle and odd tooth set (teeth in the
    support: a tooth at 0, or a crossing edge at 1 left out, adds 1 and cannot be violated)."""
    best = math.inf
    for bits in range(1, 2 ** (n - 1)):  # node n - 1 outside: each cut once
        h = np.array([(bits >> v) & 1 for v in range(n)], bool)
        cross = np.nonzero((h[ei] != h[ej]) & (x > 1e-12))[0]
        for k in range(1, len(cross) + 1, 2):
            for teeth in itertools.combinations(cross.tolist(), k):
                best = min(best, _parity_lhs(h, np.array(teeth), ei, ej, x))
    return best


def _tours(n):
    """Every Hamiltonian cycle of K_n as an edge-incidence vector over :func:`_complete`."""
    ei, ej = _complete(n)
    index = {(int(a), int(b)): k for k, (a, b) in enumerate(zip(ei, ej, strict=True))}
    out = []
    for perm in itertools.permutations(range(1, n)):
        if perm[0] > perm[-1]:
            continue  # each cycle once (its reverse is the same edge set)
        cyc = (0, *perm)
        v = np.zeros(len(ei))
        for u, w in zip(cyc, cyc[1:] + cyc[:1], strict=True):
            v[index[(min(u, w), max(u, w))]] = 1.0
        out.append(v)
    return np.array(out)


@settings(max_examples=40)
@given(n=st.integers(6, 7), seed=st.integers(0, 10**6))  # the brute force is 2^(n-1) x 2^|cut|
def test_exact_separation_finds_the_most_violated_blossom(n, seed):
    ei, ej, x = _fractional_point(n, seed)
    brute = _brute_most_violated(n, ei, ej, x)
    found = exact_blossoms(n, ei, ej, x)
    if brute >= 1.0 - 1e-6:
        assert found == []
        return
    assert found, "a violated blossom exists; the exact separation found none"
    best = min(_parity_lhs(h, t, ei, ej, x) for h, t in found)
    assert best == pytest.approx(brute, abs=1e-6)


@settings(max_examples=25)
@given(n=st.integers(6, 8), seed=st.integers(0, 10**6))
def test_every_blossom_returned_is_violated_and_holds_for_every_tour(n, seed):
    ei, ej, x = _fractional_point(n, seed)
    tours = _tours(n)
    for h, t in exact_blossoms(n, ei, ej, x) + fast_blossoms(n, ei, ej, x):
        assert len(t) % 2 == 1 and np.all(h[ei[t]] != h[ej[t]])  # odd teeth in delta(H)
        assert row_violation(h, t, ei, ej, x) > 1e-6
        coef = (h[ei] & h[ej]).astype(float)
        coef[t] += 1.0
        rhs = int(h.sum()) + (len(t) - 1) // 2
        assert np.all(tours @ coef <= rhs + 1e-12)


def test_half_integral_odd_cycles_give_the_classic_blossom():
    # two triangles at 1/2 joined by three edges at 1 (a 2-matching vertex, no tour): the
    # blossom with one triangle as handle and the three edges as teeth is violated by 1/2
    ei = np.array([0, 1, 0, 3, 4, 3, 0, 1, 2])
    ej = np.array([1, 2, 2, 4, 5, 5, 3, 4, 5])
    x = np.array([0.5] * 6 + [1.0] * 3)
    for found in (exact_blossoms(6, ei, ej, x), fast_blossoms(6, ei, ej, x)):
        assert [(np.nonzero(h)[0].tolist(), sorted(t.tolist())) for h, t in found] == [
            ([0, 1, 2], [6, 7, 8])
        ]
        assert row_violation(found[0][0], found[0][1], ei, ej, x) == pytest.approx(0.5)


# (n, seed, closed, start, end): random sets whose LPs take blossoms, one per kind of route
ROUTES = [
    (11, 0, False, None, None),
    (11, 0, True, None, None),
    (12, 8, False, 1, None),
    (13, 0, False, 1, None),
    (11, 0, False, 0, 5),
]


@pytest.mark.parametrize(("n", "seed", "closed", "start", "end"), ROUTES)
def test_branch_and_cut_with_blossoms_matches_dynamic_programming(n, seed, closed, start, end):
    # the complete graph of the tour problem (the dummy of open routes, the forced edges of
    # fixed ends) and no route to start from: the optimum must come from the cut loop's LPs
    a = distances(random_orientations(n, seed=seed), "quotient")
    c = tour_costs(n=n, closed=closed, start=start, end=end, angles=a)
    iu, ju = np.triu_indices(c.size, 1)
    cost = c.edge_cost(iu, ju)
    keep = np.isfinite(cost)
    iu, ju, cost = iu[keep], ju[keep], cost[keep]
    sp = c.size - 1
    fixed = (ju == sp) & np.isin(iu, c.forced)
    lp = SubtourLP(c.size, iu, ju, cost, fixed.astype(float), np.ones(len(iu)), slack_cost(1e3))
    out = branch_and_cut(
        c.size, iu, ju, cost, fixed_one=fixed, upper=1e3, prune_tol=0.0, deadline=math.inf, lp=lp
    )
    opt = held_karp_dp(a, closed=closed, start=start, end=end)
    assert any(kind == "B" for kind, _ in lp.defs)  # blossoms took part
    assert out.status == "OPTIMAL"
    assert abs(out.tour_length - opt) <= LENGTH_TOL and out.bound <= opt + LENGTH_TOL
    # the route itself: a Hamiltonian cycle with the fixed ends, of the stated length
    chosen = out.tour_edges
    assert chosen is not None and len(chosen) == c.size
    assert math.fsum(float(c.edge_cost(np.array([i]), np.array([j]))[0]) for i, j in chosen) == (
        pytest.approx(out.tour_length, abs=1e-12)
    )
    for f in c.forced:
        assert (min(f, sp), max(f, sp)) in {(min(i, j), max(i, j)) for i, j in chosen}
