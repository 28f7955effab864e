"""Run the command line as a process and check the contract on what it left behind.

Two runners:

``run_forked``
    The command in a child forked from a fork server that has imported routesearch once
    (milliseconds per case instead of a fresh interpreter), with its own working directory,
    stdin ``/dev/null``, stdout and stderr to files, default SIGINT/SIGTERM, an address-space
    limit (bounded memory: an allocation past it is a MemoryError, which the contract treats as
    a crash) and a wall-clock timeout (bounded time: the child is killed and the case fails).
``run_process``
    A fresh ``python -c 'from routesearch.cli import main ...'``, for what depends on the
    interpreter's own start-up and exit (stdout encoding, closed or full stdout, signals).

The contract every failing case must show (``assert_refused``): the expected exit status, exactly
one line on stderr that starts with ``routesearch:``, no traceback, and the directory exactly as
it was (no new, changed or temporary file).
"""

from __future__ import annotations

import contextlib
import hashlib
import multiprocessing
import os
import re
import resource
import signal
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

#: Address space a case may add to the fork server's (bytes).
MEMORY_LIMIT = 1536 * 1024 * 1024
CLI = "import sys; from routesearch.cli import main; sys.exit(main())"

_CTX = None
#: Imported once by the fork server, so that no case pays for them (the commands import them
#: lazily; ortools and pandas alone take seconds on a loaded machine).
PRELOAD = [
    "numpy",
    "scipy.spatial",
    "scipy.sparse.csgraph",
    "scipy.spatial.transform",
    "jsonschema",
    "pandas",
    "ortools.sat.python.cp_model",
    "routesearch.cli",
    "routesearch.search.solve",
    "routesearch.search.counting",
    "routesearch.search.estimate",
    "routesearch.io.routefile",
    "routesearch.io.listing_files",
    "routesearch.motion.interpolate",
    "cli_harness",
]


def _context():
    global _CTX
    if _CTX is None:
        ctx = multiprocessing.get_context("forkserver")
        ctx.set_forkserver_preload(PRELOAD)
        _CTX = ctx
    return _CTX


@dataclass
class Outcome:
    """What a case did: exit status, output, time, and whether it had to be killed."""

    rc: int | None
    out: bytes
    err: str
    seconds: float
    timed_out: bool

    @property
    def err_lines(self) -> list[str]:
        return [ln for ln in self.err.splitlines() if ln.strip()]

    def describe(self) -> str:
        return (
            f"rc={self.rc} timed_out={self.timed_out} {self.seconds:.2f}s\n"
            f"stderr: {self.err[-1500:]}\nstdout: {self.out[-300:]!r}"
        )


def _vm_size() -> int:
    with open("/proc/self/status") as fh:
        for line in fh:
            if line.startswith("VmSize:"):
                return int(line.split()[1]) * 1024
    return 0


