"""The local search of the first route: the sequential 3-opt move (routesearch...exact.lk), its
undo journal, and the iterated local search built on them (routesearch...exact.ils).

References: tour lengths summed here from the quaternions (tests/helpers.distances), the
Held-Karp subset dynamic programme on up to 12 orientations, and the tour before a move.
"""

from __future__ import annotations

import math
import time

import numpy as np
import pytest
from helpers import distances
from helpers import held_karp as held_karp_dp
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from routesearch.core.grids import random_orientations
from routesearch.search.solve.exact import ils
from routesearch.search.solve.exact.costs import tour_costs
from routesearch.search.solve.exact.lk import (
    keep_changes,
    new_tour,
    place,
    reverse,
    three_opt_at,
    undo,
)

ENDS = [(False, None, None), (True, None, None), (False, 1, None), (False, 0, 2)]


def _case(n, ends, seed, stored=True):
    closed, start, end = ends
    q = random_orientations(n, seed=seed)
    c = tour_costs(n=n, closed=closed, start=start, end=end, q=q)
    if not stored:
        import dataclasses

        c = dataclasses.replace(c, dense=None)
    return q, c


def _full_costs(q, c):
    """Every tour edge's cost from the quaternions, with the special node's costs: 0 to an
    allowed end, and a fixed end's partner edges priced out as the search prices them."""
    m = c.size - 1
    full = np.zeros((c.size, c.size))
    full[:m, :m] = distances(q, "quotient")[:m, :m]
    sp = ils.cost_arrays(c)[2]
    full[m, :m] = full[:m, m] = sp
    return full


def _length(full, tour):
    t = np.asarray(tour)
    return float(full[t, np.roll(t, -1)].sum())


def _random_tour(c, rng):
    """A random tour over the N nodes with the special node between the fixed ends."""
    m = c.size - 1
    rest = [v for v in rng.permutation(m).tolist() if v not in c.forced]
    f = list(c.forced)
    if len(f) == 2:
        return [f[0], m, f[1], *rest]
    return [m, *f, *rest]


def _state(tour, cap=None):
    return new_tour(tour, 4 * len(tour) if cap is None else cap)


def _kind(before, ends):
    """Which reconnection a move made, read from the tour before it: "2-opt", or the 3-opt
    kinds "two 2-opts", "both reversed", "swapped"."""
    t1, t2, t3, t4, t5, t6 = (int(x) for x in ends)
    n = len(before)
    at = {v: i for i, v in enumerate(before)}
    d = 1 if before[(at[t1] + 1) % n] == t2 else -1
    if (t5, t6) == (t1, t2):
        return "2-opt"
    if before[(at[t3] - d) % n] == t4:
        return "two 2-opts"
    return "swapped" if before[(at[t5] + d) % n] == t6 else "both reversed"


@pytest.mark.parametrize("stored", [True, False])
def test_each_move_gains_what_it_says_and_keeps_a_tour(stored):
    # one move at a time from random tours: the tour stays a permutation and shortens by the
    # gain returned, computed here from the quaternions; every kind of reconnection occurs
    kinds = set()
    for seed in range(12):
        q, c = _case(12 + seed, ENDS[seed % 4], seed, stored)
        full = _full_costs(q, c)
        cm, nbr = ils.cost_arrays(c), ils.neighbour_lists(c)
        rng = np.random.default_rng(seed)
        tr = _state(_random_tour(c, rng))
        ends = np.zeros(6, np.int64)
        for t2 in rng.permutation(c.size).tolist() * 3:
            before = tr[0].tolist()
            gain = three_opt_at(cm, nbr, tr, ends, t2, 3, 1e-12)
            after = tr[0].tolist()
            assert sorted(after) == list(range(c.size))
            assert np.array_equal(tr[1][tr[0]], np.arange(c.size))  # positions follow
            if gain > 0:
                assert _length(full, before) - _length(full, after) == pytest.approx(gain, abs=1e-9)
                kinds.add(_kind(before, ends))
            else:
                assert after == before
    assert kinds == {"2-opt", "two 2-opts", "both reversed", "swapped"}


