"""Connected components by union-find (routesearch.search.solve.exact.components).

Independent reference: scipy's ``connected_components`` on the same graph as a sparse matrix,
whose numbering (components in the order of their smallest nodes) the separations rely on.
"""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from routesearch.search.solve.exact.components import components


@st.composite
def graphs(draw):
    n = draw(st.integers(1, 40))
    m = draw(st.integers(0, 60))
    a = np.array(draw(st.lists(st.integers(0, n - 1), min_size=m, max_size=m)), dtype=np.int64)
    b = np.array(draw(st.lists(st.integers(0, n - 1), min_size=m, max_size=m)), dtype=np.int64)
    return n, a, b


@settings(max_examples=200, deadline=None)
@given(graphs())
def test_components_and_their_numbering_are_scipys(graph):
    n, a, b = graph
    k, label = components(n, a, b)
    ref_k, ref_label = connected_components(
        coo_matrix((np.ones(len(a)), (a, b)), shape=(n, n)), directed=False
    )
    assert k == ref_k
    assert label.tolist() == ref_label.tolist()


def test_a_path_in_reverse_order_is_one_component():
    n = 1000
    k, label = components(n, np.arange(n - 1, 0, -1), np.arange(n - 2, -1, -1))
    assert k == 1 and not label.any()
