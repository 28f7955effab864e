"""Rotation angles as the user's unit: what the text leads with, what JSON adds, and how a step
bound is spelled (``--max-step 25deg``), against scipy's rotation magnitudes.

The S³ arc between unit quaternions is half the rotation angle between the orientations
(``|q1 . q2| = cos(theta / 2)``): every figure here is checked against scipy's
``Rotation.magnitude`` of the relative rotation, never against the tool's own arithmetic.
"""

from __future__ import annotations

import itertools
import json
import math
import re

import numpy as np
import pytest
from cli_harness import assert_contract, run_forked, run_main
from scipy.spatial.transform import Rotation

from routesearch.cli.options import step_angle_arg


def _poses(tmp_path, n=6, seed=3):
    r = Rotation.random(n, random_state=seed)
    np.savetxt(tmp_path / "q.csv", r.as_quat(), delimiter=",", header="x,y,z,w", comments="")
    return r


def test_json_keeps_the_arc_and_adds_rotation_angles_as_scipy_measures_them(tmp_path):
    r = _poses(tmp_path)
    rc, out, err = run_main(tmp_path, "solve", "-q", "q.csv", "--json", "--quiet")
    assert rc == 0, err
    d = json.loads(out)
    turns = []
    for s in d["steps"]:
        turn = (r[s["from"] - 1].inv() * r[s["to"] - 1]).magnitude()
        assert s["rotation_angle"] == pytest.approx(turn, abs=1e-9)
        assert s["angle"] == pytest.approx(turn / 2, abs=1e-9)  # the S³ arc, unchanged
        turns.append(turn)
    assert d["total_rotation"] == pytest.approx(sum(turns), abs=1e-9)
    assert d["length"] == pytest.approx(sum(turns) / 2, abs=1e-9)


def test_text_leads_with_the_total_rotation_in_degrees_and_radians(tmp_path):
    r = _poses(tmp_path)
    rc, out, _ = run_main(tmp_path, "solve", "-q", "q.csv", "--quiet")
    route = re.search(r"route \(6 orientations\): ([\d → ]+)", out)[1]
    labels = [int(x) for x in route.split("→")]
    total = sum((r[a - 1].inv() * r[b - 1]).magnitude() for a, b in itertools.pairwise(labels))
    lines = out.splitlines()
    first_figure = next(ln for ln in lines if re.search(r"\d", ln) and "route" not in ln)
    assert first_figure == f"total rotation: {math.degrees(total):.1f}° ({total:.2f} rad)"


@pytest.mark.parametrize(
    "spelling, rotation",
    [
        ("25deg", math.radians(25)),
        ("25°", math.radians(25)),
        ("25 deg", math.radians(25)),
        ("25DEG", math.radians(25)),
        ("0.4rad", 0.4),
        ("0.4 rad", 0.4),
        ("360deg", 2 * math.pi),
    ],
)
def test_step_bounds_with_a_unit_are_rotation_angles(spelling, rotation):
    assert step_angle_arg(spelling) == pytest.approx(rotation / 2, abs=1e-15)


@pytest.mark.parametrize(
    "spelling, arc", [("0.5", 0.5), ("π/3", math.pi / 3), ("pi/4", math.pi / 4)]
)
def test_a_bare_step_bound_is_an_s3_arc(spelling, arc):
    assert step_angle_arg(spelling) == pytest.approx(arc, abs=1e-15)


def test_a_bare_step_bound_is_said_to_be_an_arc(tmp_path):
    """``0.5`` and ``0.5rad`` differ by a factor two: the run says which the bare number was."""
    _poses(tmp_path)
    rc, _, err = run_main(tmp_path, "solve", "-q", "q.csv", "--max-step", "1.2", "--quiet")
    assert rc == 0
    assert "S³ arc" in err and f"{math.degrees(2.4):.2f}°" in err  # the rotation it allows
    rc, _, err = run_main(tmp_path, "solve", "-q", "q.csv", "--max-step", "137.5deg", "--quiet")
    assert rc == 0 and "S³ arc" not in err


@pytest.mark.parametrize("spelling", ["0.4rad", "22.9183deg"])
def test_a_step_bound_too_small_is_refused_in_the_rotation_given(tmp_path, spelling):
    """The refusal names the bound as the rotation angle the user gave, and the arc as such."""
    r = _poses(tmp_path)
    smallest = min(
        (r[i].inv() * r[j]).magnitude() for i in range(len(r)) for j in range(i + 1, len(r))
    )
    assert smallest > 0.4  # the bound admits no step at all
    o = run_forked(["solve", "-q", "q.csv", "--max-step", spelling], tmp_path, timeout=30)
    assert_contract(o, 2)
    assert "22.92° rotation" in o.err and "S³ arc" in o.err, o.describe()
    assert f"{math.degrees(smallest):.2f}° rotation" in o.err, o.describe()


def test_validate_tells_the_recomputed_total_rotation_first(tmp_path):
    r = _poses(tmp_path)
    rc, _, err = run_main(tmp_path, "solve", "-q", "q.csv", "-o", "r.json", "--quiet")
    assert rc == 0, err
    labels = json.loads((tmp_path / "r.json").read_text())["labels"]
    total = sum((r[a - 1].inv() * r[b - 1]).magnitude() for a, b in itertools.pairwise(labels))
    rc, out, _ = run_main(tmp_path, "validate", "r.json", "-q", "q.csv")
    first = out.splitlines()[0]
    want = f"recomputed total rotation {math.degrees(total):.1f}° ({total:.2f} rad)"
    assert rc == 0 and want in first, first
    assert first.index(want) < first.index(f"{total / 2:.6f} rad")  # the S³ arc after it
    assert "S³ arc" in first
