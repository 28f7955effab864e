"""``routesearch interpolate`` with --mode, limits and signs; the short way by default."""

from __future__ import annotations

import json

import numpy as np
import pytest

from routesearch.cli.main import main
from routesearch.io.routefile import route_from_labels, save_route
from routesearch.motion.limits import quintic_step_times
from routesearch.search.solve import shortest_route

PAPER_ROUTE = [1, 12, 11, 3, 8, 10, 2, 7, 9, 6, 5, 4]


def run_cli(*args) -> int:
    return main([str(a) for a in args])


@pytest.fixture(scope="module")
def paper_route_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("routes") / "paper.json"
    return save_route(route_from_labels(PAPER_ROUTE, "24-cell", "paper"), path)


@pytest.fixture(scope="module")
def solved(tmp_path_factory):
    """One optimal quotient-metric route file per polytope (each solves in under a second)."""
    folder = tmp_path_factory.mktemp("solved")
    return {}, folder


def _solved_route(solved, name):
    cache, folder = solved
    if name not in cache:
        route = shortest_route(name, "quotient", time_limit=30).to_route()
        cache[name] = save_route(route, folder / f"{name}.json")
    return cache[name]


def _load(path):
    with np.load(path) as z:
        return {k: z[k] for k in z.files}


def test_quotient_route_moves_the_short_way_by_default(polytope, solved, tmp_path, capsys):
    path = _solved_route(solved, polytope)
    route = json.loads(path.read_text())
    steps = len(route["labels"]) - 1
    out = tmp_path / "s.npz"
    assert (
        run_cli("interpolate", path, "--duration", steps, "--samples", 40 * steps + 1, "-o", out)
        == 0
    )
    assert capsys.readouterr().err == ""
    z = _load(out)
    nodes = z["nodes"]
    assert np.all(np.einsum("ij,ij->i", nodes[:-1], nodes[1:]) >= 0) and bool(z["shortest"])
    # peak |ω| is what the steps imply: 15/8 × (largest rotation angle) / (1 s per step)
    rot = np.array([s["rotation_angle"] for s in route["steps"]])
    peak = np.linalg.norm(z["omega"], axis=1).max()
    assert peak == pytest.approx(15 / 8 * rot.max(), rel=1e-3)
    assert peak <= 15 / 8 * rot.max() * (1 + 1e-9)


def test_600_cell_peak_speed_is_that_of_its_72_degree_steps(solved, tmp_path):
    path = _solved_route(solved, "600-cell")
    out = tmp_path / "s.npz"
    assert run_cli("interpolate", path, "--duration", 59, "--samples", 5901, "-o", out) == 0
    z = _load(out)
    assert np.linalg.norm(z["omega"], axis=1).max() == pytest.approx(15 / 8 * np.deg2rad(72))
    assert (
        run_cli("interpolate", path, "-T", 59, "-n", 5901, "-o", out, "--force", "--as-given") == 0
    )
    assert np.linalg.norm(_load(out)["omega"], axis=1).max() > 9.0  # 288° steps, as reported


def test_rest_mode_with_limits_takes_the_quintic_minimum(paper_route_file, tmp_path, capsys):
    out = tmp_path / "rest.npz"
    args = ("--law", "quintic", "--omega-max", 1, "--alpha-max", 10, "--samples", 20001, "-o", out)
    assert run_cli("interpolate", paper_route_file, *args) == 0
    z = _load(out)
    want = quintic_step_times(np.full(11, 2 * np.pi / 3), 1.0, 10.0)
    assert z["node_times"][-1] == pytest.approx(want.sum())
    assert np.linalg.norm(z["omega"], axis=1).max() <= 1.0 * (1 + 1e-9)
    assert np.linalg.norm(z["alpha"], axis=1).max() <= 10.0 * (1 + 1e-9)
    assert "rest motion" in capsys.readouterr().out


