"""Every convention mistake of a user gives one line and exit 2, or a correct result.

The mistakes: Bunge angles read as scipy's ZXZ, scipy's scalar-last quaternions given without
their order, degrees given without ``--degrees`` (and radians with it), a CSV row with more
values than its header names, quaternions scaled far from unit norm, integer arrays.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from cli_harness import assert_contract, run_forked, run_main
from helpers import random_quaternions
from orix.quaternion import Orientation
from scipy.spatial.transform import Rotation

_run = run_main


def _bunge(tmp_path, n=6, seed=1):
    rng = np.random.default_rng(seed)
    e = np.column_stack([rng.uniform(0, 360, n), rng.uniform(0, 180, n), rng.uniform(0, 360, n)])
    e = np.round(e, 6)
    (tmp_path / "bunge.csv").write_text(
        "x,y,phi1,Phi,phi2,CI\n"
        + "\n".join(f"{k},0,{a},{b},{c},0.9" for k, (a, b, c) in enumerate(e.tolist()))
    )
    return e


def test_bunge_angles_round_trip_to_orix_through_a_passive_route_file(tmp_path):
    e = _bunge(tmp_path)
    rc, _, err = _run(tmp_path, "solve", "--euler", "bunge", "bunge.csv", "--symmetry", "m-3m",
                      "-o", "r.json", "--quiet")  # fmt: skip
    assert rc == 0 and "written passive" in err
    d = json.loads((tmp_path / "r.json").read_text())
    assert d["convention"] == "passive" and d["symmetry"] == {"group": "432", "side": "body"}
    given = Orientation.from_euler(np.radians(e)).data  # orix's own reading of the angles
    nodes = np.asarray(d["quaternions"])
    labels = np.asarray(d["labels"]) - 1
    # the file's node quaternions are orix's orientations themselves (up to q ~ -q)
    assert np.allclose(np.abs(np.einsum("ij,ij->i", nodes, given[labels])), 1.0, atol=1e-12)
    # and the motion's are equivalents of them under orix's symmetry (to 1e-12)
    from orix.quaternion import symmetry as orix_symmetry

    motion = Orientation(np.asarray(d["motion"]["quaternions"])[: len(labels)],
                         symmetry=orix_symmetry.Oh)  # fmt: skip
    ref = Orientation(given[labels], symmetry=orix_symmetry.Oh)
    assert np.abs(motion.angle_with(ref)).max() < 1e-7  # orix's arccos(2d²-1) at d = 1
    # to 1e-12 directly: each motion quaternion is ± s g for some s of orix's group
    m = np.asarray(d["motion"]["quaternions"])[: len(labels)]
    from orix.quaternion import Quaternion

    cands = (Quaternion(orix_symmetry.O.data).outer(Quaternion(given[labels]))).data
    best = np.abs(np.einsum("skd,kd->sk", cands, m)).max(axis=0)
    assert np.all(best > 1 - 1e-12)
    # the same file read by the tool again is the same route
    rc, out, _ = _run(tmp_path, "validate", "r.json", "--euler", "bunge", "bunge.csv")
    assert rc == 0 and "valid" in out


def test_json_of_a_passive_input_is_the_passive_route_file(tmp_path):
    e = _bunge(tmp_path)
    rc, out, err = _run(tmp_path, "solve", "--euler", "bunge", "bunge.csv", "--json", "-o",
                        "r.json", "--quiet")  # fmt: skip
    printed, written = json.loads(out), json.loads((tmp_path / "r.json").read_text())
    assert rc == 0 and printed["convention"] == written["convention"] == "passive"
    assert printed["quaternions"] == written["quaternions"]
    given = Orientation.from_euler(np.radians(e)).data  # orix's orientations, passive
    nodes = np.asarray(printed["quaternions"])
    labels = np.asarray(printed["labels"]) - 1
    assert np.allclose(np.abs(np.einsum("ij,ij->i", nodes, given[labels])), 1.0, atol=1e-12)
    rc, out, err = _run(tmp_path, "solve", "--euler", "bunge", "bunge.csv", "--json", "--quiet")
    assert json.loads(out)["quaternions"] == printed["quaternions"] and "printed passive" in err


def test_bunge_read_as_plain_zxz_gives_the_same_route_and_active_quaternions(tmp_path):
    """scipy's ZXZ of Bunge angles is the body's active rotation: the route is right; only the
    file's convention differs (active), and the file says so."""
    _bunge(tmp_path)
    a = _run(tmp_path, "solve", "--euler", "bunge", "bunge.csv", "--json", "--quiet")
    b = _run(tmp_path, "solve", "--euler", "ZXZ", "bunge.csv", "--degrees", "--json", "--quiet")
    da, db = json.loads(a[1]), json.loads(b[1])
    assert da["length"] == pytest.approx(db["length"], abs=1e-12)
    assert db["convention"] == "active"


