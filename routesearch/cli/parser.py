"""The command line's parser, and library errors told in the command line's words.

:class:`Parser` gives one-line usage errors. :func:`error_line` tells a library error as the
command line spells things: an error that names its parameter (``err.param``, e.g.
``"time_limit"``) is told with the option's flag (``--time-limit: ...``), and the parameters its
message mentions (:func:`routesearch.errors.mention`) as flags too (``--force``); both are read
from the error, never from the words of the message.
"""

from __future__ import annotations

import argparse
import re

from routesearch.errors import RouteSearchError, spelled

__all__ = [
    "FLAG_OF",
    "Parser",
    "cli_spelling",
    "error_line",
    "flag_for",
    "in_cli_words",
]


class Parser(argparse.ArgumentParser):
    """argparse with one-line errors (exit status 2) instead of usage dumps.

    A word that begins with a dash and a digit is a value, never an option: point groups such
    as ``-3m``, ``-43m`` and ``-6m2`` follow ``--symmetry`` as their own word (argparse before
    Python 3.13 took them for unknown options; no option of this tool begins with a digit).
    """

    def __init__(self, *args, **kwargs) -> None:
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = re.compile(r"^-\.?\d")

    def error(self, message: str):  # noqa: D401 - argparse API
        self.exit(2, f"{self.prog}: error: {message} (see --help)\n")


#: Parameters of the Python API whose option is not spelled ``--name-with-dashes`` (None: the
#: parameter is the whole input, which has no single flag; the message is told without one).
FLAG_OF: dict[str, str | None] = {
    "problem": None,
    "orientations": None,
    "quaternions": None,
    "angles": None,
    "path": "--output",
    "spec": "--grid",
    "seq": "--euler",
    "fmt": "--format",
    "criterion": "--rank",
}


def flag_for(param: str) -> str | None:
    """The command-line option of the library parameter ``param``.

    Examples
    --------
    >>> flag_for("time_limit"), flag_for("path"), flag_for("problem")
    ('--time-limit', '--output', None)
    """
    if param in FLAG_OF:
        return FLAG_OF[param]
    return "--" + param.replace("_", "-")


def cli_spelling(param: str, value: object) -> str:
    """A parameter mentioned in a message, as typed on the command line (``--unique symmetry``).

    ``form`` is the one parameter whose value is the flag: ``form='ebsd'`` is ``--ebsd``.

    Examples
    --------
    >>> [cli_spelling(*m) for m in [("force", True), ("unique", "symmetry"), ("form", "ebsd")]]
    ['--force', '--unique symmetry', '--ebsd']
    """
    if param == "form":
        return f"--{value}"
    flag = flag_for(param) or param
    return flag if value is None or value is True else f"{flag} {value}"


def in_cli_words(text: str) -> str:
    """A library text (a message, a note) with the parameters it mentions as flags."""
    return spelled(text, cli_spelling)


def error_line(exc: RouteSearchError) -> str:
    """The one line the command line prints for ``exc`` (without ``routesearch: error: ``).

    The parameter at fault (``exc.param``) leads as its flag; parameters the message mentions
    (:func:`routesearch.errors.mention`) are spelled as flags too.

    Examples
    --------
    >>> from routesearch.errors import InvalidInputError, mention
    >>> error_line(InvalidInputError("must be a positive number of seconds", param="time_limit"))
    '--time-limit: must be a positive number of seconds'
    >>> error_line(InvalidInputError(f"npy holds no orbit sizes; {mention('unique', 'none')}"))
    'npy holds no orbit sizes; --unique none'
    """
    text = exc.told(cli_spelling).strip()
    line = text.splitlines()[0] if text else type(exc).__name__
    flag = flag_for(exc.param) if exc.param else None
    return line if flag is None else f"{flag}: {line}"