def test_nonstop_mode_is_faster_and_within_limits(paper_route_file, tmp_path):
    out = tmp_path / "nonstop.npz"
    args = ("--mode", "nonstop", "--omega-max", 1, "--alpha-max", 10, "-n", 20001, "-o", out)
    assert run_cli("interpolate", paper_route_file, *args) == 0
    z = _load(out)
    assert str(z["mode"]) == "nonstop"
    assert 43.19 / z["node_times"][-1] >= 1.5
    assert np.linalg.norm(z["omega"], axis=1).max() <= 1.0 * (1 + 1e-6)
    assert np.linalg.norm(z["alpha"], axis=1).max() <= 10.0 * (1 + 1e-6)
    # body-frame ω = Rᵀ ω
    body = np.einsum("nji,nj->ni", z["R"], z["omega"])
    assert np.abs(body - z["omega_body"]).max() < 1e-12
    csv = tmp_path / "nonstop.csv"
    args = ("--mode", "nonstop", "--duration", 30, "-n", 11, "-o", csv)
    assert run_cli("interpolate", paper_route_file, *args) == 0
    header = csv.read_text().splitlines()[0].split(",")
    assert header[-8:] == [
        "omega_body_x", "omega_body_y", "omega_body_z", "alpha_x", "alpha_y", "alpha_z",
        "node", "at_node",
    ]  # fmt: skip


@pytest.mark.parametrize("flag", ["--omega-max", "--alpha-max"])
@pytest.mark.parametrize("bad", ["0", "-1", "nan", "inf", "fast"])
def test_bad_limits_are_refused_in_one_line(paper_route_file, tmp_path, capsys, flag, bad):
    other = "--alpha-max" if flag == "--omega-max" else "--omega-max"
    args = ("--mode", "nonstop", flag, bad, other, 1, "-n", 5, "-o", tmp_path / "s.npz")
    with pytest.raises(SystemExit) as exc:
        run_cli("interpolate", paper_route_file, *args)
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "must be a positive finite number" in err
    assert not (tmp_path / "s.npz").exists()


@pytest.mark.parametrize(
    ("extra", "match"),
    [
        (("--mode", "nonstop", "--omega-max", 1), "give both --omega-max and --alpha-max"),
        (("--mode", "nonstop"), "give --omega-max W --alpha-max A"),
        (("--mode", "nonstop", "--times", "0,1,2"), "--times applies to --mode rest"),
        (("--omega-max", 1, "--alpha-max", 1, "--duration", 1), "shorter than"),
        (("--mode", "nonstop", "--omega-max", 1, "--alpha-max", 1, "-T", 1), "shorter than"),
    ],
)
def test_bad_motion_requests(paper_route_file, tmp_path, capsys, extra, match):
    assert run_cli("interpolate", paper_route_file, *extra, "-n", 5, "-o", tmp_path / "s.npz") == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and match in err


def test_shortest_and_as_given_exclude_each_other(paper_route_file, tmp_path, capsys):
    with pytest.raises(SystemExit) as exc:
        run_cli("interpolate", paper_route_file, "--shortest", "--as-given", "-T", 1, "-n", 5,
                "-o", tmp_path / "s.npz")  # fmt: skip
    assert exc.value.code == 2
    assert capsys.readouterr().err.count("\n") == 1


# ------------------------------------------------------------------ route files record the signs
def test_route_file_records_the_quaternions_the_motion_uses(tmp_path):
    from routesearch.errors import RouteFileError
    from routesearch.io.routefile import load_route

    quotient = save_route(route_from_labels([1, 2, 9], "24-cell", "quotient"), tmp_path / "q.json")
    d = json.loads(quotient.read_text())
    given, moved = np.array(d["quaternions"]), np.array(d["motion"]["quaternions"])
    assert d["motion"]["signs"] == "aligned"
    assert np.allclose(np.abs(np.einsum("ij,ij->i", given, moved)), 1.0)  # same orientations
    assert np.all(np.einsum("ij,ij->i", moved[:-1], moved[1:]) >= 0)  # each step the short way
    assert np.any(np.einsum("ij,ij->i", given[:-1], given[1:]) < 0)  # which the file's are not
    paper = save_route(route_from_labels([1, 2, 9], "24-cell", "paper"), tmp_path / "p.json")
    dp = json.loads(paper.read_text())
    assert dp["motion"]["signs"] == "as_given" and dp["motion"]["quaternions"] == dp["quaternions"]
    # a file that states other signs than its metric means, or other quaternions, is refused
    for bad in ({"signs": "as_given"}, {"quaternions": d["quaternions"]}):
        tampered = dict(d, motion=dict(d["motion"], **bad))
        path = tmp_path / "bad.json"
        path.write_text(json.dumps(tampered))
        with pytest.raises(RouteFileError, match="motion"):
            load_route(path)
    # older files without the field still load
    old = {k: v for k, v in d.items() if k != "motion"}
    path.write_text(json.dumps(old))
    assert load_route(path).labels == [1, 2, 9]


