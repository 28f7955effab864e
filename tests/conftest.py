import pytest

from routesearch import POLYTOPES

SMALL = ("16-cell", "tesseract", "24-cell")


@pytest.fixture(params=list(POLYTOPES))
def polytope(request):
    return request.param
