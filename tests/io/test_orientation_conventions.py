"""Conventions and the files users hold, against scipy and orix.

ROS and TUM files are written here by hand from their specifications (``rostopic echo -p``:
a ``%time`` column and ``field.<path>.<member>`` columns; TUM RGB-D: ``timestamp tx ty tz qx qy
qz qw`` per line, Hamilton quaternions scalar last); orix's own writer makes the ``.ang``; the
``.ctf`` is written from the Channel Text File layout (orix reads but does not write it).
"""

from __future__ import annotations

import numpy as np
import pytest
from helpers import random_quaternions
from orix.quaternion import Orientation
from orix.quaternion import symmetry as orix_symmetry
from scipy.spatial.transform import Rotation

from routesearch.core.point_groups import misorientation_matrix
from routesearch.errors import InvalidInputError, RouteFileError
from routesearch.io.orientation_files import read_orientation_file, read_orientation_rows


def _same(a, b, tol=1e-12) -> bool:
    return bool(np.allclose(np.abs(np.einsum("ij,ij->i", a, b)), 1.0, atol=tol))


def _conj(q):
    return q * np.array([1.0, -1.0, -1.0, -1.0])


def test_ros_rostopic_echo_csv(tmp_path):
    r = Rotation.random(5, random_state=1)
    xyzw = r.as_quat()
    head = ("%time,field.header.seq,field.header.stamp,field.header.frame_id,"
            "field.pose.position.x,field.pose.position.y,field.pose.position.z,"
            "field.pose.orientation.x,field.pose.orientation.y,field.pose.orientation.z,"
            "field.pose.orientation.w")  # fmt: skip
    rows = [
        f"{1600000000000000000 + k},{k},{1600000000000000000 + k},map,0.1,0.2,0.3,"
        + ",".join(repr(float(c)) for c in xyzw[k])
        for k in range(5)
    ]
    p = tmp_path / "pose.csv"
    p.write_text(head + "\n" + "\n".join(rows) + "\n")
    got = read_orientation_rows(p).quaternions
    assert _same(got, xyzw[:, [3, 0, 1, 2]])


def test_ros_file_with_two_orientation_fields_is_refused(tmp_path):
    p = tmp_path / "two.csv"
    names = [f"field.{a}.orientation.{c}" for a in ("pose", "goal") for c in "xyzw"]
    p.write_text(",".join(names) + "\n" + ",".join(["0", "0", "0", "1"] * 2) + "\n")
    with pytest.raises(RouteFileError, match="2 orientation fields"):
        read_orientation_rows(p)


@pytest.mark.parametrize("layout", ["tum", "header", "comment"])
def test_tum_trajectories(tmp_path, layout):
    r = Rotation.random(6, random_state=2)
    xyzw = r.as_quat()
    lines = [
        f"{1305031102.175304 + 0.1 * k:.6f} 1.3405 0.6266 1.6575 "
        + " ".join(f"{c:.17g}" for c in xyzw[k])
        for k in range(6)
    ]
    head = {
        "tum": [],
        "header": ["timestamp tx ty tz qx qy qz qw"],
        "comment": ["# ground truth trajectory", "# timestamp tx ty tz qx qy qz qw"],
    }
    p = tmp_path / ("traj.tum" if layout == "tum" else "traj.txt")
    p.write_text("\n".join(head[layout] + lines) + "\n")  # fmt: skip
    assert _same(read_orientation_rows(p).quaternions, xyzw[:, [3, 0, 1, 2]])


def test_tum_line_of_the_wrong_width_is_refused(tmp_path):
    p = tmp_path / "bad.tum"
    p.write_text("1 0 0 0 0 0 0 1\n2 0 0 0 0 0 1\n")
    with pytest.raises(RouteFileError, match="line 2: a TUM trajectory line holds 8 values"):
        read_orientation_rows(p)


