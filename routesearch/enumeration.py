"""Exact counting and fast listing of all optimal routes through a set of orientations.

An *optimal route* is a Hamiltonian path (or, with ``closed=True``, a closed tour) through every
orientation of a set, of minimum total length under a metric (see :mod:`routesearch.graph`). The
orientations are unit quaternions ``(w, x, y, z)``, one per label ``1..n``; q and -q are the same
rotation, and the ``quotient`` metric already minimises over both signs.

How the minimum is proved
    A dynamic programme over subsets (Held-Karp) computes, for every set ``S`` of orientations and
    every ``v`` in it, the minimum length of a path that covers exactly ``S`` and ends at ``v``
    together with the number of such minimum paths. It is exhaustive, so the minimum it reports is
    the true minimum, independent of any solver. Lengths are sums of distinct distance values;
    two sums are treated as equal when they agree to :data:`LENGTH_TOL` radians (the distances of
    the polytopes are algebraic numbers whose distinct sums differ by far more). Where the
    minimum equals ``(number of steps) x (smallest distance)`` the result has a combinatorial
    certificate as well: no route can use a step shorter than the smallest distance.

How the routes are listed
    The same programme run from the ends gives, for every state (visited set, current
    orientation), the minimum length of any completion and the number of optimal completions.
    Listing expands a numpy frontier of partial routes one step at a time and keeps a step only
    if it leaves an optimal completion, so every partial route kept extends to an optimal route
    and nothing is ever thrown away. Because the number of completions of each partial route is
    known, the frontier is cut into chunks of at most ``chunk`` routes; each chunk is expanded to
    full routes and written as one block. Routes come out in lexicographic order of labels.

Counting conventions (also in :attr:`CountResult.convention`)
    ``count`` is the number of *directed* sequences: a route and its reverse are two. With free
    ends the undirected count is half of it. With a fixed start (or start and end) the reverse of
    a route is not in the set, so the two counts are equal. A closed tour is listed once per
    direction, starting at ``start`` (label 1 by default), so rotations are identified and
    ``count`` is the number of directed Hamiltonian cycles; ``count_undirected`` (cycles up to
    rotation *and* reflection) is half of it.

Examples
--------
>>> from routesearch import orientation_set
>>> r = count_optimal_routes(orientation_set("16-cell"))
>>> r.count, r.count_undirected, r.optimal_length_symbol
(24, 12, '3π/2')
"""

from __future__ import annotations

import contextlib
import os
import shutil
import signal
import threading
import time
from collections.abc import Iterator
from dataclasses import asdict, dataclass, field

import numpy as np

from .ends import check_route_ends
from .errors import InvalidInputError, TooLargeError
from .graph import LENGTH_TOL, angle_matrix, check_metric, distance_levels, symbolic_angle
from .outputs import atomic_output, check_output_path
from .polytopes import as_orientation_set

__all__ = [
    "FORMATS",
    "LENGTH_TOL",
    "MAX_DP_STATES",
    "UNIQUE",
    "CountResult",
    "EnumerationInterrupted",
    "WriteResult",
    "automorphism_group",
    "count_optimal_routes",
    "iter_optimal_routes",
    "optimal_route_array",
    "route_orbits",
    "write_optimal_routes",
]

#: Largest subset-DP table (2^n * n entries) built without being asked; n <= 18.
MAX_DP_STATES = 1 << 23
#: Output formats of :func:`write_optimal_routes`.
FORMATS = ("jsonl", "csv", "npy")
#: Reductions accepted by ``unique=``.
UNIQUE = (None, "reversal", "symmetry")
#: Largest automorphism group stored element by element.
MAX_GROUP = 2_000_000


class EnumerationInterrupted(KeyboardInterrupt):
    """Ctrl-C / SIGTERM during :func:`write_optimal_routes`; the file holds ``written`` routes.

    It is a :class:`KeyboardInterrupt`, so an interrupt still stops the caller; the output file
    has been finalised first and contains only complete routes.
    """

    def __init__(self, written: int, path: str):
        super().__init__(f"interrupted: {written} complete routes written to {path}")
        self.written = written
        self.path = path


# ------------------------------------------------------------------------------ problem setup
@dataclass(frozen=True)
class _Problem:
    """A validated request: weights, levels, 0-based constraints, and what they mean."""

    name: str
    metric: str
    weights: np.ndarray  # (n, n) radians
    levels: np.ndarray  # (n, n) int, -1 on the diagonal
    level_values: np.ndarray  # (L,)
    start: int | None  # 0-based
    end: int | None
    closed: bool
    quaternions: np.ndarray | None = None

    @property
    def n(self) -> int:
        return len(self.weights)

    @property
    def steps(self) -> int:
        return self.n if self.closed else self.n - 1

    def label(self, i: int | None) -> int | None:
        return None if i is None else i + 1


def _problem(q, metric, start, end, closed) -> _Problem:
    s = as_orientation_set(q)
    check_metric(metric)
    n = len(s)
    i0, i1 = check_route_ends(n, start, end, closed, name=s.name)
    if closed and i0 is None:
        i0 = 0
    a = angle_matrix(s.quaternions, metric)
    values, level = distance_levels(a)
    return _Problem(s.name, metric, a, level, values, i0, i1, bool(closed), s.quaternions)


