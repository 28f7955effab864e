"""Fast listing of all optimal routes, in lexicographic order of labels.

How the routes are listed
    The same programme run from the ends gives, for every state (visited set, current
    orientation), the minimum length of any completion and the number of optimal completions.
    Listing expands a numpy frontier of partial routes one step at a time and keeps a step only
    if it leaves an optimal completion, so every partial route kept extends to an optimal route
    and nothing is ever thrown away. Because the number of completions of each partial route is
    known, the frontier is cut into chunks of at most ``chunk`` routes; each chunk is expanded to
    full routes and written as one block. Routes come out in lexicographic order of labels.

Examples
--------
>>> from routesearch import orientation_set
>>> list(iter_optimal_routes(orientation_set("16-cell"), start=1, limit=2))
[(1, 2, 3, 4), (1, 2, 4, 3)]
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field

import numpy as np

from routesearch.core.orientations import Label
from routesearch.errors import InvalidInputError, TooLargeError, shown
from routesearch.results import Result
from routesearch.search.problem import ProblemInput, RouteProblem, as_problem
from routesearch.search.symmetry import RouteGroup
from routesearch.search.tables import MAX_DP_STATES, PathTables, path_tables

__all__ = [
    "CHUNK",
    "UNIQUE",
    "OrbitResult",
    "iter_optimal_routes",
    "iter_route_blocks",
    "optimal_route_array",
    "route_orbits",
]

#: Route reductions: all directed routes, one per reversal pair, one per symmetry orbit.
UNIQUE = (None, "reversal", "symmetry")

CHUNK = 1 << 18


def _one_step(t: PathTables, pre: np.ndarray, vis: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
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


def _completions(t: PathTables, pre: np.ndarray, vis: np.ndarray) -> np.ndarray:
    full = (1 << t.p.n) - 1
    v = pre[:, -1]
    return t.ce[(full & ~vis) | (np.int64(1) << v), v]


def _chunks(
    t: PathTables, *, limit: int | None = None, chunk: int = CHUNK, prefilter=None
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


def _reduce(
    t: PathTables, block: np.ndarray, unique, group
) -> tuple[np.ndarray, np.ndarray | None]:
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
        if p.first is None and p.end is None:
            return block[block[:, 0] < block[:, -1]], None
        return block, None
    canon = group.canonical(block)
    keep = np.all(canon == block, axis=1)
    reps = block[keep]
    return reps, group.orbit_sizes(reps)


def _validate_options(unique, limit) -> None:
    if unique not in UNIQUE:
        raise InvalidInputError(
            f"unknown reduction {shown(unique)}; accepted: none, reversal, symmetry",
            param="unique",
        )
    if limit is not None and (not isinstance(limit, (int, np.integer)) or limit < 0):
        raise InvalidInputError(
            f"must be a non-negative integer, got {shown(limit)}", param="limit"
        )


def iter_route_blocks(
    problem: RouteProblem,
    *,
    limit: int | None = None,
    unique: str | None = None,
    max_states: int = MAX_DP_STATES,
    chunk: int = CHUNK,
) -> tuple[PathTables, RouteGroup | None, Iterator[tuple[np.ndarray, np.ndarray, np.ndarray]]]:
    """The optimal routes of ``problem`` in numpy blocks, lexicographic, after reduction.

    Returns the subset tables (``count``, ``optimum``), the symmetry group used by
    ``unique="symmetry"`` (else None) and a generator of ``(raw block, representatives, orbit
    sizes)``; routes are 0-based index arrays of shape (k, n), at most ``chunk`` rows per block.
    Validation and the tables happen when this is called, not at the first ``next()``.

    Examples
    --------
    >>> t, _, blocks = iter_route_blocks(RouteProblem("16-cell", start=1), limit=3)
    >>> t.count, [b[1].tolist() for b in blocks]
    (6, [[[0, 1, 2, 3], [0, 1, 3, 2], [0, 2, 1, 3]]])
    """
    _validate_options(unique, limit)
    p = problem
    t = path_tables(p, max_states)
    group = RouteGroup.for_problem(p) if unique == "symmetry" else None
    if group is not None and t.routes is not None and len(group.aut) > 1:
        raise InvalidInputError(
            f"{p.name}: route lengths differ by less than the length tolerance without being "
            "equal (near-ties), so the label symmetries of the distance levels need not map an "
            "optimal route to an optimal one and their orbits are not defined; accepted here: "
            "none, reversal",
            param="unique",
        )

    def gen():
        left = limit
        # With a reduction the raw stream is thinned, so the raw limit cannot be used.
        raw_limit = limit if unique is None else None
        pf = None if group is None else group.prefix_filter
        if t.routes is None:
            source = _chunks(t, limit=raw_limit, chunk=chunk, prefilter=pf)
        else:  # near-ties: the tables listed the optimal routes themselves
            stored = t.routes[:raw_limit]
            source = (stored[a : a + chunk] for a in range(0, len(stored), chunk))
        for block in source:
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
    problem: ProblemInput,
    metric: str | None = None,
    *,
    start: Label | None = None,
    end: Label | None = None,
    closed: bool | None = None,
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
    >>> from routesearch import RouteProblem
    >>> list(iter_optimal_routes(RouteProblem("16-cell", start=1), limit=2))
    [(1, 2, 3, 4), (1, 2, 4, 3)]
    """
    _, _, blocks = iter_route_blocks(
        as_problem(problem, metric, start=start, end=end, closed=closed),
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
    problem: ProblemInput,
    metric: str | None = None,
    *,
    start: Label | None = None,
    end: Label | None = None,
    closed: bool | None = None,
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
    >>> from routesearch import RouteProblem
    >>> optimal_route_array(RouteProblem("16-cell", start=1, end=4)).tolist()
    [[1, 2, 3, 4], [1, 3, 2, 4]]
    """
    t, _, blocks = iter_route_blocks(
        as_problem(problem, metric, start=start, end=end, closed=closed),
        limit=limit,
        unique=unique,
        max_states=max_states,
        chunk=CHUNK,
    )
    total = t.count if limit is None else min(limit, t.count)
    if total > max_routes:
        raise TooLargeError(
            f"{total} routes of {t.p.n} labels exceed {max_routes:,}; stream them with "
            "iter_optimal_routes or write_optimal_routes",
            param="max_routes",
        )
    parts = [reps.astype(np.int16) + 1 for _, reps, _ in blocks]
    return np.concatenate(parts) if parts else np.empty((0, t.p.n), dtype=np.int16)


@dataclass
class OrbitResult(Result):
    """The optimal routes up to symmetry (:func:`route_orbits`).

    Attributes
    ----------
    group_order : int
        Symmetries acting on the set of routes (reversal included where it maps the set to
        itself).
    automorphisms : int
        Label permutations preserving every distance level.
    orbits : int
        Number of orbits (classes of routes).
    orbit_sizes : dict
        ``{size: how many orbits}``.
    total : int
        Sum of the orbit sizes; equals ``count``, the directed count, when complete.
    count : int
        The exact directed count.
    representatives : list of list of int
        Up to 1000 orbit representatives, 1-based, each the lexicographically smallest of its
        orbit.
    """

    group_order: int
    automorphisms: int
    orbits: int
    orbit_sizes: dict
    total: int
    count: int
    representatives: list = field(default_factory=list)

    def summary(self) -> str:
        """One line, as ``routesearch enumerate --count-only --unique symmetry`` prints it."""
        return (
            f"  up to the {self.group_order} symmetries ({self.automorphisms} label "
            f"permutations preserving every distance level): {self.orbits:,} classes, "
            f"sizes {self.orbit_sizes}"
        )

    def rows(self) -> list[dict]:
        """One row per orbit size: ``size``, ``orbits`` of that size."""
        return [{"size": k, "orbits": v} for k, v in self.orbit_sizes.items()]


def route_orbits(
    problem: ProblemInput,
    metric: str | None = None,
    *,
    start: Label | None = None,
    end: Label | None = None,
    closed: bool | None = None,
    max_states: int = MAX_DP_STATES,
) -> OrbitResult:
    """Orbits of the optimal routes under the symmetries of the weighted graph.

    Returns
    -------
    OrbitResult

    Examples
    --------
    >>> from routesearch import RouteProblem
    >>> o = route_orbits(RouteProblem("16-cell"))
    >>> o.automorphisms, o.orbits, o.total
    (24, 1, 24)
    """
    t, group, blocks = iter_route_blocks(
        as_problem(problem, metric, start=start, end=end, closed=closed),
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
    assert group is not None  # unique="symmetry" always builds the group
    return OrbitResult(
        group_order=group.order,
        automorphisms=len(group.aut),
        orbits=int(sum(hist.values())),
        orbit_sizes={int(k): int(v) for k, v in sorted(hist.items())},
        total=int(sum(k * v for k, v in hist.items())),
        count=t.count,
        representatives=reps_out,
    )
