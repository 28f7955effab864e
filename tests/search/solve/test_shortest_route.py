"""Tests of routesearch.search.solve against independent methods: Held-Karp DP and brute force."""

import itertools
import json

import numpy as np
import pytest
from helpers import held_karp, random_quaternions, shortest_length_brute_force
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import routesearch.search.solve.cpsat as cpsat_mod
import routesearch.search.solve.levels as solve_mod
from routesearch import InfeasibleRouteError, InvalidInputError, orientation_set
from routesearch.cli.main import main
from routesearch.core.metrics import LENGTH_TOL, angle_matrix
from routesearch.core.polytopes import polytope_vertices
from routesearch.io.route_validation import validate_route
from routesearch.io.routefile import load_route, route_from_labels, save_route
from routesearch.search.solve import shortest_route
from routesearch.search.solve.bounds import degree_bound, degree_edge_bounds

SMALL = ("16-cell", "tesseract", "24-cell")
PAPER_ROUTE = [1, 12, 11, 3, 8, 10, 2, 7, 9, 6, 5, 4]
VARIANTS = [
    {},
    {"start": 1},
    {"start": 1, "end": 2},
    {"start": 2, "end": 1},
    {"end": 1},
    {"closed": True},
    {"closed": True, "start": 3},
]


# ------------------------------------------------------------------ independent references


def reference_kwargs(kw):
    return {
        "start": None if kw.get("start") is None or kw.get("closed") else kw["start"] - 1,
        "end": None if kw.get("end") is None else kw["end"] - 1,
        "closed": kw.get("closed", False),
    }


def check_route(r, q, metric, kw):
    """Invariants of a SolveResult, recomputed from the input quaternions."""
    n = len(q)
    assert sorted(r.labels) == list(range(1, n + 1))
    if kw.get("start") is not None:
        assert r.labels[0] == kw["start"]
    if kw.get("end") is not None:
        assert r.labels[-1] == kw["end"]
    idx = np.array(r.labels) - 1
    np.testing.assert_allclose(r.quaternions, q[idx])
    a = angle_matrix(q, metric)
    nxt = np.roll(idx, -1) if r.closed else idx[1:]
    cur = idx if r.closed else idx[:-1]
    np.testing.assert_allclose(r.step_angles, a[cur, nxt], atol=1e-12)
    assert r.length == pytest.approx(float(a[cur, nxt].sum()), abs=1e-12)
    assert r.lower_bound <= r.length + 1e-9
    assert r.gap >= 0


# ---------------------------------------------------------------- optimality vs Held-Karp
@pytest.mark.parametrize("metric", ["quotient", "paper"])
@pytest.mark.parametrize("name", SMALL)
def test_small_polytopes_match_held_karp(name, metric):
    s = orientation_set(name)
    a = angle_matrix(s.quaternions, metric)
    for kw in VARIANTS:
        r = shortest_route(s, metric, **kw)
        assert r.status == "OPTIMAL", (kw, r.proof)
        check_route(r, s.quaternions, metric, kw)
        assert r.length == pytest.approx(held_karp(a, **reference_kwargs(kw)), abs=1e-9), kw


def test_held_karp_agrees_with_brute_force():
    a = angle_matrix(random_quaternions(6, 3), "paper")
    for kw in VARIANTS:
        ref = reference_kwargs(kw)
        assert held_karp(a, **ref) == pytest.approx(
            shortest_length_brute_force(a, **ref), abs=1e-12
        )


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    n=st.integers(3, 7),
    seed=st.integers(0, 10**6),
    metric=st.sampled_from(["quotient", "paper"]),
    variant=st.sampled_from(VARIANTS),
)
def test_random_sets_match_brute_force(n, seed, metric, variant):
    q = random_quaternions(n, seed)
    kw = {k: v for k, v in variant.items() if not isinstance(v, int) or v <= n}
    r = shortest_route(q, metric, time_limit=20, **kw)
    assert r.status == "OPTIMAL", r.proof
    check_route(r, q, metric, kw)
    ref = shortest_length_brute_force(angle_matrix(q, metric), **reference_kwargs(kw))
    assert r.length == pytest.approx(ref, abs=1e-9)


