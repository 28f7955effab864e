"""Exact counts and listings of optimal routes, checked against independent methods.

Ground truth: brute force over ``itertools.permutations`` with lengths recomputed from the raw
dot products (small sets), and a separately written memoised recursion counting Hamiltonian
paths of the smallest-distance graph (the 24-cell, where brute force is out of reach).
"""

from __future__ import annotations

import json
import math
import signal

import networkx as nx
import numpy as np
import pytest
from helpers import (
    distances,
    optimal_routes_brute_force,
    random_quaternions,
    smallest_step_paths,
)
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from routesearch import orientation_set
from routesearch.cli.main import main
from routesearch.errors import (
    EnumerationInterrupted,
    InvalidInputError,
    OutputExistsError,
    TooLargeError,
)
from routesearch.io import listing_files
from routesearch.io.listing_files import write_optimal_routes
from routesearch.search.counting import count_optimal_routes
from routesearch.search.listing import (
    iter_optimal_routes,
    iter_route_blocks,
    optimal_route_array,
    route_orbits,
)
from routesearch.search.problem import RouteProblem
from routesearch.search.symmetry import automorphism_group

TOL = 1e-9


# ------------------------------------------------------------------------ independent truth


VARIANTS = [
    {},
    {"start": 1},
    {"start": 2, "end": 3},
    {"end": 2},
    {"closed": True},
    {"closed": True, "start": 3},
]


# ----------------------------------------------------------------------------- exact counts
@pytest.mark.parametrize("name", ["16-cell", "tesseract"])
@pytest.mark.parametrize("metric", ["quotient", "paper"])
@pytest.mark.parametrize("kw", VARIANTS)
def test_count_and_listing_match_brute_force_polytopes(name, metric, kw):
    s = orientation_set(name)
    truth, best = optimal_routes_brute_force(s.quaternions, metric, **kw)
    r = count_optimal_routes(s, metric, **kw)
    assert r.exact and r.count == len(truth)
    assert r.optimal_length == pytest.approx(best, abs=1e-9)
    listed = [tuple(x) for x in optimal_route_array(s, metric, **kw).tolist()]
    assert len(listed) == len(set(listed)) == r.count  # no duplicates
    assert set(listed) == truth
    assert listed == sorted(listed)  # lexicographic order, as documented


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    n=st.integers(3, 7),
    seed=st.integers(0, 10_000),
    metric=st.sampled_from(["quotient", "paper"]),
    kw=st.sampled_from(VARIANTS),
)
def test_random_sets_match_brute_force(n, seed, metric, kw):
    q = random_quaternions(n, seed)
    if max(kw.get("start") or 0, kw.get("end") or 0) > n:
        return
    truth, best = optimal_routes_brute_force(q, metric, **kw)
    r = count_optimal_routes(q, metric, **kw)
    assert r.count == len(truth)
    assert r.optimal_length == pytest.approx(best, abs=1e-9)
    assert {tuple(x) for x in iter_optimal_routes(q, metric, **kw)} == truth


def test_ties_between_different_step_mixes_are_counted():
    # λ1, λ2, λ6, λ12 under the paper metric: optimal routes of length 4π/3 use either
    # π/3 + π/3 + 2π/3 or π/3 + π/2 + π/2, so counting by one level composition would miss some.
    q = orientation_set("24-cell").quaternions[[0, 1, 5, 11]]
    truth, best = optimal_routes_brute_force(q, "paper")
    w = distances(q, "paper")
    mixes = {
        tuple(sorted(np.round(6 * w[np.array(r[:-1]) - 1, np.array(r[1:]) - 1] / np.pi)))
        for r in truth
    }
    assert len(mixes) == 2  # the instance really has the tie
    r = count_optimal_routes(q, "paper")
    assert r.count == len(truth) and not r.all_smallest
    assert {tuple(x) for x in iter_optimal_routes(q, "paper")} == truth


@pytest.mark.parametrize("metric", ["quotient", "paper"])
@pytest.mark.parametrize("kw", [{}, {"start": 1}, {"closed": True}])
def test_24cell_counts_match_independent_recursion(metric, kw):
    s = orientation_set("24-cell")
    r = count_optimal_routes(s, metric, **kw)
    assert r.all_smallest  # so the optimal routes are the smallest-graph Hamiltonian paths
    start = None if kw.get("start") is None else kw["start"] - 1
    w = distances(s.quaternions, metric)
    assert r.count == smallest_step_paths(w, start=start, closed=kw.get("closed", False))
    assert r.optimal_length == pytest.approx(r.steps * math.pi / 3)


