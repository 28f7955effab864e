"""``routesearch estimate``: budgets, workers and schedulers from the command line."""

from __future__ import annotations

import json

import pytest

from routesearch.cli.main import main

BAD = [
    ["--time-limit", "0"],
    ["--time-limit", "-2"],
    ["--time-limit", "nan"],
    ["--time-limit", "inf"],
    ["--time-limit", "soon"],
    ["--samples", "0"],
    ["--samples", "2.5"],
    ["--samples", "1e30"],
    ["--population", "0"],
    ["--workers", "0"],
    ["--workers", "two"],
    ["--method", "magic"],
    ["--method", "sis"],
    ["--method", "twisted"],
    ["--proposal", "uniform"],
    ["--method", "smc", "--no-symmetry"],
]


@pytest.mark.parametrize("bad", BAD, ids=[" ".join(b) for b in BAD])
def test_bad_budgets_refused_in_one_line(capsys, bad):
    try:
        code = main(["estimate", "-p", "16-cell", *bad])
    except SystemExit as exc:
        code = exc.code
    err = capsys.readouterr().err.strip()
    assert code == 2, err
    assert len(err.splitlines()) == 1 and "Traceback" not in err
    flag = bad[0].lstrip("-").split("-")[0]
    assert flag in err or "scheduler" in err


def test_unreachable_scheduler_refused_in_one_line(capsys, monkeypatch):
    from routesearch.search.estimate import parallel

    monkeypatch.setattr(parallel, "CONNECT_TIMEOUT", 1)
    # smc: an exact frontier count (auto's choice here) runs in this process, needing no cluster
    code = main(
        ["estimate", "-p", "16-cell", "--method", "smc", "--scheduler", "tcp://127.0.0.1:1"]
    )
    err = capsys.readouterr().err.strip()
    assert code == 2 and len(err.splitlines()) == 1 and "--scheduler" in err, err


def test_json_carries_method_batches_and_exact_check(capsys):
    argv = ["estimate", "-p", "24-cell", "-m", "paper", "--start", "1", "--samples", "2000",
            "--compare-exact", "--json"]  # fmt: skip
    assert main(argv) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["method"].startswith("sequential Monte Carlo") and d["batches"] == 20
    assert d["exact_count"] == 4848 and d["exact"] is False
    assert d["population"] * d["batches"] == d["samples"] == 2000


def test_text_output_names_the_method_and_workers(capsys):
    assert main(["estimate", "-p", "tesseract", "-m", "paper", "--samples", "400",
                 "--method", "smc", "--workers", "2"]) == 0  # fmt: skip
    out = capsys.readouterr().out
    assert "400 particles in 20 batches" in out and "2 process(es)" in out
    assert "sequential Monte Carlo" in out


def test_time_limit_alone(capsys):
    assert main(["estimate", "-p", "24-cell", "--time-limit", "1", "--population", "50",
                 "--json"]) == 0  # fmt: skip
    d = json.loads(capsys.readouterr().out)
    assert d["time_limited"] and d["batches"] >= 2 and d["seconds"] < 2.0


def test_the_symmetry_race_is_reported_and_can_be_turned_off(capsys):
    # 24-cell quotient: vertex-transitive, 40 states per step thins, so the race runs
    args = ["estimate", "-p", "24-cell", "--method", "frontier", "--population", "40",
            "--samples", "2000", "--json"]  # fmt: skip
    assert main(args) == 0
    on = json.loads(capsys.readouterr().out)
    assert "race of 10 batches" in on["symmetry"]
    assert main([*args, "--no-symmetry"]) == 0
    off = json.loads(capsys.readouterr().out)
    assert off["symmetry"] == "" and off["batches"] == on["batches"] == 50
    assert main(args[:-1]) == 0
    assert "Symmetry: " in capsys.readouterr().out


def _session(sid: int) -> list[int]:
    """Processes of session ``sid`` (its leader and everything it started), from /proc."""
    import os

    found = []
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            try:
                if os.getsid(int(entry)) == sid:
                    found.append(int(entry))
            except OSError:  # gone meanwhile
                pass
    return found


@pytest.mark.slow
@pytest.mark.parametrize("signum,status", [("SIGINT", 130), ("SIGTERM", 143)])
def test_an_interrupted_local_dask_run_says_one_line_and_leaves_no_process(signum, status):
    # Ctrl-C reaches the whole process group, the local cluster's workers too
    import os
    import signal
    import subprocess
    import sys
    import time

    pytest.importorskip("distributed")
    argv = [sys.executable, "-m", "routesearch", "estimate", "-p", "600-cell", "--time-limit",
            "120", "--scheduler", "local", "--workers", "2", "--quiet"]  # fmt: skip
    p = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                         start_new_session=True)  # fmt: skip
    try:
        t0 = time.time()
        while len(_session(p.pid)) < 3 and time.time() - t0 < 60:  # the workers are up
            time.sleep(0.2)
        time.sleep(1.0)  # and running batches
        os.killpg(p.pid, getattr(signal, signum))
        _, err = p.communicate(timeout=60)
    finally:
        if p.poll() is None:
            os.killpg(p.pid, signal.SIGKILL)
    assert p.returncode == status, err
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err, err
    t0 = time.time()
    while _session(p.pid) and time.time() - t0 < 10:
        time.sleep(0.2)
    assert _session(p.pid) == []
