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
