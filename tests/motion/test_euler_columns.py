"""Euler angles as sample columns: against scipy's and orix's conversions, and read back."""

from __future__ import annotations

import numpy as np
import pytest
from helpers import random_quaternions
from hypothesis import given
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from routesearch.cli.main import main
from routesearch.errors import InvalidInputError
from routesearch.io.orientation_files import read_orientation_rows
from routesearch.io.routefile import route_from_labels, save_route
from routesearch.motion.sampling import MotionSamples

SEQUENCES = ("ZYZ", "ZXZ", "XYZ", "ZYX", "xyz", "zyx", "zxz", "YXY")


def _samples(q: np.ndarray) -> MotionSamples:
    zeros = np.zeros((len(q), 3))
    return MotionSamples(
        t=np.arange(len(q), dtype=float),
        quaternions=q,
        matrices=Rotation.from_quat(q, scalar_first=True).as_matrix(),
        angular_velocity=zeros,
        body_angular_velocity=zeros,
        angular_acceleration=zeros,
    )


def _status(argv: list[str]) -> int:
    """The command's exit status, whether argparse exits or the command returns."""
    try:
        return main(argv)
    except SystemExit as stop:
        return int(stop.code or 0)


def _same_rotations(a: np.ndarray, b: np.ndarray) -> float:
    """Largest 1 - |a_k · b_k| (0 when every pair is one rotation, q ~ -q)."""
    return float(np.max(1.0 - np.abs(np.einsum("ij,ij->i", a, b))))


@given(st.sampled_from(SEQUENCES), st.booleans(), st.integers(0, 2**31 - 1))
def test_angles_give_back_the_orientations_through_scipy(seq, degrees, seed):
    q = random_quaternions(20, seed)
    s = _samples(q).with_euler(seq, degrees=degrees)
    back = Rotation.from_euler(seq, s.euler, degrees=degrees).as_quat(scalar_first=True)
    assert _same_rotations(back, q) < 1e-12
    assert s.columns[-3:] == ("euler1", "euler2", "euler3")
    assert s.table().shape == (20, len(s.columns))


def test_bunge_columns_are_orix_s_euler_angles_of_the_passive_orientation():
    orix_quaternion = pytest.importorskip("orix.quaternion")
    q = random_quaternions(200, 3)  # active, as the motion gives them
    s = _samples(q).with_euler("bunge")
    assert s.columns[-3:] == ("phi1", "Phi", "phi2")
    # orix: Bunge angles (rad) -> its passive orientation g, the active rotation's inverse
    g = orix_quaternion.Orientation.from_euler(np.radians(s.euler)).data
    conjugate = q * np.array([1.0, -1.0, -1.0, -1.0])
    assert _same_rotations(g, conjugate) < 1e-12
    # and orix's own angles of g are these (away from gimbal lock, where they are unique)
    away = np.abs(np.sin(np.radians(s.euler[:, 1]))) > 1e-3
    angles = np.degrees(orix_quaternion.Orientation(conjugate).to_euler())
    assert np.allclose(np.mod(angles[away] - s.euler[away] + 180.0, 360.0), 180.0, atol=1e-7)


def test_bunge_columns_take_bunge_s_ranges_as_orix_writes_them():
    orix_quaternion = pytest.importorskip("orix.quaternion")
    q = random_quaternions(300, 5)
    e = _samples(q).with_euler("bunge").euler
    assert np.all((e[:, [0, 2]] >= 0.0) & (e[:, [0, 2]] < 360.0))
    assert np.all((e[:, 1] >= 0.0) & (e[:, 1] <= 180.0))
    conjugate = q * np.array([1.0, -1.0, -1.0, -1.0])
    orix = np.degrees(orix_quaternion.Orientation(conjugate).to_euler())
    away = np.abs(np.sin(np.radians(e[:, 1]))) > 1e-3
    away &= np.all(np.abs(np.mod(orix[:, [0, 2]] + 180.0, 360.0) - 180.0) > 1e-6, axis=1)
    assert np.allclose(e[away], orix[away], atol=1e-7)  # the same numbers, not just mod 360


def test_gimbal_lock_is_exact_and_silent(recwarn):
    q = Rotation.from_euler("ZXZ", [[30.0, 0.0, 0.0], [10.0, 180.0, 0.0]], degrees=True)
    s = _samples(q.as_quat(scalar_first=True)).with_euler("bunge")
    back = Rotation.from_euler("ZXZ", s.euler, degrees=True).as_quat(scalar_first=True)
    assert _same_rotations(back, q.as_quat(scalar_first=True)) < 1e-12
    assert not [w for w in recwarn if "imbal" in str(w.message)]


@pytest.mark.parametrize("seq", ["XYZW", "XY", "xYz", "", "bungee"])
def test_bad_sequences_are_refused_naming_the_parameter(seq):
    with pytest.raises(InvalidInputError) as err:
        _samples(random_quaternions(2, 0)).with_euler(seq)
    assert err.value.param == "seq"


@pytest.mark.parametrize("passive", [False, True])
def test_sample_file_columns_read_back_with_euler_bunge(tmp_path, passive):
    route = save_route(
        route_from_labels([1, 12, 11, 3, 8], "24-cell", "paper"), tmp_path / "r.json"
    )
    out = tmp_path / "s.csv"
    argv = ["interpolate", route, "-T", "5", "-n", "40", "--euler-columns", "bunge", "-o", out]
    assert main([str(a) for a in argv + (["--passive"] if passive else [])]) == 0
    header = out.read_text().splitlines()[0].split(",")
    assert header[-3:] == ["phi1", "Phi", "phi2"]
    table = np.loadtxt(out, delimiter=",", skiprows=1)
    written = table[:, 1:5]  # passive with --passive: the conjugates
    active = written * np.array([1.0, -1.0, -1.0, -1.0]) if passive else written
    rows = read_orientation_rows(out, form="euler", seq="bunge")  # the other columns ignored
    assert _same_rotations(rows.quaternions, active) < 1e-12


@pytest.mark.parametrize(
    "extra, says",
    [
        (["--euler-columns", "XYZW"], "--euler-columns"),
        (["--degrees"], "--degrees"),
    ],
)
def test_bad_euler_options_are_one_line(tmp_path, capsys, extra, says):
    route = save_route(route_from_labels([1, 12, 11], "24-cell", "paper"), tmp_path / "r.json")
    argv = ["interpolate", route, "-T", "5", "-n", "5", "-o", tmp_path / "s.csv", *extra]
    assert _status([str(a) for a in argv]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and says in err[0]
    assert not (tmp_path / "s.csv").exists()
