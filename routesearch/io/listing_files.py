"""Route listings as files: ``.jsonl`` (one JSON list per line), ``.csv`` or ``.npy``.

:func:`write_optimal_routes` streams every optimal route (:mod:`routesearch.search.listing`) into
a file, atomically, in blocks rendered by numpy; an interrupt finalises the complete routes
written so far under a name that says so (``routes.partial.jsonl``, never the target's, so an
earlier file stays as it was) and raises :class:`~routesearch.errors.EnumerationInterrupted`.
"""

from __future__ import annotations

import contextlib
import os
import shutil
import signal
import threading
import time
from dataclasses import asdict, dataclass, field

import numpy as np

from routesearch.core.orientations import Label
from routesearch.errors import (
    EnumerationInterrupted,
    InvalidInputError,
    Terminated,
    TooLargeError,
    mention,
    shown,
)
from routesearch.io.outputs import atomic_output, check_output_path, partial_name
from routesearch.results import Result
from routesearch.search.counting import undirected_count
from routesearch.search.listing import CHUNK, iter_route_blocks
from routesearch.search.problem import ProblemInput, as_problem
from routesearch.search.tables import MAX_DP_STATES, bytes_per_route

__all__ = [
    "FORMATS",
    "WriteResult",
    "npy_header",
    "text_block",
    "stream_route_lines",
    "token_table",
    "write_optimal_routes",
]

#: Listing file formats.
FORMATS = ("jsonl", "csv", "npy")


