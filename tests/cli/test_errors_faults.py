"""Faults of the environment: full disks, read-only places, broken stdout, signals, races.

* Full disk: a 64 KiB tmpfs filled to the last page (where this machine lets us mount one) and
  ``RLIMIT_FSIZE`` (``ulimit -f``) everywhere: exit 4, one line, no partial or temporary file.
* Read-only file system (a read-only tmpfs) and a deleted working directory: the same.
* stdout to ``/dev/full``, closed (``>&-``), unable to encode "→" (``PYTHONIOENCODING=ascii``,
  ``LC_ALL=C``), a reader that stops early (broken pipe).
* SIGINT and SIGTERM during solve, interpolate, enumerate and report: exit 130 / 143, one line,
  nothing partial under the target's name, an interrupted ``--force`` leaves the earlier file.
  The child gets SIGINT reset to the default (``make test &`` starts the suite with it ignored).
* Two concurrent writers of one target: exactly one wins, the other fails in one line, the file
  is the winner's. A run killed with SIGKILL leaves a temporary file the next run removes.
* ``--time-limit`` bounds the whole command.
"""

from __future__ import annotations

import contextlib
import json
import os
import re
import signal
import subprocess
import time

import numpy as np
import pytest
from bad_inputs import make
from cli_harness import (
    assert_contract,
    case,
    finish_forked,
    popen,
    run_forked,
    run_process,
    snapshot,
    start_forked,
)

OS_ERROR = 4  # exit status of an operating-system failure (disk full, read-only, ...)


def _case_dir(tmp_path):
    d = tmp_path / "case"
    d.mkdir()
    make(d, "route.json")
    return d


@contextlib.contextmanager
def _tmpfs(path, *, read_only=False, fill=True):
    path.mkdir()
    opts = "size=64k" + (",ro" if read_only else "")
    r = subprocess.run(
        ["mount", "-t", "tmpfs", "-o", opts, "tmpfs", str(path)], capture_output=True, text=True
    )
    if r.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs here ({r.stderr.strip()[:80]})")
    try:
        if fill and not read_only:
            fd = os.open(path / "filler", os.O_WRONLY | os.O_CREAT, 0o644)
            with contextlib.suppress(OSError):
                while True:
                    os.write(fd, b"\0" * 4096)
            os.close(fd)
        yield path
    finally:
        subprocess.run(["umount", "-l", str(path)], capture_output=True)


WRITES = {
    "solve": ["solve", "-p", "16-cell", "-o", "{out}/r.json"],
    "enumerate": ["enumerate", "-p", "tesseract", "--quiet", "-o", "{out}/x.jsonl"],
    "interpolate-csv": ["interpolate", "route.json", "-n", "3000", "-T", "5", "-o", "{out}/s.csv"],
    "interpolate-npz": ["interpolate", "route.json", "-n", "3000", "-T", "5", "-o", "{out}/s.npz"],
    "interpolate-json": [
        "interpolate",
        "route.json",
        "-n",
        "3000",
        "-T",
        "5",
        "-o",
        "{out}/s.json",
    ],
    "report": ["report", "--fast", "--quiet", "--out", "{out}/rep"],
}


def _argv(name, out):
    return [a.replace("{out}", str(out)) for a in WRITES[name]]


def _fault_cases(prefix):
    return [case(name, "oserror", f"{prefix}:{name}") for name in WRITES]


@pytest.mark.parametrize("name, expect", _fault_cases("disk-full"))
def test_disk_full(tmp_path, name, expect):
    d = _case_dir(tmp_path)
    with _tmpfs(tmp_path / "mnt") as mnt:
        before = snapshot(d, mnt)
        o = run_forked(_argv(name, mnt), d, timeout=40)
        after = snapshot(d, mnt)
    # enumerate knows its output size and may refuse up front (2) instead of failing (4)
    assert_contract(o, (OS_ERROR, 2) if name == "enumerate" else OS_ERROR)
    assert "space" in o.err.lower(), o.describe()
    assert after == before