def test_orix_abcd_columns_are_scalar_first_and_passive(tmp_path):
    g = random_quaternions(8, seed=3)  # orix data: passive, a = scalar part
    p = tmp_path / "ori.csv"
    p.write_text("a,b,c,d\n" + "\n".join(",".join(repr(float(x)) for x in row) for row in g))
    active = read_orientation_rows(p, passive=True).quaternions
    assert _same(active, _conj(g))
    # the distances orix computes on its own data are ours on the active quaternions
    o = Orientation(g, symmetry=orix_symmetry.Oh)
    ref = o.angle_with_outer(o)
    assert np.abs(2 * misorientation_matrix(active, "m-3m") - ref).max() < 2e-7
    # read as active they would be the conjugates, with wrong distances under a crystal
    # symmetry (it would act on the sample's side): the names say passive, so passive is asked
    assert np.abs(2 * misorientation_matrix(_conj(active), "m-3m") - ref).max() > 0.1
    with pytest.raises(RouteFileError, match=r"a,b,c,d.*passive=True.*w,x,y,z"):
        read_orientation_rows(p)


def _ros_and_tum(tmp_path):
    xyzw = Rotation.random(3, random_state=8).as_quat()
    ros = tmp_path / "pose.csv"
    ros.write_text(
        "%time,field.pose.orientation.x,field.pose.orientation.y,field.pose.orientation.z,"
        "field.pose.orientation.w\n"
        + "\n".join(f"{k}," + ",".join(repr(float(c)) for c in xyzw[k]) for k in range(3))
    )
    tum = tmp_path / "traj.tum"
    tum.write_text("\n".join(f"{k} 0 0 0 " + " ".join(repr(float(c)) for c in xyzw[k])
                             for k in range(3)))  # fmt: skip
    txt = tmp_path / "traj.txt"
    txt.write_text("# timestamp tx ty tz qx qy qz qw\n" + tum.read_text())
    return (ros, tum, txt), xyzw[:, [3, 0, 1, 2]]


def test_ros_and_tum_quaternions_are_active_by_their_specifications(tmp_path):
    """A ROS orientation and a TUM pose rotate the body's (child frame's, camera's) coordinates
    into the parent's: active. Declaring them passive contradicts the file: refused."""
    files, wxyz = _ros_and_tum(tmp_path)
    for p in files:
        assert _same(read_orientation_rows(p).quaternions, wxyz)
        with pytest.raises(RouteFileError, match=r"active.*drop passive=True"):
            read_orientation_rows(p, passive=True)


@pytest.mark.parametrize("seq", ["zxz", "ZYZ", "XYZ", "zyx", "ZXY"])
def test_bunge_column_names_with_another_sequence_are_refused(tmp_path, seq):
    """phi1, Phi, phi2 are Bunge's angles (intrinsic ZXZ): read in another sequence they are
    other rotations (zxz, extrinsic, swaps phi1 and phi2), with no error to show it."""
    e = np.array([[30.0, 40.0, 75.0], [120.0, 80.0, 10.0], [200.0, 30.0, 300.0]])
    p = _bunge_csv(tmp_path, e)
    other = Rotation.from_euler(seq, e, degrees=True).as_quat()[:, [3, 0, 1, 2]]
    assert not _same(other, _conj(Orientation.from_euler(np.radians(e)).data), tol=1e-3)
    with pytest.raises(RouteFileError, match=r"phi1, Phi, phi2.*Bunge.*seq='bunge'"):
        read_orientation_rows(p, form="euler", seq=seq, degrees=True)


def _bunge_csv(tmp_path, angles_deg):
    p = tmp_path / "euler.csv"
    rows = [f"{k},{2 * k},{a:.12f},{b:.12f},{c:.12f},0.9" for k, (a, b, c) in
            enumerate(angles_deg)]  # fmt: skip
    p.write_text("x,y,phi1,Phi,phi2,CI\n" + "\n".join(rows) + "\n")
    return p


def test_bunge_euler_columns_by_name_as_orix_reads_them(tmp_path):
    rng = np.random.default_rng(4)
    e = np.column_stack([rng.uniform(0, 360, 7), rng.uniform(0, 180, 7), rng.uniform(0, 360, 7)])
    p = _bunge_csv(tmp_path, e)
    orix_g = Orientation.from_euler(np.radians(e)).data  # passive, Bunge
    bunge = read_orientation_rows(p, form="euler", seq="bunge")
    assert _same(bunge.quaternions, _conj(orix_g))
    assert bunge.passive and "frame rotations (Bunge)" in bunge.note
    # passive ZXZ in degrees is the same reading; plain ZXZ too (passive changes only outputs)
    for kw in ({"passive": True}, {}):
        q = read_orientation_rows(p, form="euler", seq="ZXZ", degrees=True, **kw).quaternions
        assert _same(q, _conj(orix_g))


