"""``interpolate --symmetry`` through consecutive nodes that are one orientation under the group.

A route file that records no symmetry may hold two orientations a symmetry makes one (the
half-turn about z under 2). Moved through its equivalents, that step has length 0: the motion
holds the orientation for no time, in both modes, under the limits; a route that never moves is
refused in one line. References: scipy's rotation group C2 and finite differences of samples.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from routesearch.cli.main import main
from routesearch.io.routefile import save_route
from routesearch.search.route import Route

HALF_TURN_Z = Rotation.from_quat([0.0, 0.0, 0.0, 1.0], scalar_first=True)


def route_file(tmp_path, rotations: Rotation):
    q = rotations.as_quat(scalar_first=True)
    route = Route(labels=list(range(1, len(q) + 1)), quaternions=q, metric="quotient")
    return save_route(route, tmp_path / "route.json")


@pytest.mark.parametrize("extra", [["--mode", "rest"], ["--mode", "nonstop", "--jerk-max", "20"]])
def test_equivalent_consecutive_nodes_are_passed_together(tmp_path, capsys, extra):
    r = Rotation.random(4, random_state=11)
    given = Rotation.concatenate([r[0], r[1], r[1] * HALF_TURN_Z, r[2], r[3]])
    path, out = route_file(tmp_path, given), tmp_path / "s.npz"
    argv = ["interpolate", path, "--symmetry", "2", "--omega-max", "1", "--alpha-max", "2"]
    argv += ["--samples", "4001", "--at-nodes", "-o", out, *extra]
    assert main([str(a) for a in argv]) == 0
    err = capsys.readouterr().err
    assert "Warning" not in err and len(err.splitlines()) == 1  # the note on the symmetry only
    with np.load(out) as z:
        t, q, nodes, node_times = z["t"], z["q"], z["nodes"], z["node_times"]
        omega, alpha = z["omega"], z["alpha"]
    # every node is an equivalent of the given orientation under C2 (body side: q g)
    moved = Rotation.from_quat(nodes, scalar_first=True)
    group = Rotation.create_group("C2")
    for i in range(5):
        assert min((given[i].inv() * moved[i] * g).magnitude() for g in group) < 1e-12
    assert node_times[2] == node_times[1] and np.all(np.diff(node_times)[[0, 2, 3]] > 0)
    at = np.searchsorted(t, node_times)
    assert np.allclose(np.abs(np.einsum("ij,ij->i", q[at], nodes)), 1.0, atol=1e-12)
    # limits on the samples, analytic and by finite differences of the rotations
    assert np.linalg.norm(omega, axis=1).max() <= 1 + 1e-9
    assert np.linalg.norm(alpha, axis=1).max() <= 2 + 1e-9
    rot = Rotation.from_quat(q, scalar_first=True)
    dt = np.diff(t)
    step = (rot[:-1].inv() * rot[1:]).magnitude()
    assert np.all(step[dt > 0] / dt[dt > 0] <= 1 + 1e-9)


@pytest.mark.parametrize("mode", ["rest", "nonstop"])
def test_a_route_of_one_orientation_under_the_group_is_refused_in_one_line(tmp_path, capsys, mode):
    r = Rotation.random(random_state=12)
    path = route_file(tmp_path, Rotation.concatenate([r, r * HALF_TURN_Z]))
    argv = ["interpolate", path, "--symmetry", "2", "--mode", mode, "--omega-max", "1"]
    argv += ["--alpha-max", "2", "--samples", "11", "-o", tmp_path / "s.npz"]
    assert main([str(a) for a in argv]) == 2
    lines = [x for x in capsys.readouterr().err.splitlines() if "note:" not in x]
    assert len(lines) == 1 and "same orientation" in lines[0]
    assert not (tmp_path / "s.npz").exists()