def _check_dp_size(p: _Problem, max_states: int) -> None:
    states = (1 << p.n) * p.n
    if states > max_states:
        raise TooLargeError(
            f"{p.name}: {p.n} orientations; exact counting or listing needs a subset table of "
            f"2^{p.n}*{p.n} = {float(states):.3g} states (limit {max_states:.3g}, n <= "
            f"{_max_n(max_states)}); {_quick_estimate(p)}; run `routesearch estimate` for an "
            "estimate with a confidence interval"
        )


def _quick_estimate(p: _Problem) -> str:
    """A few hundred probes, to put a size on a refusal (well under a second)."""
    if p.quaternions is None:
        return "no estimate available"
    from .estimate import estimate_route_count

    samples = 300
    try:
        r = estimate_route_count(
            p.quaternions,
            p.metric,
            start=p.label(p.start),
            end=p.label(p.end),
            closed=p.closed,
            samples=samples,
            seed=0,
        )
    except Exception as exc:  # the refusal must not fail because of its own hint
        return f"no estimate ({type(exc).__name__})"
    if not r.exists:
        return f"a quick estimate ({samples} probes) completed no route"
    size = r.estimate * _bytes_per_route(p.n, "jsonl")
    return (
        f"a quick estimate ({samples} probes, seed 0) puts the number of optimal routes near "
        f"{r.estimate:.2g} (about {size:.2g} bytes as jsonl)"
    )


def _max_n(max_states: int) -> int:
    n = 1
    while (1 << (n + 1)) * (n + 1) <= max_states:
        n += 1
    return n


