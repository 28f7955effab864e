"""Minimum cuts of the exact blossom separation (routesearch.search.solve.exact.mincut).

Independent reference: networkx's maximum flows (``minimum_cut_value``) on the same weighted
graphs, for every cut Gusfield's loop computes and for every edge of the final cut tree (a
Gomory-Hu tree: the subtree below a node is a minimum cut between it and its parent).
"""

from __future__ import annotations

import networkx as nx
import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from routesearch.search.solve.exact.mincut import gusfield


@st.composite
def _graphs(draw):
    k = draw(st.integers(2, 8))
    pairs = [(i, j) for i in range(k) for j in range(i + 1, k)]
    chosen = draw(st.lists(st.sampled_from(pairs), min_size=1, max_size=len(pairs), unique=True))
    # weights like the separation's min(x, 1 - x): multiples of 1/8 up to 1/2 (exact sums)
    w = draw(st.lists(st.integers(1, 4), min_size=len(chosen), max_size=len(chosen)))
    a = np.array([p[0] for p in chosen])
    b = np.array([p[1] for p in chosen])
    return k, a, b, np.array(w) / 8.0


def _nx(k, a, b, w):
    g = nx.Graph()
    g.add_nodes_from(range(k))
    for u, v, c in zip(a.tolist(), b.tolist(), w.tolist(), strict=True):
        g.add_edge(u, v, capacity=c)
    return g


def _below(parent, v):
    """The nodes whose path up the tree passes through ``v``."""
    out = np.zeros(len(parent), dtype=bool)
    for u in range(len(parent)):
        node = u
        while True:
            if node == v:
                out[u] = True
                break
            if parent[node] == node:
                break
            node = parent[node]
    return out


def _cut(side, a, b, w):
    return float(w[side[a] != side[b]].sum())


@settings(max_examples=60, deadline=None)
@given(_graphs())
def test_every_cut_is_a_minimum_cut_between_its_two_nodes(graph):
    k, a, b, w = graph
    g = _nx(k, a, b, w)
    sides, sinks, parent = gusfield(k, a, b, w)
    assert sides.shape == (k - 1, k)
    for s in range(1, k):
        side, t = sides[s - 1], int(sinks[s - 1])
        assert side[s] and not side[t]
        assert abs(_cut(side, a, b, w) - nx.minimum_cut_value(g, s, t)) < 1e-12
    # the final tree: below each node, a minimum cut between it and its parent
    for v in [v for v in range(k) if parent[v] != v]:
        side = _below(parent, v)
        assert side[v] and not side[parent[v]]
        assert abs(_cut(side, a, b, w) - nx.minimum_cut_value(g, v, int(parent[v]))) < 1e-12
