"""The text that ``solve`` and ``validate`` print for routes of small steps shows every angle
with at least three significant figures: a non-zero rotation, step, length or bound never
prints as 0. The figures are read back from the text and compared with the JSON's numbers
and with the steps recomputed here from the quaternions."""

from __future__ import annotations

import json
import math
import re

import numpy as np
import pytest
from cli_harness import run_main

#: Relative error of a number printed with three significant figures (or more).
THREE_FIGURES = 5e-3


def _line_of_rotations(tmp_path, arcs) -> tuple[str, np.ndarray]:
    """Orientations along one axis whose consecutive S³ arcs are ``arcs`` (so the shortest
    open route takes them in order), written as a scalar-first CSV; and those arcs."""
    theta = 2.0 * np.concatenate([[0.0], np.cumsum(arcs)])
    q = np.stack([np.cos(theta / 2), 0 * theta, 0 * theta, np.sin(theta / 2)], axis=1)
    path = tmp_path / "set.csv"
    np.savetxt(path, q, delimiter=",", fmt="%.17g")
    return str(path), np.abs(np.diff(theta)) / 2


def _close(printed: str, value: float) -> bool:
    return value > 0 and abs(float(printed) - value) <= THREE_FIGURES * value


def _numbers(pattern: str, text: str) -> tuple[str, ...]:
    m = re.search(pattern, text)
    assert m, f"{pattern!r} not in:\n{text}"
    return m.groups()


@pytest.mark.parametrize("scale", [2e-6, 3e-5, 4e-4, 7e-3])
@pytest.mark.parametrize("count", [3, 16])  # by level (a few lengths), compact (many)
def test_small_angles_print_with_three_significant_figures(tmp_path, scale, count):
    arcs_given = scale * (1.0 + 0.37 * np.arange(count))
    qf, arcs = _line_of_rotations(tmp_path, arcs_given)
    argv = ["solve", "-q", qf, "--scalar-first", "--time-limit", "20"]
    rc, out, _ = run_main(tmp_path, *argv, "--json")
    assert rc == 0
    d = json.loads(out)
    assert d["status"] == "OPTIMAL"
    rc, text, _ = run_main(tmp_path, *argv, "-o", "route.json")
    assert rc == 0
    total = math.fsum(2 * arcs)  # every step a rotation of twice its arc (all below π/2)
    assert abs(d["total_rotation"] - total) <= 1e-9 * total
    deg, rad = _numbers(r"total rotation: (\S+)° \((\S+) rad\)", text)
    assert _close(deg, math.degrees(total)) and _close(rad, total), text
    (length,) = _numbers(r"length \(S³ arc, half the rotation\): (\S+) rad", text)
    (bound,) = _numbers(r"lower bound: (\S+) rad", text)
    assert _close(length, math.fsum(arcs)) and _close(bound, d["lower_bound"]), text
    (steps,) = _numbers(r"steps \(\d+\): (.*)", text)
    if count == 3:  # by level: each distinct step with its arc and rotation
        shown = re.findall(r"1 × (\S+) \(level \d+, (\S+)° rotation\)", steps)
        assert len(shown) == count, steps
        for (arc, turn), a in zip(shown, np.sort(arcs), strict=True):
            assert _close(arc, a) and _close(turn, math.degrees(2 * a)), steps
    else:  # compact: shortest / median / longest
        for label, a in (("shortest", arcs.min()), ("median", np.median(arcs))):
            arc, turn = _numbers(rf"{label} (\S+) rad \((\S+)° rotation\)", steps)
            assert _close(arc, a) and _close(turn, math.degrees(2 * a)), steps
    rc, checked, _ = run_main(tmp_path, "validate", "route.json")
    assert rc == 0
    deg, rad, length = _numbers(
        r"recomputed total rotation (\S+)° \((\S+) rad\), length \(S³ arc\) (\S+) rad", checked
    )
    assert _close(deg, math.degrees(total)) and _close(rad, total), checked
    assert _close(length, math.fsum(arcs)), checked
