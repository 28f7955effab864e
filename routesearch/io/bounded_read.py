"""Reading input files with bounded work: regular files only, size caps, checks before allocation.

Every file routesearch reads goes through these functions, so no input can hang it (a FIFO, a
terminal, ``/dev/zero``), exhaust its memory (an ``.npy`` header claiming 10^12 rows, a 5 GB
file) or crash the parser (JSON nested 100,000 deep, numbers of 400 digits). Each refusal is a
:class:`~routesearch.errors.RouteFileError` whose message names the file, what was wrong and the
limit.

Examples
--------
>>> import tempfile, pathlib
>>> p = pathlib.Path(tempfile.mkdtemp()) / "a.json"
>>> _ = p.write_text('{"labels": [1, 2]}')
>>> load_json_file(p, what="route file")
{'labels': [1, 2]}
>>> load_json_text("[" * 200 + "]" * 200, what="x")  # doctest: +IGNORE_EXCEPTION_DETAIL
Traceback (most recent call last):
RouteFileError: x is nested 200 deep; at most 64 levels are accepted
"""

from __future__ import annotations

import json
import os
import re
import stat

import numpy as np

from routesearch.errors import RouteFileError, shown

__all__ = [
    "MAX_INPUT_BYTES",
    "MAX_JSON_DEPTH",
    "MAX_NUMBER_CHARS",
    "load_json_file",
    "load_json_text",
    "load_npy",
    "npy_header",
    "read_bytes",
    "read_text",
]

#: Largest input file read (bytes). A 120-cell route is ~100 kB; 100,000 orientations ~5 MB.
MAX_INPUT_BYTES = 64 * 1024 * 1024
#: Deepest JSON nesting accepted (a route file needs 3).
MAX_JSON_DEPTH = 64
#: Longest number literal accepted in JSON (float64 has 17 significant digits).
MAX_NUMBER_CHARS = 40
#: Real numeric dtype kinds accepted in .npy files: signed/unsigned integers and floats.
REAL_KINDS = "iuf"

_KINDS = {
    stat.S_ISDIR: "a directory",
    stat.S_ISFIFO: "a FIFO",
    stat.S_ISCHR: "a character device",
    stat.S_ISBLK: "a block device",
    stat.S_ISSOCK: "a socket",
}


