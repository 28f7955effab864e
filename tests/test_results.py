"""The result protocol: summary() is what the CLI prints, to_dict() is JSON, to_frame() a table."""

from __future__ import annotations

import json

import numpy as np
import pytest

from routesearch.cli.main import main
from routesearch.core.rotations import step_rotations
from routesearch.results import jsonable
from routesearch.search.counting import count_optimal_routes
from routesearch.search.listing import route_orbits


def test_jsonable_survives_a_json_round_trip():
    obj = {"a": np.arange(3), "b": np.float32(0.5), "c": (np.int64(1), 2), 4: np.bool_(True)}
    assert json.loads(json.dumps(jsonable(obj))) == {
        "a": [0, 1, 2],
        "b": 0.5,
        "c": [1, 2],
        "4": True,
    }


def test_count_summary_is_what_enumerate_prints(capsys):
    assert main(["enumerate", "-p", "tesseract", "-m", "paper", "--count-only"]) == 0
    printed = capsys.readouterr().out
    r = count_optimal_routes("tesseract", "paper")
    # the same text up to the measured time
    strip = [line.split(", exact (")[0] for line in printed.splitlines()]
    assert strip == [line.split(", exact (")[0] for line in r.summary().splitlines()]
    frame = r.to_frame()
    assert frame.loc[0, "count"] == r.count == 144


def test_count_json_is_to_dict(capsys):
    assert main(["enumerate", "-p", "16-cell", "--count-only", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    ref = count_optimal_routes("16-cell").to_dict()
    assert {k: v for k, v in d.items() if k != "seconds"} == {
        k: v for k, v in ref.items() if k != "seconds"
    }


def test_orbits_tabulate_their_sizes():
    o = route_orbits("16-cell")
    frame = o.to_frame()
    assert (frame["size"] * frame["orbits"]).sum() == o.total == o.count == 24


def test_step_rotations_tabulate_per_step():
    q = np.array([[1.0, 0, 0, 0], [0.5, 0.5, 0.5, 0.5], [0, 1.0, 0, 0]])
    r = step_rotations(q, [1, 2, 3])
    frame = r.to_frame()
    assert list(frame["step"]) == [1, 2]
    assert frame["rotation_angle"].iloc[0] == pytest.approx(2 * np.pi / 3)
    assert "120.0000°" in r.summary().splitlines()[0]


def test_solve_summary_many_step_lengths_compact():
    """A set without repeated distances prints shortest/median/longest, not one group per step;
    the figures match the route's steps recomputed from the distance matrix."""
    import re

    from routesearch.core.grids import random_orientations
    from routesearch.core.metrics import angle_matrix
    from routesearch.search.solve import shortest_route

    q = random_orientations(40, seed=3)
    r = shortest_route(q, time_limit=30)
    a = angle_matrix(q, "quotient")
    idx = np.array(r.labels) - 1
    steps = a[idx[:-1], idx[1:]]
    lines = r.summary(name="random:40:3").splitlines()
    # the body's rotation leads: the sum of the steps' rotation angles, in degrees
    assert (
        lines[2]
        == f"total rotation: {np.degrees(2 * steps.sum()):.1f}° ({2 * steps.sum():.2f} rad)"
    )
    line = lines[3]
    assert line.startswith("steps (39): 39 distinct lengths")
    got = [float(x) for x in re.findall(r"(\d+\.\d+) rad", line)]
    assert got == pytest.approx([steps.min(), np.median(steps), steps.max()], abs=1e-6)
    turns = [float(x) for x in re.findall(r"\((\d+\.\d+)° rotation\)", line)]
    assert turns == pytest.approx(np.degrees(2 * np.array(got)), abs=0.01)
