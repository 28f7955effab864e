import math
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from routesearch import InvalidInputError, orientation_set
from routesearch.core.angles import parse_angle_symbol, symbolic_angle
from routesearch.core.graph import quotient_graph
from routesearch.core.metrics import angle_matrix, distance_levels, rotation_angle_matrix


def test_24cell_graph_attributes():
    s = orientation_set("24-cell")
    g = quotient_graph(s.quaternions)
    assert g.number_of_nodes() == 12 and g.number_of_edges() == 66
    # quotient metric on the 24-cell: only π/3 (level 0) and π/2 (level 1)
    assert g.graph["levels"] == pytest.approx([math.pi / 3, math.pi / 2])
    counts = {}
    for _, _, d in g.edges(data=True):
        counts[d["symbol"]] = counts.get(d["symbol"], 0) + 1
        assert d["rotation_angle"] == pytest.approx(2 * d["angle"])
    # 24-cell = three mutually orthogonal 16-cells: 3 * C(4, 2) = 18 right angles
    assert counts == {"π/3": 48, "π/2": 18}


def test_paper_metric_levels_24cell():
    g = quotient_graph(orientation_set("24-cell").quaternions, metric="paper")
    assert [symbolic_angle(v) for v in g.graph["levels"]] == ["π/3", "π/2", "2π/3"]


def test_metrics_agree_iff_dot_nonnegative():
    q = orientation_set("600-cell").quaternions
    d = q @ q.T
    same = np.isclose(angle_matrix(q, "paper"), angle_matrix(q, "quotient"))
    assert np.array_equal(same, d >= -1e-12)


def test_rotation_angle_closed_form():
    # relative rotation between identity and (cos a/2, sin a/2 n) is a
    for a in (0.3, 1.0, 2.5, math.pi):
        q = [[1, 0, 0, 0], [math.cos(a / 2), math.sin(a / 2), 0, 0]]
        assert rotation_angle_matrix(q)[0, 1] == pytest.approx(a, abs=1e-7)


def test_distance_levels_rank():
    q = orientation_set("120-cell").quaternions
    a = angle_matrix(q)
    values, level = distance_levels(a)
    assert np.all(np.diff(values) > 1e-6)
    off = ~np.eye(len(q), dtype=bool)
    np.testing.assert_allclose(values[level[off]], a[off], atol=1e-9)


def test_unknown_metric():
    with pytest.raises(InvalidInputError, match="accepted: quotient, paper"):
        angle_matrix([[1, 0, 0, 0]], "euclid")


def _written(f: Fraction) -> str:
    """How a multiple of π is written, in lowest terms (independent of the library)."""
    if f == 0:
        return "0"
    top = "π" if f.numerator == 1 else f"{f.numerator}π"
    return top if f.denominator == 1 else f"{top}/{f.denominator}"


@given(st.integers(0, 36), st.integers(1, 12))
def test_symbol_round_trip(p, q):
    f = Fraction(p, q)  # lowest terms: 2π/4 is written π/2
    theta = float(f) * math.pi
    s = symbolic_angle(theta)
    assert s == _written(f)
    assert parse_angle_symbol(s) == pytest.approx(theta, abs=1e-12)
    # a nudge far beyond rounding is no longer that multiple of π
    assert symbolic_angle(theta + 1e-6) != s


def test_irrational_angle_has_no_symbol():
    assert symbolic_angle(math.acos((1 + 3 * 5**0.5) / 8)) is None


@given(st.lists(st.floats(0.5, 0.5 + 2e-8), min_size=3, max_size=12))
def test_levels_do_not_chain(xs):
    # a dense run of distances must not merge into one level wider than the tolerance
    n = len(xs) + 1
    a = np.zeros((n, n))
    a[0, 1:] = a[1:, 0] = xs
    a[np.triu_indices(n, 1)[0][n - 1 :], np.triu_indices(n, 1)[1][n - 1 :]] = 0.5
    a = np.maximum(a, a.T)
    values, level = distance_levels(a, tol=1e-9)
    off = ~np.eye(n, dtype=bool)
    lo = values[level[off]]
    assert np.all(lo <= a[off]) and np.all(a[off] <= lo + 1e-9)
    assert np.all(np.diff(values) > 1e-9)