def _open_regular(path: str | os.PathLike, what: str, max_bytes: int) -> tuple[int, int]:
    """Open ``path`` without blocking, check it is a regular file within ``max_bytes``."""
    name = os.fspath(path)
    try:
        fd = os.open(name, os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_CLOEXEC", 0))
    except OSError as exc:
        raise RouteFileError(f"cannot read {what} {shown(name)}: {exc.strerror}") from None
    st = os.fstat(fd)
    if not stat.S_ISREG(st.st_mode):
        os.close(fd)
        kind = next((k for test, k in _KINDS.items() if test(st.st_mode)), "not a regular file")
        raise RouteFileError(f"{what} {shown(name)} is {kind}; only regular files are read")
    if st.st_size > max_bytes:
        os.close(fd)
        raise RouteFileError(
            f"{what} {shown(name)} is {st.st_size:,} bytes; at most {max_bytes:,} bytes are "
            "accepted"
        )
    return fd, st.st_size


def read_bytes(path: str | os.PathLike, *, what: str, max_bytes: int = MAX_INPUT_BYTES) -> bytes:
    """The contents of a regular file of at most ``max_bytes`` (also if it grows meanwhile)."""
    fd, size = _open_regular(path, what, max_bytes)
    try:
        with os.fdopen(fd, "rb") as fh:
            # the file's size first: read(max_bytes + 1) would allocate max_bytes at once
            data = fh.read(size + 1)
            while len(data) <= max_bytes and (
                more := fh.read(min(1 << 20, max_bytes + 1 - len(data)))
            ):
                data += more
    except OSError as exc:
        raise RouteFileError(
            f"cannot read {what} {shown(os.fspath(path))}: {exc.strerror}"
        ) from None
    if len(data) > max_bytes:
        raise RouteFileError(
            f"{what} {shown(os.fspath(path))} is over {max_bytes:,} bytes; refused"
        )
    return data


def read_text(path: str | os.PathLike, *, what: str, max_bytes: int = MAX_INPUT_BYTES) -> str:
    """UTF-8 text of a regular file; a byte-order mark (Excel's "CSV UTF-8") is dropped."""
    data = read_bytes(path, what=what, max_bytes=max_bytes)
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise RouteFileError(
            f"{what} {shown(os.fspath(path))} is not UTF-8 text (byte {exc.start}); save it as "
            "UTF-8"
        ) from None


_STRING = re.compile(rb'"(?:[^"\\]|\\.)*"', re.DOTALL)
#: Bytes that can be part of a JSON number (outside strings, only true/false add an ``e``).
_NUMBER_BYTES = np.zeros(256, dtype=bool)
_NUMBER_BYTES[np.frombuffer(b"0123456789.eE+-", dtype=np.uint8)] = True
#: +1 for a byte that opens a level, -1 for one that closes it.
_NESTING = np.zeros(256, dtype=np.int32)
_NESTING[[ord("["), ord("{")]], _NESTING[[ord("]"), ord("}")]] = 1, -1
_DIGIT = np.zeros(256, dtype=bool)
_DIGIT[np.frombuffer(b"0123456789", dtype=np.uint8)] = True
_CHUNK = 1 << 20


def _may_overflow(codes: np.ndarray) -> bool:
    """Whether an exponent has three digits or more (signed or with leading zeros: a superset):
    the only way a number of at most 40 characters can overflow float64 (10^40 x 10^99 is
    finite). In chunks, each read with the 4 bytes past it (an exponent across the edge)."""
    for lo in range(0, len(codes), _CHUNK):
        c = np.concatenate([codes[lo : lo + _CHUNK + 4], np.zeros(4, dtype=np.uint8)])
        e = np.flatnonzero((c[:_CHUNK] | 0x20) == ord("e"))  # e or E
        j = e + 1 + ((c[e + 1] == ord("+")) | (c[e + 1] == ord("-")))
        if np.any(_DIGIT[c[j]] & _DIGIT[c[j + 1]] & _DIGIT[c[j + 2]]):
            return True
    return False


def _longest_number(codes: np.ndarray) -> int:
    """The longest run of number bytes (an upper bound of the longest number literal), in
    chunks of bounded temporary memory; a run crossing a chunk boundary is carried over."""
    longest, carry = 0, 0
    for lo in range(0, len(codes), _CHUNK):
        c = _NUMBER_BYTES[codes[lo : lo + _CHUNK]]
        edges = np.flatnonzero(np.diff(c.view(np.int8), prepend=np.int8(0), append=np.int8(0)))
        starts, ends = edges[::2], edges[1::2]  # runs [start, end)
        if not len(starts):
            carry = 0
            continue
        runs = ends - starts
        if starts[0] == 0:
            runs[0] += carry
        longest = max(longest, int(runs.max()))
        carry = int(runs[-1]) if ends[-1] == len(c) else 0
    return longest


def _json_shape_check(text: str, what: str, max_depth: int, max_number: int) -> bool:
    """Nesting depth and number lengths, in C-speed passes (no recursion, no big ints); whether
    a number may overflow float64 (then each is parsed with a check)."""
    raw = _STRING.sub(b'""', text.encode("utf-8", "surrogatepass"))
    codes = np.frombuffer(raw, dtype=np.uint8)
    depth, level = 0, 0
    for lo in range(0, len(codes), _CHUNK):  # chunks: bounded temporary memory
        run = level + np.cumsum(_NESTING[codes[lo : lo + _CHUNK]], dtype=np.int32)
        if len(run):
            depth, level = max(depth, int(run.max())), int(run[-1])
    if depth > max_depth:
        raise RouteFileError(
            f"{what} is nested {depth} deep; at most {max_depth} levels are accepted"
        )
    longest = _longest_number(codes)
    if longest > max_number:
        raise RouteFileError(
            f"{what} has a number of {longest} characters; at most {max_number} are accepted "
            "(float64 holds 17 significant digits)"
        )
    return _may_overflow(codes)


def _reject_constant(name: str):
    raise ValueError(f"{name} is not a finite number")


def load_json_text(
    text: str,
    *,
    what: str,
    max_depth: int = MAX_JSON_DEPTH,
    max_number: int = MAX_NUMBER_CHARS,
):
    """Parse JSON with bounded depth and number sizes; NaN, Infinity and overflows refused."""
    may_overflow = _json_shape_check(text, what, max_depth, max_number)

    def parse_float(s: str) -> float:
        x = float(s)
        if not np.isfinite(x):
            raise ValueError(f"{s[:20]} overflows float64")
        return x

    try:
        return json.loads(
            text, parse_constant=_reject_constant, parse_float=parse_float if may_overflow else None
        )
    except json.JSONDecodeError as exc:
        raise RouteFileError(f"{what} is not valid JSON: {exc.msg} at line {exc.lineno}") from None
    except ValueError as exc:
        raise RouteFileError(f"{what}: {exc}; only finite numbers are accepted") from None
    except RecursionError:  # pragma: no cover - the depth check comes first
        raise RouteFileError(f"{what} is nested too deeply") from None


def load_json_file(path: str | os.PathLike, *, what: str, max_bytes: int = MAX_INPUT_BYTES):
    """:func:`load_json_text` of a regular file read with :func:`read_text`."""
    text = read_text(path, what=what, max_bytes=max_bytes)
    return load_json_text(text, what=f"{what} {shown(os.fspath(path))}")


def load_npy(
    path: str | os.PathLike,
    *,
    what: str,
    shapes: tuple[tuple[int | None, ...], ...],
    max_rows: int,
    max_bytes: int = MAX_INPUT_BYTES,
) -> np.ndarray:
    """Load a real-numeric ``.npy`` array as float64, checking its header before allocating.

    Parameters
    ----------
    shapes : tuple of shape patterns
        Accepted shapes, ``None`` for the free row count, e.g. ``((None, 4),)``.
    max_rows : int
        Largest accepted first dimension.

    Raises
    ------
    RouteFileError
        Not a regular file, too large, not an ``.npy`` file, a dtype that is not a real number
        (complex, datetime, object, string, structured, bool), a shape not in ``shapes``, more
        than ``max_rows`` rows, or a header that claims more data than the file holds.
    """
    name = os.fspath(path)
    fd, size = _open_regular(path, what, max_bytes)
    with os.fdopen(fd, "rb") as fh:
        shape, fortran, dtype = npy_header(fh, size, f"{what} {shown(name)}")
        if dtype.kind not in REAL_KINDS or dtype.hasobject or dtype.fields:
            raise RouteFileError(
                f"{what} {shown(name)} has dtype {dtype}; only real numbers (integer or float) are "
                "accepted"
            )
        if not any(_shape_matches(shape, s) for s in shapes):
            want = " or ".join(
                "(" + ", ".join("n" if d is None else str(d) for d in s) + ")" for s in shapes
            )
            raise RouteFileError(f"{what} {shown(name)} has shape {shape}; expected {want}")
        if shape[0] > max_rows:
            raise RouteFileError(
                f"{what} {shown(name)} has {shape[0]:,} rows; at most {max_rows:,} are accepted"
            )
        need = int(np.prod(shape, dtype=np.int64)) * dtype.itemsize
        if need > size - fh.tell():
            raise RouteFileError(
                f"{what} {shown(name)}: its header claims shape {shape} ({need:,} bytes) but the "
                f"file holds {size - fh.tell():,}"
            )
        data = np.frombuffer(fh.read(need), dtype=dtype)
    arr = data.reshape(shape, order="F" if fortran else "C")
    return np.asarray(arr, dtype=np.float64)


def npy_header(fh, size: int, what: str) -> tuple[tuple[int, ...], bool, np.dtype]:
    """The shape, Fortran order and dtype of the ``.npy`` data at ``fh`` (a seekable binary
    file of ``size`` bytes), the header's length checked before numpy reads (and allocates) it.

    Raises
    ------
    RouteFileError
        Not an ``.npy`` header (``what`` names the file in the message).
    """
    fmt = np.lib.format
    try:
        version = fmt.read_magic(fh)
        if version not in ((1, 0), (2, 0), (3, 0)):
            raise ValueError(f"unknown .npy version {version}")
        width = 2 if version == (1, 0) else 4
        header_len = int.from_bytes(fh.read(width), "little")
        if header_len > min(size, 1 << 16):  # checked before numpy reads (and allocates) it
            raise ValueError(f"header of {header_len:,} bytes")
        fh.seek(-width, os.SEEK_CUR)
        reader = fmt.read_array_header_1_0 if version == (1, 0) else fmt.read_array_header_2_0
        return reader(fh)
    except (ValueError, OSError, SyntaxError, TypeError) as exc:
        raise RouteFileError(f"{what} is not a valid .npy file: {exc}") from None


def _shape_matches(shape: tuple, pattern: tuple) -> bool:
    return len(shape) == len(pattern) and all(
        p is None or p == s for s, p in zip(shape, pattern, strict=True)
    )
