import routesearch


def test_every_public_name_resolves():
    for name in routesearch.__all__:
        assert getattr(routesearch, name) is not None, name


def test_unknown_attribute():
    import pytest

    with pytest.raises(AttributeError, match="no attribute"):
        routesearch.no_such_thing  # noqa: B018
