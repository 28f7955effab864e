"""Exceptions raised by routesearch.

Every error a user can cause is a :class:`RouteSearchError`; the command line turns it into one
line on stderr and exit status 2.
"""

from __future__ import annotations

__all__ = [
    "RouteSearchError",
    "InvalidInputError",
    "InfeasibleRouteError",
    "RouteFileError",
    "OutputExistsError",
    "TooLargeError",
    "EnumerationInterrupted",
    "SolveInterrupted",
    "Terminated",
]


class RouteSearchError(Exception):
    """Base class of all errors routesearch raises on purpose.

    Parameters
    ----------
    message : str
        What was wrong and what is accepted, without naming the parameter's spelling.
    param : str, optional
        The parameter at fault, as the Python API spells it (``"start"``, ``"time_limit"``).
        ``str(err)`` then reads ``"start: <message>"``; the command line prints the option's
        flag instead (``"--start: <message>"``), from this attribute and never by reading the
        message.

    Examples
    --------
    >>> err = InvalidInputError("label 13 out of range; 24-cell has labels 1..12", param="start")
    >>> str(err)
    'start: label 13 out of range; 24-cell has labels 1..12'
    >>> err.param, err.message[:9]
    ('start', 'label 13 ')
    """

    def __init__(self, message: str = "", *, param: str | None = None):
        super().__init__(message)
        self.message = message
        self.param = param

    def __str__(self) -> str:
        return f"{self.param}: {self.message}" if self.param else self.message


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

    It is a :class:`KeyboardInterrupt`, so an interrupt still stops the caller; the complete
    routes have been finalised first under a name that says they are partial (``path``);
    ``signum`` is the signal (2 SIGINT, 15 SIGTERM).
    """

    def __init__(self, written: int, path: str, signum: int = 2):
        super().__init__(f"interrupted: {written} complete routes written to {path}")
        self.written = written
        self.path = path
        self.signum = signum


class Terminated(BaseException):  # noqa: N818 - a signal, like KeyboardInterrupt
    """SIGTERM, raised in the main thread once the command line asks for it.

    A ``BaseException`` like ``KeyboardInterrupt``, so ``except Exception`` does not swallow it
    and every ``finally`` (temporary files, staging directories) runs on the way out.
    """

    def __init__(self, signum: int = 15):
        super().__init__(signum)
        self.signum = signum


class SolveInterrupted(KeyboardInterrupt):
    """SIGINT or SIGTERM during ``shortest_route``: the search stopped, ``result`` is its best.

    ``result`` is a complete :class:`~routesearch.search.solve.SolveResult` (status FEASIBLE
    unless the bound already met the route; its proof says it was interrupted); ``cause`` is the
    KeyboardInterrupt or :class:`Terminated` that stopped it.
    """

    def __init__(self, result, cause: BaseException):
        super().__init__(f"interrupted after {result.solve_time_s:.1f} s")
        self.result = result
        self.cause = cause
