"""Options and output targets: every command, bad values and places.

Same contract as ``test_errors_inputs``: refused -> exit 2, one stderr line, no traceback, the
directory as it was (a FIFO, a device node, a symbolic link or an existing file is never
replaced without ``--force``, and a non-regular one never); accepted -> exit 0.
"""

from __future__ import annotations

import os

import pytest
from bad_inputs import make, needs
from cli_harness import assert_contract, case, run_forked, snapshot

I = ["interpolate", "route.json", "-n", "10"]  # noqa: E741 - reads as the command
BAD_NUMBERS = [
    # polytopes / table1 / audit
    ["polytopes", "--json", "--bogus"],
    ["table1", "--format", "xml"],
    ["table1", "--metric", "euclid"],
    ["table1", "--verify", "--format", "yaml"],
    ["audit", "--bogus"],
    ["audit", "--json", "extra"],
    # solve
    ["solve", "--seed", "99999999999"],
    ["solve", "--seed", "-1"],
    ["solve", "--seed", "1.5"],
    ["solve", "--seed", "1" + "0" * 400],
    ["solve", "--time-limit", "nan"],
    ["solve", "--time-limit", "inf"],
    ["solve", "--time-limit", "0"],
    ["solve", "--time-limit", "-1"],
    ["solve", "--time-limit", "1e400"],
    ["solve", "--time-limit", "abc"],
    ["solve", "--workers", "0"],
    ["solve", "--workers", "-1"],
    ["solve", "--workers", "100000"],
    ["solve", "--workers", "1e3"],
    ["solve", "--max-step", "0"],
    ["solve", "--max-step", "-π/3"],
    ["solve", "--max-step", "nan"],
    ["solve", "--max-step", "pi/0"],
    ["solve", "--start", "1" + "0" * 30],
    ["solve", "--start", "-1"],
    ["solve", "--start", "1.5"],
    ["solve", "--start", "nan"],
    ["solve", "--end", "1" + "0" * 400],
    ["solve", "--start", "2", "--end", "2"],
    ["solve", "--closed", "--end", "3"],
    ["solve", "-p", "600-cell", "--max-step", "0.1"],
    # enumerate
    ["enumerate", "--limit", "-1", "-o", "x.jsonl"],
    ["enumerate", "--limit", "1e30", "-o", "x.jsonl"],
    ["enumerate", "--limit", "1" + "0" * 400, "-o", "x.jsonl"],
    ["enumerate", "--limit", "nan", "-o", "x.jsonl"],
    ["enumerate", "--start", "1" + "0" * 30, "--count-only"],
    ["enumerate", "-p", "600-cell", "--count-only"],
    ["enumerate", "-q", "q_1100.csv", "--count-only"],
    ["enumerate", "-q", "q_1100.csv", "-o", "x.jsonl"],
    ["enumerate", "-p", "120-cell", "-o", "x.jsonl"],
    ["enumerate", "-o", "x.txt"],
    ["enumerate", "-f", "npy"],
    # estimate
    ["estimate", "--seed", "-1"],
    ["estimate", "--seed", "1" + "0" * 400],
    ["estimate", "--samples", "1e30"],
    ["estimate", "--samples", "1.5"],
    ["estimate", "--samples", "0"],
    ["estimate", "--samples", "99999999999999"],
    ["estimate", "--beta", "nan"],
    ["estimate", "--beta", "inf"],
    ["estimate", "--beta", "1e400"],
    ["estimate", "--confidence", "0"],
    ["estimate", "--confidence", "1"],
    ["estimate", "--confidence", "nan"],
    ["estimate", "-p", "120-cell", "--compare-exact", "-n", "10"],
    # interpolate
    [*I, "-T", "inf", "-o", "s.csv"],
    [*I, "-T", "0", "-o", "s.csv"],
    [*I, "-T", "1e400", "-o", "s.csv"],
    [*I, "-T", "1e-320", "-o", "s.csv"],
    [*I, "--times", "0,1,nan,3,4,5,6,7,8,9,10,11", "-o", "s.csv"],
    [*I, "--times", "0,1", "-o", "s.csv"],
    [*I, "--times", "0,1,2,3,4,5,6,7,8,9,10,1e400", "-o", "s.csv"],
    [*I, "--times", ",,,", "-o", "s.csv"],
    [*I, "-T", "5", "--times", "0,1,2,3,4,5,6,7,8,9,10,11", "-o", "s.csv"],
    ["interpolate", "route.json", "-n", "1e30", "-T", "5", "-o", "s.csv"],
    ["interpolate", "route.json", "-n", "1" + "0" * 400, "-T", "5", "-o", "s.csv"],
    ["interpolate", "route.json", "-n", "1", "-T", "5", "-o", "s.csv"],
    ["interpolate", "route.json", "-n", "1e9", "-T", "5", "-o", "s.npz"],
    ["interpolate", "route.json", "-n", "10", "-T", "5", "-o", "s.CSV.gz"],
    ["interpolate", "route.json", "-n", "10", "-T", "5"],
    # plot / animate: bad route files and numbers
    ["plot", "x_fifo.json", "-o", "f.png"],
    ["plot", "r_deep.json", "-o", "f.png"],
    ["plot", "r_bigq.json", "-o", "f.svg"],
    ["plot", "route.json", "-o", "f.xyz"],
    ["plot", "route.json", "-o", "f.png", "--dpi", "1" + "0" * 400],
    ["plot", "route.json", "-o", "f.png", "--samples-per-step", "1e30"],
    ["plot", "route.json", "-o", "f.png", "-T", "nan"],
    ["animate", "x_devzero.json", "-o", "a.html"],
    ["animate", "r_label30.json", "-o", "a.html"],
    ["animate", "route.json", "-o", "a.html", "--speed", "inf"],
    ["animate", "route.json", "-o", "a.html", "--frames-per-step", "-1"],
    ["animate", "route.json", "-o", "a.xyz"],
    # enumerate --rank
    ["enumerate", "-p", "16-cell", "--rank", "turning", "-o", "x.jsonl"],
    ["enumerate", "-p", "16-cell", "--rank", "bogus"],
    ["enumerate", "-p", "16-cell", "--rank", "turning", "--top", "1" + "0" * 400],
    # report
    ["report"],
    ["report", "--out"],
    ["report", "--out", "existing.json"],
]

