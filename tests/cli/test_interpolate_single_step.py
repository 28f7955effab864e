"""One rest-to-rest step through the whole command: ``interpolate``'s duration is ruckig's.

A route of two orientations, moved with ``--mode rest`` (the time-optimal law) or ``--mode
nonstop`` (nothing to fly through), takes exactly the time-optimal one-axis duration for the
step's rotation angle under the same limits. The angle is computed with scipy: the plain
rotation angle, or under ``--symmetry`` the misorientation over scipy's rotation group. Steps of
exactly 180° (the axis is the data's, q · q' = 0) and just below are included.
"""

from __future__ import annotations

import numpy as np
import pytest
from helpers import ruckig_duration
from scipy.spatial.transform import Rotation

from routesearch.cli.main import main
from routesearch.io.routefile import save_route
from routesearch.search.route import Route

pytest.importorskip("ruckig")

GROUPS = {None: "C1", "432": "O", "2": "C2"}


@pytest.mark.parametrize("mode", ["rest", "nonstop"])
@pytest.mark.parametrize("jerk", [None, 30.0])
@pytest.mark.parametrize(
    "angle, symmetry", [(0.7, None), (np.pi, None), (np.pi - 1e-7, None), (2.5, "432"), (3.0, "2")]
)
def test_one_step_takes_ruckig_s_duration(tmp_path, capsys, mode, jerk, angle, symmetry):
    start = Rotation.random(random_state=4)
    end = start * Rotation.from_rotvec(angle * np.array([0.48, -0.6, 0.64]))
    q = Rotation.concatenate([start, end]).as_quat(scalar_first=True)
    path = save_route(Route([1, 2], q, metric="quotient"), tmp_path / "r.json")
    out = tmp_path / "s.npz"
    w, a = 1.3, 2.1
    argv = ["interpolate", path, "--mode", mode, "--omega-max", w, "--alpha-max", a]
    argv += ["--samples", 3, "-o", out]
    argv += [] if jerk is None else ["--jerk-max", jerk]
    argv += [] if symmetry is None else ["--symmetry", symmetry]
    assert main([str(x) for x in argv]) == 0
    capsys.readouterr()
    group = Rotation.create_group(GROUPS[symmetry])
    theta = min((start.inv() * end * g).magnitude() for g in group)
    with np.load(out) as z:
        duration = float(z["node_times"][-1])
        moved = Rotation.from_quat(z["nodes"], scalar_first=True)
    assert (moved[0].inv() * moved[1]).magnitude() == pytest.approx(theta, abs=1e-12)
    assert duration == pytest.approx(ruckig_duration(theta, w, a, jerk), rel=1e-9)
