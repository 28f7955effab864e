"""Every command, given bad input, prints one line, exits 2, and writes nothing."""

import json
import os
import re
import signal
import subprocess
import sys
import time

import pytest

from routesearch.cli.main import main
from routesearch.io.routefile import route_from_labels, save_route

PAPER_ROUTE = [1, 12, 11, 3, 8, 10, 2, 7, 9, 6, 5, 4]


@pytest.fixture
def workdir(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    save_route(route_from_labels(PAPER_ROUTE, "24-cell", "paper"), tmp_path / "route.json")
    (tmp_path / "existing.json").write_text("keep me\n")
    (tmp_path / "existing.csv").write_text("keep me\n")
    (tmp_path / "garbage.json").write_text("{not json")
    (tmp_path / "nan.json").write_text(
        (tmp_path / "route.json").read_text().replace("0.5", "NaN", 1)
    )
    (tmp_path / "sub").mkdir()
    return tmp_path


CASES = [
    # polytopes / table1
    ["polytopes", "--bogus"],
    ["table1", "--format", "xml"],
    ["table1", "--metric", "euclid"],
    # solve
    ["solve", "--polytope", "dodecahedron"],
    ["solve", "--start", "13"],
    ["solve", "--start", "0"],
    ["solve", "--start", "abc"],
    ["solve", "--start", "1", "--end", "1"],
    ["solve", "--end", "2", "--closed"],
    ["solve", "--time-limit", "-1"],
    ["solve", "--metric", "euclid"],
    ["solve", "-o", "existing.json"],
    ["solve", "--quaternions", "missing.csv"],
    ["solve", "-o", "nodir/route.json"],
    # validate
    ["validate", "missing.json"],
    ["validate", "garbage.json"],
    ["validate", "nan.json"],
    ["validate", "sub"],
    # enumerate
    ["enumerate", "--polytope", "600-cell", "-o", "all.jsonl"],
    ["enumerate", "--polytope", "120-cell", "--count-only"],
    ["enumerate", "--limit", "-5", "-o", "x.jsonl"],
    ["enumerate", "--limit", "abc", "-o", "x.jsonl"],
    ["enumerate", "--start", "99", "--count-only"],
    ["enumerate", "--format", "xml", "-o", "x.xml"],
    ["enumerate", "-p", "16-cell", "-o", "existing.csv"],
    ["enumerate", "--unique", "everything", "-o", "x.jsonl"],
    # estimate
    ["estimate", "--samples", "0"],
    ["estimate", "--samples", "-3"],
    ["estimate", "--samples", "1e30"],
    ["estimate", "--seed", "x"],
    ["estimate", "--confidence", "2"],
    ["estimate", "--polytope", "nope"],
    # audit
    ["audit", "--bogus"],
    # interpolate
    ["interpolate", "missing.json", "--samples", "10", "-o", "s.csv"],
    ["interpolate", "garbage.json", "--samples", "10", "-o", "s.csv"],
    ["interpolate", "route.json", "--samples", "0", "-o", "s.csv"],
    ["interpolate", "route.json", "--samples", "-1", "-o", "s.csv"],
    ["interpolate", "route.json", "--samples", "1e12", "--duration", "11", "-o", "s.csv"],
    ["interpolate", "route.json", "--samples", "10", "-o", "s.csv"],  # no duration or times
    ["interpolate", "route.json", "--samples", "10", "--duration", "-1", "-o", "s.csv"],
    ["interpolate", "route.json", "--samples", "10", "--duration", "nan", "-o", "s.csv"],
    ["interpolate", "route.json", "--samples", "10", "--times", "3,2,1", "-o", "s.csv"],
    ["interpolate", "route.json", "--samples", "10", "-o", "existing.csv"],
    ["interpolate", "route.json", "--samples", "10", "-o", "s.xyz"],
    # report
    ["report", "--out", "existing.json"],
]


def _snapshot(d):
    return {
        os.path.relpath(os.path.join(root, f), d): open(os.path.join(root, f), "rb").read()
        for root, _, files in os.walk(d)
        for f in files
    }


@pytest.mark.parametrize("argv", CASES, ids=[" ".join(c) for c in CASES])
def test_bad_input_one_line_exit_2_nothing_written(workdir, capsys, argv):
    before = _snapshot(workdir)
    try:
        rc = main(argv)
    except SystemExit as exc:  # argparse errors
        rc = exc.code
    err = capsys.readouterr().err
    assert rc == 2, err
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert len(lines) == 1, err
    assert "Traceback" not in err
    assert _snapshot(workdir) == before, "an output file appeared or changed"


def test_real_process_no_traceback(workdir):
    r = subprocess.run(
        [sys.executable, "-m", "routesearch.cli", "solve", "--start", "13"],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 2 and r.stderr.count("\n") == 1 and "Traceback" not in r.stderr
    assert "1..12" in r.stderr


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_interrupted_enumeration_leaves_only_complete_routes(tmp_path, sig):
    out = tmp_path / "routes.jsonl"
    proc = subprocess.Popen(
        [sys.executable, "-m", "routesearch.cli", "enumerate", "-p", "24-cell", "-o", str(out)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    # wait until writing has started (the temporary file exists), then interrupt
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and not any(  # a first block written (not just opened)
        p.name.endswith(".part") and p.stat().st_size > 0 for p in tmp_path.iterdir()
    ):
        if proc.poll() is not None:
            break
        time.sleep(0.02)
    time.sleep(0.2)
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=60)
    if proc.returncode == 0:
        pytest.skip("enumeration finished before the signal arrived")
    assert proc.returncode == 128 + sig, err
    assert "written" in err and "Traceback" not in err
    assert not out.exists()  # a partial listing says so in its name
    lines = (tmp_path / "routes.partial.jsonl").read_text().splitlines()
    assert 0 < len(lines) < 15_095_808
    for line in lines[:: max(1, len(lines) // 1000)] + lines[-1:]:
        route = json.loads(line)
        assert sorted(route) == list(range(1, 13))
    stated = re.search(r"([\d,]+) complete routes written", err)
    assert stated and int(stated.group(1).replace(",", "")) == len(lines), err
    assert not [p for p in tmp_path.iterdir() if p.name.endswith(".part")]