@pytest.mark.parametrize("name, expect", _fault_cases("readonly-fs"))
def test_read_only_file_system(tmp_path, name, expect):
    d = _case_dir(tmp_path)
    with _tmpfs(tmp_path / "mnt", read_only=True) as mnt:
        o = run_forked(_argv(name, mnt), d, timeout=40)
        assert os.listdir(mnt) == []
    assert_contract(o, OS_ERROR)
    assert "read-only" in o.err.lower(), o.describe()


@pytest.mark.parametrize("name, expect", _fault_cases("fsize-limit"))
def test_file_size_limit(tmp_path, name, expect):
    d = _case_dir(tmp_path)
    out = d / "out"
    out.mkdir()
    before = snapshot(d)
    o = run_forked(_argv(name, out), d, timeout=40, fsize=1000)
    assert_contract(o, OS_ERROR)
    assert snapshot(d) == before


@pytest.mark.parametrize(
    "argv, expect",
    [
        case(["solve", "-p", "16-cell", "-o", "r.json"], "oserror", "deleted-cwd:solve -o"),
        case(
            ["interpolate", "../route.json", "-n", "9", "-T", "5", "-o", "s.csv"],
            "oserror",
            "deleted-cwd:interpolate",
        ),
        case(["polytopes"], "ok", "deleted-cwd:polytopes"),
    ],
)
def test_deleted_working_directory(tmp_path, argv, expect):
    d = _case_dir(tmp_path)
    gone = d / "gone"
    gone.mkdir()
    import shlex
    import sys

    from cli_harness import CLI

    cmd = f"cd {shlex.quote(str(gone))} && rmdir {shlex.quote(str(gone))} && exec " + " ".join(
        shlex.quote(a) for a in [sys.executable, "-c", CLI, *argv]
    )
    r = subprocess.run(["sh", "-c", cmd], capture_output=True, text=True, timeout=30)
    assert "Traceback" not in r.stderr, r.stderr
    if expect == "ok":
        assert r.returncode == 0, r.stderr
    else:
        assert r.returncode == OS_ERROR, r.stderr
        assert len(r.stderr.strip().splitlines()) == 1, r.stderr


# ----------------------------------------------------------------------------------- stdout
STDOUT_COMMANDS = {
    "polytopes": ["polytopes"],
    "table1": ["table1"],
    "solve": ["solve", "-p", "16-cell"],
    "enumerate": ["enumerate", "-p", "16-cell"],
    "estimate": ["estimate", "-p", "16-cell", "-n", "100"],
    "validate": ["validate", "route.json"],
}


def _stdout_cases():
    # fresh interpreters (about a second each): a few commands per fault
    out = [case(("dev-full", c), "oserror", f"stdout-dev-full:{c}") for c in STDOUT_COMMANDS]
    out += [case(("closed", c), "oserror", f"stdout-closed:{c}") for c in ("polytopes", "solve")]
    out += [
        case((mode, c), "ok", f"stdout-encoding-{mode}:{c}")
        for mode, commands in (("ascii", ("table1", "solve", "validate")), ("lc-all-c", ("solve",)))
        for c in commands
    ]
    return out


@pytest.mark.parametrize("spec, expect", _stdout_cases())
def test_stdout(tmp_path, spec, expect):
    mode, name = spec
    d = _case_dir(tmp_path)
    argv = STDOUT_COMMANDS[name]
    env = {}
    kw = {}
    if mode == "dev-full":
        kw["stdout"] = open("/dev/full", "wb")  # noqa: SIM115
    elif mode == "closed":
        kw["close_stdout"] = True
    elif mode == "ascii":
        env = {"PYTHONIOENCODING": "ascii"}
    else:
        env = {
            "LC_ALL": "C",
            "LANG": "C",
            "PYTHONUTF8": "0",
            "PYTHONCOERCECLOCALE": "0",
            "PYTHONIOENCODING": "",
        }
    o = run_process(argv, d, env=env, timeout=40, **kw)
    if expect == "oserror":
        assert_contract(o, OS_ERROR)
    else:
        assert_contract(o, 0, lines=0)
        o.out.decode("ascii")  # what was printed is plain ASCII
        assert o.out.strip()