CONFLICTS = [
    ["solve", "-p", "600-cell", "-q", "q_good.csv"],
    ["enumerate", "-p", "16-cell", "-q", "q_good.csv", "--count-only"],
    ["estimate", "-p", "16-cell", "-q", "q_good.csv"],
    ["validate", "r5.json", "-p", "16-cell", "-q", "q_good.csv"],
    ["enumerate", "-p", "16-cell", "--count-only", "--limit", "5"],
    ["enumerate", "-p", "16-cell", "--count-only", "--format", "csv"],
    ["enumerate", "-p", "16-cell", "--count-only", "--quiet", "-o", "x.jsonl"],
    ["enumerate", "-p", "16-cell", "--count-only", "--force"],
    ["solve", "-p", "16-cell", "--force"],
    ["solve", "-p", "16-cell", "--scalar-last"],
    ["solve", "-p", "16-cell", "--normalize"],
    ["solve", "-p", "16-cell", "--degrees"],
    ["solve", "-q", "q_good.csv", "--matrices", "m_good.npy"],
    ["solve", "-q", "q_good.csv", "--degrees"],
    ["solve", "--matrices", "m_good.npy", "--scalar-last"],
    ["interpolate", "route.json", "-n", "10", "-T", "5", "-o", "s.csv", "--force", "--bogus"],
]