@pytest.mark.parametrize("scale", [2, 7])
def test_coarse_integer_costs_still_exact(monkeypatch, scale):
    """With absurdly coarse integer costs rounding reorders routes; the exact check in real
    arithmetic (level counts / window enumeration) must still return the true optimum."""
    monkeypatch.setattr(solve_mod, "SCALE", scale)
    proofs = []
    for seed in range(12):
        n = 4 + seed % 4
        q = random_quaternions(n, 100 + seed)
        metric = ("quotient", "paper")[seed % 2]
        kw = VARIANTS[seed % len(VARIANTS)]
        r = shortest_route(q, metric, time_limit=20, method="levels", **kw)
        ref = shortest_length_brute_force(angle_matrix(q, metric), **reference_kwargs(kw))
        assert r.status == "OPTIMAL", r.proof
        assert r.length == pytest.approx(ref, abs=1e-9)
        proofs.append(r.proof)
    assert any("enumerated" in p or "combinations of level counts" in p for p in proofs)


def test_widening_after_infeasible_level_is_exact():
    # Seed chosen so that a low distance level is proved INFEASIBLE by CP-SAT before widening.
    found = False
    for seed in range(40):
        q = random_quaternions(7, seed)
        r = shortest_route(q, "paper", closed=True, start=2, method="levels")
        if any("INFEASIBLE" in line for line in r.log):
            found = True
            ref = shortest_length_brute_force(angle_matrix(q, "paper"), closed=True)
            assert r.status == "OPTIMAL" and r.length == pytest.approx(ref, abs=1e-9)
            assert r.levels_used > 1
            break
    assert found


# --------------------------------------------------------------------- the five polytopes
@pytest.mark.parametrize("name", ["600-cell", "120-cell"])
def test_large_polytopes_certificate(name):
    s = orientation_set(name)
    r = shortest_route(s, "quotient", start=1)
    assert r.status == "OPTIMAL" and r.proof.startswith("certificate")
    assert r.solve_time_s < 10
    # independent minimum distance between orientations, straight from the vertices
    v = polytope_vertices(name)
    d = np.abs(v @ v.T)
    v0 = float(np.arccos(d[d < 1 - 1e-9].max()))
    np.testing.assert_allclose(r.step_angles, v0, atol=1e-9)
    assert sorted(r.labels) == list(range(1, len(s) + 1)) and r.labels[0] == 1
    assert r.lower_bound == pytest.approx((len(s) - 1) * v0)


def test_paper_route_is_optimal_under_paper_metric():
    r = route_from_labels(PAPER_ROUTE, "24-cell", "paper")
    v = validate_route(r)
    assert v.ok, v.problems
    np.testing.assert_allclose(r.step_angles, np.pi / 3, atol=1e-12)
    a = angle_matrix(orientation_set("24-cell").quaternions, "paper")
    opt = held_karp(a, start=0)
    assert v.length == pytest.approx(opt, abs=1e-12)
    best = shortest_route("24-cell", "paper", start=1)
    assert best.status == "OPTIMAL" and best.length == pytest.approx(opt, abs=1e-12)


def test_deterministic():
    a = shortest_route("600-cell", "paper", start=5)
    b = shortest_route("600-cell", "paper", start=5)
    assert a.labels == b.labels


def test_time_limit_gives_feasible_with_gap():
    # The level method (the exact solver proves this set within the limit: test_exact_solver)
    q = random_quaternions(60, 11)
    r = shortest_route(q, "quotient", time_limit=0.5, method="levels")
    assert r.status == "FEASIBLE" and "not proved optimal" in r.proof
    assert r.gap > 0 and r.lower_bound < r.length
    assert r.solve_time_s < 5
    check_route(r, q, "quotient", {})