@pytest.mark.parametrize(
    "argv, expect",
    [
        case(["solve", "--bogus"], 2, "stderr-closed:usage error"),
        case(["solve", "-p", "16-cell", "--start", "99"], 2, "stderr-closed:label out of range"),
        case(["validate", "c_steps.json"], 1, "stderr-closed:verdict invalid"),
        case(["solve", "-p", "16-cell", "-o", "r.json"], 0, "stderr-closed:solve -o"),
    ],
)
def test_stderr_closed_keeps_the_exit_status(tmp_path, argv, expect):
    # 2>&-: the one line has nowhere to go, but the status is still the contract's (it was 1,
    # the status of a verdict, for every command, and 0 runs ended 1 too)
    from routesearch.io.routefile import load_route

    d = _case_dir(tmp_path)
    make(d, "c_steps.json")
    o = run_process(argv, d, close_stderr=True, timeout=40)
    assert not o.timed_out and o.rc == expect, o.describe()
    if "-o" in argv:  # the file opened where stderr was is the route file, intact
        assert load_route(d / "r.json").labels


@pytest.mark.parametrize(
    "fmt, expect",
    [
        case("jsonl", "pipe", "stdout-broken-pipe:jsonl"),
        case("csv", "pipe", "stdout-broken-pipe:csv"),
    ],
)
def test_broken_pipe(tmp_path, fmt, expect):
    d = _case_dir(tmp_path)
    p = popen(["enumerate", "-p", "24-cell", "-f", fmt], d)
    p.stdout.readline()
    p.stdout.close()
    try:
        _, err = p.communicate(timeout=30)
    except subprocess.TimeoutExpired:
        p.kill()
        raise
    err = err.decode()
    assert "Traceback" not in err and err.strip() == "", err
    assert p.returncode == 128 + signal.SIGPIPE, (p.returncode, err)


# ---------------------------------------------------------------------------------- signals
def _wait_for(pred, timeout=30.0, proc=None):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if pred():
            return True
        if proc is not None and proc.poll() is not None:
            return False
        time.sleep(0.02)
    return False


def _parts(d):
    return [p for p in os.listdir(d) if p.endswith(".part") or p.startswith(".report-staging")]


def _random_set(d, n, seed):
    q = np.random.default_rng(seed).normal(size=(n, 4))
    q /= np.linalg.norm(q, axis=1)[:, None]
    np.savetxt(d / f"r{n}.csv", q, delimiter=",", header="w,x,y,z", comments="")
    return f"r{n}.csv"


def _group_left(pgid: int, wait: float = 5.0) -> bool:
    """Whether a process of group ``pgid`` is still there ``wait`` seconds after its leader
    ended (a worker or helper process the command started and did not stop)."""

    def gone() -> bool:
        try:
            os.killpg(pgid, 0)
        except ProcessLookupError:
            return True
        return False

    return not _wait_for(gone, timeout=wait)


def _signal_run(d, argv, sig, *, ready, delay=0.3, timeout=30.0):
    # its own process group: what it started is found by the group id, and the signal goes
    # to the command alone (as with kill PID)
    p = popen(argv, d, stdout=subprocess.PIPE, start_new_session=True)
    started = ready is None or _wait_for(ready, proc=p)
    time.sleep(delay)
    t_sig = time.monotonic()
    if p.poll() is None:
        p.send_signal(sig)
    try:
        out, err = p.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        p.kill()
        out, err = p.communicate()
    assert not _group_left(p.pid), "a process the command started outlived it"
    return (
        p.returncode,
        out.decode(errors="replace"),
        err.decode(errors="replace"),
        (time.monotonic() - t_sig),
        started,
    )


SIGNALS = [("SIGINT", signal.SIGINT, 130), ("SIGTERM", signal.SIGTERM, 143)]


