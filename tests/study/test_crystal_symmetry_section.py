"""The crystal-symmetry report section against Held-Karp on scipy's rotation angles."""

from __future__ import annotations

import math

import numpy as np
import pytest
from helpers import held_karp
from scipy.spatial.transform import Rotation

from routesearch.core.grids import random_orientations
from routesearch.core.point_groups import point_group
from routesearch.study.report import crystal_symmetry


def _table(q: np.ndarray, group: str | None) -> np.ndarray:
    """Rotation angles (radians) between the rotations, minimised over the group by scipy."""
    r = Rotation.from_quat(q[:, [1, 2, 3, 0]])
    gs = point_group(group or "1").quaternions[:, [1, 2, 3, 0]]
    out = np.full((len(q), len(q)), np.inf)
    for g in Rotation.from_quat(gs):
        for i in range(len(q)):
            out[i] = np.minimum(out[i], (r[i].inv() * (r * g)).magnitude())
    np.fill_diagonal(out, 0.0)
    return out


def test_rows_are_held_karp_optima_of_the_three_distances(monkeypatch):
    monkeypatch.setattr(crystal_symmetry, "CASES", (("cubic", "432", 9, 1), ("hex", "622", 9, 2)))
    rows = crystal_symmetry.symmetry_rows()
    for row, (_, group, n, seed) in zip(rows, crystal_symmetry.CASES, strict=True):
        q = random_orientations(n, seed)
        # the fundamental zone by scipy: each rotation's equivalent of smallest angle
        r = Rotation.from_quat(q[:, [1, 2, 3, 0]])
        gs = Rotation.from_quat(point_group(group).quaternions[:, [1, 2, 3, 0]])
        zone = np.array(
            [min((r[i] * g for g in gs), key=lambda x: x.magnitude()).as_quat() for i in range(n)]
        )[:, [3, 0, 1, 2]]
        want = {
            "plain_deg": held_karp(_table(q, None)),
            "fundamental_zone_deg": held_karp(_table(zone, None)),
            "symmetric_deg": held_karp(_table(q, group)),
        }
        for key, value in want.items():
            assert row[key] == pytest.approx(math.degrees(value), abs=1e-3), key
        assert row["status"] == "OPTIMAL"
        assert row["symmetric_deg"] <= min(row["fundamental_zone_deg"], row["plain_deg"]) + 1e-9
