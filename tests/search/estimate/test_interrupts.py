"""A signal that stops an estimate comes out as itself, never as numba's SystemError."""

from __future__ import annotations

import signal

import networkx as nx
import numpy as np
import pytest

from routesearch.search.estimate import EstimateOptions, estimate_path_count


class Stop(BaseException):  # noqa: N818 - stands for KeyboardInterrupt / Terminated
    """What a signal handler raises."""


def _stop(signum, frame):
    raise Stop


@pytest.fixture
def alarm():
    previous = signal.signal(signal.SIGALRM, _stop)
    yield lambda seconds: signal.setitimer(signal.ITIMER_REAL, seconds)
    signal.setitimer(signal.ITIMER_REAL, 0)
    signal.signal(signal.SIGALRM, previous)


# a signal landing in a weakref or gc callback is ignored there (and reported unraisable)
@pytest.mark.filterwarnings("ignore::pytest.PytestUnraisableExceptionWarning")
def test_a_signal_inside_the_compiled_kernels_is_raised_as_itself(alarm):
    # a handler raising while numba's dispatcher calls or returns from a kernel made CPython
    # report "SystemError: CPUDispatcher(...) returned a result with an exception set" in
    # about 1 of 40 of these interruptions
    torus = nx.to_numpy_array(nx.grid_2d_graph(5, 6, periodic=True)).astype(bool)
    estimate_path_count(torus, EstimateOptions(population=20, samples=400, workers=1))
    outcomes = set()
    for trial in range(150):
        alarm(0.001 + (trial % 20) * 0.001)
        try:
            estimate_path_count(
                torus, EstimateOptions(population=200, samples=20_000, seed=trial, workers=1)
            )
            outcomes.add("finished")  # the signal came after, or inside a gc callback (ignored)
        except Stop:
            outcomes.add("stopped")
        except SystemError:
            outcomes.add("SystemError")
        finally:
            alarm(0)
    assert "stopped" in outcomes and "SystemError" not in outcomes


def test_other_system_errors_are_left_alone(monkeypatch):
    from routesearch.search.estimate import api

    def broken(*args):
        raise SystemError("a genuine one")

    monkeypatch.setattr(api, "_estimate_now", broken)
    with pytest.raises(SystemError, match="genuine"):
        estimate_path_count(np.ones((3, 3), dtype=bool) & ~np.eye(3, dtype=bool))
