"""The proper point groups: the same rotation sets as orix's, group axioms, names, icosahedral."""

from __future__ import annotations

import numpy as np
import pytest
from orix.quaternion import symmetry as orix_symmetry
from scipy.spatial.transform import Rotation

from routesearch.core.point_groups import GROUP_NAMES, point_group
from routesearch.core.polytopes import polytope_vertices
from routesearch.errors import InvalidInputError

#: orix's proper groups, by their international names, and ours under the same name.
ORIX_PROPER = ["1", "211", "121", "112", "222", "4", "422", "3", "32", "312", "6", "622", "23",
               "432"]  # fmt: skip


def _orix_group(name: str):
    return next(g for g in orix_symmetry._groups if g.name == name)


def _same_rotations(a: np.ndarray, b: np.ndarray) -> bool:
    """Equal as sets of rotations (each row ± some row of the other, same count)."""
    return len(a) == len(b) and bool(np.abs(a @ b.T).max(axis=1).min() > 1 - 1e-12)


@pytest.mark.parametrize("name", ORIX_PROPER)
def test_each_proper_group_is_orix_s(name):
    ours = point_group(name).quaternions
    assert _same_rotations(ours, _orix_group(name).data)


@pytest.mark.parametrize("group", orix_symmetry._groups, ids=lambda g: g.name)
def test_every_point_group_name_maps_to_orix_s_proper_subgroup(group):
    """All 32 crystallographic point groups: orix's proper subgroup, element by element."""
    assert _same_rotations(point_group(group.name).quaternions, group.proper_subgroup.data)
    # orix measures misorientations with the proper elements of the group it is given
    proper = group.data[~group.improper]
    assert _same_rotations(point_group(group.name).quaternions, proper)


@pytest.mark.parametrize(
    "schoenflies, orix_name",
    [("C1", "1"), ("C2", "2"), ("D2", "222"), ("C4", "4"), ("D4", "422"), ("C3", "3"),
     ("D3", "32"), ("C6", "6"), ("D6", "622"), ("T", "23"), ("O", "432"), ("Oh", "m-3m"),
     ("D6h", "6/mmm"), ("Td", "-43m"), ("C2v", "mm2"), ("D3d", "-3m")],
)  # fmt: skip
def test_schoenflies_names_are_orix_s_groups(schoenflies, orix_name):
    g = getattr(orix_symmetry, schoenflies)
    assert g.name == orix_name  # the pairing itself as orix states it
    assert _same_rotations(point_group(schoenflies).quaternions, g.proper_subgroup.data)
    assert _same_rotations(point_group(schoenflies.lower()).quaternions, g.proper_subgroup.data)


@pytest.mark.parametrize("name", sorted(set(GROUP_NAMES)))
def test_group_axioms(name):
    g = point_group(name).quaternions
    assert g[0].tolist() == [1.0, 0.0, 0.0, 0.0]
    assert np.allclose(np.linalg.norm(g, axis=1), 1.0, atol=1e-15)
    r = Rotation.from_quat(g[:, [1, 2, 3, 0]])
    m = len(g)
    table = np.array([[(r[i] * r[j]).as_quat() for j in range(m)] for i in range(m)])
    closes = np.abs(table.reshape(-1, 4)[:, [3, 0, 1, 2]] @ g.T).max(axis=1)
    assert closes.min() > 1 - 1e-12  # closed under products
    inverse = np.abs(r.inv().as_quat()[:, [3, 0, 1, 2]] @ g.T).max(axis=1)
    assert inverse.min() > 1 - 1e-12
    assert np.all(np.abs(g @ g.T)[~np.eye(m, dtype=bool)] < 1 - 1e-9)  # no rotation twice
    first = g[np.arange(m), np.argmax(np.abs(g) > 1e-12, axis=1)]
    assert np.all(first > 0)  # the canonical one of each ±pair


def test_icosahedral_group_is_the_600_cell_and_contains_the_tetrahedral_group():
    ico = point_group("532").quaternions
    assert point_group("I").order == 60
    # the 120 vertices of the 600-cell are the binary icosahedral group (closed form there)
    v = polytope_vertices("600-cell")
    assert np.abs(ico @ v.T).max(axis=0).min() > 1 - 1e-12
    assert np.abs(point_group("23").quaternions @ ico.T).max(axis=1).min() > 1 - 1e-12
    # scipy's icosahedral group (another setting): the same rotation angles, class by class
    scipy_angles = np.sort(Rotation.create_group("I").magnitude())
    ours = np.sort(Rotation.from_quat(ico[:, [1, 2, 3, 0]]).magnitude())
    assert np.allclose(ours, scipy_angles, atol=1e-12)


@pytest.mark.parametrize("name", ["T", "O", "I"])
def test_orders_match_scipy_s_rotation_groups(name):
    assert point_group(name).order == len(Rotation.create_group(name))


def test_group_orders_by_name():
    orders = {"1": 1, "2": 2, "222": 4, "4": 4, "422": 8, "3": 3, "32": 6, "6": 6, "622": 12,
              "23": 12, "432": 24, "532": 60}  # fmt: skip
    assert {k: point_group(k).order for k in orders} == orders


@pytest.mark.parametrize("bad", ["", "m-3mm", "7", "C5", "cubic", "O h", "432 "[:-1] + "x"])
def test_unknown_names_are_refused_naming_what_is_accepted(bad):
    with pytest.raises(InvalidInputError) as err:
        point_group(bad)
    assert err.value.param == "symmetry"
    assert "432/O" in err.value.message and "m-3m" in err.value.message