# -------------------------------------------------------------------------------- subset DP
def _subset_dp(w: np.ndarray, init: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Held-Karp with counting: ``f[S, v]`` min length of a path covering ``S`` ending at ``v``.

    The path starts at some ``s`` with finite ``init[s]`` (its cost is added once). ``c[S, v]``
    counts the paths attaining ``f[S, v]`` within :data:`LENGTH_TOL`. Vectorised over all subsets
    of one size at a time (pull form), so the Python loop is only over sizes and end vertices.
    """
    n = len(w)
    size = 1 << n
    f = np.full((size, n), np.inf)
    c = np.zeros((size, n), dtype=np.int64)
    for s in np.flatnonzero(np.isfinite(init)):
        f[1 << s, s] = init[s]
        c[1 << s, s] = 1
    masks = np.arange(size, dtype=np.int64)
    pop = np.zeros(size, dtype=np.int64)
    for b in range(n):
        pop += (masks >> b) & 1
    by_size = np.argsort(pop, kind="stable")
    bounds = np.searchsorted(pop[by_size], np.arange(n + 2))
    for k in range(2, n + 1):
        layer = by_size[bounds[k] : bounds[k + 1]]
        for u in range(n):
            mu = layer[((layer >> u) & 1) == 1]
            prev = mu ^ (1 << u)
            cand = f[prev] + w[:, u]  # f[prev, v] is inf for v outside prev (incl. v == u)
            best = cand.min(axis=1)
            tie = cand <= best[:, None] + LENGTH_TOL
            f[mu, u] = best
            c[mu, u] = np.where(np.isfinite(best), (c[prev] * tie).sum(axis=1), 0)
    return f, c


@dataclass
class _Tables:
    """The reverse DP (from the allowed ends) plus the optimum; enough to count and to list."""

    p: _Problem
    fe: np.ndarray  # fe[T, u]: min length of a path from u covering T to an allowed end
    ce: np.ndarray
    starts: np.ndarray  # 0-based allowed first orientations that reach the optimum
    optimum: float
    count: int
    _next: tuple | None = None

    def next_steps(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Listing tables, built once: ``nxt[T, v]`` bitmask of the optimal next orientations
        from ``v`` with ``T`` (``v`` included) still to cover; set bits of every mask in CSR form
        (``off``, ``val``, ``pop``)."""
        if self._next is None:
            n = self.p.n
            size = 1 << n
            masks = np.arange(size, dtype=np.int64)
            nxt = np.zeros((size, n), dtype=np.int64)
            w = self.p.weights
            for v in range(n):
                has_v = ((masks >> v) & 1) == 1
                tv = masks[has_v]
                rest = tv ^ (1 << v)
                need = self.fe[tv, v]
                with np.errstate(invalid="ignore"):  # inf - inf where no completion exists
                    ok = np.abs(w[v][None, :] + self.fe[rest] - need[:, None]) <= LENGTH_TOL
                bits = (ok.astype(np.int64) << np.arange(n, dtype=np.int64)).sum(axis=1)
                nxt[tv, v] = bits
            pop = np.zeros(size, dtype=np.int64)
            for b in range(n):
                pop += (masks >> b) & 1
            off = np.concatenate([[0], np.cumsum(pop)])
            bitmat = ((masks[:, None] >> np.arange(n)) & 1).astype(bool)
            val = np.nonzero(bitmat)[1].astype(np.int16)  # row-major: ascending bits per mask
            self._next = (nxt, off, val, pop)
        return self._next


def _tables(p: _Problem, max_states: int = MAX_DP_STATES) -> _Tables:
    _check_dp_size(p, max_states)
    n = p.n
    w = p.weights
    if p.closed:
        # A tour from s is a path s -> ... -> e plus the closing step e -> s: run the reverse DP
        # from every e != s with the closing step as its initial cost.
        init = w[:, p.start].copy()
        init[p.start] = np.inf
    else:
        init = np.zeros(n) if p.end is None else np.full(n, np.inf)
        if p.end is not None:
            init[p.end] = 0.0
    if n == 1:
        init = np.zeros(1)
    fe, ce = _subset_dp(w, init)
    full = (1 << n) - 1
    first = np.arange(n) if p.start is None else np.array([p.start])
    lengths = fe[full, first]
    optimum = float(lengths.min())
    hit = first[lengths <= optimum + LENGTH_TOL]
    count = int(ce[full, hit].sum()) if np.isfinite(optimum) else 0
    return _Tables(p, fe, ce, hit, optimum, count)


# ------------------------------------------------------------------------------------ counts
@dataclass
class CountResult:
    """Exact number of optimal routes and the proof of their length.

    Attributes
    ----------
    count : int
        Directed sequences (see :attr:`convention`).
    count_undirected : int
        A route and its reverse once (closed tours: up to rotation and reflection).
    optimal_length : float
        Minimum total length, radians, under ``metric``.
    optimal_length_symbol : str or None
        The same as a multiple of π where it is one (``"11π/3"``).
    steps : int
        Steps per route (n - 1, or n for a closed tour).
    smallest_step : float
        Smallest distance between two distinct orientations.
    all_smallest : bool
        The optimum uses only smallest steps: a combinatorial certificate of optimality.
    step_levels : dict
        Steps of the lexicographically first optimal route per distance (symbol or radians).
    certificate : str
        Why the length is the minimum.
    exact : bool
        Always true: the count comes from an exhaustive dynamic programme.
    method : str
    convention : str
    """

    name: str
    metric: str
    n: int
    start: int | None
    end: int | None
    closed: bool
    count: int
    count_undirected: int
    optimal_length: float
    optimal_length_symbol: str | None
    steps: int
    smallest_step: float
    smallest_step_symbol: str | None
    all_smallest: bool
    step_levels: dict
    certificate: str
    convention: str
    exact: bool = True
    method: str = "subset dynamic programme (Held-Karp) with path counting"
    seconds: float = 0.0
    first_route: list[int] = field(default_factory=list)

    def to_dict(self) -> dict:
        """JSON-ready dictionary (``count`` first)."""
        d = asdict(self)
        return {"count": d.pop("count"), "exact": d.pop("exact"), **d}


def _convention(p: _Problem) -> str:
    if p.closed:
        return (
            f"closed tours listed from label {p.start + 1}, one per direction (rotations "
            "identified): count = directed Hamiltonian cycles; count_undirected = cycles up to "
            "rotation and reflection = count / 2"
        )
    if p.start is None and p.end is None:
        return "free ends: count = directed sequences; count_undirected = count / 2"
    return "an end is fixed, so the reverse of a route is not in the set: count = count_undirected"


def _undirected(p: _Problem, count: int) -> int:
    if p.n == 1:
        return count
    if p.closed or (p.start is None and p.end is None):
        return count // 2
    return count


def _symbol(x: float) -> str | None:
    return symbolic_angle(x, max_denominator=60, tol=1e-8)


def count_optimal_routes(
    q,
    metric: str = "quotient",
    *,
    start=None,
    end=None,
    closed: bool = False,
    max_states: int = MAX_DP_STATES,
) -> CountResult:
    """Count the optimal routes exactly, without listing them.

    Parameters
    ----------
    q : OrientationSet or array_like, shape (n, 4)
        Unit quaternions ``(w, x, y, z)``, label ``k`` in row ``k - 1``.
    metric : {"quotient", "paper"}
    start, end : int, optional
        1-based labels of the first / last orientation.
    closed : bool
        Closed tours (return to the start) instead of open paths.
    max_states : int
        Refuse (:class:`~routesearch.errors.TooLargeError`) if the subset table would be larger.

    Returns
    -------
    CountResult

    Examples
    --------
    >>> from routesearch import orientation_set
    >>> s = orientation_set("24-cell")
    >>> r = count_optimal_routes(s, "paper", start=1)
    >>> r.count, r.optimal_length_symbol, r.all_smallest
    (4848, '11π/3', True)
    """
    t0 = time.perf_counter()
    p = _problem(q, metric, start, end, closed)
    t = _tables(p, max_states)
    first = next(_chunks(t, limit=1), None)
    first_route = [] if first is None else [int(x) + 1 for x in first[0]]
    levels: dict[str, int] = {}
    if first is not None:
        r = first[0]
        pairs = list(zip(r[:-1], r[1:], strict=True)) + ([(r[-1], r[0])] if p.closed else [])
        for i, j in pairs:
            key = _symbol(p.weights[i, j]) or f"{p.weights[i, j]:.12g}"
            levels[key] = levels.get(key, 0) + 1
    smallest = float(p.level_values[0]) if len(p.level_values) else 0.0
    all_small = bool(abs(t.optimum - p.steps * smallest) <= LENGTH_TOL * max(1, p.steps))
    sym = _symbol(smallest)
    if all_small:
        cert = (
            f"every one of the {p.steps} steps has the smallest distance "
            f"{sym or f'{smallest:.12g}'} occurring between two orientations, so no route "
            "can be shorter; the subset programme confirms it exhaustively"
        )
    else:
        cert = (
            "exhaustive subset dynamic programme over all 2^n*n states (no route of the "
            f"requested kind uses only the smallest distance {sym or f'{smallest:.12g}'})"
        )
    return CountResult(
        name=p.name,
        metric=metric,
        n=p.n,
        start=p.label(p.start),
        end=p.label(p.end),
        closed=p.closed,
        count=t.count,
        count_undirected=_undirected(p, t.count),
        optimal_length=t.optimum,
        optimal_length_symbol=_symbol(t.optimum),
        steps=p.steps,
        smallest_step=smallest,
        smallest_step_symbol=sym,
        all_smallest=all_small,
        step_levels=levels,
        certificate=cert,
        convention=_convention(p),
        seconds=time.perf_counter() - t0,
        first_route=first_route,
    )


# ---------------------------------------------------------------------------------- listing
CHUNK = 1 << 18


def _one_step(t: _Tables, pre: np.ndarray, vis: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Extend every partial route by each next orientation that keeps an optimal completion."""
    n = t.p.n
    full = (1 << n) - 1
    nxt, off, val, pop = t.next_steps()
    v = pre[:, -1]
    rest = full & ~vis
    if pre.shape[1] == n - 1:
        # One orientation left: the step is forced (the state was kept, so it is optimal).
        new = np.empty((len(pre), n), dtype=pre.dtype)
        new[:, :-1] = pre
        new[:, -1] = val[off[rest]]
        return new, vis | rest
    nm = nxt[rest | (np.int64(1) << v), v]
    cnt = pop[nm]
    rows = np.repeat(np.arange(len(pre)), cnt)
    first = np.cumsum(cnt) - cnt
    local = np.arange(len(rows)) - np.repeat(first, cnt)
    us = val[np.repeat(off[nm], cnt) + local]  # ascending -> lexicographic order kept
    new = np.empty((len(rows), pre.shape[1] + 1), dtype=pre.dtype)
    new[:, :-1] = pre[rows]
    new[:, -1] = us
    return new, vis[rows] | (np.int64(1) << us.astype(np.int64))


def _completions(t: _Tables, pre: np.ndarray, vis: np.ndarray) -> np.ndarray:
    full = (1 << t.p.n) - 1
    v = pre[:, -1]
    return t.ce[(full & ~vis) | (np.int64(1) << v), v]


def _chunks(
    t: _Tables, *, limit: int | None = None, chunk: int = CHUNK, prefilter=None
) -> Iterator[np.ndarray]:
    """Blocks (m, n) of 0-based optimal routes in lexicographic order, each m <= chunk.

    ``prefilter(pre) -> keep`` may drop partial routes that cannot lead to a wanted route
    (used by the symmetry reduction); ``limit`` must then be None.
    """

    def step(pre, vis):
        pre, vis = _one_step(t, pre, vis)
        if prefilter is not None:
            keep = prefilter(pre)
            pre, vis = pre[keep], vis[keep]
        return pre, vis

    if t.count == 0 or limit == 0:
        return
    n = t.p.n
    dtype = np.int16
    pre = t.starts.astype(dtype)[:, None]
    vis = np.int64(1) << t.starts.astype(np.int64)
    if prefilter is not None:
        keep = prefilter(pre)
        pre, vis = pre[keep], vis[keep]
    left = [t.count if limit is None else min(limit, t.count)]

    def expand(pre, vis):
        if left[0] <= 0:
            return
        comp = _completions(t, pre, vis)
        if pre.shape[1] == n or int(comp.sum()) <= chunk:
            # Expanding a block whose completions fit in one chunk never exceeds a chunk.
            if left[0] < int(comp.sum()):
                keep = np.searchsorted(np.cumsum(comp), left[0]) + 1
                pre, vis = pre[:keep], vis[:keep]
            while pre.shape[1] < n and len(pre):
                pre, vis = step(pre, vis)
            out = pre[: left[0]]
            left[0] -= len(out)
            yield out
            return
        if len(pre) > 1:
            # Split the block into consecutive pieces of at most `chunk` completions each.
            cum = np.cumsum(comp)
            cuts = np.searchsorted(cum, np.arange(chunk, int(cum[-1]), chunk), side="right")
            edges = np.unique(np.concatenate([[0], cuts, [len(pre)]]))
            if len(edges) > 2:
                for a, b in zip(edges[:-1], edges[1:], strict=True):
                    yield from expand(pre[a:b], vis[a:b])
                return
        yield from expand(*step(pre, vis))

    yield from expand(pre, vis)


def _reduce(t: _Tables, block: np.ndarray, unique, group) -> tuple[np.ndarray, np.ndarray | None]:
    """Keep one route per orbit; return the kept routes and their orbit sizes (or None)."""
    if unique is None:
        return block, None
    p = t.p
    if unique == "reversal":
        # Orbits of {route, reverse} have size 2 when the reverse is in the set; only the
        # symmetry reduction reports sizes (they are all 1 or 2 here, see the convention).
        if p.n < 2:
            return block, None
        if p.closed:
            return block[block[:, 1] < block[:, -1]], None
        if p.start is None and p.end is None:
            return block[block[:, 0] < block[:, -1]], None
        return block, None
    canon = group.canonical(block)
    keep = np.all(canon == block, axis=1)
    reps = block[keep]
    return reps, group.orbit_sizes(reps)


def _validate_options(unique, limit) -> None:
    if unique not in UNIQUE:
        raise InvalidInputError(
            f"unknown reduction unique={unique!r}; accepted: none, reversal, symmetry"
        )
    if limit is not None and (not isinstance(limit, (int, np.integer)) or limit < 0):
        raise InvalidInputError(f"limit must be a non-negative integer, got {limit!r}")


def _iter_blocks(q, metric, start, end, closed, *, limit, unique, max_states, chunk):
    """(tables, generator of (routes, orbit sizes) blocks), routes 0-based, after reduction."""
    _validate_options(unique, limit)
    p = _problem(q, metric, start, end, closed)
    t = _tables(p, max_states)
    group = _RouteGroup.for_problem(p) if unique == "symmetry" else None

    def gen():
        left = limit
        # With a reduction the raw stream is thinned, so the raw limit cannot be used.
        raw_limit = limit if unique is None else None
        pf = None if group is None else group.prefix_filter
        for block in _chunks(t, limit=raw_limit, chunk=chunk, prefilter=pf):
            reps, sizes = _reduce(t, block, unique, group)
            if left is not None:
                reps = reps[:left]
                sizes = None if sizes is None else sizes[:left]
                left -= len(reps)
            yield block, reps, sizes
            if left is not None and left <= 0:
                return

    return t, group, gen()


def iter_optimal_routes(
    q,
    metric: str = "quotient",
    *,
    start=None,
    end=None,
    closed: bool = False,
    limit: int | None = None,
    unique: str | None = None,
    max_states: int = MAX_DP_STATES,
) -> Iterator[tuple[int, ...]]:
    """Every optimal route as a tuple of 1-based labels, in lexicographic order (an iterator).

    Bad arguments and sizes that cannot be counted are refused when this is called, not at the
    first ``next()``.

    Parameters are those of :func:`count_optimal_routes`, plus ``limit`` (stop after that many)
    and ``unique`` (``None``: all directed routes; ``"reversal"``: a route and its reverse once;
    ``"symmetry"``: one route per orbit of the weighted graph's automorphisms, see
    :func:`route_orbits`). The work is done in numpy blocks; this generator only unpacks them.

    Examples
    --------
    >>> from routesearch import orientation_set
    >>> list(iter_optimal_routes(orientation_set("16-cell"), start=1, limit=2))
    [(1, 2, 3, 4), (1, 2, 4, 3)]
    """
    _, _, blocks = _iter_blocks(
        q,
        metric,
        start,
        end,
        closed,
        limit=limit,
        unique=unique,
        max_states=max_states,
        chunk=CHUNK,
    )
    # Validation and the subset table happen above, when the function is called; only the
    # unpacking below is lazy.
    return _unpack(blocks)


def _unpack(blocks) -> Iterator[tuple[int, ...]]:
    for _, reps, _ in blocks:
        for row in (reps + 1).tolist():
            yield tuple(row)


def optimal_route_array(
    q,
    metric: str = "quotient",
    *,
    start=None,
    end=None,
    closed: bool = False,
    limit: int | None = None,
    unique: str | None = None,
    max_routes: int = 20_000_000,
    max_states: int = MAX_DP_STATES,
) -> np.ndarray:
    """All optimal routes as one array of 1-based labels, shape (count, n), lexicographic.

    Refuses (:class:`~routesearch.errors.TooLargeError`) if more than ``max_routes`` rows would
    be returned.

    Examples
    --------
    >>> from routesearch import orientation_set
    >>> optimal_route_array(orientation_set("16-cell"), start=1, end=4).tolist()
    [[1, 2, 3, 4], [1, 3, 2, 4]]
    """
    t, _, blocks = _iter_blocks(
        q,
        metric,
        start,
        end,
        closed,
        limit=limit,
        unique=unique,
        max_states=max_states,
        chunk=CHUNK,
    )
    total = t.count if limit is None else min(limit, t.count)
    if total > max_routes:
        raise TooLargeError(
            f"{total} routes of {t.p.n} labels exceed max_routes={max_routes}; "
            "stream them with iter_optimal_routes or write_optimal_routes"
        )
    parts = [reps.astype(np.int16) + 1 for _, reps, _ in blocks]
    return np.concatenate(parts) if parts else np.empty((0, t.p.n), dtype=np.int16)


# ---------------------------------------------------------------------------- file writing
def _token_table(n: int, fmt: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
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
    return tuple(out)


def _text_block(labels: np.ndarray, tables, fmt: str, sizes=None) -> bytes:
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


def _bytes_per_route(n: int, fmt: str) -> int:
    digits = sum(len(str(k)) for k in range(1, n + 1))
    if fmt == "npy":
        return n * (1 if n < 256 else 2)
    return digits + n + (2 if fmt == "jsonl" else 0)


@dataclass
class WriteResult:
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
        return asdict(self)


@contextlib.contextmanager
def _deferred_signals(enabled: bool):
    """Turn SIGINT/SIGTERM into a flag (a non-empty list) for the duration of the block."""
    caught: list[int] = []
    old = {}
    if enabled and threading.current_thread() is threading.main_thread():

        def handler(signum, frame):
            caught.append(signum)

        for sig in (signal.SIGINT, signal.SIGTERM):
            if signal.getsignal(sig) in (signal.SIG_IGN, None):
                continue  # respect a deliberately ignored signal (nohup, background jobs)
            old[sig] = signal.signal(sig, handler)
    try:
        yield caught
    finally:
        for sig, h in old.items():
            signal.signal(sig, h)


def _npy_header(shape: tuple[int, int], dtype, width: int | None = None) -> bytes:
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
    q,
    metric: str = "quotient",
    *,
    path,
    start=None,
    end=None,
    closed: bool = False,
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
    q, metric, start, end, closed
        As in :func:`count_optimal_routes`.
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
        On Ctrl-C or SIGTERM: the file is finalised first (moved into place) and holds only
        the complete routes written so far.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> from routesearch import orientation_set
    >>> out = pathlib.Path(tempfile.mkdtemp()) / "r.jsonl"
    >>> res = write_optimal_routes(orientation_set("16-cell"), path=out, start=1)
    >>> res.written, out.read_text().splitlines()[0]
    (6, '[1,2,3,4]')
    """
    t0 = time.perf_counter()
    if fmt not in FORMATS:
        raise InvalidInputError(f"unknown format {fmt!r}; accepted: {', '.join(FORMATS)}")
    if fmt == "npy" and unique == "symmetry":
        raise InvalidInputError(
            "npy cannot hold orbit sizes; use jsonl or csv with unique='symmetry'"
        )
    target = check_output_path(path, force=force)
    t, group, blocks = _iter_blocks(
        q,
        metric,
        start,
        end,
        closed,
        limit=limit,
        unique=unique,
        max_states=max_states,
        chunk=chunk,
    )
    p = t.p
    expected = {None: t.count, "reversal": _undirected(p, t.count)}.get(unique, t.count)
    if limit is not None:
        expected = min(expected, limit)
    size = expected * (_bytes_per_route(p.n, fmt) + (10 if unique == "symmetry" else 0))
    free = shutil.disk_usage(target.parent if str(target.parent) else ".").free
    cap = free if max_bytes is None else max_bytes
    if size > cap:
        raise TooLargeError(
            f"{expected} routes need about {size / 1e9:.3g} GB in {fmt}, more than "
            f"{'the free disk space' if max_bytes is None else 'max_bytes'} ({cap / 1e9:.3g} GB); "
            "use --limit, --unique, or --count-only"
        )
    table = _token_table(p.n, fmt) if fmt != "npy" else None
    dtype = np.uint8 if p.n < 256 else np.uint16
    written = examined = 0
    orbit_hist: dict[int, int] = {}
    interrupted = False
    bar = None
    if progress and t.count > 200_000:
        from tqdm import tqdm

        # the symmetry reduction skips most routes unseen, so it has no meaningful total
        total = None if unique == "symmetry" else (t.count if limit is None else expected)
        bar = tqdm(total=total, unit="route", unit_scale=True, desc="routes", leave=False)
    header_len = 0
    with (
        _deferred_signals(handle_signals) as caught,
        atomic_output(target, "wb", force=force) as fh,
    ):
        good = 0  # byte offset after the last complete block
        try:
            if fmt == "npy":
                head = _npy_header((expected, p.n), dtype)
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
                    data = _text_block(labels, table, fmt, sizes)
                fh.write(data)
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
            fh.write(_npy_header((written, p.n), dtype, width=header_len))
            fh.seek(0, os.SEEK_END)
    interrupted = interrupted or bool(caught)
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
        raise EnumerationInterrupted(written, str(target))
    return res


# ------------------------------------------------------------------------------- symmetries
def automorphism_group(levels, *, max_order: int = MAX_GROUP) -> np.ndarray:
    """All permutations of the vertices that preserve every edge's distance level.

    Parameters
    ----------
    levels : array_like of int, shape (n, n)
        ``levels[i, j]`` the distance level of the pair (any labels that must be preserved);
        the diagonal is ignored.

    Returns
    -------
    ndarray of int, shape (order, n)
        Row ``g`` maps vertex ``i`` to ``G[g, i]``; the identity is row 0. Found by a
        vectorised backtracking over partial maps (all maps of vertices ``0..k-1`` at once).

    Raises
    ------
    TooLargeError
        If the group (or a layer of partial maps) has more than ``max_order`` elements.

    Examples
    --------
    >>> lev = np.array([[-1, 0, 1], [0, -1, 0], [1, 0, -1]])
    >>> automorphism_group(lev).tolist()
    [[0, 1, 2], [2, 1, 0]]
    """
    lev = np.array(levels, dtype=np.int64)
    n = len(lev)
    np.fill_diagonal(lev, -1)
    # Vertex invariant: the multiset of levels at a vertex; images must share it.
    inv = np.array([hash(tuple(sorted(row.tolist()))) for row in lev])
    maps = np.zeros((1, 0), dtype=np.int64)
    for k in range(n):
        m = len(maps)
        ok = np.broadcast_to(inv == inv[k], (m, n)).copy()
        if k:
            used = np.zeros((m, n), dtype=bool)
            np.put_along_axis(used, maps, True, axis=1)
            ok &= ~used
            for i in range(k):
                ok &= lev[maps[:, i]] == lev[i, k]
        rows, ys = np.nonzero(ok)
        if len(rows) > max_order:
            raise TooLargeError(
                f"the automorphism group has more than {max_order} elements (at vertex {k + 1} "
                f"of {n}); reduce with unique='reversal' instead"
            )
        maps = np.concatenate([maps[rows], ys[:, None]], axis=1)
    order = np.lexsort(maps.T[::-1])
    return maps[order]


_AUT_CACHE: dict[bytes, np.ndarray] = {}


class _RouteGroup:
    """The symmetries that map the requested set of routes onto itself, with canonical forms.

    ``H`` permutes labels and preserves the constraints (fixes start and end). ``swap`` is one
    automorphism exchanging start and end, if any: reversing a route and applying it maps the set
    to itself. Free ends: every automorphism, with and without reversal. Closed tours: every
    automorphism and both directions, acting on cycles (rotated to begin at the start label).
    The canonical form of a route is the lexicographically smallest route in its orbit.
    """

    def __init__(self, p: _Problem, aut: np.ndarray):
        self.p = p
        self.aut = aut
        n = p.n
        fix = np.ones(len(aut), dtype=bool)
        if p.start is not None:
            fix &= aut[:, p.start] == p.start
        if p.end is not None:
            fix &= aut[:, p.end] == p.end
        self.H = aut[fix] if not p.closed else aut[aut[:, p.start] == p.start]
        self.swap = None
        self.reversal = False
        if p.closed:
            self.reversal = True
            # For each vertex x one automorphism mapping x to the start (None if none does).
            self.to_start = {}
            for x in range(n):
                hits = np.flatnonzero(aut[:, x] == p.start)
                if len(hits):
                    self.to_start[x] = aut[hits[0]]
            self.order = 2 * len(aut)
        elif p.start is None and p.end is None:
            self.reversal = True
            self.order = 2 * len(aut)
        elif p.start is not None and p.end is not None:
            sw = np.flatnonzero((aut[:, p.start] == p.end) & (aut[:, p.end] == p.start))
            if len(sw):
                self.swap = aut[sw[0]]
            self.order = len(self.H) * (2 if self.swap is not None else 1)
        else:
            self.order = len(self.H)
        self._chain: dict[tuple, tuple] = {}

    @classmethod
    def for_problem(cls, p: _Problem) -> _RouteGroup:
        key = p.levels.tobytes() + bytes([p.n % 256])
        if key not in _AUT_CACHE:
            if len(_AUT_CACHE) > 32:
                _AUT_CACHE.clear()
            _AUT_CACHE[key] = automorphism_group(p.levels)
        return cls(p, _AUT_CACHE[key])

    # -- canonical forms under H by a stabiliser chain built lazily from the element list.
    def _node(self, key: tuple) -> tuple:
        if key not in self._chain:
            if not key:
                h = self.H
            else:
                parent = self._node(key[:-1])[0]
                h = parent[parent[:, key[-1]] == key[-1]]
            n = self.p.n
            omin = h.min(axis=0) if len(h) else np.arange(n)
            trans = np.argmax(h == omin[None, :], axis=0) if len(h) else np.zeros(n, np.int64)
            self._chain[key] = (h, omin, trans)
        return self._chain[key]

    def _canon_h(self, routes: np.ndarray) -> np.ndarray:
        """Lexicographically smallest image of each route under H."""
        cur = routes.astype(np.int64)
        n = cur.shape[1]
        if len(self.H) * n <= 4096 and n <= 15 and len(cur):
            # Small group: try every element; compare routes as base-n integers (n^n < 2^63).
            weights = n ** np.arange(n - 1, -1, -1, dtype=np.int64)
            best = cur.copy()
            code = best @ weights
            for h in self.H:
                img = h[cur]
                c = img @ weights
                better = c < code
                best[better], code[better] = img[better], c[better]
            return best
        idx_by_key = {(): np.arange(len(cur))}
        for k in range(n):
            nxt: dict[tuple, list] = {}
            for key, idx in idx_by_key.items():
                h, omin, trans = self._node(key)
                if len(h) <= 1:
                    continue  # trivial group: nothing left to minimise
                x = cur[idx, k]
                perms = h[trans[x]]
                cur[idx] = np.take_along_axis(perms, cur[idx], axis=1)
                mk = omin[x]
                for val in np.unique(mk).tolist():
                    nxt.setdefault(key + (val,), []).append(idx[mk == val])
            idx_by_key = {k2: np.concatenate(v) for k2, v in nxt.items()}
            if not idx_by_key:
                break
        return cur

    def prefix_filter(self, pre: np.ndarray, *, depth: int = 4) -> np.ndarray:
        """Keep partial routes whose last entry is minimal given the prefix before it.

        A route can be the smallest of its orbit only if it is the smallest of its orbit under
        ``H`` (the constraint-preserving automorphisms), and then every prefix is the smallest of
        its ``H``-orbit: entry ``k`` must be the smallest point of its orbit under the stabiliser
        of entries ``0..k-1``. Checked for the first ``depth`` entries only (few distinct
        prefixes there); the full check runs on the complete routes.
        """
        k = pre.shape[1] - 1
        if k >= depth or len(pre) == 0:
            return np.ones(len(pre), dtype=bool)
        if k == 0:
            return pre[:, 0] == self._node(())[1][pre[:, 0]]
        heads, inv = np.unique(pre[:, :k], axis=0, return_inverse=True)
        inv = inv.ravel()
        omins = np.stack([self._node(tuple(h))[1] for h in heads.tolist()])
        return pre[:, k] == omins[inv, pre[:, k]]

    def canonical(self, routes: np.ndarray) -> np.ndarray:
        """Smallest route (lexicographic) in each route's orbit, shape as ``routes``."""
        routes = np.asarray(routes, dtype=np.int64)
        p = self.p
        if p.closed:
            return self._canon_closed(routes)
        best = self._canon_h(routes)
        others = []
        if self.reversal:
            others.append(routes[:, ::-1])
        if self.swap is not None:
            others.append(self.swap[routes[:, ::-1]])
        for o in others:
            best = _lexmin(best, self._canon_h(o))
        return best

    def _canon_closed(self, cycles: np.ndarray) -> np.ndarray:
        n = self.p.n
        best = cycles.copy()
        for seq in (cycles, np.roll(cycles[:, ::-1], 1, axis=1)):
            for i in range(n):
                rot = np.roll(seq, -i, axis=1)
                x = rot[:, 0]
                for xv in np.unique(x).tolist():
                    if xv not in self.to_start:
                        continue
                    sel = x == xv
                    img = self.to_start[xv][rot[sel]]
                    best[sel] = _lexmin(best[sel], self._canon_h(img))
        return best

    def orbit_sizes(self, reps: np.ndarray) -> np.ndarray:
        """Orbit size of each route: group order / stabiliser order."""
        out = np.empty(len(reps), dtype=np.int64)
        p = self.p
        reps = np.asarray(reps, dtype=np.int64)
        if not p.closed and len(self.H) * p.n <= 4096:
            # Small group: count the stabiliser of every route at once.
            stab = np.zeros(len(reps), dtype=np.int64)
            images = [reps]
            if self.reversal:
                images.append(reps[:, ::-1])
            if self.swap is not None:
                images.append(self.swap[reps[:, ::-1]])
            for h in self.H:
                for img in images:
                    stab += np.all(h[img] == reps, axis=1)
            return self.order // stab
        for k, r in enumerate(reps):
            if p.closed:
                stab = 0
                for seq in (r, np.roll(r[::-1], 1)):
                    img = self.aut[:, seq]  # (|A|, n)
                    pos = np.argmax(img == p.start, axis=1)
                    idx = (pos[:, None] + np.arange(p.n)) % p.n
                    rolled = np.take_along_axis(img, idx, axis=1)
                    stab += int(np.all(rolled == r, axis=1).sum())
            else:
                stab = int(np.all(self.H[:, r] == r, axis=1).sum())
                if self.reversal:
                    stab += int(np.all(self.H[:, r[::-1]] == r, axis=1).sum())
                if self.swap is not None:
                    img = self.H[:, self.swap[r[::-1]]]
                    stab += int(np.all(img == r, axis=1).sum())
            out[k] = self.order // stab
        return out


def _lexmin(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise lexicographic minimum of two (m, n) integer arrays."""
    diff = a != b
    first = np.argmax(diff, axis=1)
    rows = np.arange(len(a))
    take_b = diff[rows, first] & (b[rows, first] < a[rows, first])
    return np.where(take_b[:, None], b, a)


def route_orbits(
    q,
    metric: str = "quotient",
    *,
    start=None,
    end=None,
    closed: bool = False,
    max_states: int = MAX_DP_STATES,
) -> dict:
    """Orbits of the optimal routes under the symmetries of the weighted graph.

    Returns
    -------
    dict
        ``group_order`` (symmetries acting on the set, reversal included where it maps the set
        to itself), ``automorphisms`` (label permutations preserving every distance level),
        ``orbits`` (number of orbits), ``orbit_sizes`` ({size: how many orbits}),
        ``total`` (sum of the orbit sizes, equal to the directed count), ``representatives``
        (up to 1000 of them, 1-based, lexicographically smallest in their orbit).

    Examples
    --------
    >>> from routesearch import orientation_set
    >>> o = route_orbits(orientation_set("16-cell"))
    >>> o["automorphisms"], o["orbits"], o["total"]
    (24, 1, 24)
    """
    t, group, blocks = _iter_blocks(
        q,
        metric,
        start,
        end,
        closed,
        limit=None,
        unique="symmetry",
        max_states=max_states,
        chunk=CHUNK,
    )
    hist: dict[int, int] = {}
    reps_out: list[list[int]] = []
    for _, reps, sizes in blocks:
        vals, cnt = np.unique(sizes, return_counts=True)
        for a, b in zip(vals.tolist(), cnt.tolist(), strict=True):
            hist[a] = hist.get(a, 0) + b
        if len(reps_out) < 1000:
            reps_out += (reps[: 1000 - len(reps_out)] + 1).tolist()
    return {
        "group_order": group.order,
        "automorphisms": len(group.aut),
        "orbits": int(sum(hist.values())),
        "orbit_sizes": {int(k): int(v) for k, v in sorted(hist.items())},
        "total": int(sum(k * v for k, v in hist.items())),
        "count": t.count,
        "representatives": reps_out,
    }
