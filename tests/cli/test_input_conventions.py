"""The user's frame on the command line, against orix: every point-group name orix knows, an EBSD
phase's symmetry against the one given, and the inputs that hold no orientation.

Each case either gives orix's own distances or one line and exit 2; none a quietly wrong route.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from cli_harness import assert_contract, run_forked, run_main
from helpers import random_quaternions
from orix.quaternion import Orientation
from orix.quaternion import symmetry as orix_symmetry


def _orix_groups():
    """Every named point group of orix's symmetry module, once per name."""
    seen = {}
    for attr in dir(orix_symmetry):
        g = getattr(orix_symmetry, attr)
        if isinstance(g, orix_symmetry.Symmetry) and g.name and g.name not in seen:
            seen[g.name] = g
    return sorted(seen.items())


ORIX_GROUPS = _orix_groups()


def test_orix_names_every_crystallographic_point_group():
    # the 32 crystallographic point groups (the test below covers each by orix's own name)
    assert len({g.name for _, g in ORIX_GROUPS}) >= 32


@pytest.mark.parametrize("name, group", ORIX_GROUPS, ids=[n for n, _ in ORIX_GROUPS])
def test_symmetry_option_takes_each_orix_name_with_orix_distances(tmp_path, name, group):
    """``--symmetry NAME`` as two words (names such as -3m, -43m, -6m2 begin with a dash):
    each step of the route is orix's misorientation under the group's rotations (passive data,
    orix's angle_with_outer, full rotation angles), and the S³ arc is half of it."""
    g = random_quaternions(5, seed=len(name) + 7)
    np.savetxt(tmp_path / "o.csv", g, delimiter=",", header="a,b,c,d", comments="")
    rc, out, err = run_main(tmp_path, "solve", "-q", "o.csv", "--passive", "--symmetry", name,
                            "--json", "--quiet")  # fmt: skip
    assert rc == 0, err
    d = json.loads(out)
    o = Orientation(g, symmetry=group.proper_subgroup)
    ref = o.angle_with_outer(o)
    for s in d["steps"]:
        want = ref[s["from"] - 1, s["to"] - 1]
        assert s["rotation_angle"] == pytest.approx(want, abs=1e-6)
        assert s["angle"] == pytest.approx(want / 2, abs=3e-7)


def _two_phase_ang(tmp_path):
    from diffpy.structure import Lattice, Structure
    from orix import io as orix_io
    from orix.crystal_map import CrystalMap, Phase, PhaseList
    from orix.quaternion import Rotation as OrixRotation

    n = 12
    phases = PhaseList(
        [
            Phase(name="ferrite", point_group="m-3m",
                  structure=Structure(lattice=Lattice(2.87, 2.87, 2.87, 90, 90, 90))),
            Phase(name="titanium", point_group="6/mmm",
                  structure=Structure(lattice=Lattice(2.95, 2.95, 4.68, 90, 90, 120))),
        ]
    )  # fmt: skip
    xmap = CrystalMap(
        rotations=OrixRotation(random_quaternions(n, seed=21)),
        phase_id=np.arange(n) % 2,
        x=np.tile(np.arange(4), 3).astype(float),
        y=np.repeat(np.arange(3), 4).astype(float),
        phase_list=phases,
    )
    orix_io.save(str(tmp_path / "map.ang"), xmap)


@pytest.mark.parametrize(
    "extra, says",
    [
        (["--symmetry", "432"], "not a subgroup"),  # a cubic group for a hexagonal phase
        (["--symmetry", "m-3m"], "not a subgroup"),
        (["--symmetry-side", "world"], "crystal"),  # the phase's group is the crystal's
    ],
)
def test_a_symmetry_the_ebsd_phase_does_not_have_is_one_line(tmp_path, extra, says):
    _two_phase_ang(tmp_path)
    o = run_forked(["solve", "--ebsd", "map.ang", "--select", "phase:titanium", *extra],
                   tmp_path, timeout=60)  # fmt: skip
    assert_contract(o, 2)
    assert says in o.err and "--symmetry" in o.err, o.describe()