def test_tiny_sets():
    with pytest.raises(InvalidInputError, match="at least 2 orientations"):
        shortest_route([[1, 0, 0, 0]])  # no step: no route (search.problem's rules)
    r = shortest_route([[1, 0, 0, 0], [0, 1, 0, 0]], start=2)
    assert r.labels == [2, 1] and r.length == pytest.approx(np.pi / 2)
    # a closed "tour" through 2 orientations would join the same pair twice: refused, as by
    # the enumeration and the estimator (one shared rule, routesearch.search.problem)
    with pytest.raises(InvalidInputError, match="closed tour needs at least 3 orientations"):
        shortest_route([[1, 0, 0, 0], [0, 1, 0, 0]], closed=True)


# -------------------------------------------------------------------------------- errors
@pytest.mark.parametrize(
    "kwargs, exc, match",
    [
        ({"start": 13}, InvalidInputError, r"out of range; 24-cell has labels 1\.\.12"),
        ({"start": 0}, InvalidInputError, "out of range"),
        ({"end": "x"}, InvalidInputError, "not an integer"),
        ({"start": 4, "end": 4}, InvalidInputError, r"start equals end \(label 4\)"),
        ({"closed": True, "end": 2}, InvalidInputError, "closed tour returns to its start"),
        ({"metric": "euclid"}, InvalidInputError, "unknown metric 'euclid'"),
        ({"time_limit": 0}, InvalidInputError, "time_limit: must be a positive"),
        ({"workers": 0}, InvalidInputError, "workers: must be a positive integer"),
        ({"max_step": 0.5}, InfeasibleRouteError, "below the shortest distance"),
    ],
)
def test_bad_input_errors(kwargs, exc, match):
    with pytest.raises(exc, match=match):
        shortest_route("24-cell", **kwargs)


def test_bad_quaternions_and_unknown_polytope():
    with pytest.raises(InvalidInputError, match=r"shape \(n, 4\)"):
        shortest_route([[1, 0, 0]])
    with pytest.raises(InvalidInputError, match="same orientation"):
        shortest_route([[1, 0, 0, 0], [-1, 0, 0, 0], [0, 1, 0, 0]])
    with pytest.raises(InvalidInputError, match="unknown polytope 'dodecahedron'"):
        shortest_route("dodecahedron")


def test_infeasible_max_step_proved_by_cpsat():
    # A star: the centre is near three leaves that are far apart; no route with short steps.
    c = np.array([1.0, 0, 0, 0])
    leaves = [np.array([np.cos(0.2), *(np.sin(0.2) * e)]) for e in np.eye(3)]
    q = np.array([c, *leaves])
    with pytest.raises(InfeasibleRouteError, match="no route through all 4 orientations"):
        shortest_route(q, max_step=0.25)
    # with longer steps allowed the same set has a route
    assert shortest_route(q, max_step=1.0).status == "OPTIMAL"


