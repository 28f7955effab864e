import contextlib

import pytest
from hypothesis import settings

from routesearch.core.polytopes import POLYTOPES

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


def pytest_configure(config):
    """In the controlling process, before pytest-xdist starts its workers: import orix once.

    orix compiles numba functions when it is imported and caches them beside its modules. In a
    fresh environment, workers importing it at the same moment wrote that cache concurrently
    and left it broken: every worker then crashed (a segmentation fault) importing orix. Written
    here once, the workers only read it.
    """
    if hasattr(config, "workerinput"):  # a worker: the controller did it already
        return
    # orix is a test dependency; without it, its tests fail on their own
    with contextlib.suppress(ImportError):
        import orix.quaternion  # noqa: F401
