"""Checking what a route file claims against recomputation: steps, length, bound, gap, status.

A route file states more than its route: every step (from, to, angle), the length, a proved lower
bound, the gap, a status (OPTIMAL only with a proof) and the constraints it was solved under.
:func:`check_claims` recomputes each of them and returns one problem per false claim; ``validate``
reports them as INVALID (exit 1).

An OPTIMAL claim is also tested against a route found cheaply here (nearest neighbour from a few
starts, then 2-opt, within a second): if that route is shorter, the claim is false. This catches a
non-optimal route that claims OPTIMAL on every built-in polytope (whose optimum the cheap search
reaches) and on most small sets; it proves nothing when it finds no shorter route.

Examples
--------
>>> from routesearch.search.route import route_from_labels
>>> r = route_from_labels(list(range(1, 13)), "24-cell", "paper")
>>> r.status, r.lower_bound, r.gap, r.proof = "OPTIMAL", r.length, 0.0, "trust me"
>>> check_claims(r, None, r.step_angles)[0][:40]
'claims OPTIMAL at 16.231562 rad, but a r'
"""

from __future__ import annotations

import math
import time

import numpy as np

from routesearch.errors import shown

__all__ = ["CLAIM_TOL", "check_claims", "cheap_route_length"]

#: Largest disagreement accepted between a stated and a recomputed angle or length (radians);
#: route files store 17 significant digits, so honest files agree to ~1e-15.
CLAIM_TOL = 1e-6
#: Largest set on which an OPTIMAL claim is tested against a cheap route (a dense n x n matrix).
MAX_CHEAP_N = 2000


def _path_length(p: np.ndarray, a: np.ndarray, closed: bool) -> float:
    total = float(a[p[:-1], p[1:]].sum())
    return total + (float(a[p[-1], p[0]]) if closed else 0.0)


def _nearest_neighbour(a: np.ndarray, first: int, end: int | None) -> np.ndarray:
    n = len(a)
    free = np.ones(n, dtype=bool)
    free[first] = False
    if end is not None and end != first:
        free[end] = False
    order = [first]
    for _ in range(n - 1 - (end is not None and end != first)):
        row = np.where(free, a[order[-1]], np.inf)
        nxt = int(np.argmin(row))
        free[nxt] = False
        order.append(nxt)
    if end is not None and end != first:
        order.append(end)
    return np.array(order)


def _two_opt(p: np.ndarray, a: np.ndarray, closed: bool, lo: int, hi: int, deadline: float):
    """Segment reversals p[i..j], lo <= i < j <= hi, while they shorten the route."""
    n = len(p)
    improved = True
    while improved and time.monotonic() < deadline:
        improved = False
        for i in range(lo, hi):
            js = np.arange(i + 1, hi + 1)
            pj = p[js]
            if closed:
                nxt = p[(js + 1) % n]
                has_next = np.ones(len(js), dtype=bool)
            else:
                has_next = js < n - 1
                nxt = p[np.minimum(js + 1, n - 1)]
            delta = np.where(has_next, a[p[i], nxt] - a[pj, nxt], 0.0)
            if closed or i > 0:
                prev = p[i - 1]
                delta = delta + a[prev, pj] - a[prev, p[i]]
            k = int(np.argmin(delta))
            if delta[k] < -1e-12:
                p[i : js[k] + 1] = p[i : js[k] + 1][::-1].copy()
                improved = True
    return p


def cheap_route_length(
    a: np.ndarray, start: int | None, end: int | None, closed: bool, *, budget: float = 1.0
) -> float:
    """Length of a good route found quickly (nearest neighbour + 2-opt), 0-based ends."""
    n = len(a)
    deadline = time.monotonic() + budget
    if closed:
        firsts = [start if start is not None else 0]
    elif start is not None:
        firsts = [start]
    else:
        firsts = sorted({int(x) for x in np.linspace(0, n - 1, min(n, 12)).round()} - {end})
    best = math.inf
    for first in firsts:
        p = _nearest_neighbour(a, first, None if closed else end)
        lo = 1 if (closed or start is not None) else 0
        hi = n - 2 if (end is not None and not closed) else n - 1
        if hi > lo:
            p = _two_opt(p, a, closed, lo, hi, deadline)
        best = min(best, _path_length(p, a, closed))
        if time.monotonic() > deadline:
            break
    return best


