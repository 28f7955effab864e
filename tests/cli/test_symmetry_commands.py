"""--symmetry and --symmetry-side on the commands that take a set or a route.

Checked against the library's independent references: scipy's rotation angles for the
misorientations, the route file's own nodes for the motion's equivalents.
"""

from __future__ import annotations

import contextlib
import io
import json

import numpy as np
import pytest
from cli_harness import assert_contract, run_forked, run_main
from helpers import random_quaternions
from scipy.spatial.transform import Rotation

from routesearch.core.point_groups import equivalents

_run = run_main


@pytest.fixture
def cubic(tmp_path):
    q = random_quaternions(9, seed=21)
    (tmp_path / "q.csv").write_text(
        "w,x,y,z\n" + "\n".join(",".join(repr(float(c)) for c in row) for row in q)
    )
    return q


def _misorientation_deg(a, b, group, side):
    """Smallest rotation between a and any equivalent of b, by scipy (degrees)."""
    ra = Rotation.from_quat(a[[1, 2, 3, 0]])
    eq = equivalents(b[None], group, side)[0]
    return np.degrees((ra.inv() * Rotation.from_quat(eq[:, [1, 2, 3, 0]])).magnitude().min())


@pytest.mark.parametrize("side", ["body", "world"])
def test_solve_json_reports_rotations_under_the_symmetry(tmp_path, cubic, side):
    rc, out, _ = _run(tmp_path, "solve", "-q", "q.csv", "--symmetry", "O", "--symmetry-side",
                      side, "--json", "-o", "r.json")  # fmt: skip
    d = json.loads(out)
    assert rc == 0 and d["status"] == "OPTIMAL" and d["symmetry"] == {"group": "432", "side": side}
    idx = np.asarray(d["labels"]) - 1
    for k, st in enumerate(d["steps"]):
        want = _misorientation_deg(cubic[idx[k]], cubic[idx[k + 1]], "432", side)
        assert np.degrees(st["rotation_angle"]) == pytest.approx(want, abs=1e-6)
        assert st["rotation_angle"] == pytest.approx(2 * st["angle"], abs=1e-12)
    assert d["total_rotation"] == pytest.approx(sum(s["rotation_angle"] for s in d["steps"]))
    rc, out, _ = _run(tmp_path, "validate", "r.json", "-q", "q.csv")
    assert rc == 0 and "symmetry 432" in out and "valid" in out


def test_text_output_leads_with_the_rotation_in_degrees(tmp_path, cubic):
    rc, out, _ = _run(tmp_path, "solve", "-q", "q.csv", "--symmetry", "m-3m")
    lines = out.splitlines()
    assert rc == 0 and "symmetry 432 (body side)" in lines[0]
    assert lines[2].startswith("total rotation: ") and "° (" in lines[2] and " rad)" in lines[2]
    assert any(ln.startswith("length (S³ arc") for ln in lines)


def test_validate_refuses_a_contradicting_symmetry(tmp_path, cubic):
    assert _run(tmp_path, "solve", "-q", "q.csv", "--symmetry", "432", "-o", "r.json")[0] == 0
    o = run_forked(["validate", "r.json", "-q", "q.csv", "--symmetry", "622"], tmp_path,
                   timeout=30)  # fmt: skip
    assert_contract(o, 2)
    assert "--symmetry" in o.err and "432" in o.err


def test_validate_refuses_a_symmetry_that_a_plain_route_file_does_not_record(tmp_path, cubic):
    assert _run(tmp_path, "solve", "-q", "q.csv", "-o", "plain.json")[0] == 0
    o = run_forked(["validate", "plain.json", "-q", "q.csv", "--symmetry", "432"], tmp_path,
                   timeout=30)  # fmt: skip
    assert_contract(o, 2)
    assert "--symmetry" in o.err and "records no symmetry" in o.err
    rc, out, _ = _run(tmp_path, "validate", "plain.json", "-q", "q.csv", "--symmetry", "1")
    assert rc == 0 and "valid" in out  # the trivial group changes nothing