def _child(argv, cwd, out_path, err_path, memory, fsize):  # pragma: no cover - in the child
    import io
    import traceback

    signal.signal(signal.SIGINT, signal.default_int_handler)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    signal.signal(signal.SIGCHLD, signal.SIG_DFL)
    os.chdir(cwd)
    fd_in = os.open(os.devnull, os.O_RDONLY)
    fd_out = os.open(out_path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
    fd_err = os.open(err_path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
    for src, dst in ((fd_in, 0), (fd_out, 1), (fd_err, 2)):
        os.dup2(src, dst)
        os.close(src)
    sys.stdin = open(0, closefd=False)  # noqa: SIM115
    sys.stdout = io.TextIOWrapper(io.FileIO(1, "w", closefd=False), encoding="utf-8")
    sys.stderr = io.TextIOWrapper(
        io.FileIO(2, "w", closefd=False),
        encoding="utf-8",
        errors="backslashreplace",
        line_buffering=True,
    )
    if memory:
        limit = _vm_size() + memory
        resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
    if fsize is not None:
        resource.setrlimit(resource.RLIMIT_FSIZE, (fsize, fsize))
    from routesearch.cli import main

    try:
        rc = main(list(argv))
    except SystemExit as exc:
        code = exc.code
        if code is None:
            rc = 0
        elif isinstance(code, int):
            rc = code
        else:
            sys.stderr.write(f"{code}\n")
            rc = 1
    except BaseException:
        traceback.print_exc()
        rc = 1
    try:
        sys.stdout.flush()
    except BaseException:
        traceback.print_exc()
        rc = 120  # what the interpreter does when flushing stdout at exit fails
    with contextlib.suppress(BaseException):
        sys.stderr.flush()
    os._exit(int(rc) & 0xFF)


def start_forked(argv, cwd, *, memory=MEMORY_LIMIT, fsize=None, tag="case"):
    """Start a forked case; returns (process, out_path, err_path, t0)."""
    ctx = _context()
    cwd = Path(cwd).resolve()
    out_path = cwd.parent / f".{cwd.name}.{tag}.out"
    err_path = cwd.parent / f".{cwd.name}.{tag}.err"
    p = ctx.Process(
        target=_child, args=(list(argv), str(cwd), str(out_path), str(err_path), memory, fsize)
    )
    t0 = time.monotonic()
    p.start()
    return p, out_path, err_path, t0


def finish_forked(handle, *, timeout: float) -> Outcome:
    p, out_path, err_path, t0 = handle
    p.join(timeout)
    timed_out = p.is_alive()
    if timed_out:
        p.kill()
        p.join(10)
    rc = p.exitcode
    if rc is not None and rc < 0:
        rc = 128 - rc  # killed by a signal: the shell's convention
    out = out_path.read_bytes() if out_path.exists() else b""
    err = err_path.read_text(errors="replace") if err_path.exists() else ""
    return Outcome(rc, out, err, time.monotonic() - t0, timed_out)


def run_forked(argv, cwd, *, timeout: float = 20.0, memory=MEMORY_LIMIT, fsize=None) -> Outcome:
    """Run ``routesearch ARGV`` in ``cwd`` in a forked child (see the module docstring)."""
    return finish_forked(start_forked(argv, cwd, memory=memory, fsize=fsize), timeout=timeout)


def _preexec(fsize=None, close=()):
    def fn():  # pragma: no cover - in the child
        # `make test &` starts the suite with SIGINT ignored; the child must see it.
        signal.signal(signal.SIGINT, signal.SIG_DFL)
        signal.signal(signal.SIGTERM, signal.SIG_DFL)
        for fd in close:
            os.close(fd)
        if fsize is not None:
            resource.setrlimit(resource.RLIMIT_FSIZE, (fsize, fsize))

    return fn


def popen(
    argv,
    cwd,
    *,
    env=None,
    stdout=subprocess.PIPE,
    fsize=None,
    close_stdout=False,
    close_stderr=False,
    **kw,
) -> subprocess.Popen:
    """Start ``routesearch ARGV`` as a fresh interpreter (``close_stdout``: as with ``>&-``,
    ``close_stderr``: as with ``2>&-``)."""
    full_env = dict(os.environ)
    full_env.update(env or {})
    full_env = {k: v for k, v in full_env.items() if v != ""}
    if close_stdout:
        stdout = subprocess.DEVNULL
    return subprocess.Popen(
        [sys.executable, "-c", CLI, *argv],
        cwd=cwd,
        env=full_env,
        stdin=subprocess.DEVNULL,
        stdout=stdout,
        stderr=subprocess.PIPE,
        preexec_fn=_preexec(fsize, (1,) * close_stdout + (2,) * close_stderr),
        **kw,
    )


def run_process(argv, cwd, *, timeout: float = 30.0, **kw) -> Outcome:
    """Run ``routesearch ARGV`` as a fresh interpreter and wait for it."""
    t0 = time.monotonic()
    p = popen(argv, cwd, **kw)
    try:
        out, err = p.communicate(timeout=timeout)
        timed_out = False
    except subprocess.TimeoutExpired:
        p.kill()
        out, err = p.communicate()
        timed_out = True
    rc = p.returncode if p.returncode >= 0 else 128 - p.returncode
    return Outcome(rc, out or b"", err.decode(errors="replace"), time.monotonic() - t0, timed_out)


def snapshot(*dirs) -> dict:
    """Every entry under ``dirs``: name -> (kind, size, content hash); special files by kind."""
    out = {}
    for d in dirs:
        for root, dirnames, files in os.walk(d):
            for name in dirnames + files:
                p = os.path.join(root, name)
                st = os.lstat(p)
                key = os.path.relpath(p, d)
                if os.path.islink(p):
                    out[key] = ("link", os.readlink(p))
                elif os.path.isfile(p) and st.st_size > 8 << 20:  # big (sparse) inputs
                    out[key] = ("file", st.st_size, st.st_mtime_ns)
                elif os.path.isfile(p):
                    h = hashlib.blake2b(Path(p).read_bytes(), digest_size=16).hexdigest()
                    out[key] = ("file", st.st_size, h)
                else:
                    out[key] = ("special", st.st_mode)
    return out


def assert_contract(o: Outcome, rc: int | tuple[int, ...], *, lines: int | None = 1) -> None:
    """Exit status ``rc``, ``lines`` stderr lines starting ``routesearch:``, no traceback."""
    want = (rc,) if isinstance(rc, int) else rc
    assert not o.timed_out, "did not finish in time: " + o.describe()
    assert "Traceback" not in o.err, o.describe()
    assert o.rc in want, o.describe()
    if lines is not None:
        assert len(o.err_lines) == lines, o.describe()
        if lines:
            assert o.err_lines[0].startswith("routesearch"), o.describe()


def case(*values_and_id):
    """``pytest.param(*values, id=case_id)``, with runs of 25 or more digits in the id shortened
    (a case of a 400-digit number keeps a readable id)."""
    import pytest

    *values, case_id = values_and_id
    case_id = re.sub(r"\d{25,}", lambda m: f"<{len(m.group())} digits>", case_id)
    return pytest.param(*values, id=case_id)


def run_main(cwd, *argv) -> tuple[int, str, str]:
    """``routesearch ARGV`` in this process, in directory ``cwd``: (status, stdout, stderr).

    For commands that succeed (fast, no fork); refusals go through :func:`run_forked`, which
    checks the whole exit contract.
    """
    import io

    from routesearch.cli.main import main

    out, err = io.StringIO(), io.StringIO()
    here = os.getcwd()
    os.chdir(cwd)
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            rc = main([str(a) for a in argv])
    finally:
        os.chdir(here)
    return rc, out.getvalue(), err.getvalue()