def test_euler_beyond_two_pi_without_degrees_is_refused_naming_degrees(tmp_path):
    p = _bunge_csv(tmp_path, [[10.0, 20.0, 30.0], [100.0, 50.0, 3.0]])
    with pytest.raises(RouteFileError, match=r"line 2: Euler angle 10 lies outside ±2π.*degrees="):
        read_orientation_rows(p, form="euler", seq="ZXZ")


def test_degrees_on_angles_all_within_two_pi_get_a_note(tmp_path):
    p = _bunge_csv(tmp_path, [[0.1, 0.2, 0.3], [1.0, 0.5, 3.0]])
    rows = read_orientation_rows(p, form="euler", seq="ZXZ", degrees=True)
    assert "within ±2π" in rows.note and "drop degrees=True" in rows.note


@pytest.mark.parametrize("suffix", [".npy", ".csv"])
def test_headerless_quaternions_must_say_their_order(tmp_path, suffix):
    q = random_quaternions(4, seed=5)
    p = tmp_path / f"q{suffix}"
    if suffix == ".npy":
        np.save(p, q[:, [1, 2, 3, 0]])
    else:
        np.savetxt(p, q[:, [1, 2, 3, 0]], delimiter=",")
    with pytest.raises(RouteFileError, match="scalar_first=True .* or scalar_last=True .*scipy"):
        read_orientation_rows(p)
    assert _same(read_orientation_rows(p, scalar_last=True).quaternions, q)
    assert not _same(read_orientation_rows(p, scalar_first=True).quaternions, q)
    with pytest.raises(InvalidInputError, match="not both"):
        read_orientation_rows(p, scalar_first=True, scalar_last=True)


@pytest.mark.parametrize("dtype", [np.int8, np.int32, np.int64, np.uint16, np.float32, ">f8"])
def test_integer_and_other_real_npy_dtypes(tmp_path, dtype):
    p = tmp_path / "eye.npy"
    np.save(p, np.eye(4, dtype=dtype))
    got = read_orientation_rows(p, scalar_first=True).quaternions
    assert np.array_equal(got, np.eye(4))


@pytest.mark.parametrize("scale", [1e-300, 1e-200, 1e200, 1e250, 1e300, 1.5e308])
def test_normalize_at_any_finite_scale(tmp_path, scale):
    q = random_quaternions(5, seed=6)
    p = tmp_path / "q.npy"
    np.save(p, q * scale)
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        got = read_orientation_rows(p, scalar_first=True, normalize=True)
    assert np.allclose(got.quaternions, q, atol=1e-15)
    with pytest.raises(RouteFileError, match="off unit"):
        read_orientation_rows(p, scalar_first=True)


def test_huge_matrices_are_judged_without_overflow(tmp_path):
    m = Rotation.random(3, random_state=7).as_matrix()
    p = tmp_path / "m.npy"
    np.save(p, m * 1e300)
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(RouteFileError, match="not a rotation matrix"):
            read_orientation_rows(p, form="matrices")
        got = read_orientation_rows(p, form="matrices", normalize=True).quaternions
    assert _same(got, Rotation.from_matrix(m).as_quat()[:, [3, 0, 1, 2]], tol=1e-9)


def test_passive_matrices_are_transposed(tmp_path):
    r = Rotation.random(4, random_state=8)
    p = tmp_path / "m.npy"
    np.save(p, np.swapaxes(r.as_matrix(), 1, 2))  # world -> body: the transpose
    got = read_orientation_rows(p, form="matrices", passive=True).quaternions
    assert _same(got, r.as_quat()[:, [3, 0, 1, 2]], tol=1e-9)


