import json
import subprocess
import sys

import pytest

from routesearch.cli.main import main
from routesearch.errors import InvalidInputError


def run(*args):
    return subprocess.run(
        [sys.executable, "-m", "routesearch.cli", *args], capture_output=True, text=True
    )


def test_table1_verify_exit_zero_and_verdict(capsys):
    assert main(["table1", "--verify"]) == 0
    out = capsys.readouterr().out
    assert "all 78 printed cells" in out and "λ(3)" in out


def test_table1_json(capsys):
    assert main(["table1", "--format", "json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert len(data["vertices"]) == 12 and len(data["angles"]) == 12
    assert data["symbols"][0][11] == "π/3"


def test_polytopes_json(capsys):
    assert main(["polytopes", "--json"]) == 0
    rows = json.loads(capsys.readouterr().out)
    assert [r["nn_degree"] for r in rows] == [3, 4, 8, 12, 4]


@pytest.mark.parametrize(
    "args, accepted",
    [
        (["table1", "--metric", "euclid"], "quotient"),
        (["table1", "--format", "xml"], "md"),
        (["polytopes", "--bogus"], "unrecognized"),
        (["nosuchcommand"], "choose from"),
    ],
)
def test_bad_options_one_line_exit_2(args, accepted):
    r = run(*args)
    assert r.returncode == 2
    assert len(r.stderr.strip().splitlines()) == 1
    assert accepted in r.stderr and "Traceback" not in r.stderr


@pytest.mark.parametrize(
    "argv", [["--debug", "solve", "--start", "0"], ["solve", "--start", "0", "--debug"]]
)
def test_debug_before_or_after_the_subcommand_shows_the_traceback(argv):
    with pytest.raises(InvalidInputError, match="out of range"):
        main(argv)


def test_python_dash_m_routesearch_runs_the_cli():
    out = subprocess.run(
        [sys.executable, "-m", "routesearch", "polytopes", "--json"], capture_output=True, text=True
    )
    assert out.returncode == 0
    assert [r["orientations"] for r in json.loads(out.stdout)] == [4, 8, 12, 60, 300]
