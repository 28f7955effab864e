"""Exceptions raised by routesearch.

Every error a user can cause is a :class:`RouteSearchError`; the command line turns it into one
line on stderr and exit status 2.
"""

from __future__ import annotations

import re
import unicodedata

__all__ = [
    "mention",
    "shown",
    "spelled",
    "python_spelling",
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


#: Delimits a parameter mentioned inside a message (see :func:`mention`); never in plain text.
_MARK = "\x00"


def mention(param: str, value: object = True) -> str:
    """A parameter named inside an error message, spelled as the reader of the message spells it.

    Python reads ``force=True`` or ``unique='symmetry'``; the command line prints ``--force`` or
    ``--unique symmetry`` (:func:`routesearch.cli.parser.error_line`). ``value`` is the value the
    message suggests (``True``: the parameter is a switch; ``None``: the parameter alone).

    Examples
    --------
    >>> err = OutputExistsError(f"'out.json' exists; pass {mention('force')} to replace it")
    >>> str(err)
    "'out.json' exists; pass force=True to replace it"
    >>> err.told(lambda name, value: "--" + name)
    "'out.json' exists; pass --force to replace it"
    """
    return f"{_MARK}{param}{_MARK}{value!r}{_MARK}"


def shown(value: object, width: int = 200) -> str:
    """A value as an error message shows it: its Python spelling (numpy scalars as the numbers
    they hold, never ``np.float64(...)``), cut to ``width`` characters.

    Examples
    --------
    >>> import numpy as np
    >>> shown(np.float64(0.5)), shown(np.int64(-3)), shown(np.str_("xml")), shown(float("inf"))
    ('0.5', '-3', "'xml'", 'inf')
    >>> shown("9" * 100, width=12)
    "'9999999..."
    """
    item = getattr(value, "item", None)
    if callable(item) and getattr(value, "shape", None) == ():  # a numpy scalar or 0-d array
        value = item()
    text = repr(value)
    return text if len(text) <= width else text[: max(width - 3, 1)] + "..."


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

    def told(self, spell) -> str:
        """The message with each :func:`mention` spelled by ``spell(param, value)``."""
        return spelled(self.message, spell)

    def __str__(self) -> str:
        text = self.told(python_spelling)
        return f"{self.param}: {text}" if self.param else text


def spelled(text: str, spell=None) -> str:
    """``text`` with each :func:`mention` in it spelled by ``spell(param, value)`` (default: as
    Python reads it). For errors, :meth:`RouteSearchError.told`; for notes that name
    parameters too (what a reader did to a file, and how to undo it).

    The result is one line without raw control characters, whatever ``text`` holds (a message
    may quote a file's bytes): line breaks and tabs read as one space, other control characters
    as their escape (``\\x00``); a mark that does not open a whole mention is such a character.

    Examples
    --------
    >>> spelled(f"read as degrees; if they are radians, drop {mention('degrees')}")
    'read as degrees; if they are radians, drop degrees=True'
    >>> spelled("could not convert 'a\\x00b'\\nto float")
    "could not convert 'a\\\\x00b' to float"
    """
    spell = python_spelling if spell is None else spell
    told, at = [], 0
    for found in _MENTION.finditer(text):
        told += [text[at : found.start()], str(spell(found["param"], _value(found["value"])))]
        at = found.end()
    told.append(text[at:])
    return _BREAKS.sub(" ", "".join(told)).translate(_ESCAPES)


#: A whole :func:`mention`: a parameter's name and a value's repr between three marks.
_MENTION = re.compile(
    f"{_MARK}(?P<param>[A-Za-z_][A-Za-z0-9_]*){_MARK}(?P<value>[^{_MARK}]*){_MARK}"
)
#: Characters that break a line or space it out: one space each run, the text stays one line.
_BREAKS = re.compile("[\t\n\v\f\r\x1c-\x1f\x85\u2028\u2029]+")
#: Every other control character (and a lone surrogate, which no output encoding takes) shown
#: by its escape, so the reader sees that it is there.
_ESCAPES = {
    c: repr(chr(c))[1:-1]
    for c in (*range(0x20), *range(0x7F, 0xA0), *range(0xD800, 0xE000))
    if unicodedata.category(chr(c)) in ("Cc", "Cs")
}


class _Verbatim(str):
    """A mentioned value that is no Python literal (``inf``): spelled as written."""

    def __repr__(self) -> str:
        return str(self)


def _value(text: str) -> object:
    import ast

    try:
        return ast.literal_eval(text)
    except (ValueError, SyntaxError, TypeError, MemoryError, RecursionError):
        return _Verbatim(text)


def python_spelling(param: str, value: object) -> str:
    """A mentioned parameter as Python reads it: ``force=True``, ``unique='symmetry'``, or the
    name alone for ``value=None``."""
    return param if value is None else f"{param}={value!r}"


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