#: output targets: (fixture or special name, extra options); each against solve, enumerate,
#: interpolate (the target's suffix is the command's format)
TARGETS = [
    ("existing", []),
    ("existing-symlink", []),
    ("dangling-symlink", []),
    ("target-dir", []),
    ("target-dir", ["--force"]),
    ("fifo", []),
    ("fifo", ["--force"]),
    ("device", ["--force"]),
    ("symlink-to-fifo", ["--force"]),
    ("empty-name", []),
    ("dash", []),
    ("missing-parent", []),
    ("parent-is-file", []),
]
WRITERS = {
    "solve": (["solve", "-p", "16-cell", "-o"], ".json"),
    "enumerate": (["enumerate", "-p", "16-cell", "--quiet", "-o"], ".jsonl"),
    "interpolate": (["interpolate", "route.json", "-n", "10", "-T", "5", "-o"], ".csv"),
    "plot": (["plot", "route.json", "-o"], ".svg"),
    "animate": (["animate", "route.json", "--frames-per-step", "2", "-o"], ".html"),
}


def _make_target(d, kind: str, suffix: str) -> str:
    name = "t" + suffix
    p = d / name
    if kind == "existing":
        p.write_text("keep me\n")
    elif kind == "existing-symlink":
        (d / "real.txt").write_text("keep me\n")
        p.symlink_to("real.txt")
    elif kind == "dangling-symlink":
        p.symlink_to("nowhere.txt")
    elif kind == "target-dir":
        p.mkdir()
    elif kind == "fifo":
        os.mkfifo(p)
    elif kind == "device":
        os.mknod(p, 0o666 | 0o020000, os.makedev(1, 3))  # a character device like /dev/null
    elif kind == "symlink-to-fifo":
        os.mkfifo(d / "pipe")
        p.symlink_to("pipe")
    elif kind == "empty-name":
        return ""
    elif kind == "dash":
        return "-"
    elif kind == "missing-parent":
        return "nodir/" + name
    elif kind == "parent-is-file":
        (d / "afile").write_text("x")
        return "afile/" + name
    return name


def _prepare(tmp_path, argv):
    d = tmp_path / "case"
    d.mkdir()
    for name in needs(argv) + ["route.json", "r5.json", "q_good.csv"]:
        make(d, name)
    (d / "existing.json").write_text("keep me\n")
    return d


def _table():
    out = [case(a, "refuse", "option:" + " ".join(a)) for a in BAD_NUMBERS]
    out += [case(a, "refuse", "conflict:" + " ".join(a)) for a in CONFLICTS]
    return out


@pytest.mark.parametrize("argv, expect", _table())
def test_option(tmp_path, argv, expect):
    d = _prepare(tmp_path, argv)
    before = snapshot(d)
    o = run_forked(argv, d, timeout=20)
    assert_contract(o, 2)
    assert snapshot(d) == before


def _target_cases():
    out = []
    for kind, extra in TARGETS:
        for cmd in WRITERS:
            out.append(case((cmd, kind, extra), "refuse", f"target:{cmd}:{kind} {extra}"))
    return out


@pytest.mark.parametrize("spec, expect", _target_cases())
def test_output_target(tmp_path, spec, expect):
    cmd, kind, extra = spec
    head, suffix = WRITERS[cmd]
    d = _prepare(tmp_path, head)
    if kind == "device" and os.geteuid() != 0:
        pytest.skip("mknod needs root")
    target = _make_target(d, kind, suffix)
    before = snapshot(d)
    o = run_forked([*head, target, *extra], d, timeout=20)
    assert_contract(o, 2)
    assert snapshot(d) == before


@pytest.mark.parametrize("cmd", list(WRITERS))
def test_force_replaces_regular_file(tmp_path, cmd):
    head, suffix = WRITERS[cmd]
    d = _prepare(tmp_path, head)
    (d / f"t{suffix}").write_text("old\n")
    o = run_forked([*head, f"t{suffix}", "--force"], d, timeout=20)
    assert_contract(o, 0, lines=None)
    assert (d / f"t{suffix}").read_text() != "old\n"
    assert not [p for p in os.listdir(d) if p.endswith(".part")]