# ----------------------------------------------------------------------------------- CLI
def test_cli_solve_json_and_validate(tmp_path, capsys):
    out = tmp_path / "route.json"
    argv = ["solve", "-p", "24-cell", "--metric", "paper", "--start", "1", "--json"]
    assert main([*argv, "-o", str(out)]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["schema"] == "routesearch.route/1" and d["status"] == "OPTIMAL"
    assert d["labels"][0] == 1 and d["proof"].startswith("certificate")
    assert {s["symbol"] for s in d["steps"]} == {"π/3"}
    assert load_route(out).labels == d["labels"]
    # refuses to overwrite without --force, one line, exit 2
    assert main([*argv, "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and "--force" in err
    assert main([*argv, "-o", str(out), "--force"]) == 0
    capsys.readouterr()
    assert main(["validate", str(out)]) == 0
    assert "valid 24-cell route" in capsys.readouterr().out


def test_cli_solve_summary(capsys):
    assert main(["solve", "-p", "tesseract", "--closed"]) == 0
    out = capsys.readouterr().out
    for word in ("route (8 orientations)", "8 × π/3", "status: OPTIMAL", "proof: certificate"):
        assert word in out


def test_cli_validate_invalid_and_unreadable(tmp_path, capsys):
    r = shortest_route("tesseract").to_route()
    r.labels, r.quaternions = r.labels[:-1], r.quaternions[:-1]  # skips an orientation
    bad = save_route(r, tmp_path / "short.json")
    assert main(["validate", str(bad)]) == 1
    assert "skips 1 orientation" in capsys.readouterr().out
    junk = tmp_path / "junk.json"
    junk.write_text("{not json")
    assert main(["validate", str(junk)]) == 2
    assert "not valid JSON" in capsys.readouterr().err


@pytest.mark.parametrize(
    "argv, match",
    [
        (["--start", "13"], "out of range"),
        (["--start", "2", "--end", "2"], "start equals end (label 2)"),
        (["--closed", "--end", "2"], "closed tour"),
        (["--polytope", "cube"], "unknown polytope"),
        (["--max-step", "abc"], "expected a positive step bound"),
        (["--time-limit", "-1"], "--time-limit: must be a positive"),
    ],
)
def test_cli_errors_one_line_exit_2(argv, match, capsys):
    with pytest.raises(SystemExit) as e:
        code = main(["solve", *argv])
        raise SystemExit(code)
    assert e.value.code == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and match in err and "Traceback" not in err


def test_route_file_round_trip(tmp_path):
    r = shortest_route("600-cell", "paper", closed=True, start=7)
    p = save_route(r.to_route(), tmp_path / "r.json")
    back = load_route(p)
    assert back.labels == r.labels and back.closed and back.status == "OPTIMAL"
    v = validate_route(back)
    assert v.ok and v.length == pytest.approx(r.length, abs=1e-12)


def test_fine_rescale_fallback_is_exact(monkeypatch):
    """No window enumeration allowed: the finer re-solve must still give the true optimum."""
    monkeypatch.setattr(solve_mod, "SCALE", 7)
    monkeypatch.setattr(cpsat_mod, "MAX_WINDOW_ROUTES", 0)
    seen = False
    for seed in range(6):
        q = random_quaternions(6, 200 + seed)
        r = shortest_route(q, "paper", time_limit=20, method="levels")
        assert r.status == "OPTIMAL", r.proof
        assert r.length == pytest.approx(
            shortest_length_brute_force(angle_matrix(q, "paper")), abs=1e-9
        )
        assert r.length - r.lower_bound <= solve_mod.LENGTH_TOL
        seen |= "re-solved" in r.proof
    assert seen


@settings(max_examples=60, deadline=None)
@given(
    n=st.integers(3, 6),
    seed=st.integers(0, 10**6),
    closed=st.booleans(),
    start=st.sampled_from([None, 0, 2]),
    end=st.sampled_from([None, 1]),
)
def test_degree_bounds_are_lower_bounds(n, seed, closed, start, end):
    """Per-step bounds never exceed the shortest route through that step (brute force)."""
    if closed:
        end = None
    if start is not None and start == end:
        end = None
    a = angle_matrix(random_quaternions(n, seed), "paper")
    per_step = degree_edge_bounds(a, start, end, closed)
    best = np.full((n, n), np.inf)
    shortest = np.inf
    for p in itertools.permutations(range(n)):
        if (start is not None and not closed and p[0] != start) or (
            end is not None and p[-1] != end
        ):
            continue
        arcs = list(zip(p, p[1:] + ((p[0],) if closed else ()), strict=False))
        length = sum(a[x, y] for x, y in arcs)
        shortest = min(shortest, length)
        for x, y in arcs:
            best[x, y] = best[y, x] = min(best[x, y], length)
    off = ~np.eye(n, dtype=bool)
    assert np.all(per_step[off] <= best[off] + 1e-12)
    assert degree_bound(a, start, end, closed) <= shortest + 1e-12


@pytest.mark.parametrize("metric", ["quotient", "paper"])
def test_tesseract_every_start_end_pair(metric):
    """The level-0 graph of the tesseract is bipartite: same-side ends need a longer step,
    proved by CP-SAT INFEASIBLE on level 0; every pair agrees with Held-Karp."""
    s = orientation_set("tesseract")
    a = angle_matrix(s.quaternions, metric)
    proofs = set()
    for i, j in itertools.permutations(range(1, 9), 2):
        r = shortest_route(s, metric, start=i, end=j)
        assert r.status == "OPTIMAL"
        assert r.length == pytest.approx(held_karp(a, start=i - 1, end=j - 1), abs=1e-9)
        proofs.add(r.proof.split(" ")[0])
    assert proofs == {"certificate:", "CP-SAT"}


def test_cli_solve_own_quaternions(tmp_path, capsys):
    q = random_quaternions(6, 5)
    f = tmp_path / "24-cell.csv"  # named like a polytope, but not one
    f.write_text("w,x,y,z\n" + "\n".join(",".join(f"{c:.17g}" for c in row) for row in q))
    assert main(["solve", "--quaternions", str(f), "--closed", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["polytope"] is None and d["status"] == "OPTIMAL" and d["closed"]
    a = angle_matrix(q, "quotient")
    assert d["length"] == pytest.approx(shortest_length_brute_force(a, closed=True), abs=1e-9)


def test_max_step_infeasible_on_polytope_and_cli(capsys):
    # level 0 of the tesseract is bipartite and 1, 4 lie on the same side
    with pytest.raises(InfeasibleRouteError, match="CP-SAT proved it infeasible"):
        shortest_route("tesseract", start=1, end=4, max_step=np.pi / 3)
    argv = ["solve", "-p", "tesseract", "--start", "1", "--end", "4", "--max-step", "π/3"]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and "no route through all 8" in err


def test_cli_entry_point_error_is_one_line(tmp_path):
    import subprocess
    import sys

    r = subprocess.run(
        [sys.executable, "-m", "routesearch.cli", "solve", "-p", "24-cell", "--start", "0"],
        capture_output=True,
        text=True,
        cwd=tmp_path,
    )
    assert r.returncode == 2 and r.stdout == ""
    assert r.stderr.count("\n") == 1 and "label '0' out of range" in r.stderr


# ------------------------------------------------------------------ near-equal distances
def perturbed(name, idx, eps, seed):
    """Rows ``idx`` of a polytope's orientations moved by Gaussian noise of size ``eps``."""
    rng = np.random.default_rng(seed)
    p = orientation_set(name).quaternions[np.asarray(idx)]
    q = p + eps * rng.normal(size=p.shape)
    return q / np.linalg.norm(q, axis=1)[:, None]


def assert_sound(r, ref, kw):
    """An answer never beats the true optimum, its bound never exceeds it, and OPTIMAL means
    within LENGTH_TOL of it."""
    assert r.length >= ref - 1e-12, kw
    assert r.lower_bound <= ref + 1e-12, (kw, r.proof)
    if r.optimal:
        assert r.length <= ref + LENGTH_TOL, (kw, r.length - ref, r.proof)
        assert not r.proof.startswith("not proved")
    else:
        assert r.proof.startswith("not proved optimal (")
    # one statement of which proof holds, never "exact" next to "no exact argument held"
    assert not ("exact in real lengths" in r.proof and "no exact argument" in r.proof), r.proof


@pytest.mark.parametrize("metric", ["quotient", "paper"])
def test_perturbed_24_cell_is_not_wrongly_certified(metric):
    """Noise of 3e-9 splits the π/3 distances into near-equal levels; the
    old solver called a route OPTIMAL by the minimum-distance certificate although another was
    shorter. Checked against Held-Karp on the real distances."""
    q = perturbed("24-cell", range(12), 3e-9, 1)
    a = angle_matrix(q, metric)
    for kw in ({}, {"start": 1}, {"closed": True}):
        r = shortest_route(q, metric, time_limit=10, **kw)
        check_route(r, q, metric, kw)
        assert_sound(r, held_karp(a, **reference_kwargs(kw)), kw)


def test_certificate_needs_the_true_minimum():
    """Four orientations whose distances are π/3 up to ±4e-10: the level minimum (not a mean)
    bounds every route, and the certificate holds only within LENGTH_TOL of k·min."""
    q = perturbed("24-cell", [0, 1, 2, 4], 4e-10, 3)
    a = angle_matrix(q, "quotient")
    r = shortest_route(q)
    assert_sound(r, shortest_length_brute_force(a), {})
    assert r.optimal
    off = ~np.eye(4, dtype=bool)
    if r.proof.startswith("certificate"):
        assert r.length - 3 * a[off].min() <= LENGTH_TOL


Q4 = np.array(
    [
        [0.49999996485295867, 0.50000001544255857, 0.50000000315802662, 0.50000001654645443],
        [0.49999998877593471, -0.49999999985869559, 0.49999999721305249, -0.50000001415231687],
        [0.49999999006857093, 0.50000000662016564, -0.50000001226801172, 0.49999999104325138],
        [0.49999996596295088, -0.50000004377521157, -0.49999997841437321, 0.50000001184746068],
    ]
)


def test_strictly_shorter_route_is_kept_and_proved():
    """Two routes 8e-8 rad apart; the longer was returned as FEASIBLE
    "(time limit)" after 7 ms. Brute force over all routes gives the shortest."""
    a = angle_matrix(Q4, "quotient")
    r = shortest_route(Q4, start=1, end=2, time_limit=10)
    ref = shortest_length_brute_force(a, start=0, end=1)
    assert r.status == "OPTIMAL", r.proof
    assert r.length == pytest.approx(ref, abs=1e-13)
    assert r.labels == [1, 4, 3, 2]
    assert "time limit" not in r.proof


Q3 = np.array(
    [
        [0.3090169943749474, 0.5, 0.0, 0.8090169943749475],
        [0.0, 0.0, 0.0, 1.0],
        [0.8090169943749475, -0.3090169943749474, 0.0, -0.5],
    ]
)


def test_closed_max_step_without_tour_is_infeasible(tmp_path, capsys):
    """CP-SAT's AddCircuit skipped an orientation without arcs and an
    assertion reached the user. An independent check: some orientation has fewer than two
    steps of at most 0.63, so no closed tour exists."""
    a = angle_matrix(Q3, "quotient")
    short = (a <= 0.63) & ~np.eye(3, dtype=bool)
    assert short.sum(axis=1).min() < 2
    with pytest.raises(InfeasibleRouteError, match="no closed tour through all 3"):
        shortest_route(Q3, closed=True, max_step=0.63)
    f = tmp_path / "q3.csv"
    f.write_text("w,x,y,z\n" + "\n".join(",".join(f"{c:.17g}" for c in row) for row in Q3))
    assert main(["solve", "--quaternions", str(f), "--closed", "--max-step", "0.63"]) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and "no closed tour" in err


def brute_force_capped(a, max_step, *, start=None, end=None, closed=False) -> float:
    """Shortest route using only steps <= max_step (inf if none), by brute force."""
    capped = np.where(a <= max_step + 1e-9, a, np.inf)
    return shortest_length_brute_force(capped, start=start, end=end, closed=closed)


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    n=st.integers(3, 6),
    seed=st.integers(0, 10**6),
    variant=st.sampled_from(VARIANTS),
    pick=st.floats(0, 1),
)
def test_max_step_matches_brute_force(n, seed, variant, pick):
    """With a step cap: InfeasibleRouteError exactly when brute force finds no route, else the
    brute-force optimum; never an assertion or a skipped orientation."""
    q = random_quaternions(n, seed)
    kw = {k: v for k, v in variant.items() if not isinstance(v, int) or v <= n}
    a = angle_matrix(q, "paper")
    d = np.unique(a[~np.eye(n, dtype=bool)])
    cap = float(d[int(pick * (len(d) - 1))])
    ref = brute_force_capped(a, cap, **reference_kwargs(kw))
    if not np.isfinite(ref):
        with pytest.raises(InfeasibleRouteError):
            shortest_route(q, "paper", max_step=cap, time_limit=20, **kw)
        return
    r = shortest_route(q, "paper", max_step=cap, time_limit=20, **kw)
    check_route(r, q, "paper", kw)
    assert r.step_angles.max() <= cap + 1e-9
    assert r.status == "OPTIMAL", r.proof
    assert r.length == pytest.approx(ref, abs=LENGTH_TOL)


POOLS = ("tesseract", "24-cell", "600-cell")


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    name=st.sampled_from(POOLS),
    n=st.integers(4, 7),
    seed=st.integers(0, 10**6),
    log_eps=st.floats(-10, -6),
    metric=st.sampled_from(["quotient", "paper"]),
    variant=st.sampled_from(VARIANTS),
)
def test_perturbed_polytope_subsets_match_brute_force(name, n, seed, log_eps, metric, variant):
    """A sweep, bounded: subsets of polytopes moved by noise 1e-10..1e-6 make many
    near-equal distances; no OPTIMAL answer may be longer than brute force by LENGTH_TOL."""
    rng = np.random.default_rng(seed)
    idx = rng.choice(len(orientation_set(name)), n, replace=False)
    q = perturbed(name, idx, 10.0**log_eps, seed)
    kw = {k: v for k, v in variant.items() if not isinstance(v, int) or v <= n}
    r = shortest_route(q, metric, time_limit=10, **kw)
    check_route(r, q, metric, kw)
    assert_sound(
        r, shortest_length_brute_force(angle_matrix(q, metric), **reference_kwargs(kw)), kw
    )
    assert r.optimal, r.proof  # n <= 7: the exact machinery always finishes


@pytest.mark.parametrize(
    "kw, match",
    [
        ({"start": 2, "end": 2}, r"start equals end \(label 2\)"),
        ({"closed": True, "end": 2}, "closed tour returns to its start"),
        ({"start": 9}, r"label 9 out of range; .* has labels 1\.\.4"),
    ],
)
def test_route_ends_are_checked_alike_everywhere(kw, match):
    """Solve, enumerate and estimate refuse the same requests alike."""
    from routesearch.search.counting import count_optimal_routes
    from routesearch.search.estimate import estimate_route_count

    q = orientation_set("16-cell")
    for fn in (shortest_route, count_optimal_routes, estimate_route_count):
        with pytest.raises(InvalidInputError, match=match):
            fn(q, **kw)
    two = np.array([[1.0, 0, 0, 0], [0, 1.0, 0, 0]])
    for fn in (shortest_route, count_optimal_routes, estimate_route_count):
        with pytest.raises(InvalidInputError, match="closed tour needs at least 3"):
            fn(two, closed=True)


# --- the steps line for sets without repeated distances  ---------------------------------


@pytest.mark.parametrize("metric", ["quotient", "paper"])
def test_cli_steps_summary_for_a_general_set(capsys, metric):
    import re

    from scipy.spatial.transform import Rotation

    from routesearch.core.grids import grid_set

    assert main(["solve", "--grid", "random:20:3", "--metric", metric, "--quiet"]) == 0
    out = capsys.readouterr().out
    line = next(x for x in out.splitlines() if x.startswith("steps"))
    route = [int(x) for x in re.search(r"route \(20 orientations\): (.*)", out)[1].split(" → ")]
    q = grid_set("random:20:3").quaternions[[i - 1 for i in route]]
    # the steps from the quaternions alone: arcs by the metric, rotation angles by scipy
    dots = np.einsum("ij,ij->i", q[:-1], q[1:])
    arc = np.arccos(np.clip(np.abs(dots) if metric == "quotient" else dots, -1, 1))
    r = Rotation.from_quat(q[:, [1, 2, 3, 0]])  # scipy is scalar-last
    deg = np.degrees((r[:-1].inv() * r[1:]).magnitude())
    pick = [int(np.argmin(arc)), int(np.argsort(arc)[len(arc) // 2]), int(np.argmax(arc))]
    nums = [float(x) for x in re.findall(r"(\d+\.\d+)", line)]
    assert line.startswith("steps (19): 19 distinct lengths (S³ arcs): shortest")
    assert nums[0::2] == pytest.approx(arc[pick], abs=1e-6)  # 19 steps: the median is a step
    assert nums[1::2] == pytest.approx(deg[pick], abs=0.006)  # degrees printed to 0.01


def test_cli_steps_by_level_for_a_polytope(capsys):
    assert main(["solve", "--polytope", "24-cell", "--metric", "paper", "--quiet"]) == 0
    assert "steps (11): 11 × π/3 (level 0, 120° rotation)" in capsys.readouterr().out.splitlines()
