"""The binary route file: a route file's columns as numpy arrays in one ``.npz`` archive.

The same schema as the JSON form (``routesearch.route/1``), for routes of 10^5-10^6 nodes (about
110 bytes a node against 420 in JSON, read in a fraction of the time). The archive (a zip, as
:func:`numpy.savez` writes) holds

``fields.json``
    every field of the route file that is not a column, as UTF-8 JSON: ``schema``, ``metric``,
    ``closed``, ``length``, the claims, ``motion`` with its ``signs`` only, ...
``<column>.npy``
    each column of :data:`routesearch.io.route_columns.COLUMNS` the route has: ``labels.npy``
    (int64), ``quaternions.npy`` ((n, 4) float64), ``steps.angle.npy``, ``motion.quaternions.npy``,
    ... (``steps.symbol.npy`` is a unicode array, ``""`` where a step has no symbol).

``numpy.load(path)["labels"]`` reads a column directly. Reading checks the archive with bounded
work before anything is allocated (the members' names, sizes and ``.npy`` headers; no pickles),
then the columns and fields pass the checks of a JSON route file
(:mod:`routesearch.io.route_columns`). Written with fixed member dates, so the same route gives
the same bytes.

Examples
--------
>>> import io
>>> from routesearch.io.route_columns import RouteRecord
>>> buf = io.BytesIO()
>>> write_binary(RouteRecord({"schema": "x"}, {"labels": np.array([2, 1])}), buf)
>>> fields, arrays = read_binary(buf.getvalue(), "r.npz")
>>> fields, arrays["labels"].tolist()
({'schema': 'x'}, [2, 1])
"""

from __future__ import annotations

import io
import json
import zipfile

import numpy as np

from routesearch.errors import RouteFileError, shown
from routesearch.io.bounded_read import load_json_text, npy_header
from routesearch.io.route_columns import COLUMNS, RouteRecord

__all__ = ["BINARY_SUFFIX", "FIELDS_MEMBER", "is_binary", "read_binary", "write_binary"]

#: The suffix :func:`routesearch.io.routefile.save_route` writes the binary form for.
BINARY_SUFFIX = ".npz"
#: The archive member holding the fields that are not columns.
FIELDS_MEMBER = "fields.json"
#: Largest fields member accepted (a route's small fields take about a kilobyte).
MAX_FIELDS_BYTES = 1 << 20
#: Most bytes the members of an archive may hold together, uncompressed (10^6 nodes take
#: about 110 MB).
MAX_DATA_BYTES = 1 << 30
#: Zip members are dated this (the earliest date zip can store): same route, same bytes.
_DATE = (1980, 1, 1, 0, 0, 0)
_ZIP_MAGIC = b"PK\x03\x04"
_MEMBERS = {f"{key}.npy": key for key in COLUMNS}


def is_binary(data: bytes) -> bool:
    """Whether ``data`` (a file's contents) is a zip archive, as a binary route file is."""
    return data[:4] == _ZIP_MAGIC


def write_binary(record: RouteRecord, fh) -> None:
    """Write ``record`` as a binary route file to the binary, seekable file ``fh``."""
    with zipfile.ZipFile(fh, "w", compression=zipfile.ZIP_STORED) as zf:
        text = json.dumps(record.fields, ensure_ascii=False, indent=1, allow_nan=False)
        zf.writestr(_member(FIELDS_MEMBER), text.encode("utf-8"))
        for key, arr in record.columns.items():
            with zf.open(_member(f"{key}.npy"), "w", force_zip64=True) as out:
                np.lib.format.write_array(out, np.ascontiguousarray(arr), allow_pickle=False)


def _member(name: str) -> zipfile.ZipInfo:
    info = zipfile.ZipInfo(name, date_time=_DATE)
    info.external_attr = 0o644 << 16
    return info


def read_binary(data: bytes, name: str) -> tuple[object, dict[str, np.ndarray]]:
    """The decoded fields and the arrays of a binary route file's contents ``data``.

    Raises
    ------
    RouteFileError
        Not a zip archive, a member that is not a route file's (or twice), a member larger than
        the archive allows, a fields member that is not JSON, an ``.npy`` member that is not a
        plain array (object, structured, pickled) or claims more data than it holds.
    """
    try:
        zf = zipfile.ZipFile(io.BytesIO(data))
        infos = zf.infolist()
    except (zipfile.BadZipFile, OSError, ValueError, EOFError) as exc:
        raise RouteFileError(f"{name}: not a valid binary route file (zip): {exc}") from None
    names = [i.filename for i in infos]
    for member in names:
        if member != FIELDS_MEMBER and member not in _MEMBERS:
            raise RouteFileError(
                f"{name}: member {shown(member[:60])} is not part of a route file; accepted: "
                f"{FIELDS_MEMBER} and the columns {', '.join(sorted(_MEMBERS))}"
            )
    if len(set(names)) != len(names) or FIELDS_MEMBER not in names:
        raise RouteFileError(
            f"{name}: a binary route file holds {FIELDS_MEMBER} once and each column at most once"
        )
    claimed = sum(i.file_size for i in infos)
    if claimed > MAX_DATA_BYTES:
        raise RouteFileError(
            f"{name}: its members claim {claimed:,} bytes; at most {MAX_DATA_BYTES:,} are accepted"
        )
    with zf:
        raw = _read_member(zf, FIELDS_MEMBER, MAX_FIELDS_BYTES, name)
        try:
            text = raw.decode("utf-8")
        except UnicodeDecodeError:
            raise RouteFileError(f"{name}: {FIELDS_MEMBER} is not UTF-8 text") from None
        fields = load_json_text(text, what=f"{name}: {FIELDS_MEMBER}")
        arrays, budget = {}, MAX_DATA_BYTES - len(raw)
        for member in names:  # the stated sizes may lie: each read is bounded by what is left
            if member != FIELDS_MEMBER:
                raw = _read_member(zf, member, budget, name)
                budget -= len(raw)
                arrays[_MEMBERS[member]] = _array(raw, name, member)
    return fields, arrays


def _read_member(zf: zipfile.ZipFile, member: str, limit: int, name: str) -> bytes:
    try:
        with zf.open(member) as fh:
            raw = fh.read(limit + 1)
    except (zipfile.BadZipFile, OSError, ValueError, EOFError, RuntimeError) as exc:
        raise RouteFileError(f"{name}: member {member} cannot be read: {exc}") from None
    if len(raw) > limit:
        raise RouteFileError(f"{name}: member {member} is over {limit:,} bytes; refused")
    return raw


def _array(raw: bytes, name: str, member: str) -> np.ndarray:
    """The array of an ``.npy`` member's bytes: a plain array (no objects, no fields)."""
    fh = io.BytesIO(raw)
    shape, fortran, dtype = npy_header(fh, len(raw), f"{name}: member {member}")
    if dtype.hasobject or dtype.fields or dtype.subdtype is not None or dtype.itemsize == 0:
        raise RouteFileError(f"{name}: member {member} has dtype {dtype}; a plain array is needed")
    need = int(np.prod(shape, dtype=np.int64)) * dtype.itemsize
    if need > len(raw) - fh.tell():
        raise RouteFileError(
            f"{name}: member {member}: its header claims shape {shape} ({need:,} bytes) but it "
            f"holds {len(raw) - fh.tell():,}"
        )
    fh.seek(0)
    try:  # the header is checked; numpy decodes the data, never unpickling anything
        return np.load(fh, allow_pickle=False)
    except (ValueError, OSError, EOFError) as exc:
        raise RouteFileError(f"{name}: member {member} cannot be read: {exc}") from None