@pytest.mark.parametrize(
    "sig, expect",
    [case(s, rc, f"signal:solve {name}") for name, s, rc in SIGNALS],
)
def test_signal_solve(tmp_path, sig, expect):
    d = _case_dir(tmp_path)
    # 500 random orientations: the exact solver is still searching (first route, Held-Karp
    # bound or branch-and-cut) when the signal comes 4 s in (60 were proved in 0.25 s), and the
    # interpreter has started even on a loaded machine; --quiet: no progress line on stderr
    qf = _random_set(d, 500, 1)
    argv = ["solve", "-q", qf, "--quiet", "--time-limit", "30", "-o", "r.json"]
    rc, out, err, after, _ = _signal_run(d, argv, sig, ready=None, delay=4.0)
    assert "Traceback" not in err, err
    assert rc == expect, (rc, out, err)
    assert after < 5, f"took {after:.1f} s to stop after the signal"
    assert len(err.strip().splitlines()) == 1, err
    assert "interrupt" in err.lower() or "terminated" in err.lower(), err
    assert "time limit" not in out
    assert not _parts(d)
    if (d / "r.json").exists():  # whatever was written is complete and says it was interrupted
        route = json.loads((d / "r.json").read_text())
        assert route["status"] != "OPTIMAL" and "interrupt" in route["proof"].lower()


@pytest.mark.parametrize(
    "sig, expect",
    [case(s, rc, f"signal:interpolate {name}") for name, s, rc in SIGNALS],
)
def test_signal_interpolate(tmp_path, sig, expect):
    d = _case_dir(tmp_path)
    argv = ["interpolate", "route.json", "-n", "1500000", "-T", "5", "-o", "s.csv"]
    rc, out, err, after, started = _signal_run(d, argv, sig, ready=lambda: _parts(d))
    assert started, err
    assert "Traceback" not in err, err
    assert rc == expect, (rc, err)
    assert len(err.strip().splitlines()) == 1, err
    assert not (d / "s.csv").exists() and not _parts(d)


@pytest.mark.parametrize(
    "sig, expect",
    [case(s, rc, f"signal:enumerate-stdout {name}") for name, s, rc in SIGNALS],
)
def test_signal_enumerate_stdout(tmp_path, sig, expect):
    d = _case_dir(tmp_path)
    p = popen(["enumerate", "-p", "24-cell"], d, stdout=subprocess.PIPE)
    assert p.stdout.readline()
    p.send_signal(sig)
    out, err = p.communicate(timeout=30)
    err = err.decode()
    assert "Traceback" not in err, err
    assert p.returncode == expect, (p.returncode, err)
    assert len(err.strip().splitlines()) == 1, err
    assert out.endswith(b"\n"), "the output stops in the middle of a route"
    assert sorted(json.loads(out.rstrip(b"\n").split(b"\n")[-1])) == list(range(1, 13))


@pytest.mark.parametrize(
    "sig, expect",
    [case(s, rc, f"signal:enumerate-force {name}") for name, s, rc in SIGNALS],
)
def test_signal_enumerate_force_keeps_old_file(tmp_path, sig, expect):
    d = _case_dir(tmp_path)
    (d / "x.jsonl").write_text("[1, 2, 3]\n")
    argv = ["enumerate", "-p", "24-cell", "--quiet", "-o", "x.jsonl", "--force"]
    rc, out, err, after, started = _signal_run(d, argv, sig, ready=lambda: _parts(d))
    assert started, err
    assert "Traceback" not in err and rc == expect, (rc, err)
    assert len(err.strip().splitlines()) == 1, err
    assert (d / "x.jsonl").read_text() == "[1, 2, 3]\n", "the earlier file was replaced"
    assert not _parts(d)
    partial = [p for p in os.listdir(d) if "partial" in p]
    for name in partial:  # a partial listing says so in its name, and holds complete routes
        lines = (d / name).read_text().splitlines()
        assert all(sorted(json.loads(x)) == list(range(1, 13)) for x in lines[-3:])


@pytest.mark.parametrize(
    "sig, expect",
    [case(s, rc, f"signal:enumerate-new {name}") for name, s, rc in SIGNALS],
)
def test_signal_enumerate_partial_is_marked(tmp_path, sig, expect):
    d = _case_dir(tmp_path)
    argv = ["enumerate", "-p", "24-cell", "--quiet", "-o", "x.jsonl"]
    rc, out, err, after, started = _signal_run(d, argv, sig, ready=lambda: _parts(d))
    assert started, err
    assert "Traceback" not in err and rc == expect, (rc, err)
    assert not (d / "x.jsonl").exists(), "a partial listing under the final name"
    assert not _parts(d)


