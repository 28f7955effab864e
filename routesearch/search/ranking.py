"""Secondary criteria over equal-length optimal routes: rank ties by the motion they make.

Criteria (smaller is better), each on the quaternions the motion uses (sign-aligned for the
quotient metric, ``shortest=True``; as given for the paper metric):

``turning`` (built in)
    Sum over interior nodes (every node of a closed tour) of the angle on S³ between the
    outgoing great-circle arc and the continuation of the incoming one: 0 where the route goes
    straight on, π/2 at a right-angle corner. Radians. Vectorised through a table of all
    (previous, node, next) triples: n³ angles, then one gather per route block.
any criterion object
    with ``name``, ``unit``, ``tolerance``, ``tolerance_kind``, ``parameters`` and
    ``values(quaternions, *, shortest, closed)`` mapping a (batch, n, 4) block of routes'
    quaternions to (batch,) values. :func:`routesearch.motion.criteria.motion_criterion` builds
    the two of the non-stop motion (peak acceleration at a speed, minimum time under limits);
    this module does not import the motion layer.

Ties are counted within the criterion's stated tolerance: values within it of the best count as
best. Ranks are best first; equal values keep the order of the listing.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass, field

import numpy as np

from routesearch.core.quaternions import check_quaternions
from routesearch.errors import InvalidInputError, shown
from routesearch.results import Result
from routesearch.search.problem import ProblemInput, as_problem

__all__ = [
    "TURNING_TOL",
    "RankResult",
    "rank_routes",
    "route_turning",
    "turning_angles",
    "turning_table",
    "turning_triples",
]

#: Tie tolerance of the turning criterion, radians (absolute): sums of exactly computed angles.
TURNING_TOL = 1e-9
#: Routes per batch handed to a criterion's ``values`` (bounds the working memory).
MOTION_BATCH = 256
#: Routes per block for the turning gather.
TURNING_BLOCK = 1 << 18


def _unit(v: np.ndarray) -> np.ndarray:
    n = np.linalg.norm(v, axis=-1, keepdims=True)
    with np.errstate(invalid="ignore", divide="ignore"):
        return v / n


def turning_angles(a, b, c) -> np.ndarray:
    """Angle at b between the continuation of arc a→b and arc b→c on S³, radians in [0, π].

    Quaternions are used as given (shape (..., 4), unit, broadcasting). The incoming tangent at
    b is b (a·b) - a, the outgoing one c - (b·c) b, both normalised; the angle is
    2 atan2(|t_out - t_in|, |t_out + t_in|).

    Examples
    --------
    >>> c, s = np.cos(0.3), np.sin(0.3)
    >>> a, b, c = [c, -s, 0, 0], [1.0, 0, 0, 0], [c, 0, s, 0]  # in along x, out along y
    >>> round(float(turning_angles(a, b, c) / np.pi), 12)
    0.5
    """
    a, b, c = (np.asarray(v, dtype=np.float64) for v in (a, b, c))
    t_in = _unit(b * np.sum(a * b, axis=-1, keepdims=True) - a)
    t_out = _unit(c - np.sum(b * c, axis=-1, keepdims=True) * b)
    return 2.0 * np.arctan2(
        np.linalg.norm(t_out - t_in, axis=-1), np.linalg.norm(t_out + t_in, axis=-1)
    )


def turning_table(quaternions, *, shortest: bool) -> np.ndarray:
    """T[i, j, k]: turning at orientation j coming from i and going on to k, shape (n, n, n).

    With ``shortest`` the neighbours take the sign nearer to j (what sign alignment along any
    route gives them, up to one sign for all three, which the angle ignores); otherwise the
    quaternions are used as given. Entries with repeated indices are NaN. A neighbour exactly a
    half-turn away (dot 0) has no nearer sign; it keeps its given one, as the motion does.
    """
    q = check_quaternions(quaternions)
    b = q[None, :, None, :]
    a, c = q[:, None, None, :], q[None, None, :, :]
    if shortest:
        dots = q @ q.T
        sa = np.where(dots < 0, -1.0, 1.0)  # sa[i, j]: sign for i as neighbour of j
        a = a * sa[:, :, None, None]
        c = c * sa.T[None, :, :, None]
    with np.errstate(invalid="ignore"):
        t = turning_angles(a, b, c)
    n = len(q)
    i, j, k = np.ogrid[:n, :n, :n]
    t[(i == j) | (j == k) | (i == k)] = np.nan
    return t


def turning_triples(quaternions, triples, *, shortest: bool) -> np.ndarray:
    """The turning of :func:`turning_table` for the triples ``(i, j, k)`` only, shape (m,).

    For a search that needs the turns along the smallest-step graph (a few per node) rather
    than all n³ of them: the same signs and the same formula, O(m) memory.

    Examples
    --------
    >>> q = np.array([[np.cos(t), np.sin(t), 0, 0] for t in (0.0, 0.4, 0.8, 1.2)])
    >>> t = turning_triples(q, [(0, 1, 2), (3, 1, 0)], shortest=True)
    >>> bool(np.allclose(t, turning_table(q, shortest=True)[[0, 3], 1, [2, 0]]))
    True
    """
    q = check_quaternions(quaternions)
    ijk = np.asarray(triples, dtype=np.int64).reshape(-1, 3)
    a, b, c = q[ijk[:, 0]], q[ijk[:, 1]], q[ijk[:, 2]]
    if shortest:  # each neighbour takes the sign nearer to the middle orientation
        a = a * np.where(np.einsum("ij,ij->i", a, b) < 0, -1.0, 1.0)[:, None]
        c = c * np.where(np.einsum("ij,ij->i", c, b) < 0, -1.0, 1.0)[:, None]
    with np.errstate(invalid="ignore"):
        return turning_angles(a, b, c)


def route_turning(routes, table: np.ndarray, *, closed: bool = False, base: int = 0) -> np.ndarray:
    """Total turning of each route (labels ``base``-based, shape (m, n)) from a turning table.

    ``table`` is a :func:`turning_table`; each route's sum is gathered triple by triple on
    contiguous columns (about 20 ns per route of 12 nodes).

    Examples
    --------
    >>> q = np.array([[np.cos(t), np.sin(t), 0, 0] for t in (0.0, 0.4, 0.8, 1.2)])
    >>> route_turning([[0, 1, 2, 3]], turning_table(q, shortest=True)).round(12).tolist()
    [0.0]
    """
    r = np.asarray(routes)
    if r.ndim != 2:
        raise InvalidInputError(f"expected routes of shape (m, n), got {r.shape}", param="routes")
    n = table.shape[0]
    cols = np.ascontiguousarray(r.T, dtype=np.int32)
    if base:
        cols -= base
    if closed:
        cols = np.concatenate([cols[-1:], cols, cols[:1]])
    m = cols.shape[1]
    flat = table.reshape(-1)
    pair, idx = np.empty(m, np.int32), np.empty(m, np.int32)
    gathered, total = np.empty(m), np.zeros(m)
    np.multiply(cols[0], n, out=pair)
    pair += cols[1]
    for k in range(2, len(cols)):
        np.multiply(pair, n, out=idx)
        idx += cols[k]
        np.take(flat, idx, out=gathered)
        total += gathered
        np.multiply(cols[k - 1], n, out=pair)
        pair += cols[k]
    return total


@dataclass
class RankResult(Result):
    """Routes ranked by a secondary criterion, best first.

    Attributes
    ----------
    criterion, unit : str
    count : int
        Routes ranked.
    best_value : float
    best_count : int
        Routes within ``tolerance`` of ``best_value`` (absolute or relative: ``tolerance_kind``).
    top_routes : ndarray, shape (k, n)
        The k best routes (labels with the caller's ``base``), ties in listing order.
    top_values : ndarray, shape (k,)
    levels, level_counts : ndarray
        The distinct values (grouped within the tolerance) and how many routes have each,
        ascending: the distribution.
    parameters : dict
        Limits, signs and grid used.
    """

    criterion: str
    unit: str
    count: int
    best_value: float
    best_count: int
    tolerance: float
    tolerance_kind: str
    top_routes: np.ndarray
    top_values: np.ndarray
    levels: np.ndarray
    level_counts: np.ndarray
    parameters: dict = field(default_factory=dict)
    seconds: float = 0.0

    def summary(self) -> str:
        """The text the command line prints."""
        tol = f"{self.tolerance:g} {self.tolerance_kind}"
        lines = [
            f"ranked {self.count} routes by {self.criterion} ({self.unit}, smaller is better)",
            f"best {self.criterion}: {self.best_value:.12g} {self.unit}, attained by "
            f"{self.best_count} route(s) (ties within {tol}); "
            f"{len(self.levels)} distinct value(s), worst {self.levels[-1]:.12g}"
            if self.count
            else "no routes to rank",
        ]
        for k, (v, r) in enumerate(zip(self.top_values, self.top_routes, strict=True), 1):
            lines.append(f"{k:>4}  {v:.12g}  {' '.join(str(int(x)) for x in r)}")
        return "\n".join(lines)

    def to_dict(self) -> dict:
        """JSON-ready dictionary (``count``, ``best_value``, ``best_count`` first)."""
        return {
            "count": self.count,
            "best_value": self.best_value,
            "best_count": self.best_count,
            "criterion": self.criterion,
            "unit": self.unit,
            "tolerance": self.tolerance,
            "tolerance_kind": self.tolerance_kind,
            "top": [
                {"rank": k, "value": float(v), "route": [int(x) for x in r]}
                for k, (v, r) in enumerate(zip(self.top_values, self.top_routes, strict=True), 1)
            ],
            "distribution": [
                {"value": float(v), "count": int(c)}
                for v, c in zip(self.levels, self.level_counts, strict=True)
            ],
            "parameters": dict(self.parameters),
            "seconds": self.seconds,
        }

    def to_frame(self):
        """The top routes as a pandas DataFrame (rank, value, route)."""
        import pandas as pd

        return pd.DataFrame(
            {
                "rank": np.arange(1, len(self.top_values) + 1),
                "value": self.top_values,
                "route": [" ".join(str(int(x)) for x in r) for r in self.top_routes],
            }
        )


def _check_options(criterion, top, base):
    if isinstance(criterion, str):
        if criterion != "turning":
            raise InvalidInputError(
                f"{shown(criterion)}: only 'turning' is built in; pass a criterion object "
                "(routesearch.motion.criteria.motion_criterion) for the motion criteria",
                param="criterion",
            )
    elif not callable(getattr(criterion, "values", None)):
        raise InvalidInputError(
            f"must be 'turning' or a criterion object, got {shown(criterion)}",
            param="criterion",
        )
    if isinstance(top, bool) or not isinstance(top, (int, np.integer)) or top < 0:
        raise InvalidInputError(f"must be a non-negative integer, got {shown(top)}", param="top")
    if base not in (0, 1):
        raise InvalidInputError(
            f"must be 0 or 1 (the first label), got {shown(base)}", param="base"
        )


def _blocks(routes) -> Iterable[np.ndarray]:
    if isinstance(routes, np.ndarray) or (
        isinstance(routes, (list, tuple)) and routes and not isinstance(routes[0], np.ndarray)
    ):
        arr = np.asarray(routes)
        if arr.ndim != 2:
            raise InvalidInputError(
                f"expected routes of shape (m, n), got {arr.shape}", param="routes"
            )
        for lo in range(0, len(arr), TURNING_BLOCK):
            yield arr[lo : lo + TURNING_BLOCK]
    else:
        for b in routes:
            b = np.asarray(b)
            if b.ndim != 2:
                raise InvalidInputError(
                    f"expected route blocks of shape (m, n), got {b.shape}", param="routes"
                )
            yield b


def _top(values: np.ndarray, k: int) -> np.ndarray:
    """Indices of the k smallest values, ties in index order."""
    if k == 0 or len(values) == 0:
        return np.empty(0, dtype=np.intp)
    if len(values) > k:
        kth = np.partition(values, k - 1)[k - 1]
        sel = np.flatnonzero(values <= kth)
    else:
        sel = np.arange(len(values))
    return sel[np.lexsort((sel, values[sel]))][:k]


def rank_routes(
    problem: ProblemInput,
    routes=None,
    *,
    criterion="turning",
    top: int = 10,
    base: int = 1,
) -> RankResult:
    """Rank routes through the problem's orientations by a secondary criterion (:data:`CRITERIA`).

    Parameters
    ----------
    problem : RouteProblem
        The set and its metric: the quotient metric's motion moves the short way (sign-aligned
        quaternions), the paper metric's as given; a closed tour's closing step and the turning
        at its first node count.
    routes : array_like of int, shape (m, n), or an iterable of such blocks, optional
        Routes as labels, ``base``-based (1: labels 1..n, as in route files and
        :func:`~routesearch.search.listing.optimal_route_array`; 0: row indices). Default: every
        optimal route of the problem, streamed in blocks.
    criterion : "turning" or a criterion object
        See the module docstring; e.g. ``motion_criterion("time", omega_max=1, alpha_max=10)``.
    top : int
        How many of the best routes to return.

    Examples
    --------
    >>> from routesearch.search.problem import RouteProblem
    >>> r = rank_routes(RouteProblem("16-cell"), top=1)
    >>> r.count, r.best_count, round(r.best_value / np.pi, 9)
    (24, 24, 1.0)
    """
    p = as_problem(problem)
    if p.quaternions is None:
        raise InvalidInputError("needs the orientations, not distances alone", param="problem")
    _check_options(criterion, top, base)
    if routes is None:
        from routesearch.search.listing import iter_route_blocks

        _, _, blocks = iter_route_blocks(p)
        routes = (reps + base for _, reps, _ in blocks)
    return _rank(routes, p.quaternions, criterion, p.metric == "quotient", p.closed, top, base)


def _rank(routes, quaternions, criterion, shortest: bool, closed: bool, top: int, base: int):
    import time

    t0 = time.perf_counter()
    q = check_quaternions(quaternions)
    n = len(q)
    turning = isinstance(criterion, str)
    table = turning_table(q, shortest=shortest) if turning else None
    hist_v, hist_c, cand_v, cand_r, seen = [], [], [], [], 0
    for block in _blocks(routes):
        if block.size and (block.min() < base or block.max() >= n + base):
            raise InvalidInputError(
                f"route labels must lie in {base}..{n - 1 + base}", param="routes"
            )
        if table is not None:
            v = route_turning(block, table, closed=closed, base=base)
        else:
            qr = q[block.astype(np.intp) - base]
            v = _criterion_values(criterion, qr, shortest, closed)
        if not np.all(np.isfinite(v)):
            raise InvalidInputError(
                "a route repeats an orientation (no turning angle defined)", param="routes"
            )
        uv, uc = np.unique(v, return_counts=True)  # exact values: few per block
        hist_v.append(uv)
        hist_c.append(uc)
        pick = _top(v, top)
        cand_v.append(v[pick])
        cand_r.append(block[pick])
        seen += len(block)
    allv = np.concatenate(hist_v) if hist_v else np.empty(0)
    allc = np.concatenate(hist_c) if hist_c else np.empty(0, dtype=np.intp)
    if turning:
        name, unit, kind, tol, params = "turning", "rad", "absolute", TURNING_TOL, {}
    else:
        name, unit = criterion.name, criterion.unit
        kind, tol, params = criterion.tolerance_kind, criterion.tolerance, criterion.parameters
    best = float(allv.min()) if len(allv) else math.nan
    tol_abs = tol if kind == "absolute" else tol * abs(best)
    cv = np.concatenate(cand_v) if cand_v else np.empty(0)
    order = _top(cv, top)
    levels, level_counts = _levels(allv, allc, tol_abs)
    return RankResult(
        criterion=name,
        unit=unit,
        count=seen,
        best_value=best,
        best_count=int(allc[allv <= best + tol_abs].sum()),
        tolerance=tol,
        tolerance_kind=kind,
        top_routes=(np.concatenate(cand_r) if cand_r else np.empty((0, n), int))[order],
        top_values=cv[order],
        levels=levels,
        level_counts=level_counts,
        parameters={
            "signs": "sign-aligned (short way)" if shortest else "as given",
            "closed": bool(closed),
            **params,
        },
        seconds=time.perf_counter() - t0,
    )


def _levels(values: np.ndarray, counts: np.ndarray, tol: float):
    """Group exact values (with counts) into levels closer than ``tol``: (smallest, total)."""
    if len(values) == 0:
        return values, counts
    order = np.argsort(values, kind="stable")
    v, c = values[order], counts[order]
    start = np.concatenate([[True], np.diff(v) > tol])
    group = np.cumsum(start) - 1
    return v[start], np.bincount(group, weights=c).astype(np.int64)


def _criterion_values(criterion, qr, shortest, closed) -> np.ndarray:
    out = [
        np.asarray(criterion.values(qr[lo : lo + MOTION_BATCH], shortest=shortest, closed=closed))
        for lo in range(0, len(qr), MOTION_BATCH)
    ]
    return np.concatenate(out) if out else np.empty(0)
