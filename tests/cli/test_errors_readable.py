"""One-line refusals: each names what is wrong, readably."""

from __future__ import annotations

import numpy as np
import pytest

from routesearch.cli.main import main
from routesearch.errors import InvalidInputError
from routesearch.motion.rest import RouteMotion
from routesearch.search.route_ends import check_route_ends


def test_huge_euler_angles_refused(tmp_path, capsys):
    f = tmp_path / "e.csv"
    f.write_text("1e300,0,0\n0,1,2\n")
    assert main(["solve", "--euler", "ZYZ", str(f)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "line 1" in err[0] and "Euler angle beyond" in err[0]


def test_a_few_turns_of_euler_angles_are_fine(tmp_path, capsys):
    from scipy.spatial.transform import Rotation

    angles = np.array([[720.0 + 10, 20, 30], [0, 1, 2], [5, 60, -400]])
    f = tmp_path / "e.csv"
    np.savetxt(f, angles, delimiter=",")
    out = tmp_path / "r.json"
    assert main(["solve", "--euler", "ZYZ", str(f), "--degrees", "-o", str(out)]) == 0
    import json

    q = np.array(json.loads(out.read_text())["quaternions"])
    ref = Rotation.from_euler("ZYZ", angles, degrees=True).as_quat()[:, [3, 0, 1, 2]]
    labels = json.loads(out.read_text())["labels"]
    # the same orientations as scipy's (up to sign), in route order
    assert np.allclose(np.abs(np.einsum("ij,ij->i", q, ref[np.array(labels) - 1])), 1.0)


def test_long_labels_are_cut_in_messages():
    with pytest.raises(InvalidInputError) as exc:
        check_route_ends(12, "1" + "0" * 400, None, False, name="24-cell")
    msg = str(exc.value)
    assert len(msg) < 120 and "..." in msg and "labels 1..12" in msg
    with pytest.raises(InvalidInputError, match="not an integer"):
        check_route_ends(12, float("inf"), None, False)


def test_duration_disagreeing_with_times_is_said_in_plain_numbers():
    q = np.eye(4)[:3]
    with pytest.raises(InvalidInputError) as exc:
        RouteMotion(q, times=[0.0, 1.0, 11.0], duration=5.0, shortest=True)
    assert "span 11 s" in str(exc.value) and "np." not in str(exc.value)


@pytest.mark.parametrize(
    "kw, words",
    [
        ({"population": 10**12}, "at most 1,000,000"),
        ({"samples": 1}, "at least 2"),
        ({"samples": 100, "population": 1000}, "twice the population"),
        ({"samples": 100, "workers": 100_000}, "at most 256"),
    ],
)
def test_estimate_budgets_that_cannot_run_are_refused(kw, words):
    from routesearch.search.estimate import estimate_route_count

    with pytest.raises(InvalidInputError, match=words):
        estimate_route_count("24-cell", "paper", **kw)