def test_names_sets_and_arrays_are_the_same_orientations():
    from routesearch import orientation_set
    from routesearch.core.graph import quotient_graph
    from routesearch.core.metrics import angle_matrix

    s = orientation_set("600-cell")
    a = angle_matrix(s.quaternions)
    assert np.array_equal(angle_matrix(s), a)
    assert np.array_equal(angle_matrix("600-cell"), a)
    g = quotient_graph("tesseract")
    assert g.number_of_nodes() == 8


def test_networkx_algorithms_see_the_distances_as_weights():
    import networkx as nx

    from routesearch.core.graph import quotient_graph

    g = quotient_graph("24-cell", "paper")
    assert all(d["weight"] == d["angle"] for _, _, d in g.edges(data=True))
    # networkx's default weight key is "weight": its MST must be the MST of the angles,
    # 11 edges of the smallest distance π/3 (the quotient graph's NN graph is connected).
    mst = nx.minimum_spanning_tree(g)
    total = sum(d["angle"] for _, _, d in mst.edges(data=True))
    assert abs(total - 11 * np.pi / 3) < 1e-9


@given(
    st.lists(
        st.tuples(st.integers(0, 4), st.sampled_from([0.0, 1e-10, 4e-10, 9e-10, 1e-9, 1.5e-9])),
        min_size=1,
        max_size=40,
    )
)
def testlevel_starts_equal_the_sequential_greedy_sweep(pairs):
    from routesearch.core.metrics import level_starts

    distinct = np.unique([a * 0.01 + b for a, b in pairs])
    starts = [distinct[0]]
    for x in distinct[1:]:  # the definition: a new level more than tol above the last start
        if x - starts[-1] > 1e-9:
            starts.append(x)
    assert level_starts(distinct, 1e-9).tolist() == starts


@given(
    n=st.integers(2, 12),
    seed=st.integers(0, 10_000),
    shape=st.sampled_from(["symmetric", "nearly symmetric", "asymmetric"]),
    grain=st.sampled_from([0.0, 1e-10, 5e-10, 2e-9]),
)
def test_distance_levels_match_a_plain_greedy_sweep(n, seed, shape, grain):
    """Levels against a plain Python sweep over every off-diagonal cell: ties, near-ties
    within and beyond the tolerance, symmetric tables, asymmetric ones, and symmetric ones but
    for a few cells a rounding or a tolerance away from their mirror (as a misorientation
    table's near pairs are)."""
    rng = np.random.default_rng(seed)
    base = rng.choice([0.5, 0.5 + 1e-9, 0.7, 1.1], size=(n, n))  # many exact and near ties
    a = base + grain * rng.integers(0, 3, size=(n, n))
    if shape != "asymmetric":
        a = np.triu(a, 1) + np.triu(a, 1).T
    if shape == "nearly symmetric":
        r, c = rng.integers(0, n, size=(2, 3))
        a[r, c] = np.where(rng.random(3) < 0.5, np.nextafter(a[r, c], 2.0), a[r, c] + 1e-9)
    np.fill_diagonal(a, rng.choice([0.0, 0.3]))  # the diagonal never counts
    values, level = distance_levels(a, tol=1e-9)
    cells = sorted({float(a[i, j]) for i in range(n) for j in range(n) if i != j})
    starts = []
    for x in cells:  # a level starts at the first value more than tol above the last start
        if not starts or x - starts[-1] > 1e-9:
            starts.append(x)
    assert values.tolist() == starts
    for i in range(n):
        for j in range(n):
            want = -1 if i == j else max(k for k, s in enumerate(starts) if s <= a[i, j])
            assert level[i, j] == want