# ------------------------------------------------------------------ enumerate --rank
def test_enumerate_rank_count_only_json(capsys):
    from routesearch import RouteProblem
    from routesearch.search.ranking import rank_routes

    assert (
        run_cli("enumerate", "-p", "tesseract", "--count-only", "--rank", "turning", "--json") == 0
    )
    d = json.loads(capsys.readouterr().out)
    want = rank_routes(RouteProblem("tesseract"))
    assert d["count"] == d["optimal_routes"] == want.count
    assert d["best_value"] == pytest.approx(want.best_value, abs=1e-12)
    assert d["best_count"] == want.best_count
    assert d["tolerance"] == 1e-9 and d["tolerance_kind"] == "absolute" and "top" not in d
    assert sum(x["count"] for x in d["distribution"]) == d["count"]


def test_enumerate_rank_lists_the_best_first(capsys):
    args = ("enumerate", "-p", "24-cell", "--metric", "paper", "--start", 1)
    assert run_cli(*args, "--rank", "turning", "--top", 3, "--json") == 0
    d = json.loads(capsys.readouterr().out)
    assert d["count"] == 4848 and len(d["top"]) == 3
    assert [t["value"] for t in d["top"]] == sorted(t["value"] for t in d["top"])
    assert d["top"][0]["value"] == d["best_value"] and d["top"][0]["route"][0] == 1
    crit = ("--rank", "time", "--omega-max", 1, "--alpha-max", 10, "--limit", 20, "--top", 2)
    assert run_cli(*args, *crit) == 0
    out = capsys.readouterr().out
    assert "ranked 20 routes by time (s" in out and "\n   2  " in out


@pytest.mark.parametrize(
    ("extra", "match"),
    [
        (("--rank", "time", "--omega-max", 1), "needs omega_max and alpha_max"),
        (("--rank", "peak-acceleration"), "needs a speed"),
        (("--rank", "turning", "-o", "x.jsonl"), "drop --output"),
        (("--metric", "quotient", "--rank", "time", "--omega-max", 1, "--alpha-max", 1), "at most"),
    ],
)
def test_enumerate_rank_bad_requests(capsys, tmp_path, extra, match, monkeypatch):
    monkeypatch.chdir(tmp_path)
    args = ("enumerate", "-p", "24-cell", "--metric", "paper", *extra)
    assert run_cli(*args) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and match in err
    assert not (tmp_path / "x.jsonl").exists()


def test_enumerate_rank_bad_limit_is_refused_by_the_parser(capsys):
    with pytest.raises(SystemExit) as exc:
        run_cli("enumerate", "-p", "16-cell", "--rank", "time", "--omega-max", "nan")
    assert exc.value.code == 2 and "argument --omega-max: must be" in capsys.readouterr().err


def test_enumerate_rank_turning_on_a_set_too_large_to_list(capsys):
    assert (
        run_cli("enumerate", "-p", "600-cell", "--rank", "turning", "--time-limit", 3, "--json")
        == 0
    )
    d = json.loads(capsys.readouterr().out)
    assert d["status"] in ("OPTIMAL", "FEASIBLE", "UNKNOWN")
    assert d["lower_bound"] >= 0 and "CP-SAT" in d["method"]
    if d["labels"]:
        assert sorted(d["labels"]) == list(range(1, 61))
        assert d["length"] == pytest.approx(59 * np.pi / 5)


