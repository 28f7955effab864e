"""Exceptions raised by routesearch.

Every error a user can cause is a :class:`RouteSearchError`; the command line turns it into one
line on stderr and exit status 2.
"""

__all__ = [
    "RouteSearchError",
    "InvalidInputError",
    "InfeasibleRouteError",
    "RouteFileError",
    "OutputExistsError",
    "TooLargeError",
]


class RouteSearchError(Exception):
    """Base class of all errors routesearch raises on purpose."""


class InvalidInputError(RouteSearchError, ValueError):
    """An argument is malformed: wrong shape, unknown name, label out of range, ..."""


class InfeasibleRouteError(RouteSearchError):
    """No route satisfies the requested constraints."""


class RouteFileError(RouteSearchError, ValueError):
    """A route (or orientation) file is unreadable or does not follow its schema."""


class OutputExistsError(RouteSearchError):
    """An output file exists already and ``force`` was not given."""


class TooLargeError(RouteSearchError):
    """The requested work or output cannot fit; refused before starting."""
