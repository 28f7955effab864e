"""What the subcommands print and when: strict JSON on stdout, notes on stderr, time left."""

from __future__ import annotations

import json
import math
import sys

__all__ = [
    "EXIT_RESERVE",
    "NOTES",
    "note",
    "print_json",
    "process_age",
    "time_left",
]


#: Notes for stderr (``--normalize``'s worst deviation, long-way steps), printed by ``main``
#: once the command has done its work: a failure after them prints its one line only.
NOTES: list[str] = []


def note(text: str) -> None:
    """Say ``text`` on stderr when the command succeeds (see :data:`NOTES`)."""
    NOTES.append(text)


def _strict_json(obj):
    """``obj`` with NaN and infinities as null: they are not JSON (RFC 8259), jq refuses them."""
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if isinstance(obj, dict):
        return {k: _strict_json(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_strict_json(v) for v in obj]
    return obj


#: Seconds of a ``--time-limit`` kept back for printing the result and leaving the process
#: (which skips the interpreter's teardown, :func:`routesearch.cli.main.leave`: that alone took
#: 0.4-0.6 s after a 2,000-orientation solve under 432).
EXIT_RESERVE = 0.3


def time_left(args, limit: float, after: str = "the work") -> float:
    """What is left of ``limit`` seconds counted from ``args.started`` (the process's start,
    set by :func:`routesearch.cli.main.main`), less :data:`EXIT_RESERVE`.

    Refused (:class:`~routesearch.errors.InvalidInputError` for ``time_limit``) when nothing
    is left: the limit is a promise, and an answer after it would break it. The refusal names
    the least limit accepted at that moment, and ``after``, what the limit must still cover.

    Examples
    --------
    >>> import argparse, time
    >>> args = argparse.Namespace(started=time.perf_counter() - 0.5)  # started 0.5 s ago
    >>> round(time_left(args, 10.0), 1)
    9.2
    >>> time_left(args, 0.6)
    Traceback (most recent call last):
    ...
    routesearch.errors.InvalidInputError: time_limit: 0.6 s from the start ...
    """
    import time

    from routesearch.errors import InvalidInputError

    started = getattr(args, "started", None)
    spent = 0.0 if started is None else time.perf_counter() - started
    left = limit - spent - EXIT_RESERVE
    if left <= 0:
        raise InvalidInputError(
            f"{limit:g} s from the start of the command cannot be kept: {spent:.2f} s of it had "
            f"passed and {EXIT_RESERVE:g} s is kept to print the result and exit; accepted: "
            f"more than {spent + EXIT_RESERVE:.2f} s and time for {after}",
            param="time_limit",
        )
    return left


def process_age() -> float:
    """Seconds since this process started (interpreter start-up and imports included), or 0.

    Read from ``/proc`` (Linux, 10 ms resolution); 0 where that is not available. The command
    line counts ``--time-limit`` from here, because that is when the user's clock started.
    """
    import os

    try:
        with open("/proc/self/stat", encoding="ascii") as fh:
            fields = fh.read().rsplit(")", 1)[1].split()
        with open("/proc/uptime", encoding="ascii") as fh:
            uptime = float(fh.read().split()[0])
        return max(uptime - int(fields[19]) / os.sysconf("SC_CLK_TCK"), 0.0)
    except (OSError, ValueError, IndexError, AttributeError):
        return 0.0


def print_json(obj) -> None:
    """``obj`` as strict JSON on stdout (a value that is not a number, NaN or inf, is null).

    Examples
    --------
    >>> print_json({"length": float("nan"), "gap": [0.5, float("inf")]})
    {
      "length": null,
      "gap": [
        0.5,
        null
      ]
    }
    """
    text = json.dumps(_strict_json(obj), indent=2, ensure_ascii=False, allow_nan=False)
    sys.stdout.write(text + "\n")
