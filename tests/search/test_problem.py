"""search.problem: one validated request for every search (solve, count, list, estimate)."""

from __future__ import annotations

import numpy as np
import pytest
from helpers import distances

from routesearch import OrientationSet, orientation_set
from routesearch.errors import InvalidInputError
from routesearch.search.problem import RouteProblem


@pytest.mark.parametrize("source", ["24-cell", "set", "array"])
def test_every_orientation_input_builds_the_same_problem(source):
    s = orientation_set("24-cell")
    given = {"24-cell": "24-cell", "set": s, "array": s.quaternions}[source]
    p = RouteProblem.build(given, "paper", start=3, end="5")
    assert (p.n, p.start, p.end, p.closed, p.steps) == (12, 2, 4, False, 11)
    np.testing.assert_allclose(p.angles, distances(s.quaternions, "paper"), atol=1e-12)
    assert p.level_values[0] == pytest.approx(np.pi / 3)
    assert np.all((p.levels == 0) == np.isclose(p.angles, np.pi / 3))


def test_closed_tours_are_listed_from_label_one_unless_given():
    p = RouteProblem.build("tesseract", closed=True)
    assert (p.start, p.first, p.steps) == (None, 0, 8)
    assert RouteProblem.build("tesseract", closed=True, start=4).first == 3


@pytest.mark.parametrize(
    ("kw", "match"),
    [
        ({"start": 0}, "out of range"),
        ({"start": 13}, "out of range"),
        ({"start": "x"}, "not an integer"),
        ({"start": 2, "end": 2}, "start equals end"),
        ({"end": 3, "closed": True}, "no separate end"),
        ({"metric": "euclid"}, "unknown metric"),
    ],
)
def test_bad_requests_are_refused_with_what_is_accepted(kw, match):
    metric = kw.pop("metric", "quotient")
    with pytest.raises(InvalidInputError, match=match):
        RouteProblem.build("24-cell", metric, **kw)


def test_a_repeated_orientation_is_refused():
    q = orientation_set("16-cell").quaternions
    with pytest.raises(InvalidInputError, match="same orientation"):
        RouteProblem.build(np.vstack([q, -q[:1]]))


def test_closed_tours_need_three_orientations():
    q = orientation_set("16-cell").quaternions[:2]
    with pytest.raises(InvalidInputError, match="at least 3"):
        RouteProblem.build(OrientationSet("two", q, "test"), closed=True)


def test_from_angles_takes_an_explicit_distance_matrix():
    w = np.array([[0, 1, 2], [1, 0, 1], [2, 1, 0]], dtype=float)
    p = RouteProblem.from_angles(w, "line", start=1)
    assert (p.n, p.start, p.quaternions) == (3, 0, None)
    assert p.level_values.tolist() == [1.0, 2.0]
    with pytest.raises(InvalidInputError, match="square"):
        RouteProblem.from_angles(np.ones((2, 3)), "bad")


def test_sets_beyond_the_dense_table_limit_are_refused_before_any_work():
    from helpers import random_quaternions

    from routesearch.errors import TooLargeError
    from routesearch.search.problem import MAX_ORIENTATIONS

    q = random_quaternions(MAX_ORIENTATIONS + 1, 5)
    with pytest.raises(TooLargeError, match="at most 10,000 orientations"):
        RouteProblem.build(q)
