"""Safe output files: never lost, never half-written, never clobbered by a concurrent run.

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
>>> with atomic_output(d / "a.txt") as fh:
...     _ = fh.write("hello")
>>> (d / "a.txt").read_text()
'hello'
>>> with atomic_output(d / "a.txt") as fh:  # doctest: +IGNORE_EXCEPTION_DETAIL
...     _ = fh.write("again")
Traceback (most recent call last):
OutputExistsError: path: file '.../a.txt' exists; pass force=True to replace it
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
from pathlib import Path

from routesearch.errors import OutputExistsError, RouteSearchError, Terminated, mention, shown

__all__ = [
    "Terminated",
    "atomic_output",
    "check_output_path",
    "check_output_target",
    "commit_exclusive",
    "live_temporaries",
    "remove_live_temporaries",
    "partial_name",
    "remove_stale_temporaries",
    "safe_output",
    "stale_temporaries",
    "temporary_name",
    "terminate_as_exception",
]

_TEMP_RE = re.compile(r"^\.(?P<target>.+)\.routesearch-(?P<pid>\d+)-[0-9a-f]{8}\.part$")
_LIVE: set[str] = set()
_LIVE_LOCK = threading.Lock()


def _raise_terminated(signum, frame):  # pragma: no cover - exercised in subprocess tests
    raise Terminated(signum)


def terminate_as_exception():
    """Make SIGTERM raise :class:`~routesearch.errors.Terminated` in the main thread.

    Returns the previous handler (to restore), or None if nothing was changed (not the main
    thread, or SIGTERM deliberately ignored: it stays ignored).
    """
    if threading.current_thread() is not threading.main_thread():
        return None
    if signal.getsignal(signal.SIGTERM) is signal.SIG_IGN:
        return None
    return signal.signal(signal.SIGTERM, _raise_terminated)


def temporary_name(target: Path) -> Path:
    """The name of a new temporary file for ``target``: same directory, recognisable, unique."""
    return target.with_name(f".{target.name}.routesearch-{os.getpid()}-{secrets.token_hex(4)}.part")


def live_temporaries() -> list[str]:
    """Temporary files this process is writing now (removed at exit if still there)."""
    with _LIVE_LOCK:
        return sorted(_LIVE)


@atexit.register
def remove_live_temporaries() -> None:
    """Remove the temporary files this process has not finished (run at exit; also by a
    command that leaves without the interpreter's teardown)."""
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
        raise RouteSearchError("the file name is empty; give a file name", param="path")
    if text == "-":
        raise RouteSearchError("'-' (stdout) is not supported here; give a file name", param="path")
    p = Path(text)
    try:
        st = os.lstat(p)
    except FileNotFoundError:
        st = None
    except OSError as exc:
        raise RouteSearchError(f"cannot use {shown(text)}: {exc.strerror}", param="path") from None
    if st is not None:
        if stat.S_ISLNK(st.st_mode):
            with contextlib.suppress(OSError):
                target_st = os.stat(p)
                if not stat.S_ISREG(target_st.st_mode):
                    raise RouteSearchError(
                        f"{shown(text)} links to {_kind(target_st.st_mode)}; only regular files "
                        "are written",
                        param="path",
                    )
        elif not stat.S_ISREG(st.st_mode):
            raise RouteSearchError(
                f"{shown(text)} is {_kind(st.st_mode)}; only regular files are written"
                + (f" ({mention('force')} does not change that)" if force else ""),
                param="path",
            )
        if not force:
            raise OutputExistsError(
                f"file {shown(text)} exists; pass {mention('force')} to replace it", param="path"
            )
    parent = p.parent
    if not parent.is_dir():
        raise RouteSearchError(
            f"directory {shown(str(parent))} of {shown(text)} does not exist", param="path"
        )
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
            f"file {shown(target)} was created by another process while this run wrote it; that "
            f"file is left as it is (pass {mention('force')} to replace it)",
            param="path",
        ) from None
    except OSError as exc:
        if exc.errno not in (errno.EPERM, errno.ENOTSUP, errno.EOPNOTSUPP, errno.EMLINK):
            raise
        try:  # no hard links here (vfat, some FUSE): an exclusive rename instead
            _renameat2_noreplace(tmp, target)
        except FileExistsError:
            raise OutputExistsError(
                f"file {shown(target)} was created by another process while this run wrote it; "
                f"that file is left as it is (pass {mention('force')} to replace it)",
                param="path",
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


def partial_name(target: str | os.PathLike) -> Path:
    """Where an interrupted listing is finalised: ``routes.jsonl`` -> ``routes.partial.jsonl``.

    Examples
    --------
    >>> partial_name("out/routes.jsonl").as_posix()
    'out/routes.partial.jsonl'
    """
    p = Path(target)
    return p.with_name(f"{p.stem}.partial{p.suffix}")


class safe_output:  # noqa: N801 - used as a function, like open()
    """Open a temporary file that becomes ``path`` only when the block ends without error.

    Parameters
    ----------
    path : path-like
        The target file.
    mode : {"w", "wb"}
        Text (``encoding``) or binary.
    force : bool
        Replace an existing regular file (after the new one is complete).

    Attributes
    ----------
    commit_to : Path
        Where the file goes on success (``path``); a writer that was interrupted may point it
        elsewhere before the block ends (e.g. :func:`partial_name`), so the target is left as
        it was. Set ``discard = True`` to keep nothing.

    Raises
    ------
    OutputExistsError
        The target exists (without ``force``), or another process created it meanwhile.
    RouteSearchError
        See :func:`check_output_target`.
    OSError
        Disk full, read-only file system, permission denied, ... (the temporary file is gone;
        the error names the target).
    """

    def __init__(self, path, mode: str = "w", *, force: bool = False, encoding="utf-8"):
        self.target = check_output_target(path, force=force)
        self.commit_to = self.target
        self.discard = False
        self.mode, self.force, self.encoding = mode, force, encoding
        self._tmp: Path | None = None
        self._fh = None

    def __enter__(self):
        remove_stale_temporaries(self.target.parent, self.target.name)
        tmp = temporary_name(self.target)
        flags = os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_CLOEXEC", 0)
        try:
            with _LIVE_LOCK:
                fd = os.open(tmp, flags, 0o666)  # permissions as a plain open() gives (umask)
                _LIVE.add(str(tmp))
        except OSError as exc:
            raise OSError(exc.errno, exc.strerror, os.fspath(self.target)) from None
        self._tmp = tmp
        enc = None if "b" in self.mode else self.encoding
        self._fh = os.fdopen(fd, self.mode, encoding=enc)
        return self._fh

    def __exit__(self, exc_type, exc, tb):
        tmp = self._tmp
        try:
            try:
                if exc_type is None and not self.discard:
                    self._fh.flush()
                    os.fsync(self._fh.fileno())
                self._fh.close()
            except OSError as err:  # disk full, file too large: name the target, not the temp
                if err.filename is None or os.fspath(err.filename) == os.fspath(tmp):
                    raise OSError(err.errno, err.strerror, os.fspath(self.target)) from None
                raise
            if exc_type is None and not self.discard:
                self._commit(tmp)
        finally:
            with contextlib.suppress(OSError, ValueError):
                self._fh.close()
            with contextlib.suppress(FileNotFoundError):
                os.unlink(tmp)
            with _LIVE_LOCK:
                _LIVE.discard(str(tmp))
        if exc is not None and isinstance(exc, OSError) and exc.filename in (None, str(tmp)):
            raise OSError(exc.errno, exc.strerror, os.fspath(self.target)) from None
        return False

    def _commit(self, tmp: Path) -> None:
        dest = Path(self.commit_to)
        if self.force:
            check_output_target(dest, force=True)  # still not a FIFO/device/directory
            os.replace(tmp, dest)
        else:
            if dest != self.target:
                check_output_target(dest)
            commit_exclusive(tmp, dest)
        _fsync_dir(dest.parent)


#: The names the rest of the package uses.
atomic_output = safe_output
check_output_path = check_output_target
