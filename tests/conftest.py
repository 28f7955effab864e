import atexit
import contextlib
import os
import shutil
import signal
import sys
import tempfile
from pathlib import Path


def _private_numba_cache() -> None:
    """Give this pytest-xdist worker a numba cache directory of its own.

    numba's cache is not safe for processes compiling the same function at once: two workers
    appending signatures to one index number their compiled files alike, and a later load takes
    another signature's machine code (a segmentation fault on import, in every process after).
    Each worker therefore writes only its own directory, seeded with the orix functions
    ``make test`` compiled beforehand (``tests/numba_seed.py`` into ``.venv/numba-seed``). This
    has to run before anything imports numba, hence here, at the top of the first conftest.
    """
    worker = os.environ.get("PYTEST_XDIST_WORKER")
    run = os.environ.get("PYTEST_XDIST_TESTRUNUID")
    if not worker or not run:
        return  # one process: nothing compiles concurrently
    cache = Path(tempfile.gettempdir()) / f"routesearch-numba-{run}" / worker
    seed = Path(sys.prefix) / "numba-seed"
    if seed.is_dir():
        shutil.copytree(seed, cache, dirs_exist_ok=True)
    cache.mkdir(parents=True, exist_ok=True)
    os.environ["NUMBA_CACHE_DIR"] = str(cache)  # subprocesses of the tests inherit it
    atexit.register(_remove_cache, cache)


def _remove_cache(cache: Path) -> None:
    shutil.rmtree(cache, ignore_errors=True)
    with contextlib.suppress(OSError):  # the other workers' directories may still be there
        cache.parent.rmdir()


_private_numba_cache()


def _interrupts_as_from_a_terminal() -> None:
    """Let SIGINT raise KeyboardInterrupt in this process, as it does from a terminal.

    A shell starts a background job (``make test &``, ``nohup``) with SIGINT ignored, and Python
    then leaves it ignored: the tests that send SIGINT to their own process would see nothing
    happen (and the workers of pytest-xdist inherit the same). The suite is about what the
    tool does when interrupted, not about how it was started.
    """
    if signal.getsignal(signal.SIGINT) is signal.SIG_IGN:
        signal.signal(signal.SIGINT, signal.default_int_handler)


_interrupts_as_from_a_terminal()

import pytest  # noqa: E402
from hypothesis import settings  # noqa: E402

from routesearch.core.polytopes import POLYTOPES  # noqa: E402

# No per-example deadline: tests assert properties, never timings (a deadline fails a correct
# test on a loaded machine). Derandomised so every run checks the same examples.
settings.register_profile("routesearch", deadline=None, derandomize=True)
settings.load_profile("routesearch")


SMALL = ("16-cell", "tesseract", "24-cell")


@pytest.fixture(params=list(POLYTOPES))
def polytope(request):
    return request.param


@pytest.fixture(scope="session")
def fast_report(tmp_path_factory):
    """One fast report build (no 600-/120-cell solves, no GIF) for every test that reads one
    (:func:`helpers.build_fast_report`).

    Tests using it carry ``pytest.mark.xdist_group("report")``: they run on one process, so the
    report is built once per test run.
    """
    from helpers import build_fast_report

    out = tmp_path_factory.mktemp("report") / "reports"
    return out, build_fast_report(out)


def pytest_collection_modifyitems(items):
    """The audit's doctests run the whole audit (cached per process): on the process of the
    audit tests' group, once, instead of again on another."""
    for item in items:
        if item.nodeid.startswith("routesearch/study/audit/"):
            item.add_marker(pytest.mark.xdist_group("audit"))