@pytest.mark.parametrize("suffix", ["npy", "csv"])
def test_scipy_scalar_last_without_its_order_is_one_line(tmp_path, suffix):
    xyzw = Rotation.random(5, random_state=2).as_quat()
    if suffix == "npy":
        np.save(tmp_path / "q.npy", xyzw)
    else:
        np.savetxt(tmp_path / "q.csv", xyzw, delimiter=",")
    o = run_forked(["solve", "-q", f"q.{suffix}"], tmp_path, timeout=30)
    assert_contract(o, 2)
    assert "--scalar-first" in o.err and "--scalar-last" in o.err and "scipy" in o.err
    rc, out, _ = _run(tmp_path, "solve", "-q", f"q.{suffix}", "--scalar-last", "--json")
    got = json.loads(out)
    r = Rotation.from_quat(np.asarray(got["quaternions"])[:, [1, 2, 3, 0]])
    want = Rotation.from_quat(xyzw[np.asarray(got["labels"]) - 1])
    assert rc == 0 and np.allclose((r.inv() * want).magnitude(), 0.0, atol=1e-9)


def test_degrees_left_out_is_one_line_naming_degrees(tmp_path):
    _bunge(tmp_path)
    o = run_forked(["solve", "--euler", "ZXZ", "bunge.csv"], tmp_path, timeout=30)
    assert_contract(o, 2)
    assert "--degrees" in o.err and "2π" in o.err


def test_radians_with_degrees_get_a_note(tmp_path):
    e = np.random.default_rng(3).uniform(0, 1.5, (5, 3))
    np.savetxt(tmp_path / "e.csv", e, delimiter=",", header="alpha,beta,gamma", comments="")
    rc, _, err = _run(tmp_path, "solve", "--euler", "ZYZ", "e.csv", "--degrees", "--quiet")
    assert rc == 0 and "within ±2π" in err and "drop --degrees" in err


def test_more_values_than_the_header_names_is_one_line_naming_the_line(tmp_path):
    (tmp_path / "q.csv").write_text("w,x,y,z\n1,0,0,0,5\n0,1,0,0,5\n")
    o = run_forked(["solve", "-q", "q.csv"], tmp_path, timeout=30)
    assert_contract(o, 2)
    assert "line 2" in o.err and "5 values" in o.err


@pytest.mark.parametrize("scale", [1e-300, 1e200, 1e300])
def test_normalize_far_from_unit(tmp_path, scale):
    q = random_quaternions(6, seed=4)
    np.save(tmp_path / "q.npy", q * scale)
    rc, out, _ = _run(tmp_path, "solve", "-q", "q.npy", "--scalar-first", "--normalize", "--json")
    np.save(tmp_path / "u.npy", q)
    rc2, out2, _ = _run(tmp_path, "solve", "-q", "u.npy", "--scalar-first", "--json")
    assert rc == rc2 == 0
    assert json.loads(out)["length"] == pytest.approx(json.loads(out2)["length"], abs=1e-12)


def test_integer_quaternions_are_four_orientations(tmp_path):
    np.save(tmp_path / "eye.npy", np.eye(4, dtype=int))
    rc, out, _ = _run(tmp_path, "solve", "-q", "eye.npy", "--scalar-first", "--json")
    d = json.loads(out)
    assert rc == 0 and len(d["labels"]) == 4
    assert d["length"] == pytest.approx(3 * np.pi / 2, abs=1e-12)


@pytest.mark.parametrize(
    "argv, says",
    [
        (["solve", "--passive"], "--passive applies to an orientation file"),
        (["solve", "--select", "every:2"], "--select applies to an orientation file"),
        (["solve", "-q", "q.csv", "--select", "every:2"], "--select"),
        (["solve", "-q", "q.csv", "--scalar-first", "--scalar-last"], "not both"),
        (["solve", "-q", "q.csv", "--symmetry", "m-3"], "one orientation under 23"),
        (["solve", "-q", "q.csv", "--symmetry", "cubic"], "--symmetry"),
        (["solve", "-q", "q.csv", "--symmetry", "432", "--metric", "paper"], "--metric"),
        (["solve", "-q", "q.csv", "--max-step", "25 degrees"], "--max-step"),
        (["solve", "--euler", "bunge", "q.csv", "--scalar-first"], "quaternions"),
        (["solve", "--ebsd", "q.csv"], ".ang or .ctf"),
        (["solve", "-q", "map.ang"], "--ebsd"),
    ],
)
def test_convention_flags_in_the_wrong_place_are_one_line(tmp_path, argv, says):
    (tmp_path / "q.csv").write_text("w,x,y,z\n1,0,0,0\n0.5,0.5,0.5,0.5\n0.6,0.8,0,0\n")
    (tmp_path / "map.ang").write_text("# not really\n")
    o = run_forked(argv, tmp_path, timeout=30)
    assert_contract(o, 2)
    assert says in o.err, o.describe()
