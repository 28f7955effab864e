"""The motion ``interpolate`` writes is one a machine can execute, checked from the samples alone.

Routes solved on a random set, without symmetry and through the recorded equivalents under a
group (body and world side, open and closed), are moved rest-to-rest and non-stop under speed,
acceleration and jerk limits. From the sample file only, with scipy: the angular speed as the
rotation angle between consecutive samples over their time step (never above the mean speed,
so never above the limit), acceleration and jerk as differences of those (uniform samples), the
nodes as equivalents of the set's orientations under scipy's rotation group, rest at the ends
and (rest mode) at every node, every node passed (or within --tolerance), unit quaternions,
no sign flip between consecutive samples.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from cli_harness import run_main
from helpers import random_quaternions
from scipy.spatial.transform import Rotation

W, A, J = 1.2, 3.0, 40.0
SAMPLES = 6001
#: scipy's rotation group of each route's symmetry
GROUPS = {"plain": "C1", "432": "O", "622-world-closed": "D6"}


@pytest.fixture(scope="module")
def routes(tmp_path_factory):
    folder = tmp_path_factory.mktemp("limits")
    q = random_quaternions(12, seed=8)
    (folder / "q.csv").write_text(
        "w,x,y,z\n" + "\n".join(",".join(repr(float(c)) for c in row) for row in q)
    )
    made = {}
    for name, extra in {
        "plain": [],
        "432": ["--symmetry", "432"],
        "622-world-closed": ["--symmetry", "622", "--symmetry-side", "world", "--closed"],
    }.items():
        argv = ["solve", "-q", "q.csv", "--time-limit", "20", "-o", f"{name}.json", *extra]
        assert run_main(folder, *argv)[0] == 0
        made[name] = folder / f"{name}.json"
    return q, made


def speeds(t, q):
    """(t_mid, space-frame ω at the midpoints) from consecutive rotations."""
    r = Rotation.from_quat(q, scalar_first=True)
    dt = np.diff(t)
    return 0.5 * (t[:-1] + t[1:]), (r[1:] * r[:-1].inv()).as_rotvec() / dt[:, None]


def differences(t, x):
    return 0.5 * (t[:-1] + t[1:]), np.diff(x, axis=0) / np.diff(t)[:, None]


MODES = {
    "rest": ["--mode", "rest"],
    "rest-scurve": ["--mode", "rest", "--jerk-max", J],
    "nonstop": ["--mode", "nonstop"],
    "nonstop-jerk": ["--mode", "nonstop", "--jerk-max", J],
    "nonstop-flyby": ["--mode", "nonstop", "--jerk-max", J, "--tolerance", "1deg"],
}


@pytest.mark.parametrize("mode", list(MODES))
@pytest.mark.parametrize("route", ["plain", "432", "622-world-closed"])
def test_samples_keep_the_limits_and_pass_the_nodes(routes, tmp_path, mode, route):
    q_set, made = routes
    out = tmp_path / "s.npz"
    argv = ["interpolate", made[route], "--omega-max", W, "--alpha-max", A, *MODES[mode]]
    assert run_main(tmp_path, *argv, "--samples", SAMPLES, "--at-nodes", "-o", out)[0] == 0
    with np.load(out) as z:
        t, q, nodes, node_times = z["t"], z["q"], z["nodes"], z["node_times"]
        omega = z["omega"]
    assert np.abs(np.linalg.norm(q, axis=1) - 1).max() < 1e-14
    assert np.einsum("ij,ij->i", q[:-1], q[1:]).min() > 0
    # limits from the uniform samples alone
    uniform = np.isin(t, np.linspace(t[0], t[-1], SAMPLES))
    tm, w = speeds(t[uniform], q[uniform])
    assert np.linalg.norm(w, axis=1).max() <= W * (1 + 1e-9)
    tm, a = differences(tm, w)
    assert np.linalg.norm(a, axis=1).max() <= A * (1 + 1e-6)
    if "jerk" in mode or "scurve" in mode or "flyby" in mode:
        assert np.linalg.norm(differences(tm, a)[1], axis=1).max() <= J * (1 + 1e-6)
    assert np.linalg.norm(omega[[0, -1]], axis=1).max() <= 1e-9  # starts and ends at rest
    # the nodes are the set's orientations (equivalents under the route's group), in route order
    d = json.loads(made[route].read_text())
    labels = list(d["labels"]) + ([d["labels"][0]] if d["closed"] else [])
    given = Rotation.from_quat(q_set[np.asarray(labels) - 1], scalar_first=True)
    moved = Rotation.from_quat(nodes, scalar_first=True)
    group = Rotation.create_group(GROUPS[route])
    world = "world" in route
    for i in range(len(labels)):
        rel = (moved[i] * given[i].inv()) if world else (given[i].inv() * moved[i])
        assert min((rel * g).magnitude() for g in group) < 1e-9
    # passed at the node times: exactly, or within the tolerance (1°) when flying by
    at = Rotation.from_quat(q[np.searchsorted(t, node_times)], scalar_first=True)
    miss = (at.inv() * moved).magnitude()
    assert miss.max() <= (np.radians(1.0) * (1 + 1e-9) if "flyby" in mode else 1e-9)
    if mode.startswith("rest"):
        assert np.linalg.norm(omega[np.isin(t, node_times)], axis=1).max() <= 1e-9
