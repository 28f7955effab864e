"""Output files that are never lost, never half-written and never clobbered by a concurrent run.

The contract, for every file routesearch writes:

* The data go to a temporary file **in the target's directory** whose name says what it is
  (``.<target>.routesearch-<pid>-<random>.part``), so it is on the same file system and can be
  moved into place without copying; a reader of the target never sees a partial file.
* Without ``force`` the temporary file is moved into place by an **exclusive** operation that
  cannot replace anything: ``os.link(tmp, target)`` (fails with ``EEXIST`` if the target has
  appeared meanwhile) or, where the file system has no hard links, ``renameat2`` with
  ``RENAME_NOREPLACE``. Of two concurrent runs writing the same target exactly one wins; the
  other fails with :class:`~routesearch.errors.OutputExistsError` and leaves the winner's file.
* With ``force`` an existing *regular* file (or symbolic link) is replaced by ``os.replace``,
  only after the new file is complete and synced: an interrupted ``--force`` run leaves the
  earlier file as it was.
* Targets that are not regular files (directories, FIFOs, device nodes, sockets) are refused,
  with or without ``force``.
* The temporary file is removed on every exit path: an exception, ``KeyboardInterrupt``,
  SIGTERM (turned into an exception by :func:`terminate_as_exception`) and interpreter exit.
  Temporary files of runs that were killed (``kill -9``) are recognised by their name and by
  their process id being gone, and :func:`remove_stale_temporaries` removes them.

Examples
--------
>>> import tempfile, pathlib
>>> d = pathlib.Path(tempfile.mkdtemp())
>>> with safe_output(d / "a.txt") as fh:
...     _ = fh.write("hello")
>>> (d / "a.txt").read_text()
'hello'
>>> with safe_output(d / "a.txt") as fh:  # doctest: +IGNORE_EXCEPTION_DETAIL
...     _ = fh.write("again")
Traceback (most recent call last):
OutputExistsError: output file '.../a.txt' exists; pass --force to replace it
"""

from __future__ import annotations

import atexit
import contextlib
import ctypes
import ctypes.util
import errno
import os
import re
import secrets
import signal
import stat
import threading
from collections.abc import Iterator
from pathlib import Path
from typing import IO

from routesearch.errors import OutputExistsError, RouteSearchError

__all__ = [
    "Terminated",
    "check_output_target",
    "commit_exclusive",
    "live_temporaries",
    "remove_stale_temporaries",
    "safe_output",
    "stale_temporaries",
    "temporary_name",
    "terminate_as_exception",
]

_TEMP_RE = re.compile(r"^\.(?P<target>.+)\.routesearch-(?P<pid>\d+)-[0-9a-f]{8}\.part$")
_LIVE: set[str] = set()
_LIVE_LOCK = threading.Lock()


class Terminated(BaseException):  # noqa: N818 - it is a signal, like KeyboardInterrupt
    """Raised in the main thread on SIGTERM (see :func:`terminate_as_exception`).

    A ``BaseException``, like ``KeyboardInterrupt``, so ``except Exception`` blocks do not
    swallow it and every ``finally`` runs on the way out.
    """

    def __init__(self, signum: int = signal.SIGTERM):
        super().__init__(signum)
        self.signum = signum


def _raise_terminated(signum, frame):  # pragma: no cover - exercised in subprocess tests
    raise Terminated(signum)


def terminate_as_exception() -> None:
    """Make SIGTERM raise :class:`Terminated` in the main thread (unless it is ignored)."""
    if threading.current_thread() is not threading.main_thread():
        return
    if signal.getsignal(signal.SIGTERM) is signal.SIG_IGN:
        return  # a deliberately ignored signal stays ignored
    signal.signal(signal.SIGTERM, _raise_terminated)


def temporary_name(target: Path) -> Path:
    """The name of a new temporary file for ``target``: same directory, recognisable, unique."""
    return target.with_name(f".{target.name}.routesearch-{os.getpid()}-{secrets.token_hex(4)}.part")


def live_temporaries() -> list[str]:
    """Temporary files this process is writing now (removed at exit if still there)."""
    with _LIVE_LOCK:
        return sorted(_LIVE)


@atexit.register
def _cleanup_at_exit() -> None:
    for tmp in live_temporaries():
        with contextlib.suppress(OSError):
            os.unlink(tmp)


def _pid_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def stale_temporaries(directory: str | os.PathLike, target: str | None = None) -> list[Path]:
    """Temporary files in ``directory`` left by routesearch runs whose process is gone.

    Only names of the form ``.<target>.routesearch-<pid>-<hex>.part`` count, and only when
    process ``pid`` no longer exists (and is not this process); ``target`` restricts them to one
    target name.
    """
    out = []
    try:
        names = os.listdir(directory)
    except OSError:
        return []
    for name in names:
        m = _TEMP_RE.match(name)
        if not m or (target is not None and m["target"] != target):
            continue
        pid = int(m["pid"])
        if pid != os.getpid() and not _pid_alive(pid):
            out.append(Path(directory) / name)
    return sorted(out)


def remove_stale_temporaries(directory: str | os.PathLike, target: str | None = None) -> list[Path]:
    """Remove :func:`stale_temporaries` and return the ones removed."""
    removed = []
    for p in stale_temporaries(directory, target):
        with contextlib.suppress(OSError):
            os.unlink(p)
            removed.append(p)
    return removed


