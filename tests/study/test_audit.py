"""The audit of the paper's route claims, each checked against an independent computation."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from helpers import smallest_step_paths
from scipy.spatial.transform import Rotation

from routesearch import orientation_set
from routesearch.cli.main import main
from routesearch.core.angles import parse_angle_symbol
from routesearch.core.rotations import step_rotations
from routesearch.study.audit import VERDICTS, audit_claims
from routesearch.study.paper import paper_claims, printed_table1
from routesearch.study.readings import twelve_readings

ROUTE = [1, 12, 11, 3, 8, 10, 2, 7, 9, 6, 5, 4]


#: The module shares one costly fixture: its tests run on one process (pytest-xdist).
pytestmark = pytest.mark.xdist_group("audit")


@pytest.fixture(scope="module")
def claims():
    return {c.id: c for c in audit_claims()}


def test_every_claim_has_a_verdict(claims):
    assert {c.verdict for c in claims.values()} <= set(VERDICTS)
    assert {
        "vertex_counts",
        "routes_total",
        "shortest_count",
        "route_steps",
        "route_optimal",
        "rotation_angle",
        "rotation_axes",
        "orientations_120cell",
    } <= set(claims)
    for c in claims.values():
        assert c.explanation and c.quote


def test_routes_total_is_eleven_factorial(claims):
    assert paper_claims()["routes_total"]["value"] == math.factorial(11)
    assert claims["routes_total"].verdict == "holds"


def test_twelve_shortest_against_the_printed_table(claims):
    # Table 1 exactly as printed, read symbol by symbol; routes from λ(1) with every step π/3.
    w = np.array([[parse_angle_symbol(c) for c in row] for row in printed_table1()])
    assert np.isclose(w[~np.eye(12, dtype=bool)].min(), math.pi / 3)
    truth = smallest_step_paths(w, start=0)
    c = claims["shortest_count"]
    assert c.computed == truth != 12
    assert c.verdict == "does not hold"
    assert c.numbers["printed_table1_from_1"] == truth


def test_no_reading_gives_twelve():
    rows = twelve_readings()
    assert len(rows) == 100
    assert not any(12 in (r["directed"], r["undirected"], r["orbits"]) for r in rows)
    # spot-check the quotient reading from λ(1) against the independent recursion
    q = orientation_set("24-cell").quaternions
    w = np.arccos(np.clip(np.abs(q @ q.T), -1, 1))
    (row,) = [
        r
        for r in rows
        if (r["metric"], r["variant"]) == ("quotient", "start λ(1)")
        and "corrected" in r["vertices"]
    ]
    assert row["directed"] == smallest_step_paths(w, start=0)


def test_route_steps_and_optimality(claims):
    q = orientation_set("24-cell").quaternions
    dots = [float(q[a - 1] @ q[b - 1]) for a, b in zip(ROUTE[:-1], ROUTE[1:], strict=True)]
    assert np.allclose(dots, 0.5)  # every step arccos(1/2) = π/3 on the representatives
    assert sorted(ROUTE) == list(range(1, 13))
    assert claims["route_steps"].verdict == "holds"
    assert claims["route_optimal"].verdict == "holds"  # 11 smallest steps: nothing is shorter


@pytest.mark.parametrize("frame", ["body", "space"])
def test_step_rotations_against_scipy(frame):
    q = orientation_set("24-cell").quaternions
    r = step_rotations(q, ROUTE, frame=frame)
    rot = Rotation.from_quat(q[np.array(ROUTE) - 1], scalar_first=True)
    for k in range(len(ROUTE) - 1):
        a, b = rot[k], rot[k + 1]
        rel = a.inv() * b if frame == "body" else b * a.inv()
        vec = rel.as_rotvec()
        assert r.angle[k] == pytest.approx(np.linalg.norm(vec), abs=1e-9)
        assert np.allclose(r.axis[k], vec / np.linalg.norm(vec), atol=1e-9)
    assert np.allclose(r.angle, 2 * math.pi / 3)
    assert np.allclose(np.abs(r.axis), 1 / math.sqrt(3))


def test_rotation_verdicts(claims):
    assert claims["rotation_angle"].verdict == "does not hold"  # 2π/3, not π/3
    assert claims["rotation_axes"].verdict == "holds"


def test_counts_of_vertices_and_orientations(claims):
    assert claims["vertex_counts"].verdict == "misprint"  # right numbers, one wrong name
    assert claims["orientations_120cell"].computed == 300 == len(orientation_set("120-cell"))
    assert claims["orientations_24cell"].verdict == "holds"


def test_cli_audit(capsys):
    assert main(["audit", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert {c["verdict"] for c in d["claims"]} <= set(VERDICTS)
    assert main(["audit"]) == 0
    out = capsys.readouterr().out
    assert "[DOES NOT HOLD] shortest_count" in out
