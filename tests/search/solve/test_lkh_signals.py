"""A signal that stops a search while LKH-3 runs in its forked child: the parent answers it
alone, and no LKH process outlives the search or prints anything."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
import time

import pytest

pytest.importorskip("elkai")

# A set big enough that LKH is still running when the signal comes, in a child started with
# the command's own SIGTERM handler (which raises in whatever process it runs).
SCRIPT = textwrap.dedent(
    """
    import sys, time
    from routesearch.core.grids import random_orientations
    from routesearch.io.outputs import terminate_as_exception
    from routesearch.search.solve.exact.costs import tour_costs
    from routesearch.search.solve.exact.primal import lkh_tour

    costs = tour_costs(n=800, closed=True, start=None, end=None, q=random_orientations(800, 3))
    terminate_as_exception()
    print("ready", flush=True)
    try:
        lkh_tour(costs, budget=60.0)
    except BaseException as exc:
        print(type(exc).__name__, flush=True)
        sys.exit(0)
    print("finished", flush=True)
    """
)


def _running(pid: int) -> bool:
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().split()[2] != "Z"
    except OSError:
        return False


def _children(pid: int) -> list[int]:
    try:
        with open(f"/proc/{pid}/task/{pid}/children") as f:
            return [int(x) for x in f.read().split()]
    except OSError:
        return []


@pytest.mark.parametrize(
    "sig, raised", [(signal.SIGTERM, "Terminated"), (signal.SIGINT, "KeyboardInterrupt")]
)
def test_a_signal_during_lkh_reaches_the_parent_alone_and_leaves_no_child(sig, raised):
    p = subprocess.Popen(
        [sys.executable, "-c", SCRIPT], stdout=subprocess.PIPE, stderr=subprocess.PIPE
    )
    assert p.stdout.readline().strip() == b"ready"
    for _ in range(600):  # wait until LKH's child has started
        kids = _children(p.pid)
        if kids:
            break
        time.sleep(0.05)
    else:
        p.kill()
        pytest.fail("LKH's child process never started")
    time.sleep(0.3)
    os.kill(p.pid, sig)
    out, err = p.communicate(timeout=30)
    assert out.decode().split() == [raised], (out, err)
    assert b"Traceback" not in err, err.decode()
    assert not [kid for kid in kids if _running(kid)], "an LKH process outlived the search"
