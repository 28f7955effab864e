"""The command line's parser, and library errors told in the command line's words.

:class:`Parser` gives one-line usage errors. :func:`error_line` tells a library error as the
command line spells things: an error that names its parameter (``err.param``, e.g.
``"time_limit"``) is told with the option's flag (``--time-limit: ...``), read from that
attribute and never from the message. Messages that carry no parameter may still speak of
parameters in the library's spelling (``start=``); :func:`in_flags` rewrites those.
"""

from __future__ import annotations

import argparse
import re

from routesearch.errors import RouteSearchError, spelled

__all__ = [
    "FLAG_OF",
    "Parser",
    "cli_spelling",
    "in_cli_words",
    "error_line",
    "flag_for",
    "in_flags",
]


class Parser(argparse.ArgumentParser):
    """argparse with one-line errors (exit status 2) instead of usage dumps."""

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
    if exc.param:
        flag = flag_for(exc.param)
        return line if flag is None else f"{flag}: {line}"
    return in_flags(line)


#: Library parameters as the command line spells them: library errors speak of parameters
#: (``start=``, ``force=True``), the CLI's one-line messages of flags.
FLAGS = {
    "force=True": "--force",
    "normalize=True": "--normalize",
    "scalar_last=True": "--scalar-last",
    "scalar_first=True": "--scalar-first",
    "passive=True": "--passive",
    "degrees=True": "--degrees",
    "select=": "--select",
    "form='ebsd'": "--ebsd",
    "closed=True": "--closed",
    "start=": "--start",
    "end=": "--end",
    "limit=": "--limit",
    "unique=": "--unique",
    "time_limit=": "--time-limit",
    "scheduler=": "--scheduler",
    "count them with count_optimal_routes()": "use --count-only",
}

#: ``name=`` or ``name='value'`` of a parameter in :data:`FLAGS`, not inside a longer name.
_PARAMETER = re.compile(
    r"(?<![\w-])("
    + "|".join(re.escape(k[:-1]) for k in FLAGS if k.endswith("="))
    + r")=(?:'([^']*)'|\"([^\"]*)\"|([^\s'\",;)]+))?"
)

#: Parameters that open a library message (``time_limit must be ...``) and their flags.
LEADING_FLAGS = {
    name: "--" + name.replace("_", "-")
    # not time_limit yet: tests/test_solve.py (issue 12's) matches "time_limit must be"
    for name in (
        "max_step",
        "gap",
        "beta",
        "samples",
        "population",
        "duration",
        "omega_max",
        "alpha_max",
        "speed",
    )
}

_LEADING = re.compile(r"^(" + "|".join(LEADING_FLAGS) + r")(?= must | [-+.\d])")


def _flag(match: re.Match) -> str:
    value = next((g for g in match.groups()[1:] if g is not None), None)
    flag = FLAGS[match.group(1) + "="]
    return flag if value is None else f"{flag} {value}"


def in_flags(message: str) -> str:
    """``message`` with library parameter names replaced by the CLI's flags.

    A parameter with a value (``unique='symmetry'``) becomes the flag and the value as typed on
    the command line (``--unique symmetry``).

    Examples
    --------
    >>> in_flags("give start= only, not end=, with closed=True")
    'give --start only, not --end, with --closed'
    >>> in_flags("use jsonl or csv with unique='symmetry'; append= stays")
    'use jsonl or csv with --unique symmetry; append= stays'
    >>> in_flags("duration must be a positive finite number of seconds, got nan")
    '--duration must be a positive finite number of seconds, got nan'
    """
    for word, flag in FLAGS.items():
        if not word.endswith("="):
            message = message.replace(word, flag)
    message = _LEADING.sub(lambda m: LEADING_FLAGS[m.group(1)], message)
    return _PARAMETER.sub(_flag, message)
