"""The solver baselines of the benchmarks agree with an independent Held-Karp optimum."""

import pytest
from helpers import held_karp

from bench.solver_baselines import solve_complete_cpsat, solve_routing_heuristic
from routesearch import orientation_set
from routesearch.core.metrics import angle_matrix


def test_baselines_agree_with_held_karp():
    s = orientation_set("24-cell")
    a = angle_matrix(s.quaternions, "paper")
    opt = held_karp(a)
    cp = solve_complete_cpsat(s, "paper", 10)
    assert cp.proved and cp.length == pytest.approx(opt, abs=1e-9)
    assert sorted(cp.labels) == list(range(1, 13))
    rt = solve_routing_heuristic(s, "paper", 0.5, start=1)
    assert not rt.proved and rt.status == "FEASIBLE" and rt.labels[0] == 1
    assert sorted(rt.labels) == list(range(1, 13)) and rt.length >= opt - 1e-9
