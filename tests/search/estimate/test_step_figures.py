"""The smallest step an estimate's text names (as an S³ arc and as the rotation it makes) is
printed with at least three significant figures: read back from the text, it is the
``to_dict()`` / JSON value, and the step recomputed here by scipy from the rotations."""

from __future__ import annotations

import json
import math
import re

import numpy as np
import pytest
from cli_harness import run_main
from scipy.spatial.transform import Rotation

from routesearch.search.estimate import estimate_route_count
from routesearch.search.problem import RouteProblem

#: Relative error of a number printed with three significant figures (or more).
THREE_FIGURES = 5e-3
STEP = r"(\S+) rad \(S³ arc; a (\S+)° rotation\)"


def _about_z(degrees) -> tuple[np.ndarray, float]:
    """Rotations about z by ``degrees``, scalar-first, and their smallest rotation between two
    of them (degrees, by scipy)."""
    r = Rotation.from_euler("z", np.asarray(degrees, dtype=float)[:, None], degrees=True)
    between = [(r[i].inv() * r[j]).magnitude() for i in range(len(r)) for j in range(i)]
    return r.as_quat()[:, [3, 0, 1, 2]], math.degrees(min(between))


def _check(text: str, smallest_step: float, turn: float) -> None:
    m = re.search(STEP, text)
    assert m, text
    arc, deg = (float(x) for x in m.groups())
    for printed, value in ((arc, smallest_step), (arc, math.radians(turn) / 2), (deg, turn)):
        assert value > 0 and abs(printed - value) <= THREE_FIGURES * value, text


@pytest.mark.parametrize("turn", [4e-4, 6e-3, 0.07, 0.9, 12.0])  # degrees
def test_the_counted_step_prints_as_its_value(turn):
    q, smallest = _about_z(turn * np.arange(6))  # a line: frontier counts its 2 routes exactly
    r = estimate_route_count(RouteProblem(q), samples=200, seed=0)
    assert r.exact and r.estimate == 2
    _check(r.summary(), r.to_dict()["smallest_step"], smallest)


@pytest.mark.parametrize("turn", [4e-4, 0.07])  # degrees
def test_a_proof_of_no_route_prints_the_step_as_its_value(turn):
    q, smallest = _about_z([0.0, turn, 90.0, 90.0 + turn])  # two pairs, far apart
    r = estimate_route_count(RouteProblem(q), samples=200, seed=0)
    assert r.proved_zero
    _check(r.summary(), r.to_dict()["smallest_step"], smallest)


def test_the_command_s_text_and_json_name_one_step(tmp_path):
    q, smallest = _about_z(0.005 * np.arange(5))
    np.savetxt(tmp_path / "set.csv", q, delimiter=",", fmt="%.17g")
    argv = ["estimate", "-q", "set.csv", "--scalar-first", "--samples", "200", "--seed", "0"]
    rc, out, _ = run_main(tmp_path, *argv, "--json")
    assert rc == 0
    rc, text, _ = run_main(tmp_path, *argv)
    assert rc == 0
    _check(text, json.loads(out)["smallest_step"], smallest)
