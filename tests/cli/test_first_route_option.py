"""``routesearch solve --first-route``: where the exact solver's first route comes from.

Refused values end in one line naming what is accepted, exit 2, the directory unchanged; an
accepted value reaches the solver, whose proof names the first route that ran.
"""

from __future__ import annotations

import json
import sys

import pytest
from cli_harness import assert_contract, case, run_forked, run_main, snapshot


@pytest.mark.parametrize(
    "argv, says",
    [
        case(["--first-route", "bogus"], "auto, lkh, local-search", "unknown"),
        case(["--first-route", "LKH"], "auto, lkh, local-search", "case matters"),
        case(["--first-route", ""], "auto, lkh, local-search", "empty"),
        case(["--grid", "random:3000:1", "--first-route", "lkh"], "2,500", "too large for LKH"),
    ],
)
def test_a_first_route_that_cannot_be_had_is_refused(tmp_path, argv, says):
    if "lkh" in argv:
        pytest.importorskip("elkai")
    before = snapshot(tmp_path)
    o = run_forked(["solve", *argv], tmp_path, timeout=60)
    assert_contract(o, 2)
    assert o.err_lines[0].startswith("routesearch: error: --first-route:"), o.describe()
    assert says in o.err_lines[0], o.describe()
    assert snapshot(tmp_path) == before


def test_lkh_without_elkai_is_refused_in_one_line(tmp_path, monkeypatch):
    monkeypatch.setitem(sys.modules, "elkai", None)  # as if elkai were not installed
    rc, out, err = run_main(tmp_path, "solve", "--grid", "random:20:1", "--first-route", "lkh")
    lines = err.strip().splitlines()
    assert rc == 2 and out == "" and len(lines) == 1, err
    assert lines[0].startswith("routesearch: error: --first-route:") and "pip install elkai" in err
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("how", ["local-search", "auto", "lkh"])
def test_the_first_route_asked_for_is_the_one_named(tmp_path, how):
    if how == "lkh":
        pytest.importorskip("elkai")
    argv = ["solve", "--grid", "random:20:3", "--quiet", "--json", "--first-route", how]
    rc, out, err = run_main(tmp_path, *argv)
    assert rc == 0, err
    proof = json.loads(out)["proof"]
    lkh = "first route by LKH-3 (elkai)"
    if how == "local-search":
        assert "iterated 2-opt/3-opt/Or-opt" in proof.rsplit("first route by ", 1)[1]
        assert lkh not in proof
    elif how == "lkh":
        assert lkh in proof
    else:  # auto: LKH-3 where it is installed
        from routesearch.search.solve.exact.primal import lkh_available

        assert (lkh in proof) == lkh_available(), proof