@pytest.mark.parametrize(
    "sig, expect",
    [case(s, rc, f"signal:report {name}") for name, s, rc in SIGNALS],
)
def test_signal_report(tmp_path, sig, expect):
    d = _case_dir(tmp_path)
    argv = ["report", "--fast", "--quiet", "--out", "rep"]
    rc, out, err, after, started = _signal_run(
        d, argv, sig, ready=lambda: (d / "rep").exists(), delay=1.0
    )
    assert "Traceback" not in err and rc == expect, (rc, err)
    assert len(err.strip().splitlines()) == 1, err
    assert not (d / "rep").exists() or not os.listdir(d / "rep"), os.listdir(d / "rep")


class _InterruptedImport:
    """A meta-path finder that answers the import of ``name`` with a Ctrl-C."""

    def __init__(self, name):
        self.name = name

    def find_spec(self, fullname, path=None, target=None):
        if fullname == self.name:
            raise KeyboardInterrupt
        return None


@pytest.mark.parametrize(
    "module, expect",
    [
        case("routesearch.cli.guard", "one line", "signal:ctrl-c importing the guard"),
        case("routesearch.cli.report", "one line", "signal:ctrl-c importing a subcommand"),
    ],
)
def test_ctrl_c_while_starting_is_one_line(monkeypatch, capsys, module, expect):
    # the subcommands' imports (numpy, scipy) took most of the start-up, before the guard: a
    # Ctrl-C there (to a pipeline such as `enumerate | head`, just started) printed a traceback
    import sys

    from routesearch.cli.main import main

    monkeypatch.delitem(sys.modules, module, raising=False)
    monkeypatch.setattr(sys, "meta_path", [_InterruptedImport(module), *sys.meta_path])
    assert main(["polytopes"]) == 130
    out, err = capsys.readouterr()
    assert out == "" and len(err.splitlines()) == 1 and err.startswith("routesearch: interrupted")


