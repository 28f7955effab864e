"""Proofs that no route exists: never claimed where one does, and given before any sampling."""

from __future__ import annotations

import json

import networkx as nx
import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from routesearch.cli.main import main
from routesearch.search.estimate import estimate_path_count, hamilton_target
from routesearch.search.estimate.zero import no_route_proof


def routes_by_search(adj, start=None, end=None, closed=False) -> int:
    """Directed Hamiltonian paths (cycles listed from ``start``) by depth-first listing."""
    n = len(adj)
    nb = [np.flatnonzero(adj[v]).tolist() for v in range(n)]
    first = [0 if start is None else start] if closed else ([start] if start is not None else None)

    def go(path, seen):
        if len(path) == n:
            if closed:
                return int(path[0] in nb[path[-1]])
            return int(end is None or path[-1] == end)
        return sum(go([*path, u], seen | {u}) for u in nb[path[-1]] if u not in seen)

    return sum(go([s], {s}) for s in (first if first is not None else range(n)))


ends = st.sampled_from(["free", "start", "both", "end", "closed"])


@settings(max_examples=300, deadline=None)
@given(st.integers(1, 8), st.data(), ends)
def test_a_proof_is_only_given_where_no_route_exists(n, data, kind):
    bits = data.draw(st.lists(st.booleans(), min_size=n * (n - 1) // 2, max_size=n * (n - 1) // 2))
    a = np.zeros((n, n), dtype=bool)
    a[np.triu_indices(n, 1)] = bits
    a |= a.T
    if kind == "closed" and n < 3 or kind == "both" and n < 2:
        return
    kw = {
        "free": {}, "start": {"start": 0}, "end": {"end": n - 1},
        "both": {"start": 0, "end": n - 1}, "closed": {"closed": True},
    }[kind]  # fmt: skip
    proof = no_route_proof(hamilton_target(a, **kw))
    if proof is not None:
        assert routes_by_search(a, **kw) == 0, proof


def _graph(g) -> np.ndarray:
    return nx.to_numpy_array(g, nodelist=sorted(g)).astype(bool)


MADE_FOR_IT = [
    (_graph(nx.star_graph(3)), {}, "single neighbour"),  # three leaves, two ends
    (_graph(nx.complete_bipartite_graph(2, 4)), {}, "bipartite"),  # sides of 2 and 4
    (_graph(nx.cycle_graph(6)), {"start": 0, "end": 2}, "both fixed ends lie on one side"),
    (
        _graph(nx.Graph([(0, 1), (1, 2), (2, 0), (2, 3), (3, 4), (4, 2)])),
        {"start": 2},
        "first step",
    ),  # the bow tie from its centre  # fmt: skip
    (np.zeros((4, 4), dtype=bool), {}, "disconnected"),
]


def test_each_proof_on_a_graph_made_for_it():
    for adj, kw, words in MADE_FOR_IT:
        assert routes_by_search(adj, **kw) == 0
        assert words in no_route_proof(hamilton_target(adj, **kw)), (words, kw)
    assert no_route_proof(hamilton_target(_graph(nx.cycle_graph(6)))) is None  # 12 routes


def test_a_proved_zero_runs_no_batch_and_says_why():
    r = estimate_path_count(nx.to_numpy_array(nx.star_graph(3)).astype(bool), samples=10**6)
    assert r.proved_zero and r.exact and r.batches == 0 and r.estimate == 0
    assert "single neighbour" in r.proof and r.proof in r.summary()


def test_the_command_refuses_a_grid_without_routes_at_once(capsys, monkeypatch):
    # hopf:2 (4,608 orientations): most have no neighbour at the smallest step; the graph comes
    # from a neighbour search, so no n x n table is built (it took 17 s and 0.95 GB)
    import routesearch.search.problem as problem

    def refused(*args, **kw):
        raise AssertionError("a dense distance table was built")

    monkeypatch.setattr(problem, "angle_matrix", refused)
    assert main(["estimate", "--grid", "hopf:2", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["proved_zero"] and d["batches"] == 0 and "no neighbour" in d["proof"]


def test_the_proof_says_the_smallest_step_as_an_arc_and_as_the_rotation(tmp_path, capsys):
    from scipy.spatial.transform import Rotation

    # two pairs 10 degrees apart about z, the pairs 80 degrees apart: the smallest steps join
    # only the pairs, so no route has them all
    r = Rotation.from_euler("z", [[0.0], [10.0], [90.0], [100.0]], degrees=True)
    xyzw = r.as_quat()
    np.save(tmp_path / "q.npy", xyzw)
    assert main(["estimate", "-q", str(tmp_path / "q.npy"), "--scalar-last"]) == 0
    out = capsys.readouterr().out
    turn = np.degrees((r[0].inv() * r[1]).magnitude())  # scipy's rotation between them
    assert f"{np.radians(turn) / 2:.6f} rad (S³ arc; a {turn:.2f}° rotation)" in out