def test_undirected_conventions():
    s = orientation_set("tesseract")
    free = count_optimal_routes(s)
    assert free.count_undirected * 2 == free.count
    fixed = count_optimal_routes(s, start=1)
    assert fixed.count_undirected == fixed.count
    tour = count_optimal_routes(s, closed=True)
    assert tour.count_undirected * 2 == tour.count


def test_paper_route_is_listed_under_the_paper_metric():
    s = orientation_set("24-cell")
    route = (1, 12, 11, 3, 8, 10, 2, 7, 9, 6, 5, 4)
    listed = optimal_route_array(s, "paper", start=1)
    assert route in {tuple(r) for r in listed.tolist()}
    w = distances(s.quaternions, "paper")
    steps = w[listed[:, :-1] - 1, listed[:, 1:] - 1]
    assert np.allclose(steps, math.pi / 3)  # every listed route: all steps π/3


def test_limit_and_chunking_keep_order():
    s = orientation_set("24-cell")
    full = optimal_route_array(s, "paper")
    t, _, blocks = iter_route_blocks(RouteProblem(s, metric="paper"), chunk=1000)
    pieces = [reps for _, reps, _ in blocks]
    assert max(len(p) for p in pieces) <= 1000
    assert np.array_equal(np.concatenate(pieces) + 1, full)
    assert np.array_equal(optimal_route_array(s, "paper", limit=777), full[:777])


# ---------------------------------------------------------------------------- reductions
@pytest.mark.parametrize("kw", [{}, {"start": 1}, {"closed": True}])
def test_reversal_reduction(kw):
    s = orientation_set("tesseract")
    allr = {tuple(r) for r in optimal_route_array(s, "paper", **kw).tolist()}
    reps = [tuple(r) for r in optimal_route_array(s, "paper", unique="reversal", **kw).tolist()]
    c = count_optimal_routes(s, "paper", **kw)
    assert len(reps) == len(set(reps)) == c.count_undirected

    def rev(r):
        if kw.get("closed"):
            return (r[0],) + tuple(reversed(r[1:]))
        return tuple(reversed(r))

    covered = set(reps) | ({rev(r) for r in reps} & allr)
    assert covered == allr


def _weighted_graph(q, metric):
    w = distances(q, metric)
    n = len(w)
    vals = np.unique(np.round(w[~np.eye(n, dtype=bool)], 9))
    g = nx.Graph()
    for i in range(n):
        for j in range(i + 1, n):
            g.add_edge(i, j, level=int(np.searchsorted(vals, round(w[i, j], 9))))
    return g


@pytest.mark.parametrize(
    "q",
    [
        orientation_set("16-cell").quaternions,
        orientation_set("tesseract").quaternions,
        orientation_set("24-cell").quaternions[:7],
        random_quaternions(6, 3),
    ],
)
@pytest.mark.parametrize("metric", ["quotient", "paper"])
def test_automorphisms_match_networkx(q, metric):
    g = _weighted_graph(q, metric)
    gm = nx.algorithms.isomorphism.GraphMatcher(
        g, g, edge_match=lambda a, b: a["level"] == b["level"]
    )
    ref = {tuple(m[i] for i in range(len(q))) for m in gm.isomorphisms_iter()}
    p = RouteProblem(q, metric=metric)
    ours = {tuple(r) for r in automorphism_group(p.levels).tolist()}
    assert ours == ref


def _orbits_brute(q, metric, kw):
    """Orbits of the optimal routes under automorphisms (x reversal where it keeps the set)."""
    routes = {tuple(r) for r in optimal_route_array(q, metric, **kw).tolist()}
    p = RouteProblem(q, metric=metric, **kw)
    aut = automorphism_group(p.levels) + 1

    def norm(r):
        if kw.get("closed"):
            s = kw.get("start") or 1
            k = r.index(s)
            return r[k:] + r[:k]
        return r

    images = {}
    for r in routes:
        orb = set()
        for g in aut:
            img = tuple(int(g[x - 1]) for x in r)
            for cand in (img, img[::-1]):
                cand = norm(cand)
                if cand in routes:
                    orb.add(cand)
        images[r] = frozenset(orb)
    return set(images.values())