@pytest.mark.parametrize("given", ["6", "32", "1", "6/mmm"])
def test_a_subgroup_of_the_ebsd_phase_is_taken_as_given(tmp_path, given):
    """A subgroup of the phase's rotations (or the whole) is a choice the user may make: the
    steps are orix's misorientations under it."""
    _two_phase_ang(tmp_path)
    rc, out, err = run_main(tmp_path, "solve", "--ebsd", "map.ang", "--select",
                            "phase:titanium", "--symmetry", given, "--json", "--quiet")  # fmt: skip
    assert rc == 0, err
    from orix import io as orix_io

    o = orix_io.load(str(tmp_path / "map.ang"))["titanium"].orientations
    group = {"6": orix_symmetry.C6, "32": orix_symmetry.D3, "1": orix_symmetry.C1}.get(
        given, orix_symmetry.D6
    )
    o = Orientation(o.data, symmetry=group)
    ref = o.angle_with_outer(o)
    d = json.loads(out)
    worst = max(abs(s["rotation_angle"] - ref[s["from"] - 1, s["to"] - 1]) for s in d["steps"])
    assert worst < 1e-6


@pytest.mark.parametrize(
    "name, text, argv",
    [
        ("h.csv", "w,x,y,z\n", ["-q", "h.csv"]),
        ("h.csv", "w,x,y,z\n# nothing yet\n", ["-q", "h.csv"]),
        ("e.csv", "phi1,Phi,phi2\n", ["--euler", "bunge", "e.csv"]),
        ("m.csv", "r11,r12,r13,r21,r22,r23,r31,r32,r33\n", ["--matrices", "m.csv"]),
        ("q.json", "[]", ["-q", "q.json"]),
        ("q.json", '{"quaternions": []}', ["-q", "q.json"]),
        ("q.npy", (0, 4), ["-q", "q.npy", "--scalar-first"]),
        ("e.npy", (0, 3), ["--euler", "ZYZ", "e.npy"]),
        ("m.npy", (0, 3, 3), ["--matrices", "m.npy"]),
    ],
)
def test_a_file_without_orientations_is_one_line(tmp_path, name, text, argv):
    if isinstance(text, tuple):
        np.save(tmp_path / name, np.zeros(text))
    else:
        (tmp_path / name).write_text(text)
    o = run_forked(["solve", *argv], tmp_path, timeout=30)
    assert_contract(o, 2)
    assert "no orientations" in o.err or "no data rows" in o.err, o.describe()


def test_orix_abcd_columns_without_passive_are_one_line(tmp_path):
    """orix's and MTEX's a,b,c,d are passive quaternions: read as active, a crystal symmetry
    would act on the wrong side (wrong distances, no error): refused, naming --passive."""
    np.savetxt(tmp_path / "o.csv", random_quaternions(5, seed=2), delimiter=",",
               header="a,b,c,d", comments="")  # fmt: skip
    o = run_forked(["solve", "-q", "o.csv", "--symmetry", "m-3m"], tmp_path, timeout=30)
    assert_contract(o, 2)
    assert "--passive" in o.err and "w,x,y,z" in o.err, o.describe()


def test_a_symmetry_side_without_a_group_is_one_line(tmp_path):
    """``--symmetry-side`` alone changes nothing: said, not ignored."""
    o = run_forked(["solve", "--grid", "random:5:1", "--symmetry-side", "world"], tmp_path,
                   timeout=30)  # fmt: skip
    assert_contract(o, 2)
    assert "--symmetry-side" in o.err and "--symmetry GROUP" in o.err, o.describe()


@pytest.mark.parametrize("recorded", [None, "432"])
def test_a_symmetry_side_the_route_file_contradicts_is_one_line(tmp_path, recorded):
    """A route file records its group and side; ``--symmetry-side world`` alone on a file that
    records the body side (or no group at all) would be ignored: refused instead."""
    extra = [] if recorded is None else ["--symmetry", recorded]
    rc, _, err = run_main(tmp_path, "solve", "--grid", "random:5:1", *extra, "-o", "r.json",
                          "--quiet")  # fmt: skip
    assert rc == 0, err
    argv = ["interpolate", "r.json", "--duration", "2", "--samples", "5", "-o", "m.csv"]
    o = run_forked([*argv, "--symmetry-side", "world"], tmp_path, timeout=30)
    assert_contract(o, 2)
    assert "--symmetry-side" in o.err, o.describe()
    if recorded is not None:  # the side the file records is accepted as a statement of it
        rc, _, err = run_main(tmp_path, *argv, "--symmetry-side", "body")
        assert rc == 0, err