def _kind(mode: int) -> str:
    for test, what in (
        (stat.S_ISDIR, "a directory"),
        (stat.S_ISFIFO, "a FIFO"),
        (stat.S_ISCHR, "a character device"),
        (stat.S_ISBLK, "a block device"),
        (stat.S_ISSOCK, "a socket"),
    ):
        if test(mode):
            return what
    return "not a regular file"


def check_output_target(path: str | os.PathLike, *, force: bool = False) -> Path:
    """Return ``path`` as a :class:`~pathlib.Path` if it may be written, else raise.

    Raises
    ------
    RouteSearchError
        Empty name, ``-``, a non-regular target (directory, FIFO, device, socket; also with
        ``force``), or a missing parent directory.
    OutputExistsError
        ``path`` exists (a file or a symbolic link, dangling or not) and ``force`` is false.
    """
    text = os.fspath(path)
    if text == "":
        raise RouteSearchError("output file name is empty; give a file name")
    if text == "-":
        raise RouteSearchError("output '-' (stdout) is not supported here; give a file name")
    p = Path(text)
    try:
        st = os.lstat(p)
    except FileNotFoundError:
        st = None
    except OSError as exc:
        raise RouteSearchError(f"cannot use output {text!r}: {exc.strerror}") from None
    if st is not None:
        if stat.S_ISLNK(st.st_mode):
            with contextlib.suppress(OSError):
                target_st = os.stat(p)
                if not stat.S_ISREG(target_st.st_mode):
                    raise RouteSearchError(
                        f"output {text!r} links to {_kind(target_st.st_mode)}; only regular "
                        "files are written"
                    )
        elif not stat.S_ISREG(st.st_mode):
            raise RouteSearchError(
                f"output {text!r} is {_kind(st.st_mode)}; only regular files are written"
                + (" (--force does not change that)" if force else "")
            )
        if not force:
            raise OutputExistsError(f"output file {text!r} exists; pass --force to replace it")
    parent = p.parent
    if not parent.is_dir():
        raise RouteSearchError(f"directory {str(parent)!r} for output {text!r} does not exist")
    return p


_RENAME_NOREPLACE = 1
_AT_FDCWD = -100


def _renameat2_noreplace(src: str, dst: str) -> None:
    """``renameat2(src, dst, RENAME_NOREPLACE)`` (Linux >= 3.15); OSError on failure."""
    libc = ctypes.CDLL(ctypes.util.find_library("c") or None, use_errno=True)
    fn = getattr(libc, "renameat2", None)
    if fn is None:
        raise OSError(errno.ENOSYS, "renameat2 is not available")
    rc = fn(_AT_FDCWD, os.fsencode(src), _AT_FDCWD, os.fsencode(dst), _RENAME_NOREPLACE)
    if rc != 0:
        e = ctypes.get_errno()
        raise OSError(e, os.strerror(e), dst)


def commit_exclusive(tmp: str | os.PathLike, target: str | os.PathLike) -> None:
    """Move the finished ``tmp`` to ``target``, failing if ``target`` exists (never replacing).

    Raises
    ------
    OutputExistsError
        ``target`` appeared while ``tmp`` was written (another run won).
    """
    tmp, target = os.fspath(tmp), os.fspath(target)
    try:
        os.link(tmp, target)
    except FileExistsError:
        raise OutputExistsError(
            f"output file {target!r} was created by another process while this run wrote it; "
            "that file is left as it is (pass --force to replace it)"
        ) from None
    except OSError as exc:
        if exc.errno not in (errno.EPERM, errno.ENOTSUP, errno.EOPNOTSUPP, errno.EMLINK):
            raise
        try:  # no hard links here (vfat, some FUSE): an exclusive rename instead
            _renameat2_noreplace(tmp, target)
        except FileExistsError:
            raise OutputExistsError(
                f"output file {target!r} was created by another process while this run wrote "
                "it; that file is left as it is (pass --force to replace it)"
            ) from None
        return
    os.unlink(tmp)


def _fsync_dir(directory: Path) -> None:
    with contextlib.suppress(OSError):
        fd = os.open(directory, os.O_RDONLY | os.O_DIRECTORY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)


@contextlib.contextmanager
def safe_output(
    path: str | os.PathLike, mode: str = "w", *, force: bool = False, encoding: str | None = "utf-8"
) -> Iterator[IO]:
    """Open a temporary file that becomes ``path`` only when the block ends without error.

    Parameters
    ----------
    path : path-like
        The target file.
    mode : {"w", "wb"}
        Text (``encoding``) or binary.
    force : bool
        Replace an existing regular file (after the new one is complete).

    Raises
    ------
    OutputExistsError
        The target exists (without ``force``), or another process created it meanwhile.
    RouteSearchError
        See :func:`check_output_target`.
    OSError
        Disk full, read-only file system, permission denied, ... (the temporary file is gone).
    """
    target = check_output_target(path, force=force)
    remove_stale_temporaries(target.parent, target.name)
    tmp = temporary_name(target)
    flags = os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_CLOEXEC", 0)
    with _LIVE_LOCK:
        fd = os.open(tmp, flags, 0o666)  # permissions as a plain open() gives (umask)
        _LIVE.add(str(tmp))
    try:
        with os.fdopen(fd, mode, encoding=None if "b" in mode else encoding) as fh:
            yield fh
            fh.flush()
            os.fsync(fh.fileno())
        if force:
            check_output_target(target, force=True)  # still not a FIFO/device/directory
            os.replace(tmp, target)
        else:
            commit_exclusive(tmp, target)
        _fsync_dir(target.parent)
    finally:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        with _LIVE_LOCK:
            _LIVE.discard(str(tmp))
