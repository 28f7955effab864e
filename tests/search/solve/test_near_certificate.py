"""The level method on sets where its certificate (every step the smallest distance) holds,
nearly holds, or fails by a hair: a polytope with one orientation turned by 1e-12..1e-7 rad,
or left out. The reference is the Held-Karp subset programme of tests/helpers.py on the
problem's own distances; an OPTIMAL answer reports a gap of 0 (SolveResult's contract).
"""

import numpy as np
import pytest
from helpers import check_solve_result, held_karp
from scipy.spatial.transform import Rotation

from routesearch import RouteProblem, orientation_set, shortest_route


def nearly(name: str, turn: float, drop: bool) -> np.ndarray:
    q = orientation_set(name).quaternions.copy()
    kick = Rotation.from_rotvec([[turn, 0.0, 0.0]]) * Rotation.from_quat(q[:1, [1, 2, 3, 0]])
    q[0] = kick.as_quat()[0, [3, 0, 1, 2]]
    return q[1:] if drop else q


@pytest.mark.parametrize("ends", [{}, {"start": 2, "end": 3}, {"closed": True}], ids=str)
@pytest.mark.parametrize(
    ("name", "turn", "drop"),
    [
        ("8-cell", 0.0, False),
        ("8-cell", 1e-10, False),
        ("8-cell", 1e-9, False),
        ("8-cell", 1e-7, True),
        ("24-cell", 1e-12, False),
        ("24-cell", 1e-10, False),
        ("24-cell", 0.0, True),
    ],
)
def test_level_method_near_its_certificate(name, turn, drop, ends):
    p = RouteProblem(nearly(name, turn, drop), **ends)
    r = shortest_route(p, method="levels", time_limit=20)
    check_solve_result(p, r, held_karp(p.angles, start=p.start, end=p.end, closed=p.closed))
    assert r.status == "OPTIMAL"
