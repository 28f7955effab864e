"""The subset tables behind exact counting and listing (Held-Karp with path counting).

For every set ``T`` of orientations still to visit and every current orientation ``u``, the
minimum length of a completion to an allowed end and the number of completions attaining it
(within :data:`~routesearch.core.metrics.LENGTH_TOL`). Exhaustive, so the minimum is the true
minimum, independent of any solver; 2^n * n states, refused above :data:`MAX_DP_STATES`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from routesearch.core.metrics import LENGTH_TOL
from routesearch.errors import TooLargeError
from routesearch.search.problem import RouteProblem

__all__ = [
    "MAX_DP_STATES",
    "NEAR_TIE_ROUTES_MAX",
    "PathTables",
    "QUICK_ESTIMATE_MAX_N",
    "bytes_per_route",
    "check_countable",
    "first_optimal_route",
    "path_tables",
]


#: Largest subset-DP table (2^n * n entries) built without being asked; n <= 18.
MAX_DP_STATES = 1 << 23
#: Largest set whose too-large refusal carries a quick estimate: the estimator's tables grow as
#: n^2 (9,000 random orientations took 85 s and 4.2 GB to say "too large"; 1,000 take about a
#: second).
QUICK_ESTIMATE_MAX_N = 1_000


def _big(x: int) -> str:
    """``x`` in 3 significant digits, also past the range of a float (2^1100 * 1100) and of
    Python's int-to-text conversion (4,300 digits: 2^100000 * 100000).

    Examples
    --------
    >>> _big(2**20 * 20), _big(2**1100 * 1100), _big(2**100_000 * 100_000)
    ('2.1e+07', 'about 10^334', 'about 10^30107')
    """
    return f"{float(x):.3g}" if x.bit_length() < 1000 else f"about 10^{math.floor(math.log10(x))}"


def check_countable(p: RouteProblem, max_states: int = MAX_DP_STATES) -> None:
    """Refuse (:class:`~routesearch.errors.TooLargeError`) a set too large for the subset table,
    saying how large it is and roughly how many optimal routes it has.

    Examples
    --------
    >>> from routesearch import orientation_set
    >>> check_countable(RouteProblem(orientation_set("24-cell"), metric="paper"))  # 12: fine
    """
    states = (1 << p.n) * p.n
    if states > max_states:
        raise TooLargeError(
            f"{p.name}: {p.n} orientations; exact counting or listing needs a subset table of "
            f"2^{p.n}*{p.n} = {_big(states)} states (limit {max_states:.3g}, n <= "
            f"{_max_n(max_states)}); {_quick_estimate(p)}; run `routesearch estimate` for an "
            "estimate with a confidence interval"
        )


def _quick_estimate(p: RouteProblem) -> str:
    """A few hundred smc particles, to put a size on a refusal (well under a second).

    smc, not the default frontier method: its pilot alone takes seconds on the 120-cell. On
    graphs that sparse smc can fall far low (its stored 600-s run on the 120-cell gave 2.0e54,
    the frontier method 5.1e55), so the hint says it is rough.
    """
    if p.quaternions is None:
        return "no estimate available"
    if p.n > QUICK_ESTIMATE_MAX_N:  # the hint would cost more than the refusal is worth
        return f"no quick estimate above {QUICK_ESTIMATE_MAX_N:,} orientations"
    from routesearch.search.estimate import EstimateOptions, estimate_route_count

    samples = 300
    try:
        r = estimate_route_count(
            p, EstimateOptions(method="smc", samples=samples, seed=0, workers=1)
        )
    except Exception:  # the refusal must not fail because of its own hint
        return "no quick estimate"
    if not r.exists:
        return f"a quick estimate ({samples} smc particles) completed no route"
    size = r.estimate * bytes_per_route(p.n, "jsonl")
    return (
        f"a rough quick estimate ({samples} smc particles, seed 0; it can fall far low on "
        f"sparse graphs) puts the number of optimal routes near {r.estimate:.2g} (about "
        f"{size:.2g} bytes as jsonl)"
    )


def _max_n(max_states: int) -> int:
    n = 1
    while (1 << (n + 1)) * (n + 1) <= max_states:
        n += 1
    return n


# -------------------------------------------------------------------------------- subset DP
def _subset_dp(w: np.ndarray, init: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Held-Karp with counting: ``f[S, v]`` min length of a path covering ``S`` ending at ``v``.

    The path starts at some ``s`` with finite ``init[s]`` (its cost is added once). ``c[S, v]``
    counts the paths whose every step extends a shortest path to within :data:`LENGTH_TOL` of
    ``f[S, v]``, and ``g[S, v]`` is the longest of them: these include every path within
    ``LENGTH_TOL`` of ``f[S, v]`` (and are exactly those when ``g <= f + LENGTH_TOL``, see
    :func:`path_tables`). Vectorised over all subsets of one size at a time (pull form), so the
    Python loop is only over sizes and end vertices.
    """
    n = len(w)
    size = 1 << n
    f = np.full((size, n), np.inf)
    g = np.full((size, n), -np.inf)
    c = np.zeros((size, n), dtype=np.int64)
    for s in np.flatnonzero(np.isfinite(init)):
        f[1 << s, s] = g[1 << s, s] = init[s]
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
            g[mu, u] = np.where(tie, g[prev] + w[:, u], -np.inf).max(axis=1)
    return f, c, g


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
    #: Where sub-tolerance differences add up past LENGTH_TOL (near-ties), the optimal routes
    #: themselves, lexicographic (0-based, shape (count, n)); None otherwise, where the tables'
    #: tie steps give exactly the optimal routes.
    routes: np.ndarray | None = None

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
    check_countable(p, max_states)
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
    fe, ce, ge = _subset_dp(w, init)
    full = (1 << n) - 1
    first = np.arange(n) if p.first is None else np.array([p.first])
    lengths = fe[full, first]
    optimum = float(lengths.min())
    hit = first[lengths <= optimum + LENGTH_TOL]
    count = int(ce[full, hit].sum()) if np.isfinite(optimum) else 0
    t = PathTables(p, fe, ce, hit, optimum, count)
    # Every optimal route takes only tie steps (a suffix more than LENGTH_TOL above the shortest
    # completion would leave a shorter route), but tie steps can add up to more than LENGTH_TOL
    # in all: then the optimal routes are listed by their exact remaining budget.
    if count and float(ge[full, hit].max()) > optimum + LENGTH_TOL:
        t.routes = _routes_within(t, optimum + LENGTH_TOL)
        t.count = len(t.routes)
    return t