def _step_problems(route, record, steps: np.ndarray) -> list[str]:
    """The first stated step that is not the route's (its ends, angle, rotation angle)."""
    stated = record.column("steps.from")
    if stated is None:  # optional in the schema: a file that states no steps claims none
        return []
    labels = np.asarray(route.labels, dtype=np.int64)
    nxt = np.roll(labels, -1)[: len(steps)]
    if len(stated) != len(nxt):
        return [f"states {len(stated)} steps; the route has {len(nxt)}"]
    rot = 2.0 * np.minimum(steps, np.pi - steps)  # the SO(3) angle of each step
    to, angle = record.column("steps.to"), record.column("steps.angle")
    stated_rot = record.column("steps.rotation_angle")
    stated_rot = np.where(np.isnan(stated_rot), rot, stated_rot)  # NaN: not stated
    ends = (stated != labels[: len(nxt)]) | (to != nxt)
    off = np.abs(angle - steps) > CLAIM_TOL
    turn = np.abs(stated_rot - rot) > CLAIM_TOL
    bad = ends | off | turn
    if not bad.any():
        return []
    k = int(np.argmax(bad))
    a, b = int(labels[k]), int(nxt[k])
    if ends[k]:
        return [
            f"step {k + 1} is stated {int(stated[k])} -> {int(to[k])}; the route has {a} -> {b}"
        ]
    if off[k]:
        return [
            f"step {k + 1} ({a} -> {b}) is stated {shown(float(angle[k]))} rad; the quaternions "
            f"give {float(steps[k]):.9f}"
        ]
    return [
        f"step {k + 1} states rotation angle {shown(float(stated_rot[k]))}; the quaternions give "
        f"{rot[k]:.9f}"
    ]


def _bound_problems(route, length: float) -> list[str]:
    problems = []
    lb, gap, status = route.lower_bound, route.gap, route.status
    if lb is not None and lb > length + CLAIM_TOL:
        problems.append(f"lower bound {lb!r} is above the length {length:.9f}")
    if gap is not None:
        if gap < -CLAIM_TOL:
            problems.append(f"gap {gap!r} is negative")
        if lb is not None and abs(gap - (length - lb)) > CLAIM_TOL:
            problems.append(f"gap {gap!r} but length - lower bound = {length - lb:.9f}")
    if status == "OPTIMAL":
        if lb is None or length - lb > CLAIM_TOL:
            problems.append(
                f"claims OPTIMAL but its proved lower bound {lb!r} is below the length "
                f"{length:.9f} (OPTIMAL needs a bound that meets the length)"
            )
        if gap is not None and gap > CLAIM_TOL:
            problems.append(f"claims OPTIMAL with a gap of {gap!r}")
        if not route.proof:
            problems.append("claims OPTIMAL without a proof")
    return problems


def _constraint_problems(route) -> list[str]:
    cons = route.constraints or {}
    problems = []
    if cons.get("start") is not None and route.labels[0] != cons["start"]:
        problems.append(f"states start {cons['start']} but begins at {route.labels[0]}")
    if cons.get("end") is not None and not route.closed and route.labels[-1] != cons["end"]:
        problems.append(f"states end {cons['end']} but ends at {route.labels[-1]}")
    return problems


def check_claims(route, record, steps: np.ndarray, q=None) -> list[str]:
    """Every false claim of ``route`` (and of its file's content ``record``), one line each.

    Parameters
    ----------
    route : Route
    record : RouteRecord or None
        The route file's content (:class:`~routesearch.io.route_columns.RouteRecord`: its
        stated steps and length), or None for a Route object.
    steps : ndarray
        The step angles recomputed from the reference orientations.
    q : ndarray, optional
        The reference quaternions in label order (for the cheap-route test of OPTIMAL claims);
        the route's own quaternions if None.
    """
    from routesearch.core.metrics import angle_matrix

    length = float(np.sum(steps))
    problems: list[str] = []
    if record is not None:
        stated = record.fields.get("length", math.nan)
        if abs(float(stated) - length) > CLAIM_TOL:
            problems.append(f"states length {shown(stated)}; recomputed {length:.9f}")
        problems += _step_problems(route, record, steps)
    problems += _bound_problems(route, length)
    problems += _constraint_problems(route)
    if route.status == "OPTIMAL" and not problems:
        ref = route.quaternions if q is None else q
        if len(ref) <= MAX_CHEAP_N:
            a = angle_matrix(
                ref, route.metric, symmetry=route.symmetry, symmetry_side=route.symmetry_side
            )
            s = route.constraints.get("start")
            e = route.constraints.get("end")
            index = {lab: i for i, lab in enumerate(route.labels)} if q is None else None
            s0 = None if s is None else (index[s] if index else s - 1)
            e0 = None if e is None or route.closed else (index[e] if index else e - 1)
            cheap = cheap_route_length(a, s0, e0, route.closed)
            if cheap < length - CLAIM_TOL:
                problems.append(
                    f"claims OPTIMAL at {length:.6f} rad, but a route of {cheap:.6f} rad exists "
                    "(found by nearest neighbour + 2-opt)"
                )
    return problems
