"""What ``interpolate --mode nonstop`` says about its path agrees with the samples it writes.

The non-stop motion is either great arcs joined by corner blends (the angular velocity keeps
its axis along every arc) or the C² spline through the nodes (the axis turns all the time).
The summary line names one of them; the samples show which, by the share of consecutive
samples whose angular velocity has the same direction.
"""

from __future__ import annotations

import numpy as np
import pytest
from helpers import random_walk_route

from routesearch.cli.main import main
from routesearch.io.routefile import save_route
from routesearch.search.route import Route


def share_on_fixed_axes(omega: np.ndarray) -> float:
    """Share of consecutive moving samples whose ω directions agree to 1e-7 rad."""
    speed = np.linalg.norm(omega, axis=1)
    u = omega[speed > 1e-9] / speed[speed > 1e-9, None]
    turn = np.arccos(np.clip(np.einsum("ij,ij->i", u[:-1], u[1:]), -1.0, 1.0))
    return float(np.mean(turn < 1e-7))


@pytest.mark.parametrize("alpha", [2, 200])
def test_the_summary_names_the_path_the_samples_follow(tmp_path, capsys, alpha):
    q = random_walk_route(0, 8, 0.2)
    path = save_route(Route(list(range(1, 9)), q, metric="quotient"), tmp_path / "r.json")
    out = tmp_path / "s.npz"
    argv = ["interpolate", path, "--mode", "nonstop", "--omega-max", "1", "--alpha-max", alpha]
    assert main([str(a) for a in [*argv, "--samples", "4001", "-o", out]]) == 0
    text = capsys.readouterr().out
    with np.load(out) as z:
        share = share_on_fixed_axes(z["omega"])
    arcs = "great arcs and corner blends" in text
    spline = "spline" in text
    assert arcs != spline  # one path named
    # great arcs: the axis is fixed on most samples; the spline: almost nowhere
    assert (share > 0.5) == arcs and (share < 0.05) == spline