#: Most optimal routes listed when near-ties make the tables' counts an over-count.
NEAR_TIE_ROUTES_MAX = 1 << 20


def _routes_within(t: PathTables, budget: float) -> np.ndarray:
    """Every route (0-based, lexicographic) from ``t.starts`` no longer than ``budget``.

    Grown one step at a time, keeping a step only if the exact shortest completion
    (``t.fe``) still fits the budget, so every partial route kept leads to a route counted.
    """
    p = t.p
    n, w = p.n, p.angles
    full = (1 << n) - 1
    pre = t.starts.astype(np.int16)[:, None]
    vis = np.int64(1) << t.starts.astype(np.int64)
    length = np.zeros(len(pre))
    bits = np.int64(1) << np.arange(n, dtype=np.int64)
    for _ in range(n - 1):
        rest = full & ~vis
        v = pre[:, -1].astype(np.int64)
        with np.errstate(invalid="ignore"):
            total = length[:, None] + w[v] + t.fe[rest[:, None], np.arange(n)[None, :]]
        ok = ((rest[:, None] & bits[None, :]) != 0) & (total <= budget)
        rows, us = np.nonzero(ok)  # row-major: lexicographic order kept
        if len(rows) > NEAR_TIE_ROUTES_MAX:
            raise TooLargeError(
                f"{p.name}: route lengths differ by less than {LENGTH_TOL:g} rad without being "
                f"equal (near-ties), so the optimal routes are counted one by one, and there are "
                f"more than {NEAR_TIE_ROUTES_MAX:,}"
            )
        pre = np.concatenate([pre[rows], us.astype(np.int16)[:, None]], axis=1)
        vis = vis[rows] | bits[us]
        length = length[rows] + w[v[rows], us]
    return pre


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
    if t.routes is not None:
        return t.routes[:1].astype(np.int64)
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
