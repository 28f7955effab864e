"""Refusals that must name the option at fault and what is accepted.

The other ``test_errors_*`` files check status, line count and the directory; these cases also
check the words of the line: an option silently ignored, a size that would run out of memory
(exit 4) or past a minute instead of a refusal, a message naming a parameter mangled
(``--unique'symmetry'``).
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from bad_inputs import FIVE, make
from cli_harness import assert_contract, case, run_forked, snapshot

R = ["route.json"]


def _matrices() -> np.ndarray:
    from scipy.spatial.transform import Rotation

    return Rotation.from_quat(FIVE[:, [1, 2, 3, 0]]).as_matrix()


def _csv(header: str, rows) -> str:
    return header + "\n" + "\n".join(",".join(repr(float(x)) for x in r) for r in rows) + "\n"


def _long_way_route(path) -> None:
    # λ1 -> λ2 -> λ9 as given (paper metric): λ2·λ9 = -1/2, one step the long way round
    from routesearch.io.routefile import route_from_labels, save_route

    save_route(route_from_labels([1, 2, 9], "24-cell", "paper"), path)


#: files a case needs besides ``route.json``, written into its directory
FILES = {
    "dup_w.csv": lambda p: p.write_text(_csv("w,x,y,z,w", np.c_[FIVE, np.zeros(5)])),
    "m.json": lambda p: p.write_text(json.dumps(_matrices().tolist())),
    "e.json": lambda p: p.write_text(json.dumps(np.zeros((5, 3)).tolist())),
    "off_unit.csv": lambda p: p.write_text(_csv("w,x,y,z", 1.1 * FIVE)),
    "long_way.json": _long_way_route,
}

#: (argv, words the one stderr line must contain)
REFUSED = [
    # enumerate: ranking options without --rank, or that the criterion does not use
    (["enumerate", "-p", "16-cell", "--top", "3"], ["--top", "--rank"]),
    (["enumerate", "-p", "16-cell", "--speed", "1"], ["--speed", "--rank"]),
    (["enumerate", "-p", "16-cell", "--count-only", "--time-limit", "5"], ["--time-limit"]),
    (
        [
            "enumerate",
            "-p",
            "16-cell",
            "--rank",
            "time",
            "--omega-max",
            "1",
            "--alpha-max",
            "1",
            "--speed",
            "3",
        ],
        ["--speed", "peak-acceleration"],
    ),  # fmt: skip
    (["enumerate", "-p", "16-cell", "--rank", "turning", "--omega-max", "1"], ["--omega-max"]),
    (["enumerate", "-p", "16-cell", "--rank", "turning", "--count-only", "--top", "3"], ["--top"]),
    # --rank turning on large sets built an n^3 table first: out of memory (exit 4), or 30 s and
    # 6 GB for a search that cannot succeed (the smallest step joins too few pairs)
    (["enumerate", "--grid", "hopf:1", "--rank", "turning"], ["--rank turning", "96 pairs"]),
    (["enumerate", "--grid", "random:40:1", "--rank", "turning"], ["1 pairs", "18"]),
    # library parameters read as flags with their values
    (["enumerate", "-p", "16-cell", "-o", "x.npy", "--unique", "symmetry"], ["--unique symmetry"]),
    (["solve", "-p", "600-cell", "--max-step", "0.1"], ["--max-step", "0.628319"]),
    (["estimate", "-p", "16-cell", "--beta", "nan"], ["--beta", ">= 0"]),
    (["solve", "--grid", "hopf:-1"], ["--grid", "'hopf:-1'", "R must be", "0..4"]),
    (["solve", "--grid", "random:0:1"], ["--grid", "'random:0:1'", "2..1,000,000"]),
    # one orientation: no route (it wrote a route file validate refused as too short)
    (["solve", "--grid", "random:1:1", "-o", "one.json"], ["--grid", "N must be", "2.."]),
    (["solve", "--grid", "random:3:-1"], ["--grid", "SEED must be", "0..2,147,483,647"]),
    # refusals the options decide come before the set is read (the missing file is not named)
    (["enumerate", "-q", "missing.csv", "-o", "route.json"], ["'route.json' exists", "--force"]),
    (["enumerate", "-q", "missing.csv", "--count-only", "--limit", "3"], ["--limit", "ignored"]),
    (["enumerate", "-q", "missing.csv", "-o", "x.txt"], ["'x.txt'", ".jsonl, .csv"]),
    (["enumerate", "-q", "missing.csv", "--rank", "turning", "-o", "x.jsonl"], ["--output"]),
    (["solve", "-q", "missing.csv", "-o", "route.json"], ["'route.json' exists"]),
    # sizes that ran out of memory or past a minute
    ([*["plot", *R], "-o", "f.png", "--dpi", "100000"], ["--dpi", "1..600"]),
    ([*["plot", *R], "-o", "f.png", "--samples-per-step", "100000000"], ["200,000"]),
    ([*["animate", *R], "-o", "a.gif", "--size", "100000"], ["--size", "GB"]),
    ([*["animate", *R], "-o", "a.html", "--frames-per-step", "100000000"], ["100,000"]),
    # a playback speed the format cannot show: refused, not rounded (it played 23 s, not 1,100)
    (
        [*["animate", *R], "-o", "a.gif", "-T", "1100", "--speed", "0.01"]
        + ["--frames-per-step", "2"],
        ["--speed", "5000 s", "655.35"],
    ),
    ([*["animate", *R], "-o", "a.gif", "--speed", "1000"], ["--speed", "0.02"]),
    (["report", "--out", "rep", "--dpi", "100000"], ["--dpi", "1..600"]),
    # options a format or mode ignores
    ([*["plot", *R], "-o", "f.svg", "--dpi", "50"], ["--dpi", ".png"]),
    ([*["animate", *R], "-o", "a.html", "--size", "100"], ["--size", ".gif"]),
    (["table1", "--verify", "--metric", "quotient"], ["--metric", "--verify"]),
    (["table1", "--verify", "--format", "csv"], ["--format csv", "json"]),
    # a note (--normalize's deviation, long-way steps) printed before a later refusal: 2 lines
    (["solve", "-q", "off_unit.csv", "--normalize", "--start", "99"], ["'99'", "1..5"]),
    (["plot", "long_way.json", "-o", "f.png", "--samples-per-step", "1000000"], ["200,000"]),
    # an empty directory name built the report into the working directory
    (["report", "--out", "", "--fast"], ["--out"]),
    # orientation files
    (["solve", "-q", "dup_w.csv"], ["'w'", "more than once"]),
    (["solve", "--matrices", "m.json"], ["'.json'", ".csv, .txt, .npy"]),
    (["solve", "--euler", "ZYZ", "e.json"], ["'.json'", ".csv, .txt, .npy"]),
    # estimate: a silly population runs out of memory (exit 4)
    (["estimate", "-p", "24-cell", "--population", "1e12"], ["--population"]),
]


def _cases():
    return [
        case(argv, words, "named:" + " ".join(a or "''" for a in argv)) for argv, words in REFUSED
    ]


@pytest.mark.parametrize("argv, words", _cases())
def test_refused_in_one_line_naming_the_option(tmp_path, argv, words):
    d = tmp_path / "case"
    d.mkdir()
    make(d, "route.json")
    for name, build in FILES.items():
        if name in argv:
            build(d / name)
    before = snapshot(d)
    o = run_forked(argv, d, timeout=30)
    assert_contract(o, 2)
    assert snapshot(d) == before, "a file appeared or changed"
    line = o.err_lines[0]
    missing = [w for w in words if w not in line]
    assert not missing, f"{missing} not in: {line}"


def test_least_turning_never_builds_the_cubic_table(monkeypatch):
    # the search needs the turns along the smallest-step graph only (a few per node): the
    # n^3 table (2.4 GB and 11 s on the 120-cell) must not be built
    import routesearch.search.ranking as ranking
    from routesearch.search.lexicographic import least_turning_route

    def refuse(*args, **kwargs):
        raise AssertionError("turning_table was built")

    monkeypatch.setattr(ranking, "turning_table", refuse)
    r = least_turning_route("600-cell", time_limit=1.0)
    assert r.status in ("OPTIMAL", "FEASIBLE", "UNKNOWN")


def _strict_loads(text: str):
    def refuse(constant):
        raise ValueError(f"{constant} is not JSON")

    return json.loads(text, parse_constant=refuse)


def test_validate_against_a_smaller_set_is_a_verdict_not_a_crash(tmp_path):
    # a 24-cell route (labels 1..12) checked against five orientations: exit 3 "internal error:
    # cannot convert NaN to integer ratio" before (its length cannot be recomputed); and
    # --json printed "length": NaN, which is not JSON
    make(tmp_path, "route.json")
    (tmp_path / "five.csv").write_text(_csv("w,x,y,z", FIVE))
    o = run_forked(["validate", "route.json", "-q", "five.csv"], tmp_path, timeout=30)
    assert_contract(o, 1, lines=0)
    assert b"INVALID" in o.out and b"labels outside 1..5" in o.out
    o = run_forked(["validate", "route.json", "-q", "five.csv", "--json"], tmp_path, timeout=30)
    assert_contract(o, 1, lines=0)
    d = _strict_loads(o.out.decode())
    assert d["ok"] is False and d["length"] is None