@given(
    n=st.integers(5, 40),
    ends=st.sampled_from(ENDS),
    seed=st.integers(0, 10_000),
    kicks=st.sampled_from([0, 50]),
)
@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
def test_the_search_never_lengthens_and_keeps_the_fixed_ends(n, ends, seed, kicks):
    _check_search(*_case(n, ends, seed), ends, seed, kicks, slack=1e-12)


def _check_search(q, c, ends, seed, kicks, slack):
    """The search from a random tour: a tour of every node, no longer than the start (lengths
    summed from the quaternions, within ``slack``), the fixed ends kept, never below the DP
    optimum on small sets."""
    full = _full_costs(q, c)
    start = _random_tour(c, np.random.default_rng(seed))
    tour, done = ils.ils_tour(c, start, kicks=kicks, deadline=time.perf_counter() + 60, seed=seed)
    assert sorted(tour) == list(range(c.size))
    assert _length(full, tour) <= _length(full, start) + slack
    i = tour.index(c.size - 1)
    for f in c.forced:
        assert f in (tour[i - 1], tour[(i + 1) % len(tour)])
    if len(q) <= 11:
        opt = held_karp_dp(distances(q, "quotient"), closed=ends[0], start=ends[1], end=ends[2])
        assert c.tour_length(tour) >= opt - 1e-9
    return done


def test_iterated_search_reaches_the_optimum_on_small_sets():
    hits, cases = 0, 0
    for seed in range(24):
        n, ends = 8 + seed % 5, ENDS[seed % 4]
        q, c = _case(n, ends, 500 + seed)
        start = _random_tour(c, np.random.default_rng(seed))
        tour, _ = ils.ils_tour(c, start, kicks=100 * c.size, deadline=time.perf_counter() + 60)
        opt = held_karp_dp(distances(q, "quotient"), closed=ends[0], start=ends[1], end=ends[2])
        hits += abs(c.tour_length(tour) - opt) <= 1e-9
        cases += 1
    assert hits >= cases - 1


def test_three_opt_improves_on_two_opt_local_optima(monkeypatch):
    # from the end of a 2-opt/Or-opt descent the depth-3 descent still finds gains on most sets
    # (never a loss: it only makes improving moves)
    found = 0
    for seed in range(10):
        q, c = _case(60, ENDS[seed % 4], 900 + seed)
        start = _random_tour(c, np.random.default_rng(seed))
        monkeypatch.setattr(ils, "DEPTH", 2)
        two, _ = ils.ils_tour(c, start, kicks=0, deadline=time.perf_counter() + 60)
        monkeypatch.setattr(ils, "DEPTH", 3)
        three, _ = ils.ils_tour(c, two, kicks=0, deadline=time.perf_counter() + 60)
        assert c.tour_length(three) <= c.tour_length(two) + 1e-12
        found += c.tour_length(three) < c.tour_length(two) - 1e-12
    assert found >= 5


def test_same_seed_same_tour(monkeypatch):
    # whatever the chunks the kicks are made in between looks at the clock
    q, c = _case(300, ENDS[0], 7, stored=False)
    start = _random_tour(c, np.random.default_rng(7))

    def run(seed):
        return ils.ils_tour(c, start, kicks=3001, deadline=time.perf_counter() + 60, seed=seed)

    first, kicks = run(4)
    monkeypatch.setattr(ils, "CHUNK", 3)
    assert run(4) == (first, kicks) and kicks == 3001
    assert run(5)[0] != first  # the seed is used


