"""Safe output files: written to a temporary file beside the target, then moved into place.

A reader never sees a half-written file, and an existing file is replaced only with ``force``.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import IO

from routesearch.errors import OutputExistsError, RouteSearchError

__all__ = ["atomic_output", "check_output_path"]


def check_output_path(path: str | os.PathLike, *, force: bool = False) -> Path:
    """Return ``path`` as a :class:`~pathlib.Path` if it may be written, else raise.

    Raises
    ------
    OutputExistsError
        ``path`` exists and ``force`` is false.
    RouteSearchError
        The parent directory does not exist or ``path`` is a directory.
    """
    p = Path(path)
    if p.is_dir():
        raise RouteSearchError(f"output path {str(p)!r} is a directory; give a file name")
    if p.exists() and not force:
        raise OutputExistsError(f"output file {str(p)!r} exists; pass --force to overwrite it")
    parent = p.parent if str(p.parent) else Path(".")
    if not parent.is_dir():
        raise RouteSearchError(f"directory {str(parent)!r} for output {str(p)!r} does not exist")
    return p


@contextlib.contextmanager
def atomic_output(
    path: str | os.PathLike, mode: str = "w", *, force: bool = False, encoding: str | None = "utf-8"
) -> Iterator[IO]:
    """Open a temporary file that replaces ``path`` only when the block ends without error.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> d = pathlib.Path(tempfile.mkdtemp())
    >>> with atomic_output(d / "a.txt") as fh:
    ...     _ = fh.write("hello")
    >>> (d / "a.txt").read_text()
    'hello'
    """
    target = check_output_path(path, force=force)
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".part", dir=target.parent or ".")
    # mkstemp creates the file 0600; give it the permissions a plain open() would (umask).
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp, 0o666 & ~umask)
    if "b" in mode:
        encoding = None
    try:
        with os.fdopen(fd, mode, encoding=encoding) as fh:
            yield fh
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, target)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise
