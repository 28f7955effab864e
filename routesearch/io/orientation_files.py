"""Reading a user's own set of orientations from a file.

Accepted formats, all scalar-first ``(w, x, y, z)``:

``.csv``
    Four numeric columns; a header line naming ``w,x,y,z`` is allowed, ``#`` lines are comments.
``.npy``
    A float array of shape (n, 4).
``.json``
    A list of ``[w, x, y, z]`` lists, or an object with a ``"quaternions"`` list.

The quaternions must be unit norm (within :data:`routesearch.io.routefile.UNIT_TOL`). Antipodal
duplicates (q and -q) are merged; the labels are 1..m in order of first appearance.
"""

from __future__ import annotations

import csv
import io
import json
import os
from pathlib import Path

import numpy as np

from routesearch.core.orientations import OrientationSet, antipode_quotient
from routesearch.core.quaternions import check_quaternions
from routesearch.errors import InvalidInputError, RouteFileError

__all__ = ["load_orientation_set"]

MAX_BYTES = 64 * 1024 * 1024
MAX_ORIENTATIONS = 100_000


def _rows_from_csv(text: str) -> list[list[float]]:
    rows = []
    lines = [ln for ln in text.splitlines() if ln.strip() and not ln.lstrip().startswith("#")]
    for k, row in enumerate(csv.reader(io.StringIO("\n".join(lines)))):
        cells = [c.strip() for c in row if c.strip() != ""]
        if k == 0 and [c.lower() for c in cells] == ["w", "x", "y", "z"]:
            continue
        try:
            rows.append([float(c) for c in cells])
        except ValueError:
            raise RouteFileError(
                f"line {k + 1}: {','.join(cells)[:60]!r} is not four numbers w,x,y,z"
            ) from None
    return rows


def load_orientation_set(path: str | os.PathLike, *, name: str | None = None) -> OrientationSet:
    """Load unit quaternions ``(w, x, y, z)`` from ``.csv``, ``.npy`` or ``.json``.

    Raises
    ------
    RouteFileError
        Unreadable or malformed file, non-unit or non-finite quaternions, fewer than two
        distinct orientations.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> p = pathlib.Path(tempfile.mkdtemp()) / "q.csv"
    >>> _ = p.write_text("w,x,y,z\\n1,0,0,0\\n-1,0,0,0\\n0,1,0,0\\n")
    >>> s = load_orientation_set(p)
    >>> len(s), s.quaternions.tolist()
    (2, [[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0]])
    """
    p = Path(path)
    if not p.is_file():
        raise RouteFileError(f"cannot read orientation file {str(p)!r}: no such file")
    if p.stat().st_size > MAX_BYTES:
        raise RouteFileError(f"orientation file {str(p)!r} is over {MAX_BYTES} bytes; refused")
    suffix = p.suffix.lower()
    try:
        if suffix == ".npy":
            data = np.load(p, allow_pickle=False)
        elif suffix == ".json":
            obj = json.loads(p.read_text(encoding="utf-8"))
            data = obj.get("quaternions") if isinstance(obj, dict) else obj
        elif suffix in (".csv", ".txt"):
            data = _rows_from_csv(p.read_text(encoding="utf-8"))
        else:
            raise RouteFileError(
                f"orientation file {str(p)!r}: unknown format {suffix!r}; "
                "accepted: .csv, .npy, .json"
            )
    except (OSError, UnicodeDecodeError, ValueError) as exc:
        if isinstance(exc, RouteFileError):
            raise
        raise RouteFileError(f"cannot read orientation file {str(p)!r}: {exc}") from None
    try:
        q = check_quaternions(data, name=f"quaternions in {p.name}", tol=1e-6)
    except InvalidInputError as exc:
        raise RouteFileError(str(exc)) from None
    if len(q) > MAX_ORIENTATIONS:
        raise RouteFileError(f"{p.name}: {len(q)} quaternions; at most {MAX_ORIENTATIONS} accepted")
    reps = antipode_quotient(q)
    if len(reps) < 2:
        raise RouteFileError(f"{p.name}: fewer than two distinct orientations (q and -q are one)")
    merged = len(q) - len(reps)
    note = f"{p.name}; {merged} antipodal/duplicate rows merged" if merged else p.name
    return OrientationSet(name or p.stem, reps, note)