@pytest.mark.parametrize(
    "name,metric,kw",
    [
        ("tesseract", "paper", {}),
        ("tesseract", "paper", {"start": 1, "end": 4}),
        ("tesseract", "quotient", {"start": 1, "end": 4}),
        ("tesseract", "paper", {"closed": True}),
        ("16-cell", "quotient", {"start": 2}),
    ],
)
def test_symmetry_orbits_match_brute_force(name, metric, kw):
    s = orientation_set(name)
    ref = _orbits_brute(s.quaternions, metric, kw)
    o = route_orbits(s, metric, **kw)
    assert o.orbits == len(ref)
    sizes = {}
    for orb in ref:
        sizes[len(orb)] = sizes.get(len(orb), 0) + 1
    assert o.orbit_sizes == sizes
    assert o.total == o.count == sum(len(x) for x in ref)
    # representatives: the lexicographically smallest member of each orbit
    assert {tuple(r) for r in o.representatives} == {min(x) for x in ref}


@pytest.mark.parametrize("metric", ["quotient", "paper"])
@pytest.mark.parametrize("kw", [{}, {"start": 1}, {"closed": True}])
def test_24cell_orbit_sizes_sum_to_count(metric, kw):
    s = orientation_set("24-cell")
    o = route_orbits(s, metric, **kw)
    assert o.total == count_optimal_routes(s, metric, **kw).count
    assert all(o.group_order % k == 0 for k in o.orbit_sizes)  # orbit-stabiliser


# ---------------------------------------------------------------------------------- files
@pytest.mark.parametrize("fmt", ["jsonl", "csv", "npy"])
def test_write_round_trip(tmp_path, fmt):
    s = orientation_set("24-cell")
    ref = optimal_route_array(s, "paper", start=1)
    out = tmp_path / f"r.{fmt}"
    res = write_optimal_routes(
        RouteProblem(s, metric="paper", start=1), out, fmt=fmt, progress=False
    )
    assert res.written == len(ref) and res.complete
    if fmt == "npy":
        got = np.load(out)
    elif fmt == "jsonl":
        got = np.array([json.loads(line) for line in out.read_text().splitlines()])
    else:
        lines = out.read_text().splitlines()
        assert lines[0] == ",".join(f"v{k}" for k in range(1, 13))
        got = np.array([[int(x) for x in line.split(",")] for line in lines[1:]])
    assert np.array_equal(got, ref)


def test_write_symmetry_jsonl_orbit_sizes(tmp_path):
    s = orientation_set("24-cell")
    out = tmp_path / "sym.jsonl"
    res = write_optimal_routes(s, path=out, unique="symmetry", progress=False)
    rows = [json.loads(line) for line in out.read_text().splitlines()]
    assert sum(r["orbit_size"] for r in rows) == res.orbit_size_sum == res.total_directed
    assert len(rows) == res.written


def test_write_refuses_existing_and_too_large(tmp_path):
    s = orientation_set("16-cell")
    out = tmp_path / "r.jsonl"
    out.write_text("keep")
    with pytest.raises(OutputExistsError):
        write_optimal_routes(s, path=out)
    assert out.read_text() == "keep"
    with pytest.raises(TooLargeError, match="GB"):
        write_optimal_routes(s, path=tmp_path / "b.jsonl", max_bytes=10)
    assert not (tmp_path / "b.jsonl").exists()
    with pytest.raises(TooLargeError, match="estimate"):
        write_optimal_routes(orientation_set("600-cell"), path=tmp_path / "c.jsonl")
    assert not (tmp_path / "c.jsonl").exists()
    with pytest.raises(InvalidInputError, match="format"):
        write_optimal_routes(s, path=tmp_path / "d.x", fmt="xml")


def test_interrupt_leaves_complete_routes(tmp_path, monkeypatch):
    s = orientation_set("24-cell")
    ref = optimal_route_array(s, "paper")
    real = listing_files.text_block
    calls = {"n": 0}

    def interrupting(*a, **k):
        calls["n"] += 1
        if calls["n"] == 3:
            signal.raise_signal(signal.SIGINT)  # handled between blocks
        return real(*a, **k)

    monkeypatch.setattr(listing_files, "text_block", interrupting)
    out = tmp_path / "r.jsonl"
    with pytest.raises(EnumerationInterrupted) as exc:
        write_optimal_routes(s, out, metric="paper", chunk=1000, progress=False)
    partial = tmp_path / "r.partial.jsonl"  # never under the target's name
    assert not out.exists() and exc.value.path == str(partial)
    got = np.array([json.loads(line) for line in partial.read_text().splitlines()])
    assert exc.value.written == len(got) > 0
    assert np.array_equal(got, ref[: len(got)])
    assert len(got) < len(ref)
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]  # no temp file left


