import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from routesearch import InvalidInputError, orientation_set
from routesearch.core.orientations import antipode_quotient
from routesearch.core.polytopes import polytope_vertices
from routesearch.core.quaternions import canonical_sign

PHI = (1 + 5**0.5) / 2
# Closed forms: vertex count, cos of the smallest angle between vertices, nearest-neighbour count.
CLOSED_FORM = {
    "16-cell": (8, 0.0, 6),
    "tesseract": (16, 0.5, 4),
    "24-cell": (24, 0.5, 8),
    "600-cell": (120, PHI / 2, 12),  # edge 1/φ: cos(π/5) = φ/2
    "120-cell": (600, (1 + 3 * 5**0.5) / 8, 4),  # edge 1/(φ²√2): 1 - 1/(4φ⁴)
}
# Orientations (quotient) and nearest-neighbour degree in the quotient under arccos|q.q'|.
QUOTIENT = {
    "16-cell": (4, 3),
    "tesseract": (8, 4),
    "24-cell": (12, 8),
    "600-cell": (60, 12),
    "120-cell": (300, 4),
}


def test_counts_and_unit_norm(polytope):
    v = polytope_vertices(polytope)
    assert v.shape == (CLOSED_FORM[polytope][0], 4)
    np.testing.assert_allclose(np.linalg.norm(v, axis=1), 1.0, atol=1e-14)


def test_closed_under_negation_and_distinct(polytope):
    v = polytope_vertices(polytope)
    d = v @ v.T
    np.fill_diagonal(d, 0)
    assert np.all(d < 1 - 1e-9), "duplicate vertex"
    assert np.all(np.isclose(d, -1, atol=1e-12).sum(axis=1) == 1), "each vertex has one antipode"


def test_smallest_angle_and_vertex_transitive_degree(polytope):
    n, cos_min, degree = CLOSED_FORM[polytope]
    v = polytope_vertices(polytope)
    d = v @ v.T
    np.fill_diagonal(d, -2)
    assert d.max() == pytest.approx(cos_min, abs=1e-12)
    counts = np.isclose(d, cos_min, atol=1e-9).sum(axis=1)
    assert set(counts.tolist()) == {degree}


def test_quotient_rule_and_size(polytope):
    s = orientation_set(polytope)
    m, degree = QUOTIENT[polytope]
    q = s.quaternions
    assert q.shape == (m, 4)
    first = q[np.arange(m), np.argmax(np.abs(q) > 1e-9, axis=1)]
    assert np.all(first > 0), "first non-zero coordinate must be positive"
    d = np.abs(q @ q.T)
    np.fill_diagonal(d, -1)
    assert d.max() < 1 - 1e-9, "two labels are the same orientation"
    cos_min = d.max()
    assert set(np.isclose(d, cos_min, atol=1e-9).sum(axis=1).tolist()) == {degree}
    # every vertex of the polytope is ± one representative
    v = polytope_vertices(polytope)
    assert np.all(np.isclose(np.abs(v @ q.T), 1, atol=1e-9).sum(axis=1) == 1)


def test_labels_deterministic_and_identity_first(polytope):
    a = orientation_set(polytope).quaternions
    b = orientation_set(polytope).quaternions
    assert np.array_equal(a, b)
    has_identity = np.any(np.all(polytope_vertices(polytope) == [1, 0, 0, 0], axis=1))
    assert has_identity == (polytope in ("16-cell", "24-cell", "600-cell"))
    if has_identity:
        assert a[0].tolist() == [1.0, 0.0, 0.0, 0.0]


def _scalar_first(group: str) -> np.ndarray:
    xyzw = Rotation.create_group(group).as_quat()
    return canonical_sign(xyzw[:, [3, 0, 1, 2]])


def test_24cell_is_scipy_tetrahedral_group():
    ours = orientation_set("24-cell").quaternions
    theirs = _scalar_first("T")
    # same set of orientations: every one of ours equals ± exactly one of theirs
    match = np.isclose(np.abs(ours @ theirs.T), 1, atol=1e-12)
    assert match.sum(axis=0).tolist() == [1] * 12 and match.sum(axis=1).tolist() == [1] * 12


def test_600cell_matches_scipy_icosahedral_group_up_to_frame():
    ours = orientation_set("600-cell").quaternions
    theirs = _scalar_first("I")
    assert len(theirs) == len(ours) == 60

    def spectrum(q):
        d = np.abs(q @ q.T)[np.triu_indices(len(q), 1)]
        return np.sort(np.round(d, 9))

    np.testing.assert_array_equal(spectrum(ours), spectrum(theirs))


def test_antipode_quotient_of_user_set_keeps_first_appearance():
    q = [[0, 0, -1, 0], [1, 0, 0, 0], [0, 0, 1, 0], [-1, 0, 0, 0]]
    assert antipode_quotient(q).tolist() == [[0, 0, 1, 0], [1, 0, 0, 0]]


@pytest.mark.parametrize(
    "bad, match",
    [
        ([[1, 0, 0]], r"shape \(n, 4\)"),
        ([[2, 0, 0, 0]], "norm 2"),
        ([[np.nan, 0, 0, 0]], "not finite"),
        ("abc", "shape|numbers"),
    ],
)
def test_bad_quaternions_are_rejected(bad, match):
    with pytest.raises(InvalidInputError, match=match):
        antipode_quotient(bad)


@pytest.mark.parametrize("label", [0, 13, -1, "x", 2.5, True])
def test_bad_labels(label):
    with pytest.raises(InvalidInputError, match="label"):
        orientation_set("24-cell").index(label)


def test_unknown_polytope_names_accepted_values():
    with pytest.raises(InvalidInputError, match="accepted: 16-cell, tesseract, 24-cell"):
        polytope_vertices("dodecahedron")
