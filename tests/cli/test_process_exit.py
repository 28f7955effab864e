"""How a command-line process ends (routesearch.cli.main.leave): its status, its output all
written, its unfinished temporary files removed, without the interpreter's teardown.

Independent references: the operating system's view of the child process (exit status, bytes
on its pipes, files left in its directory), and an ``atexit`` handler that would run only under
the interpreter's teardown.
"""

from __future__ import annotations

import subprocess
import sys
import textwrap


def _child(tmp_path, body: str) -> subprocess.CompletedProcess:
    code = textwrap.dedent(body).format(tmp=str(tmp_path))
    return subprocess.run([sys.executable, "-c", code], capture_output=True, timeout=60)


def test_leave_keeps_the_status_and_the_output_and_skips_the_teardown(tmp_path):
    done = _child(
        tmp_path,
        """
        import atexit, pathlib, sys
        from routesearch.cli.main import leave
        atexit.register(lambda: pathlib.Path("{tmp}/teardown-ran").touch())
        sys.stdout.write("x" * 100000)  # buffered, not yet written
        sys.stderr.write("a note\\n")
        leave(3)
        """,
    )
    assert done.returncode == 3
    assert done.stdout == b"x" * 100000 and done.stderr == b"a note\n"
    assert not (tmp_path / "teardown-ran").exists()


def test_leave_removes_an_unfinished_output(tmp_path):
    done = _child(
        tmp_path,
        """
        from routesearch.cli.main import leave
        from routesearch.io.outputs import safe_output
        out = safe_output("{tmp}/route.json")
        fh = out.__enter__()  # a write that never finished
        fh.write("{{")
        leave(143)
        """,
    )
    assert done.returncode == 143, done.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == []


def test_leave_with_stdout_closed_still_exits_with_its_status(tmp_path):
    done = _child(
        tmp_path,
        """
        import os, sys
        from routesearch.cli.main import leave
        sys.stdout.write("lost")
        os.close(1)
        leave(4)
        """,
    )
    assert done.returncode == 4
    assert b"Traceback" not in done.stderr
