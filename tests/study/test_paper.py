import numpy as np

from routesearch import orientation_set
from routesearch.core.polytopes import polytope_vertices
from routesearch.study.paper import (
    paper_vertices,
    printed_table1,
    printed_vertices,
    verify_table1,
    vertex_list_findings,
)


def test_printed_list_has_the_duplicate():
    v = printed_vertices()
    assert v[2].tolist() == v[3].tolist() == [0, 0, 0, 1]


def test_corrected_list_is_the_24cell_quotient():
    v = paper_vertices()
    full = polytope_vertices("24-cell")
    assert np.all(np.isclose(np.abs(v @ full.T), 1).sum(axis=1) == 2)  # each is ± a vertex
    d = np.abs(v @ v.T)
    np.fill_diagonal(d, 0)
    assert d.max() < 1 - 1e-9
    assert v[0].tolist() == [1, 0, 0, 0]
    assert np.array_equal(orientation_set("24-cell").quaternions, v)


def test_misprint_found_at_lambda3():
    (f,) = vertex_list_findings()
    assert f.label == 3 and f.corrected == (0.0, 0.0, 1.0, 0.0)


def test_table1_verified_against_independent_dot_products():
    # independent of the code: the printed symbol's cosine must be the plain dot product
    cos = {"0": 1.0, "π/3": 0.5, "π/2": 0.0, "2π/3": -0.5}
    table = printed_table1()
    v = paper_vertices()
    for i in range(12):
        for j in range(12):
            assert cos[table[i][j]] == v[i] @ v[j]
    res = verify_table1()
    assert res.ok and res.cells == 78 and res.mismatches == []
    # as printed (λ3 = λ4) the table contradicts the list in column/row 3
    assert {(m["row"], m["col"]) for m in res.mismatches_as_printed} == {
        (4, 3),
        (7, 3),
        (8, 3),
        (9, 3),
        (11, 3),
    }
