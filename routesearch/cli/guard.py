"""The top-level guard's parts: exit statuses, one-line failure messages, usable stdout.

Exit statuses (:data:`EXIT`) and what each guarantees about files:

==== ============ =========================================================================
 0   ok           the command did what it says; every file it names is complete
 1   invalid      a verdict: ``validate`` found the route invalid, ``table1 --verify`` a
                  mismatch (never a crash)
 2   usage        bad input or a refusal (bad option, unreadable or malformed file, output
                  exists without ``--force``, too large): nothing was written or changed
 3   internal     a bug: an unexpected exception (``--debug`` shows the traceback); no partial
                  file under a target's name, temporary files removed
 4   os           the operating system failed the command (disk full, read-only file system,
                  file too large, permission denied, stdout closed or full, out of memory):
                  no partial file under a target's name, temporary files removed
 130 interrupted  SIGINT (Ctrl-C): stopped cleanly; an earlier file is as it was, only complete
                  files under a target's name (a partial listing is named ``*.partial.*``)
 141 pipe         the reader of stdout went away (``| head``): no message
 143 terminated   SIGTERM: as for 130
==== ============ =========================================================================
"""

from __future__ import annotations

import codecs
import contextlib
import errno
import io
import os
import signal
import sys
import time

from routesearch.cli.output import NOTES, process_age
from routesearch.cli.parser import error_line
from routesearch.errors import RouteSearchError
from routesearch.io.outputs import Terminated, terminate_as_exception

__all__ = ["EXIT", "describe_failure", "prepare_streams", "run_guarded", "silence_stdout"]

EXIT = {
    "ok": 0,
    "invalid": 1,
    "usage": 2,
    "internal": 3,
    "os": 4,
    "interrupted": 130,
    "pipe": 141,
    "terminated": 143,
}

_ASCII = {
    "→": "->",
    "←": "<-",
    "π": "pi",
    "°": " deg",
    "λ": "lambda",
    "×": "x",
    "·": "*",
    "≤": "<=",
    "≥": ">=",
    "±": "+-",
    "…": "...",
    "—": "--",
    "–": "-",
    "√": "sqrt",
    "θ": "theta",
    "ω": "omega",
    "∞": "inf",
    "≈": "~",
    "≠": "!=",
    "²": "^2",
    "³": "^3",
    "⁵": "^5",
    "⁴": "^4",
    "₀": "0",
    "₁": "1",
    "ϑ": "theta",
    "φ": "phi",
    "Δ": "Delta",
}


def _transliterate(exc: UnicodeError) -> tuple[str, int]:
    assert isinstance(exc, UnicodeEncodeError)  # registered for encoding only
    text = exc.object[exc.start : exc.end]
    return "".join(_ASCII.get(ch, "?") for ch in text), exc.end


codecs.register_error("routesearch-ascii", _transliterate)

_OS_ERRNOS = {
    errno.ENOSPC: "no space left on device (disk full)",
    errno.EDQUOT: "disk quota exceeded",
    errno.EROFS: "read-only file system",
    errno.EFBIG: "file too large",
    errno.EACCES: "permission denied",
    errno.EPERM: "operation not permitted",
    errno.EIO: "input/output error",
    errno.EBADF: "bad file descriptor (a closed stream?)",
    errno.ENOENT: "no such file or directory",
    errno.ENOTDIR: "not a directory",
    errno.EISDIR: "is a directory",
    errno.EMFILE: "too many open files",
    errno.ENAMETOOLONG: "file name too long",
    errno.ELOOP: "too many levels of symbolic links",
}


def prepare_streams() -> str | None:
    """Make stdout/stderr safe to print to; return a message if stdout cannot be used at all.

    stdout closed (``>&-``) is refused before any work. A stream whose encoding cannot hold the
    tool's symbols (→, π, λ under ``PYTHONIOENCODING=ascii`` or ``LC_ALL=C``) transliterates
    them (``->``, ``pi``, ``lambda``) instead of failing.
    """
    _occupy_closed_descriptors()
    out = sys.stdout
    if out is None:
        return "stdout is closed; run with stdout open (e.g. > /dev/null)"
    try:
        fd = out.fileno()
    except (OSError, ValueError, AttributeError):
        fd = None  # not a file descriptor (an in-memory stream): nothing to check
    if fd is not None:
        try:
            os.fstat(fd)
        except OSError:
            return "stdout is closed; run with stdout open (e.g. > /dev/null)"
    for stream in (sys.stdout, sys.stderr):
        if stream is None or not hasattr(stream, "reconfigure"):
            continue
        try:
            "→π°λ×·≤".encode(stream.encoding or "ascii")
        except (UnicodeEncodeError, LookupError):
            stream.reconfigure(errors="routesearch-ascii")
    return None