def token_table(n: int, fmt: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Each label's text as one fixed-width word: first, middle and last position of a line.

    The text ``"[12,"`` is stored zero-padded in a uint32 (uint64 for longer labels), so a whole
    block renders with three ``take``s and one pass that drops the zero bytes.
    """
    width = 4 if len(str(n)) <= 2 else 8
    forms = ("[{},", "{},", "{}]\n") if fmt == "jsonl" else ("{},", "{},", "{}\n")
    out = []
    for form in forms:
        table = np.zeros((n + 1, width), dtype=np.uint8)
        for k in range(n + 1):
            b = form.format(k).encode()
            table[k, : len(b)] = np.frombuffer(b, dtype=np.uint8)
        out.append(table.view(np.uint32 if width == 4 else np.uint64).ravel())
    first, middle, last = out
    return first, middle, last


def text_block(labels: np.ndarray, tables, fmt: str, sizes=None) -> bytes:
    """Render routes (m, n) of 1-based labels as jsonl or csv lines, vectorised."""
    if sizes is not None:
        # Orbit representatives are few (one per orbit); plain formatting is fine here.
        if fmt == "jsonl":
            lines = [
                f'{{"route":[{",".join(map(str, r))}],"orbit_size":{k}}}\n'
                for r, k in zip(labels.tolist(), sizes.tolist(), strict=True)
            ]
        else:
            lines = [
                ",".join(map(str, r)) + f",{k}\n"
                for r, k in zip(labels.tolist(), sizes.tolist(), strict=True)
            ]
        return "".join(lines).encode()
    first, mid, last = tables
    idx = labels.astype(np.intp)
    out = np.empty(labels.shape, dtype=first.dtype)
    out[:, 0] = first[idx[:, 0]]
    out[:, 1:-1] = mid[idx[:, 1:-1]]
    out[:, -1] = last[idx[:, -1]]
    if labels.shape[1] == 1:
        solo = "[{}]\n" if fmt == "jsonl" else "{}\n"
        return "".join(solo.format(r[0]) for r in labels.tolist()).encode()
    return out.tobytes().translate(None, b"\x00")


@dataclass
class WriteResult(Result):
    """What :func:`write_optimal_routes` wrote.

    Attributes
    ----------
    written : int
        Routes in the file (orbit representatives with ``unique="symmetry"``).
    total_directed : int
        All directed optimal routes of the request (the exact count).
    examined : int
        Complete routes generated before reduction (with ``unique="symmetry"`` most routes are
        never generated: prefixes that cannot be the smallest of their orbit are cut early).
    complete : bool
        False if the listing was interrupted (the file then holds the first ``written``).
    orbit_sizes : dict
        ``{orbit size: number of orbits}`` with ``unique="symmetry"``; ``orbit_size_sum``
        equals ``total_directed`` when complete.
    group_order : int or None
        Number of symmetries acting on the set (reversal included where it keeps the set).
    """

    path: str
    fmt: str
    written: int
    total_directed: int
    examined: int
    unique: str | None
    complete: bool
    seconds: float
    bytes: int
    optimal_length: float
    orbit_size_sum: int | None = None
    orbit_sizes: dict = field(default_factory=dict)
    group_order: int | None = None

    def to_dict(self) -> dict:
        """JSON-ready dictionary of the fields."""
        return asdict(self)

    def summary(self) -> str:
        """One line, as ``routesearch enumerate -o FILE`` prints it."""
        extra = ""
        if self.unique == "symmetry":
            extra = (
                f"; {self.written:,} classes under {self.group_order} symmetries, orbit sizes "
                f"{self.orbit_sizes} (sum {self.orbit_size_sum:,})"
            )
        elif self.unique == "reversal":
            extra = " (a route and its reverse once)"
        return (
            f"wrote {self.written:,} routes to {self.path} ({self.fmt}, {self.bytes:,} bytes, "
            f"{self.seconds:.3g} s) of {self.total_directed:,} directed optimal routes{extra}"
        )


@contextlib.contextmanager
def deferred_signals(enabled: bool, *, raise_now: bool = False):
    """Turn SIGINT/SIGTERM into a flag (a non-empty list) for the duration of the block.

    ``raise_now``: also raise at once (KeyboardInterrupt, or
    :class:`~routesearch.errors.Terminated`), for work that may stop anywhere; the flag stays,
    so that an exception a finaliser swallowed ("Exception ignored in ...") still stops the
    caller at its next look at the flag.
    """
    caught: list[int] = []
    old = {}
    if enabled and threading.current_thread() is threading.main_thread():

        def handler(signum, frame):
            caught.append(signum)
            if raise_now:
                raise Terminated(signum) if signum == signal.SIGTERM else KeyboardInterrupt

        for sig in (signal.SIGINT, signal.SIGTERM):
            if signal.getsignal(sig) in (signal.SIG_IGN, None):
                continue  # respect a deliberately ignored signal (nohup, background jobs)
            old[sig] = signal.signal(sig, handler)
    try:
        yield caught
    finally:
        for sig, h in old.items():
            signal.signal(sig, h)


def npy_header(shape: tuple[int, int], dtype, width: int | None = None) -> bytes:
    """A version-1.0 .npy header padded to ``width`` bytes (so it can be rewritten in place)."""
    d = {
        "descr": np.lib.format.dtype_to_descr(np.dtype(dtype)),
        "fortran_order": False,
        "shape": shape,
    }
    text = repr(d).encode("latin1")
    base = len(b"\x93NUMPY") + 2 + 2 + len(text) + 1
    if width is None:
        width = ((base + 64 + 63) // 64) * 64  # room for the shape to change length
    pad = width - base
    return (
        b"\x93NUMPY\x01\x00"
        + (len(text) + pad + 1).to_bytes(2, "little")
        + text
        + b" " * pad
        + b"\n"
    )


def write_optimal_routes(
    problem: ProblemInput,
    path: str | os.PathLike,
    *,
    metric: str | None = None,
    start: Label | None = None,
    end: Label | None = None,
    closed: bool | None = None,
    fmt: str = "jsonl",
    limit: int | None = None,
    unique: str | None = None,
    progress: bool = True,
    force: bool = False,
    chunk: int = CHUNK,
    max_states: int = MAX_DP_STATES,
    max_bytes: int | None = None,
    handle_signals: bool = True,
) -> WriteResult:
    """Stream every optimal route to ``path`` (jsonl, csv or npy), in chunks, atomically.

    Parameters
    ----------
    problem : RouteProblem
        The set, its metric and the route's ends (or, the old call form, an orientation input
        with ``metric``, ``start``, ``end`` and ``closed``; see
        :func:`~routesearch.search.problem.as_problem`).
    path : str or path-like
        Output file; written to a temporary file beside it and moved into place at the end.
    fmt : {"jsonl", "csv", "npy"}
        ``jsonl``: one JSON array of labels per line (with ``unique="symmetry"``: one object
        ``{"route": [...], "orbit_size": k}`` per line). ``csv``: a header ``v1,...,vn`` (plus
        ``orbit_size``) and one route per line. ``npy``: an (m, n) array of labels, uint8 when
        n < 256 (orbit sizes are not stored in npy).
    limit : int, optional
        Write at most this many routes (the first in lexicographic order).
    unique : {None, "reversal", "symmetry"}
    progress : bool
        tqdm progress bar on stderr for runs over 200,000 routes.
    force : bool
        Overwrite an existing ``path``.
    max_bytes : int, optional
        Refuse up front if the output would be larger (default: the free disk space).
    handle_signals : bool
        While the file is written (main thread only), SIGINT and SIGTERM stop the listing
        after the current block instead of killing it mid-write; the previous handlers are
        restored afterwards. Ignored signals stay ignored.

    Returns
    -------
    WriteResult

    Raises
    ------
    TooLargeError
        Before any work, if the subset table or the output cannot fit.
    EnumerationInterrupted
        On Ctrl-C or SIGTERM: the complete routes written so far are finalised under
        :func:`~routesearch.io.outputs.partial_name` of ``path``; ``path`` is not touched.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> from routesearch import RouteProblem
    >>> out = pathlib.Path(tempfile.mkdtemp()) / "r.jsonl"
    >>> res = write_optimal_routes(RouteProblem("16-cell", start=1), out)
    >>> res.written, out.read_text().splitlines()[0]
    (6, '[1,2,3,4]')
    """
    t0 = time.perf_counter()
    if fmt not in FORMATS:
        raise InvalidInputError(
            f"unknown format {shown(fmt)}; accepted: {', '.join(FORMATS)}", param="fmt"
        )
    if fmt == "npy" and unique == "symmetry":
        raise InvalidInputError(
            f"npy cannot hold orbit sizes; use jsonl or csv with {mention('unique', 'symmetry')}",
            param="fmt",
        )
    target = check_output_path(path, force=force)
    t, group, blocks = iter_route_blocks(
        as_problem(problem, metric, start=start, end=end, closed=closed),
        limit=limit,
        unique=unique,
        max_states=max_states,
        chunk=chunk,
    )
    p = t.p
    expected = {None: t.count, "reversal": undirected_count(p, t.count)}.get(unique, t.count)
    if limit is not None:
        expected = min(expected, limit)
    size = expected * (bytes_per_route(p.n, fmt) + (10 if unique == "symmetry" else 0))
    free = shutil.disk_usage(target.parent if str(target.parent) else ".").free
    cap = free if max_bytes is None else max_bytes
    if size > cap:
        raise TooLargeError(
            f"{expected} routes need about {size / 1e9:.3g} GB in {fmt}, more than "
            f"{'the free disk space' if max_bytes is None else mention('max_bytes', None)} "
            f"({cap / 1e9:.3g} GB); "
            f"pass {mention('limit', None)} or {mention('unique', None)}, or count the routes "
            "instead of listing them"
        )
    table = token_table(p.n, fmt) if fmt != "npy" else None
    dtype = np.uint8 if p.n < 256 else np.uint16
    written = examined = 0
    orbit_hist: dict[int, int] = {}
    interrupted = False
    bar = None
    # a bar only on a terminal: tqdm's \r updates would litter a log file
    if progress and t.count > 200_000 and _stderr_is_terminal():
        from tqdm import tqdm

        # the symmetry reduction skips most routes unseen, so it has no meaningful total
        total = None if unique == "symmetry" else (t.count if limit is None else expected)
        bar = tqdm(total=total, unit="route", unit_scale=True, desc="routes", leave=False)
    header_len = 0
    out = atomic_output(target, "wb", force=force)
    with deferred_signals(handle_signals) as caught, out as fh:
        good = 0  # byte offset after the last complete block
        try:
            if fmt == "npy":
                head = npy_header((expected, p.n), dtype)
                header_len = len(head)
                fh.write(head)
            elif fmt == "csv":
                cols = ",".join(f"v{k}" for k in range(1, p.n + 1))
                fh.write((cols + (",orbit_size" if unique == "symmetry" else "") + "\n").encode())
            good = fh.tell()
            for block, reps, sizes in blocks:
                if caught:
                    break  # a signal arrived: stop between blocks, the file is consistent
                labels = reps + 1
                if fmt == "npy":
                    data = labels.astype(dtype).tobytes()
                else:
                    data = text_block(labels, table, fmt, sizes)
                _write_all(fh, data)
                good += len(data)
                written += len(reps)
                examined += len(block)
                if sizes is not None:
                    vals, cnt = np.unique(sizes, return_counts=True)
                    for a, b in zip(vals.tolist(), cnt.tolist(), strict=True):
                        orbit_hist[a] = orbit_hist.get(a, 0) + b
                if bar is not None:
                    bar.update(len(block))
        except KeyboardInterrupt:
            # Only when signals are not deferred (another thread, handle_signals=False): a
            # block may have been cut mid-write; drop it, keep only complete routes.
            interrupted = True
            fh.flush()
            fh.truncate(good)
            fh.seek(good)
        finally:
            if bar is not None:
                bar.close()
        if fmt == "npy" and written != expected:
            fh.flush()
            fh.seek(0)
            fh.write(npy_header((written, p.n), dtype, width=header_len))
            fh.seek(0, os.SEEK_END)
        interrupted = interrupted or bool(caught)
        if interrupted:  # never under the target's name: an earlier file stays as it was
            out.commit_to = partial_name(target)
    target = out.commit_to
    res = WriteResult(
        path=str(target),
        fmt=fmt,
        written=written,
        total_directed=t.count,
        examined=examined,
        unique=unique,
        complete=not interrupted,
        seconds=time.perf_counter() - t0,
        bytes=target.stat().st_size,
        optimal_length=t.optimum,
        orbit_size_sum=(
            int(sum(k * v for k, v in orbit_hist.items())) if unique == "symmetry" else None
        ),
        orbit_sizes={int(k): int(v) for k, v in sorted(orbit_hist.items())},
        group_order=None if group is None else group.order,
    )
    if interrupted:
        signum = caught[0] if caught else signal.SIGINT
        raise EnumerationInterrupted(written, str(target), signum=int(signum))
    return res


# ------------------------------------------------------------------------------- symmetries


def _stderr_is_terminal() -> bool:
    import sys

    try:
        return sys.stderr.isatty()
    except (AttributeError, ValueError):
        return False


def _write_all(stream, data: bytes) -> None:
    """``stream.write(data)`` to the last byte: a signal handled during a large write to a
    pipe makes ``BufferedWriter.write`` return a short count (the rest would be lost)."""
    view = memoryview(data)
    while view:
        n = stream.write(view)
        view = view[n if n is not None else 0 :]


def stream_route_lines(stream, problem, *, fmt: str = "jsonl", limit=None, unique=None) -> int:
    """Write every optimal route of ``problem`` as text lines to a binary ``stream`` (a pipe).

    ``fmt`` is ``"jsonl"`` or ``"csv"`` (``.npy`` needs a seekable file: use
    :func:`write_optimal_routes`). Returns the number of routes written.
    """
    if fmt not in ("jsonl", "csv"):
        raise InvalidInputError(
            f"streamed listings are jsonl or csv, got {shown(fmt)}", param="fmt"
        )
    _, _, blocks = iter_route_blocks(problem, limit=limit, unique=unique)
    tables = token_table(problem.n, fmt)
    if fmt == "csv":
        cols = ",".join(f"v{k}" for k in range(1, problem.n + 1))
        stream.write((cols + (",orbit_size" if unique == "symmetry" else "") + "\n").encode())
    written = 0
    with deferred_signals(True) as caught:
        for _, reps, sizes in blocks:
            if caught:
                break  # between blocks: every line written is a complete route
            _write_all(stream, text_block(reps + 1, tables, fmt, sizes))
            written += len(reps)
        stream.flush()
    if caught:
        if caught[0] == signal.SIGTERM:
            raise Terminated(signal.SIGTERM)
        raise KeyboardInterrupt(f"interrupted (SIGINT): {written:,} complete routes written")
    return written