def _crystal_map(n=12, phases=1, seed=9):
    from diffpy.structure import Lattice, Structure
    from orix.crystal_map import CrystalMap, Phase, PhaseList
    from orix.quaternion import Rotation as OrixRotation

    r = OrixRotation(random_quaternions(n, seed=seed))
    lattices = [Lattice(2.87, 2.87, 2.87, 90, 90, 90), Lattice(2.95, 2.95, 4.68, 90, 90, 120)]
    names, groups = ["ferrite", "titanium"], ["m-3m", "6/mmm"]
    pl = PhaseList(
        [
            Phase(name=names[k], point_group=groups[k], structure=Structure(lattice=lattices[k]))
            for k in range(phases)
        ]
    )
    ids = np.arange(n) % phases
    x = np.tile(np.arange(4), n // 4).astype(float)
    y = np.repeat(np.arange(n // 4), 4).astype(float)
    return CrystalMap(rotations=r, phase_id=ids, x=x, y=y, phase_list=pl), r.data


def test_ang_written_by_orix(tmp_path, capsys):
    from orix import io as orix_io

    xmap, g = _crystal_map()
    p = tmp_path / "map.ang"
    orix_io.save(str(p), xmap)
    capsys.readouterr()
    read = read_orientation_file(p, form="ebsd")
    out = capsys.readouterr()
    assert out.out == "" and out.err == ""  # orix's progress lines do not leak
    assert read.rows.symmetry is not None
    assert read.rows.passive
    # .ang stores Bunge angles to 5 decimals: the orientations agree to that
    assert _same(read.rows.quaternions, _conj(g), tol=1e-8)
    from routesearch.core.point_groups import point_group

    assert point_group(read.rows.symmetry).name == "432"


def test_ebsd_select_phase_and_subsample(tmp_path):
    from orix import io as orix_io

    xmap, g = _crystal_map(n=16, phases=2)
    p = tmp_path / "two.ang"
    orix_io.save(str(p), xmap)
    with pytest.raises(RouteFileError, match="different symmetry"):
        read_orientation_rows(p, form="ebsd")
    ti = read_orientation_rows(p, form="ebsd", select="phase:titanium")
    from routesearch.core.point_groups import point_group

    assert point_group(ti.symmetry).name == "622" and len(ti.quaternions) == 8
    assert _same(ti.quaternions, _conj(g[1::2]), tol=1e-8)
    every = read_orientation_rows(p, form="ebsd", select="phase:ferrite,every:2")
    assert _same(every.quaternions, _conj(g[0::2][::2]), tol=1e-8)
    rnd = read_orientation_rows(p, form="ebsd", select="phase:1,random:3:5")
    assert len(rnd.quaternions) == 3
    with pytest.raises(RouteFileError, match="accepted: phase:NAME"):
        read_orientation_rows(p, form="ebsd", select="grains")
    with pytest.raises(RouteFileError, match="no phase 'steel'"):
        read_orientation_rows(p, form="ebsd", select="phase:steel")


CTF_HEADER = """Channel Text File
Prj\troutesearch test
Author\t[Unknown]
JobMode\tGrid
XCells\t{nx}
YCells\t{ny}
XStep\t1.0000
YStep\t1.0000
AcqE1\t0.0000
AcqE2\t0.0000
AcqE3\t0.0000
Euler angles refer to Sample Coordinate system (CS0)!\tMag\t100.0000\tCoverage\t100\
\tDevice\t0\tKV\t20.0000\tTiltAngle\t70.0000\tTiltAxis\t0
Phases\t1
4.079;4.079;4.079\t90.000;90.000;90.000\tGold\t11\t225
Phase\tX\tY\tBands\tError\tEuler1\tEuler2\tEuler3\tMAD\tBC\tBS"""


def test_ctf_from_its_layout(tmp_path):
    n = 8
    g = random_quaternions(n, seed=10)
    e = np.degrees(Orientation(g).to_euler())  # Bunge, degrees, as a .ctf stores them
    phase = np.ones(n)
    phase[3] = 0  # not indexed
    rows = [
        f"{int(phase[k])}\t{k % 4:.4f}\t{k // 4:.4f}\t8\t0\t{e[k, 0]:.6f}\t{e[k, 1]:.6f}\t"
        f"{e[k, 2]:.6f}\t0.5\t100\t100"
        for k in range(n)
    ]
    p = tmp_path / "map.ctf"
    p.write_text(CTF_HEADER.format(nx=4, ny=2) + "\n" + "\n".join(rows) + "\n")
    rows_read = read_orientation_rows(p, form="ebsd")
    keep = phase > 0
    assert len(rows_read.quaternions) == keep.sum() and "1 not indexed dropped" in rows_read.note
    assert _same(rows_read.quaternions, _conj(g[keep]), tol=1e-9)
    from routesearch.core.point_groups import point_group

    assert point_group(rows_read.symmetry).name == "432"  # Laue class 11 is m-3m


@pytest.mark.parametrize("mark", ["% ", "%", "%\t"])
def test_matlab_percent_header_with_whitespace_columns(tmp_path, mark):
    """A MATLAB-style header ``% phi1 Phi phi2`` over whitespace columns (as MATLAB and MTEX
    scripts write text files) names the columns; the ``%`` is no column of its own."""
    e = np.array([[30.0, 40.0, 75.0], [120.0, 80.0, 10.0], [200.0, 30.0, 300.0]])
    p = tmp_path / "mtex.txt"
    p.write_text(f"{mark}phi1 Phi phi2\n" + "\n".join(" ".join(f"{v:10.4f}" for v in r) for r in e))
    got = read_orientation_rows(p, form="euler", seq="bunge").quaternions
    assert _same(got, _conj(Orientation.from_euler(np.radians(e)).data))
    g = random_quaternions(3, seed=12)
    q = tmp_path / "abcd.txt"
    q.write_text(f"{mark}a b c d\n" + "\n".join(" ".join(repr(float(v)) for v in r) for r in g))
    assert _same(read_orientation_rows(q, passive=True).quaternions, _conj(g))


@pytest.mark.parametrize(
    "fields",
    [
        # geometry_msgs/QuaternionStamped: a header and a quaternion field
        ["field.header.seq", "field.header.stamp", "field.header.frame_id", "field.quaternion"],
        # geometry_msgs/Quaternion itself: its members are the message's fields
        ["field"],
    ],
)
def test_ros_quaternion_messages(tmp_path, fields):
    xyzw = Rotation.random(4, random_state=6).as_quat()
    *meta, q = fields
    head = ["%time", *meta, *(f"{q}.{c}" for c in "xyzw")]
    rows = [[str(k), *(["7", "8", "map"][: len(meta)]), *map(repr, map(float, xyzw[k]))]
            for k in range(4)]  # fmt: skip
    p = tmp_path / "quat.csv"
    p.write_text("\n".join(",".join(r) for r in [head, *rows]) + "\n")
    assert _same(read_orientation_rows(p).quaternions, xyzw[:, [3, 0, 1, 2]])


def test_matthies_columns_read_as_bunge_are_refused(tmp_path):
    """MTEX exports Matthies' angles (ZYZ) as alpha, beta, gamma: read as Bunge's (ZXZ) they are
    other rotations. Another sequence for them is the user's to state."""
    e = np.array([[30.0, 40.0, 75.0], [120.0, 80.0, 10.0], [200.0, 30.0, 300.0]])
    p = tmp_path / "abg.csv"
    p.write_text("alpha,beta,gamma\n" + "\n".join(",".join(map(str, r)) for r in e))
    with pytest.raises(RouteFileError, match=r"alpha, beta, gamma.*Matthies.*ZYZ"):
        read_orientation_rows(p, form="euler", seq="bunge")
    zyz = read_orientation_rows(p, form="euler", seq="ZYZ", degrees=True).quaternions
    assert _same(zyz, Rotation.from_euler("ZYZ", e, degrees=True).as_quat()[:, [3, 0, 1, 2]])


def test_bunge_angles_in_radians_get_a_note_naming_the_radian_reading(tmp_path):
    """orix's ``to_euler()`` gives radians; ``bunge`` reads degrees. The note names the reading
    that gives orix's orientations back (ZXZ in radians, passive), not a flag never given."""
    g = random_quaternions(4, seed=13)
    e = Orientation(g).to_euler()
    p = tmp_path / "rad.csv"
    p.write_text("phi1,Phi,phi2\n" + "\n".join(",".join(repr(float(v)) for v in r) for r in e))
    note = read_orientation_rows(p, form="euler", seq="bunge").note
    assert "within ±2π" in note and "degrees=True" not in note, note
    assert "seq='ZXZ'" in note and "passive=True" in note, note
    radians = read_orientation_rows(p, form="euler", seq="ZXZ", passive=True).quaternions
    assert _same(radians, _conj(g), tol=1e-9)  # the reading the note names is orix's
