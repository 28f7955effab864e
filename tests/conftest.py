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