def _occupy_closed_descriptors() -> None:
    """Put ``/dev/null`` on a closed stdin or stderr (``<&-``, ``2>&-``) and give Python a stream
    on it.

    A closed descriptor 0 or 2 would be handed to the next file opened (an output's temporary
    file), and whatever a library then writes to "stderr" would land in that file; with no
    ``sys.stderr`` at all, the first failure to print a message would itself fail and end the
    process with status 1, the status of a verdict. Both streams then exist, and the exit status
    is the one the contract names even when nobody can read the message.
    """
    for fd, mode in ((0, os.O_RDONLY), (2, os.O_WRONLY)):
        try:
            os.fstat(fd)
            continue
        except OSError:
            pass
        try:
            new = os.open(os.devnull, mode)
        except OSError:
            continue
        if new != fd:
            os.dup2(new, fd)
            os.close(new)
        if fd == 2:
            sys.stderr = io.TextIOWrapper(
                io.FileIO(2, "w", closefd=False), errors="backslashreplace", line_buffering=True
            )
        else:
            sys.stdin = io.TextIOWrapper(io.FileIO(0, "r", closefd=False))


def silence_stdout() -> None:
    """Point stdout at /dev/null so nothing buffered fails again when the interpreter exits."""
    try:
        fd = os.open(os.devnull, os.O_WRONLY)
        os.dup2(fd, sys.stdout.fileno())
        os.close(fd)
    except (OSError, ValueError, AttributeError):
        pass


def _os_message(exc: OSError) -> str:
    what = _OS_ERRNOS.get(exc.errno or 0) or (exc.strerror or type(exc).__name__).lower()
    name = errno.errorcode.get(exc.errno or 0, "")
    where = f"{exc.filename}: " if exc.filename else "writing output (stdout?): "
    return f"error: {where}{what}" + (f" [{name}]" if name else "")


def describe_failure(exc: BaseException) -> tuple[int, str]:
    """The exit status and the one-line message (without ``routesearch: ``) for ``exc``.

    Examples
    --------
    >>> describe_failure(OSError(28, "No space left on device", "out.csv"))
    (4, 'error: out.csv: no space left on device (disk full) [ENOSPC]')
    >>> describe_failure(ZeroDivisionError("division by zero"))[0]
    3
    """
    if isinstance(exc, RouteSearchError):
        text = str(exc).strip()
        msg = text.splitlines()[0] if text else type(exc).__name__
        return EXIT["usage"], f"error: {msg}"
    if isinstance(exc, Terminated):
        return EXIT["terminated"], "terminated (SIGTERM); nothing partial was left behind"
    if isinstance(exc, KeyboardInterrupt):
        text = str(exc).strip()
        return EXIT["interrupted"], text or "interrupted (SIGINT); nothing partial was left behind"
    if isinstance(exc, BrokenPipeError) or getattr(exc, "errno", None) == errno.EPIPE:
        return EXIT["pipe"], ""
    if isinstance(exc, OSError):
        return EXIT["os"], _os_message(exc)
    if isinstance(exc, MemoryError):
        return EXIT["os"], "error: out of memory; try a smaller input"
    text = str(exc).splitlines()[0][:200] if str(exc).strip() else ""
    return EXIT["internal"], (
        f"internal error: {type(exc).__name__}"
        + (f": {text}" if text else "")
        + " (a bug; rerun with --debug for the traceback and please report it)"
    )


def run_guarded(argv: list[str] | None, called: float, build_parser) -> int:
    """Parse ``argv``, run the subcommand and turn whatever happens into an exit status and
    at most one line on stderr (see :data:`EXIT`); ``called`` is when ``main`` was entered."""
    problem = prepare_streams()
    if problem:
        sys.stderr.write(f"routesearch: error: {problem}\n")
        return EXIT["os"]
    previous = terminate_as_exception()
    debug = "--debug" in (sys.argv[1:] if argv is None else argv)
    NOTES.clear()
    try:
        # when the user's clock started: the process's start for a real command line (so
        # --time-limit covers start-up and imports), this call's start when called in-process;
        # the age is taken from the moment it is read, or the parsing would count twice
        args = build_parser().parse_args(argv)
        args.started = time.perf_counter() - process_age() if argv is None else called
        rc = int(args.func(args) or 0)
        if rc in (0, 1):  # done (1: a verdict); an interrupted run said its one line already
            sys.stderr.write("".join(f"{line}\n" for line in NOTES))
        sys.stdout.flush()
        return rc
    except SystemExit:  # argparse: usage errors (2, one line) and --help/--version (0)
        raise
    except BaseException as exc:
        if debug and not isinstance(exc, BrokenPipeError):
            raise
        status, message = describe_failure(exc)
        if isinstance(exc, RouteSearchError):
            message = "error: " + error_line(exc)
        if not isinstance(exc, OSError):
            with contextlib.suppress(BaseException):
                sys.stdout.flush()  # what was printed before an interrupt still goes out
        if argv is None:  # the program itself (not a call from Python): nothing may fail at exit
            silence_stdout()
        if message:  # a broken pipe (the reader stopped early) has none
            sys.stderr.write(f"routesearch: {message}\n")
        return status
    finally:
        if previous is not None:
            signal.signal(signal.SIGTERM, previous)