def test_ctrl_c_to_a_whole_pipeline(tmp_path):
    # Ctrl-C in a terminal signals every process of the pipeline: head ends, enumerate is
    # writing into a pipe whose reader is going; one line or none (a broken pipe), no traceback
    import shlex
    import sys

    from cli_harness import CLI

    argv = [sys.executable, "-c", CLI, "enumerate", "-p", "24-cell"]
    cli = " ".join(shlex.quote(a) for a in argv)
    out = tmp_path / "head.out"
    p = subprocess.Popen(
        ["sh", "-c", f"{cli} | head -n 100000000 > {shlex.quote(str(out))}"],
        stderr=subprocess.PIPE,
        start_new_session=True,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    assert _wait_for(lambda: out.exists() and out.stat().st_size > 0, proc=p), "no output"
    os.killpg(p.pid, signal.SIGINT)
    _, err = p.communicate(timeout=30)
    err = err.decode()
    assert "Traceback" not in err and "Exception ignored" not in err, err
    assert len(err.splitlines()) <= 1, err
    assert all(line.startswith("routesearch: interrupted") for line in err.splitlines()), err


# ----------------------------------------------------------------------- races and leftovers
@pytest.mark.parametrize(
    "suffix, expect",
    [
        case(".csv", "race", "concurrent:interpolate csv"),
    ],
)
def test_concurrent_writers(tmp_path, suffix, expect):
    d = _case_dir(tmp_path)
    target = "same" + suffix

    def argv(duration):
        return ["interpolate", "route.json", "-n", "60000", "-T", str(duration), "-o", target]

    a = start_forked(argv(5), d, tag="a")
    assert _wait_for(lambda: _parts(d), timeout=30), "the first writer never started writing"
    b = start_forked(argv(7), d, tag="b")
    oa, ob = finish_forked(a, timeout=60), finish_forked(b, timeout=60)
    for o in (oa, ob):
        assert "Traceback" not in o.err and not o.timed_out, o.describe()
    assert sorted([oa.rc, ob.rc]) == [0, 2], (oa.describe(), ob.describe())
    winner, loser = (oa, ob) if oa.rc == 0 else (ob, oa)
    assert len(loser.err_lines) == 1, loser.describe()
    text = (d / target).read_text()
    t_end = (
        float(text.strip().splitlines()[-1].split(",")[0])
        if suffix == ".csv"
        else (json.loads(text)["t"][-1])
    )
    assert t_end == (5.0 if winner is oa else 7.0)
    assert not _parts(d)


@pytest.mark.parametrize("what, expect", [case("stale", "stale", "stale-temporary:kill -9")])
def test_killed_run_leaves_nothing_the_next_run_keeps(tmp_path, what, expect):
    d = _case_dir(tmp_path)
    p = popen(
        ["interpolate", "route.json", "-n", "1500000", "-T", "5", "-o", "s.csv"],
        d,
        stdout=subprocess.DEVNULL,
    )
    assert _wait_for(lambda: _parts(d), proc=p)
    p.kill()
    p.wait()
    o = run_forked(["interpolate", "route.json", "-n", "10", "-T", "5", "-o", "s.csv"], d)
    assert_contract(o, 0, lines=None)
    assert not _parts(d), "the killed run's temporary file is still there"


# ------------------------------------------------------------------------------- time limit
@pytest.mark.parametrize(
    "n, limit, expect",
    [
        case(300, 4.0, "wallclock", "time-limit:solve 300 orientations"),
        case(1000, 5.0, "wallclock", "time-limit:solve 1000 orientations"),
    ],
)
def test_time_limit_is_wall_clock(tmp_path, n, limit, expect):
    d = _case_dir(tmp_path)
    qf = _random_set(d, n, 7)
    o = run_process(["solve", "-q", qf, "--time-limit", str(limit)], d, timeout=60)
    assert_contract(o, 0, lines=None)
    # the promise counts from the process's start: interpreter start-up, imports, set-up,
    # the solve and printing (0.3 s kept for it and the exit) within the limit; the margin
    # is for the interpreter's teardown on a loaded machine
    solve_time = float(re.search(rb"time: ([\d.]+) s", o.out).group(1))
    assert solve_time < limit, f"--time-limit {limit}: the solve took {solve_time:.1f} s"
    assert o.seconds < limit + 2.0, f"--time-limit {limit} took {o.seconds:.1f} s in all"


@pytest.mark.parametrize(
    "argv, limit",
    [
        # 6 s, not 2: start-up alone took 1.74 s under a loaded test run, and a limit the
        # command cannot keep is refused
        case(["enumerate", "-p", "120-cell", "--rank", "turning"], 6.0, "time-limit:ranking"),
    ],
)
def test_time_limit_of_a_ranking_is_wall_clock(tmp_path, argv, limit):
    # enumerate --rank turning on a set too large to list searches with CP-SAT under the limit,
    # counted from the process's start (it also imported the motion package it did not use)
    d = _case_dir(tmp_path)
    o = run_process([*argv, "--time-limit", str(limit)], d, timeout=60)
    assert_contract(o, 0, lines=None)
    assert f"time limit {limit:g} s".encode() in o.out, o.describe()
    assert o.seconds < limit + 8.0, f"--time-limit {limit} took {o.seconds:.1f} s in all"


@pytest.mark.parametrize(
    "cmd, expect",
    [
        case(["enumerate", "--count-only"], "bounded", "huge-set:enumerate 100,000 orientations"),
    ],
)
def test_huge_orientation_set_is_bounded(tmp_path, cmd, expect):
    """100,000 orientations: read and checked in O(n log n), then served or refused in one
    line (a refusal naming the limit, or out of memory), never a crash or a hang."""
    d = _case_dir(tmp_path)
    qf = _random_set(d, 100_000, 11)
    o = run_forked([cmd[0], "-q", qf, *cmd[1:]], d, timeout=60)
    assert_contract(o, (0, 2, OS_ERROR), lines=None)
    assert len(o.err_lines) <= 1, o.describe()
