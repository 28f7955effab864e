"""``interpolate --samples``: what is refused says what is accepted, in one line, exit 2."""

from __future__ import annotations

import numpy as np
import pytest
from cli_harness import assert_contract, run_forked, snapshot
from scipy.spatial.transform import Rotation

from routesearch.io.routefile import save_route
from routesearch.search.route import Route


@pytest.fixture(scope="module")
def route_dir(tmp_path_factory):
    folder = tmp_path_factory.mktemp("samples")
    q = Rotation.random(3, random_state=2).as_quat(scalar_first=True)
    save_route(Route([1, 2, 3], q, metric="quotient"), folder / "r.json")
    return folder


@pytest.mark.parametrize("value", ["1", "0", "-3", "2.5", "abc", "", "nan", "inf", "1e0"])
def test_a_bad_sample_count_names_the_option_and_what_it_accepts(route_dir, value):
    before = snapshot(route_dir)
    argv = ["interpolate", "r.json", "--omega-max", "1", "--alpha-max", "2"]
    o = run_forked([*argv, f"--samples={value}", "-o", "s.npz"], route_dir)
    assert_contract(o, 2)
    assert "--samples" in o.err and "integer >= 2" in o.err, o.err
    assert snapshot(route_dir) == before


@pytest.mark.parametrize("value, count", [("2", 2), ("1e3", 1000), ("2.0", 2)])
def test_integral_sample_counts_are_taken_as_written(route_dir, tmp_path, value, count):
    argv = ["interpolate", route_dir / "r.json", "--omega-max", "1", "--alpha-max", "2"]
    o = run_forked([str(a) for a in [*argv, f"--samples={value}", "-o", "s.npz"]], tmp_path)
    assert_contract(o, 0, lines=0)
    with np.load(tmp_path / "s.npz") as z:
        t, end = z["t"], float(z["node_times"][-1])
    assert len(t) == count and t[0] == 0.0 and t[-1] == end  # both ends, equally spaced
    assert np.allclose(np.diff(t), end / (count - 1), rtol=1e-9)
