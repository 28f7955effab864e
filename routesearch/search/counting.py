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

from routesearch.core.angles import symbolic_angle
from routesearch.core.metrics import LENGTH_TOL
from routesearch.core.orientations import Label
from routesearch.results import Result
from routesearch.search.problem import ProblemInput, RouteProblem, as_problem
from routesearch.search.tables import MAX_DP_STATES, first_optimal_route, path_tables

__all__ = ["CountResult", "count_optimal_routes", "describe_ends", "undirected_count"]


# ------------------------------------------------------------------------------------ counts
@dataclass
class CountResult(Result):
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

    @property
    def variant(self) -> str:
        """Which routes were counted: ``"free ends"``, ``"from label 1"``, ..."""
        return describe_ends(self.start, self.end, self.closed)

    def summary(self) -> str:
        """The count, its proof and its convention, as ``routesearch enumerate`` prints them.

        Examples
        --------
        >>> print(count_optimal_routes("16-cell").summary().splitlines()[0])
        16-cell (quotient), free ends: 24 optimal routes (directed; 12 undirected), length 3π/2 ...
        """
        length = self.optimal_length_symbol or f"{self.optimal_length:.9g} rad"
        return (
            f"{self.name} ({self.metric}), {self.variant}: {self.count:,} optimal routes "
            f"(directed; {self.count_undirected:,} undirected), length {length} over "
            f"{self.steps} steps, exact ({self.method}, {self.seconds:.3g} s)\n"
            f"  proof: {self.certificate}\n"
            f"  counting: {self.convention}"
        )

    def rows(self) -> list[dict]:
        """One row: the count and its length (for tables over several requests)."""
        return [
            {
                "set": self.name,
                "metric": self.metric,
                "routes": self.variant,
                "count": self.count,
                "count_undirected": self.count_undirected,
                "optimal_length": self.optimal_length,
                "optimal_length_symbol": self.optimal_length_symbol,
                "all_smallest": self.all_smallest,
            }
        ]


def describe_ends(start: int | None, end: int | None, closed: bool) -> str:
    """Words for a route variant given 1-based ends.

    Examples
    --------
    >>> describe_ends(1, None, False), describe_ends(None, None, True)
    ('from label 1', 'closed tours from label 1')
    """
    if closed:
        return f"closed tours from label {start or 1}"
    if start and end:
        return f"from label {start} to label {end}"
    if start:
        return f"from label {start}"
    if end:
        return f"ending at label {end}"
    return "free ends"


def _convention(p: RouteProblem) -> str:
    if p.closed:
        return (
            f"closed tours listed from label {(p.first or 0) + 1}, one per direction (rotations "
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
    problem: ProblemInput,
    metric: str | None = None,
    *,
    start: Label | None = None,
    end: Label | None = None,
    closed: bool | None = None,
    max_states: int = MAX_DP_STATES,
) -> CountResult:
    """Count the optimal routes exactly, without listing them.

    Parameters
    ----------
    problem : RouteProblem
        The set, its metric and the route's ends (closed tours return to the start). The old
        call form, an orientation input with ``metric``, ``start``, ``end`` and ``closed``
        beside it, builds one through :func:`~routesearch.search.problem.as_problem`.
    max_states : int
        Refuse (:class:`~routesearch.errors.TooLargeError`) if the subset table would be larger.

    Returns
    -------
    CountResult

    Examples
    --------
    >>> from routesearch import RouteProblem
    >>> r = count_optimal_routes(RouteProblem("24-cell", metric="paper", start=1))
    >>> r.count, r.optimal_length_symbol, r.all_smallest
    (4848, '11π/3', True)
    """
    t0 = time.perf_counter()
    p = as_problem(problem, metric, start=start, end=end, closed=closed)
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
        metric=p.metric,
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