def test_interpolate_moves_through_the_recorded_equivalents(tmp_path, cubic):
    assert _run(tmp_path, "solve", "-q", "q.csv", "--symmetry", "622", "-o", "r.json")[0] == 0
    d = json.loads((tmp_path / "r.json").read_text())
    steps = len(d["labels"]) - 1
    rc, _, _ = _run(tmp_path, "interpolate", "r.json", "-o", "s.csv", "-n", steps + 1,
                    "--duration", steps)  # fmt: skip
    assert rc == 0
    samples = np.loadtxt(tmp_path / "s.csv", delimiter=",", skiprows=1)
    q = samples[:, 1:5]  # at t = 0, 1, ..., steps: the nodes
    motion = np.asarray(d["motion"]["quaternions"])
    assert np.allclose(np.abs(np.einsum("ij,ij->i", q, motion)), 1.0, atol=1e-9)
    # consecutive samples turn by the misorientation (each step the shortest)
    turn = 2 * np.degrees(np.arccos(np.clip(np.abs(np.einsum("ij,ij->i", q[:-1], q[1:])), 0, 1)))
    idx = np.asarray(d["labels"]) - 1
    want = [_misorientation_deg(cubic[a], cubic[b], "622", "body") for a, b in
            zip(idx[:-1], idx[1:], strict=True)]  # fmt: skip
    assert np.allclose(turn, want, atol=1e-6)
    # --passive writes the orientation columns conjugated
    rc, _, err = _run(tmp_path, "interpolate", "r.json", "-o", "p.csv", "-n", steps + 1,
                      "--duration", steps, "--passive")  # fmt: skip
    p = np.loadtxt(tmp_path / "p.csv", delimiter=",", skiprows=1)
    assert rc == 0 and np.allclose(p[:, 1:5], q * [1, -1, -1, -1], atol=1e-15)


def test_symmetry_on_a_route_without_one_moves_through_equivalents(tmp_path, cubic):
    assert _run(tmp_path, "solve", "-q", "q.csv", "-o", "plain.json")[0] == 0
    rc, _, err = _run(tmp_path, "interpolate", "plain.json", "-o", "s.npz", "-n", 9,
                      "--duration", 8, "--symmetry", "432")  # fmt: skip
    assert rc == 0 and "records no symmetry" in err
    rc, _, err = _run(tmp_path, "plot", "plain.json", "-o", "f.png", "--symmetry", "432")
    assert rc == 0 and (tmp_path / "f.png").stat().st_size > 0


def test_enumerate_and_estimate_count_under_the_symmetry(tmp_path):
    a = np.radians(np.arange(9) * 10.0)
    q = np.column_stack([np.cos(a / 2), 0 * a, 0 * a, np.sin(a / 2)])
    np.save(tmp_path / "ring.npy", q)
    for group, want in (("1", 2), ("4", 18)):
        rc, out, _ = _run(tmp_path, "enumerate", "-q", "ring.npy", "--scalar-first",
                          "--symmetry", group, "--count-only", "--json")  # fmt: skip
        assert rc == 0 and json.loads(out)["count"] == want
        rc, out, _ = _run(tmp_path, "estimate", "-q", "ring.npy", "--scalar-first",
                          "--symmetry", group, "-n", 300, "--compare-exact", "--json")  # fmt: skip
        d = json.loads(out)
        assert rc == 0 and d["exact_count"] == want and d["exact_inside_ci"]


def test_max_step_as_a_rotation_angle_with_its_unit(tmp_path):
    a = np.radians(np.arange(6) * 20.0)
    q = np.column_stack([np.cos(a / 2), 0 * a, np.sin(a / 2), 0 * a])
    np.save(tmp_path / "y.npy", q)
    rc, out, _ = _run(tmp_path, "solve", "-q", "y.npy", "--scalar-first", "--max-step", "25deg",
                      "--json")  # fmt: skip
    d = json.loads(out)
    assert rc == 0 and max(s["rotation_angle"] for s in d["steps"]) <= np.radians(25)
    o = run_forked(["solve", "-q", "y.npy", "--scalar-first", "--max-step", "15°"], tmp_path,
                   timeout=30)  # fmt: skip
    assert o.rc == 2 and "Traceback" not in o.err  # no route with steps of 15° or less


def test_an_ebsd_map_brings_its_point_group(tmp_path):
    from diffpy.structure import Lattice, Structure
    from orix import io as orix_io
    from orix.crystal_map import CrystalMap, Phase, PhaseList
    from orix.quaternion import Rotation as OrixRotation

    g = random_quaternions(8, seed=22)
    phase = Phase(name="ti", point_group="6/mmm",
                  structure=Structure(lattice=Lattice(2.95, 2.95, 4.68, 90, 90, 120)))  # fmt: skip
    xmap = CrystalMap(rotations=OrixRotation(g), phase_id=np.zeros(8, int),
                      x=np.arange(8.0), y=np.zeros(8), phase_list=PhaseList(phase))  # fmt: skip
    with contextlib.redirect_stdout(io.StringIO()):
        orix_io.save(str(tmp_path / "m.ang"), xmap)
    rc, out, err = _run(tmp_path, "solve", "--ebsd", "m.ang", "--json")
    d = json.loads(out)
    assert rc == 0 and d["symmetry"]["group"] == "622" and "from the EBSD phase" in err
    rc, out, _ = _run(tmp_path, "solve", "--ebsd", "m.ang", "--symmetry", "1", "--json")
    assert rc == 0 and json.loads(out)["symmetry"] is None