@given(
    n=st.integers(4, 30),
    ops=st.lists(st.tuples(st.integers(0, 10**6), st.integers(0, 10**6)), max_size=12),
    cap=st.sampled_from([None, 3]),
)
def test_the_journal_undoes_and_keeps_any_changes(n, ops, cap):
    # cap 3: the journal overflows, undo refuses and keep_changes copies the whole tour
    start = np.random.default_rng(n).permutation(n).tolist()
    tr = _state(start, cap)
    _replay(tr, ops, n)
    changed = tr[0].tolist()
    overflow = tr[4][0] > len(tr[2])
    assert undo(tr) == (not overflow)
    if not overflow:
        assert tr[0].tolist() == start
        assert np.array_equal(tr[1][tr[0]], np.arange(n))
    tr, best = _state(start, cap), np.array(start)
    _replay(tr, ops, n)
    keep_changes(tr, best)
    assert best.tolist() == changed
    assert tr[4][0] == 0  # both clear the journal


def _replay(tr, ops, n):
    """Reversals and exchanges of two positions (by single writes)."""
    for a, b in ops:
        if a % 3:
            reverse(tr, a % n, b % n)
        else:
            i, j = a % n, b % n
            u, v = int(tr[0][i]), int(tr[0][j])
            place(tr, i, v)
            place(tr, j, u)


def test_a_spent_deadline_stops_the_first_descent_with_a_tour(monkeypatch):
    # the clock is read between chunks of the descent: a deadline already spent leaves the
    # start; a few looks between reads stop it part way, still on a valid, no longer tour
    q, c = _case(200, ENDS[2], 11, stored=False)
    full = _full_costs(q, c)
    start = _random_tour(c, np.random.default_rng(11))
    tour, kicks = ils.ils_tour(c, start, kicks=100, deadline=time.perf_counter() - 1)
    assert (tour, kicks) == (start, 0)
    monkeypatch.setattr(ils, "LOOKS", 1)
    monkeypatch.setattr(time, "perf_counter", _clock_after(40))
    part, kicks = ils.ils_tour(c, start, kicks=100, deadline=1.0)
    whole, _ = ils.ils_tour(c, start, kicks=0, deadline=math.inf)
    assert kicks == 0 and sorted(part) == list(range(c.size))
    assert _length(full, whole) < _length(full, part) < _length(full, start)


def _clock_after(reads: int):
    """A clock that reads 0 for ``reads`` reads, then 2: past a deadline of 1 part way through
    the descent."""
    count = {"n": 0}

    def clock():
        count["n"] += 1
        return 0.0 if count["n"] <= reads else 2.0

    return clock


def _tied_case(n, ends, seed):
    """``n`` of the 72 orientations of the Hopf grid r = 0, where distances tie."""
    from routesearch.core.grids import hopf_grid

    closed, start, end = ends
    q = hopf_grid(0)[np.random.default_rng(seed).choice(72, size=n, replace=False)]
    return q, tour_costs(n=n, closed=closed, start=start, end=end, q=q)


def _tied_share(q, k=ils.NEIGHBOURS):
    """Share of orientations with two of their k nearest at the same distance, from the full
    distance matrix."""
    d = distances(q, "quotient")
    np.fill_diagonal(d, np.inf)
    near = np.sort(d, axis=1)[:, :k]
    return float(np.mean(np.any(np.diff(near, axis=1) <= ils.EPS, axis=1)))


@pytest.mark.parametrize("grid", ["hopf", "random"])
def test_tied_sets_are_told_from_the_full_matrix(grid):
    for seed in range(4):
        q, c = _tied_case(40, ENDS[1], seed) if grid == "hopf" else _case(80, ENDS[1], seed)
        m = c.size - 1  # a closed tour's special node is its last orientation
        assert ils.tied(c) == (_tied_share(q[:m]) >= ils.TIED_SHARE)
        assert ils.tied(c) == (grid == "hopf")


@given(
    n=st.integers(10, 50),
    ends=st.sampled_from(ENDS),
    seed=st.integers(0, 10_000),
)
@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
def test_plateau_kicks_never_lengthen_on_tied_sets(n, ends, seed):
    # on a tied set kicks that leave the length unchanged are kept: the tour still never gets
    # longer (by the lengths summed from the quaternions) and keeps its fixed ends
    q, c = _tied_case(n, ends, seed)
    assume(ils.tied(c))
    assert _check_search(q, c, ends, seed, 300, slack=1e-9) == 300  # kept kicks: within EPS