def test_rest_mode_default_law_is_time_optimal_and_says_so(paper_route_file, tmp_path, capsys):
    out = tmp_path / "rest.npz"
    args = ("--omega-max", 1, "--alpha-max", 10, "--jerk-max", 100, "-n", 2001, "-o", out)
    assert run_cli("interpolate", paper_route_file, *args) == 0
    printed = capsys.readouterr().out
    assert "the scurve law (time-optimal under the limits)" in printed
    assert "lower bound" in printed
    z = _load(out)
    assert str(z["law"]) == "scurve" and z["jerk"].shape == (2001, 3)
    assert z["node_times"][-1] == pytest.approx(25.2383, abs=1e-4)  # ruckig: 25.24 s
    assert float(z["lower_bound_s"]) == pytest.approx(22 * np.pi / 3 + 0.1)


def test_at_nodes_samples_every_node_time(paper_route_file, tmp_path):
    out = tmp_path / "nodes.csv"
    args = ("--mode", "nonstop", "--omega-max", 1, "--alpha-max", 10, "--at-nodes", "-o", out)
    assert run_cli("interpolate", paper_route_file, *args) == 0
    lines = out.read_text().splitlines()
    header = lines[0].split(",")
    rows = np.array([[float(x) for x in ln.split(",")] for ln in lines[1:]])
    assert len(rows) == 12 and header[-2:] == ["node", "at_node"]
    assert rows[:, -1].tolist() == [1.0] * 12 and rows[:, -2].tolist() == list(range(12))
    assert all(ln.endswith(f",{k},1") for k, ln in enumerate(lines[1:]))  # integers
    q = rows[:, 1:5]
    route = json.loads(paper_route_file.read_text())
    want = np.array(route["quaternions"])
    assert np.abs(np.abs(np.einsum("ij,ij->i", q, want)) - 1).max() < 1e-12


def test_tolerance_passes_near_the_nodes_and_is_faster(paper_route_file, tmp_path, capsys):
    base = ("--mode", "nonstop", "--omega-max", 1, "--alpha-max", 10, "--at-nodes")
    assert run_cli("interpolate", paper_route_file, *base, "-o", tmp_path / "a.npz") == 0
    exact = _load(tmp_path / "a.npz")
    assert (
        run_cli(
            "interpolate", paper_route_file, *base, "--tolerance", "5deg", "-o", tmp_path / "b.npz"
        )
        == 0
    )
    fly = _load(tmp_path / "b.npz")
    assert fly["node_times"][-1] < exact["node_times"][-1]
    assert fly["closest_approach_rad"].max() <= np.deg2rad(5)
    assert "every node passed within" in capsys.readouterr().out


@pytest.mark.parametrize(
    ("flag", "value", "name"),
    [
        ("--omega-max", "1e-300", "omega_max"),
        ("--alpha-max", "1e-300", "alpha_max"),
        ("--jerk-max", "1e-300", "jerk_max"),
        ("--alpha-max", "1e300", "alpha-max"),
    ],
)
@pytest.mark.parametrize("mode", ["rest", "nonstop"])
def test_limits_at_the_edge_of_floating_point(paper_route_file, tmp_path, flag, value, name, mode):
    from cli_harness import run_forked

    limits = {"--omega-max": "1", "--alpha-max": "1", "--jerk-max": None}
    limits[flag] = value
    args = ["interpolate", str(paper_route_file), "--mode", mode, "-n", "5"]
    for f, v in limits.items():
        if v is not None:
            args += [f, v]
    res = run_forked(args + ["-o", str(tmp_path / "s.npz")], tmp_path)
    assert res.rc == 2, res.describe()
    assert len(res.err_lines) == 1, res.describe()  # no RuntimeWarning lines
    assert name.replace("_", "-") in res.err or name in res.err
    assert "np.float64" not in res.err and "Warning" not in res.err
    assert not list(tmp_path.iterdir())
