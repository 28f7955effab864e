"""Misorientation arcs computed as the solver asks for them (core.misorientation_kernels).

References: orix's ``Orientation.angle_with_outer`` (the field's library; passive data, so the
body side is orix's crystal symmetry on the conjugates, see tests/core/test_misorientation.py),
and the dense table :func:`~routesearch.core.point_groups.misorientation_matrix` (every
equivalent formed and compared, another formula), on sets with near pairs whose arc comes from
the chord.
"""

from __future__ import annotations

import numpy as np
import pytest
from helpers import close_pairs, random_quaternions
from hypothesis import given, settings
from hypothesis import strategies as st
from orix.quaternion import Orientation
from orix.quaternion import symmetry as orix_symmetry

from routesearch.core.misorientation_kernels import pair_arcs, row_arcs
from routesearch.core.point_groups import misorientation_matrix, point_group
from routesearch.core.quaternions import quaternion_conjugate, quaternion_multiply

GROUPS = ["2", "222", "4", "422", "3", "32", "312", "6", "622", "23", "432", "532"]
ORIX = {"222": "D2", "422": "D4", "32": "D3", "622": "D6", "23": "T", "432": "O"}
#: orix loses half the digits near an arc of zero (arccos(2 d² - 1)): its tolerance.
ORIX_TOL = 2e-7


def _group(name):
    return np.ascontiguousarray(point_group(name).quaternions)


@pytest.mark.parametrize("name", sorted(ORIX))
def test_rows_are_orix_misorientations(name):
    passive = random_quaternions(40, seed=11)
    active = np.ascontiguousarray(quaternion_conjugate(passive))
    o = Orientation(passive, symmetry=getattr(orix_symmetry, ORIX[name]))
    ours = 2.0 * row_arcs(active, _group(name), np.arange(40))  # rotation angle: twice the arc
    assert np.abs(ours - o.angle_with_outer(o)).max() < ORIX_TOL


@pytest.mark.parametrize("name", GROUPS)
def test_rows_and_pairs_are_the_table(name):
    q = np.ascontiguousarray(close_pairs(60, seed=5, arc=1e-6, symmetry=name))
    table = misorientation_matrix(q, name)
    rows = row_arcs(q, _group(name), np.arange(len(q)))
    assert np.abs(rows - table).max() < 5e-14  # near pairs (1e-6) included
    i, j = np.triu_indices(len(q), 1)
    assert np.array_equal(pair_arcs(q, _group(name), i, j), rows[i, j])


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 10**6), name=st.sampled_from(GROUPS))
def test_one_arc_in_either_order_within_the_quotient(seed, name):
    q = random_quaternions(30, seed)
    rng = np.random.default_rng(seed)
    i, j = rng.integers(0, 30, 200), rng.integers(0, 30, 200)
    a = pair_arcs(q, _group(name), i, j)
    assert np.array_equal(a, pair_arcs(q, _group(name), j, i))  # the same float
    assert np.all((a >= 0) & (a <= np.pi / 2 + 1e-15)) and np.all(a[i == j] == 0)
    # q ~ -q and q ~ q g: any representatives give the same orientation's arcs
    g = _group(name)[rng.integers(0, len(_group(name)), 30)]
    other = quaternion_multiply(q, g) * np.where(rng.random(30) < 0.5, -1.0, 1.0)[:, None]
    assert np.allclose(pair_arcs(np.ascontiguousarray(other), _group(name), i, j), a, atol=1e-14)