@pytest.mark.parametrize(
    "kw,match",
    [
        ({"start": 13}, "out of range"),
        ({"start": 1, "end": 1}, "start equals end"),
        ({"closed": True, "end": 2}, "closed tour"),
        ({"unique": "rotation"}, "unique"),
        ({"limit": -1}, "limit"),
    ],
)
def test_bad_arguments(kw, match):
    with pytest.raises(InvalidInputError, match=match):
        list(iter_optimal_routes(orientation_set("24-cell"), **kw))


def test_count_refuses_large_sets_with_a_size():
    with pytest.raises(TooLargeError, match="2\\^60"):
        count_optimal_routes(orientation_set("600-cell"))


# ------------------------------------------------------------------------------------- CLI
@pytest.mark.parametrize("name", ["16-cell", "tesseract", "24-cell"])
@pytest.mark.parametrize("metric", ["quotient", "paper"])
def test_cli_count_only_json(capsys, name, metric):
    assert (
        main(["enumerate", "--polytope", name, "--metric", metric, "--count-only", "--json"]) == 0
    )
    d = json.loads(capsys.readouterr().out)
    assert d["exact"] is True
    q = orientation_set(name).quaternions
    if len(q) <= 8:
        assert d["count"] == len(optimal_routes_brute_force(q, metric)[0])
    else:
        assert d["count"] == smallest_step_paths(distances(q, metric))


def test_cli_lists_to_file_and_stdout(tmp_path, capsys):
    out = tmp_path / "r.csv"
    assert (
        main(["enumerate", "-p", "tesseract", "-m", "paper", "--start", "1", "-o", str(out)]) == 0
    )
    truth, _ = optimal_routes_brute_force(
        orientation_set("tesseract").quaternions, "paper", start=1
    )
    rows = out.read_text().splitlines()[1:]
    assert {tuple(int(x) for x in r.split(",")) for r in rows} == truth
    capsys.readouterr()
    assert main(["enumerate", "-p", "16-cell", "--start", "1", "--limit", "2"]) == 0
    assert capsys.readouterr().out.splitlines() == ["[1,2,3,4]", "[1,2,4,3]"]


@pytest.mark.parametrize(
    "argv",
    [
        ["enumerate", "-p", "25-cell", "--count-only"],
        ["enumerate", "--start", "13", "--count-only"],
        ["enumerate", "--start", "x", "--count-only"],
        ["enumerate", "--start", "1", "--end", "1", "--count-only"],
        ["enumerate", "--closed", "--end", "2", "--count-only"],
        ["enumerate", "-m", "euclid", "--count-only"],
        ["enumerate", "--limit", "-1", "--count-only"],
        ["enumerate", "-p", "600-cell", "--count-only"],
        ["enumerate", "-o", "routes.txt"],
        ["enumerate", "--unique", "all", "--count-only"],
        ["enumerate", "--count-only", "-o", "r.jsonl"],
    ],
)
def test_cli_bad_input_exit_2(tmp_path, monkeypatch, capsys, argv):
    monkeypatch.chdir(tmp_path)
    try:
        code = main(argv)
    except SystemExit as exc:  # argparse errors
        code = exc.code
    err = capsys.readouterr().err.strip()
    assert code == 2
    assert len(err.splitlines()) == 1 and "error" in err
    assert list(tmp_path.iterdir()) == []  # no output file appeared


def test_cli_existing_output_needs_force(tmp_path, capsys):
    out = tmp_path / "r.jsonl"
    out.write_text("keep")
    assert main(["enumerate", "-p", "16-cell", "-o", str(out)]) == 2
    assert out.read_text() == "keep"
    assert main(["enumerate", "-p", "16-cell", "-o", str(out), "--force"]) == 0
    assert len(out.read_text().splitlines()) == 24


def test_a_set_too_large_to_count_is_refused_without_its_distance_table():
    # the refusal's hint (a quick estimate) built the estimator's n^2 tables first: 9,000
    # random orientations took 85 s and 4.2 GB to be told "too large"
    from routesearch.core.grids import grid_set
    from routesearch.search.problem import RouteProblem
    from routesearch.search.tables import QUICK_ESTIMATE_MAX_N, check_countable

    p = RouteProblem(grid_set(f"random:{QUICK_ESTIMATE_MAX_N + 1}:1"))
    with pytest.raises(TooLargeError, match="no quick estimate above 1,000 orientations"):
        check_countable(p)
    assert "angles" not in p.__dict__ and "_level_table" not in p.__dict__
