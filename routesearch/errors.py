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
    "EnumerationInterrupted",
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


class EnumerationInterrupted(KeyboardInterrupt):
    """Ctrl-C / SIGTERM while writing a listing; the file holds ``written`` complete routes.

    Raised by :func:`routesearch.io.listing_files.write_optimal_routes`.

    It is a :class:`KeyboardInterrupt`, so an interrupt still stops the caller; the output file
    has been finalised first and contains only complete routes.
    """

    def __init__(self, written: int, path: str):
        super().__init__(f"interrupted: {written} complete routes written to {path}")
        self.written = written
        self.path = path
