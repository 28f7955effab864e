"""Exact counting and fast listing of all optimal routes through a set of orientations.

An *optimal route* is a Hamiltonian path (or, with ``closed=True``, a closed tour) through every
orientation of a set, of minimum total length under a metric (see
:mod:`routesearch.core.metrics`). The orientations are unit quaternions ``(w, x, y, z)``, one per
label ``1..n``; q and -q are the same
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

import time
from dataclasses import asdict, dataclass, field

import numpy as np

from routesearch.core.angles import symbolic_angle
from routesearch.core.metrics import LENGTH_TOL
from routesearch.errors import TooLargeError
from routesearch.search.problem import RouteProblem

__all__ = [
    "MAX_DP_STATES",
    "CountResult",
    "PathTables",
    "bytes_per_route",
    "count_optimal_routes",
    "first_optimal_route",
    "undirected_count",
    "path_tables",
]

#: Largest subset-DP table (2^n * n entries) built without being asked; n <= 18.
MAX_DP_STATES = 1 << 23


def _check_dp_size(p: RouteProblem, max_states: int) -> None:
    states = (1 << p.n) * p.n
    if states > max_states:
        raise TooLargeError(
            f"{p.name}: {p.n} orientations; exact counting or listing needs a subset table of "
            f"2^{p.n}*{p.n} = {_big(states)} states (limit {max_states:.3g}, n <= "
            f"{_max_n(max_states)}); {_quick_estimate(p)}; run `routesearch estimate` for an "
            "estimate with a confidence interval"
        )


def _big(x: int) -> str:
    """``x`` in 3 significant digits, also past the range of a float (2^1100 * 1100)."""
    return f"{float(x):.3g}" if x.bit_length() < 1000 else f"about 10^{len(str(x)) - 1}"


def _quick_estimate(p: RouteProblem) -> str:
    """A few hundred probes, to put a size on a refusal (well under a second)."""
    if p.quaternions is None:
        return "no estimate available"
    from routesearch.search.estimate import estimate_route_count

    samples = 300
    try:
        r = estimate_route_count(
            p.quaternions,
            p.metric,
            start=p.label(p.first),
            end=p.label(p.end),
            closed=p.closed,
            samples=samples,
            seed=0,
        )
    except Exception as exc:  # the refusal must not fail because of its own hint
        return f"no estimate ({type(exc).__name__})"
    if not r.exists:
        return f"a quick estimate ({samples} probes) completed no route"
    size = r.estimate * bytes_per_route(p.n, "jsonl")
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
class PathTables:
    """The reverse DP (from the allowed ends) plus the optimum; enough to count and to list."""

    p: RouteProblem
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
            w = self.p.angles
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


def path_tables(p: RouteProblem, max_states: int = MAX_DP_STATES) -> PathTables:
    _check_dp_size(p, max_states)
    n = p.n
    w = p.angles
    if p.closed:
        # A tour from s is a path s -> ... -> e plus the closing step e -> s: run the reverse DP
        # from every e != s with the closing step as its initial cost.
        init = w[:, p.first].copy()
        init[p.first] = np.inf
    else:
        init = np.zeros(n) if p.end is None else np.full(n, np.inf)
        if p.end is not None:
            init[p.end] = 0.0
    if n == 1:
        init = np.zeros(1)
    fe, ce = _subset_dp(w, init)
    full = (1 << n) - 1
    first = np.arange(n) if p.first is None else np.array([p.first])
    lengths = fe[full, first]
    optimum = float(lengths.min())
    hit = first[lengths <= optimum + LENGTH_TOL]
    count = int(ce[full, hit].sum()) if np.isfinite(optimum) else 0
    return PathTables(p, fe, ce, hit, optimum, count)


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


def _convention(p: RouteProblem) -> str:
    if p.closed:
        return (
            f"closed tours listed from label {p.first + 1}, one per direction (rotations "
            "identified): count = directed Hamiltonian cycles; count_undirected = cycles up to "
            "rotation and reflection = count / 2"
        )
    if p.first is None and p.end is None:
        return "free ends: count = directed sequences; count_undirected = count / 2"
    return "an end is fixed, so the reverse of a route is not in the set: count = count_undirected"


def undirected_count(p: RouteProblem, count: int) -> int:
    if p.n == 1:
        return count
    if p.closed or (p.first is None and p.end is None):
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
    p = RouteProblem.build(q, metric, start=start, end=end, closed=closed)
    t = path_tables(p, max_states)
    first = first_optimal_route(t)
    first_route = [] if first is None else [int(x) + 1 for x in first[0]]
    levels: dict[str, int] = {}
    if first is not None:
        r = first[0]
        pairs = list(zip(r[:-1], r[1:], strict=True)) + ([(r[-1], r[0])] if p.closed else [])
        for i, j in pairs:
            key = _symbol(p.angles[i, j]) or f"{p.angles[i, j]:.12g}"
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
        start=p.label(p.first),
        end=p.label(p.end),
        closed=p.closed,
        count=t.count,
        count_undirected=undirected_count(p, t.count),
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


def bytes_per_route(n: int, fmt: str) -> int:
    digits = sum(len(str(k)) for k in range(1, n + 1))
    if fmt == "npy":
        return n * (1 if n < 256 else 2)
    return digits + n + (2 if fmt == "jsonl" else 0)


def first_optimal_route(t: PathTables) -> np.ndarray | None:
    """The lexicographically first optimal route (0-based), shape (1, n); None if there is none.

    Walks the reverse table: from the smallest allowed start, always the smallest next
    orientation that still leaves an optimal completion.
    """
    if t.count == 0 or len(t.starts) == 0:
        return None
    n, w = t.p.n, t.p.angles
    v = int(t.starts.min())
    rest = ((1 << n) - 1) ^ (1 << v)
    route = [v]
    while rest:
        need = t.fe[rest | (1 << v), v]
        for u in range(n):
            if (rest >> u) & 1 and abs(w[v, u] + t.fe[rest, u] - need) <= LENGTH_TOL:
                break
        else:  # unreachable when the table is consistent
            raise RuntimeError("subset table has no optimal continuation")
        route.append(u)
        rest ^= 1 << u
        v = u
    return np.array([route], dtype=np.int64)
