"""Planning the non-stop motion: the route's geometry, the plan of each node (stop, or a blend
and its speed) and the motion's duration, without building the motion itself.

:func:`nonstop_plan` chooses between the plan of great arcs and corner blends
(:func:`routesearch.motion.plan.best_plan`) and the spline through the nodes retimed
time-optimally, whichever is faster; :func:`nonstop_times` gives the durations of many routes
at once (the ranking criteria use it). :class:`~routesearch.motion.nonstop.NonstopMotion` builds
the motion from a plan.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from routesearch.errors import InvalidInputError, shown
from routesearch.motion.blends import PEAK_POINTS, Blends
from routesearch.motion.plan import best_plan, reachable_speeds
from routesearch.motion.profiles import Limits
from routesearch.motion.rest import great_arcs
from routesearch.motion.signs import motion_quaternions
from routesearch.motion.spline_timing import (
    SPLINE_MAX_NODES,
    SplineTiming,
    spline_times,
)

__all__ = [
    "BLOCK",
    "MARGIN",
    "MAX_RESOLUTION",
    "Plan",
    "RADIUS_HALVINGS",
    "SPEED_FRACTIONS",
    "check_resolution",
    "nonstop_plan",
    "nonstop_times",
    "route_geometry",
    "spline_timing_of",
    "unscale",
]

#: Largest accepted ``resolution``.
MAX_RESOLUTION = 100_000
#: Relative margin on the blends' speeds against their sampled peaks (which underestimate the
#: true ones by at most 2e-4 on random routes' blends: measured against 4,096 points).
MARGIN = 1e-3
#: Radii tried at a node: the largest that fits, halved again and again.
RADIUS_HALVINGS = 7
#: Speeds tried on a blend, as fractions of the fastest its limits allow.
SPEED_FRACTIONS = (1.0, 0.8, 0.6, 0.4, 0.2)
#: Samples per block when evaluating the motion (temporaries stay in cache).
BLOCK = 8192
#: Nodes whose blend candidates are built at once: a node's candidates take ~8 kB while they
#: are built, so a route of 10^5-10^6 nodes is planned in blocks of bounded memory.
BLEND_BLOCK = 1 << 14


def check_resolution(resolution) -> int:
    """Grid intervals per step of the spline's retiming, an int in 2..:data:`MAX_RESOLUTION`."""
    if (
        isinstance(resolution, bool)
        or not isinstance(resolution, (int, np.integer))
        or not (2 <= resolution <= MAX_RESOLUTION)
    ):
        raise InvalidInputError(
            f"must be an integer in 2..{MAX_RESOLUTION}, got {shown(resolution)}",
            param="resolution",
        )
    return int(resolution)


def spline_timing_of(nodes, closed, limits: Limits, resolution: int):
    """The spline alternative (:mod:`routesearch.motion.spline_timing`), None where it does
    not apply: a jerk limit, too many nodes, or nodes too far apart for one spline piece."""
    if limits.jerk_max is not None or len(nodes) > SPLINE_MAX_NODES:
        return None
    try:
        return SplineTiming(
            nodes,
            closed=closed,
            omega_max=limits.omega_max,
            alpha_max=limits.alpha_max,
            resolution=resolution if len(nodes) <= 500 else min(resolution, 32),
        )
    except InvalidInputError:
        return None


@dataclass(frozen=True)
class Plan:
    """The chosen state of every node: blend kind (0 stop, 1 through, 2 cut), radius, speed."""

    kind: np.ndarray
    radius: np.ndarray
    speed: np.ndarray
    coef: np.ndarray
    approach: np.ndarray
    total: float
    at_rest: np.ndarray | None = None


def nonstop_plan(
    nodes, tangents, arcs, limits: Limits, *, tolerance=None, points=PEAK_POINTS, forced=None
):
    """The fastest plan (:class:`Plan`) over the blend candidates at every node (module doc).

    ``forced`` (boolean, n + 1) marks where the motion must be at rest (default: the two ends;
    several routes laid end to end are planned in one pass by forcing rest where they meet).
    """
    n = len(arcs)
    if forced is None:
        forced = np.zeros(n + 1, dtype=bool)
        forced[[0, n]] = True
    ladder = np.ldexp(1.0, -np.arange(RADIUS_HALVINGS))  # 1, 1/2, 1/4, ... exactly
    radii = np.zeros((n + 1, RADIUS_HALVINGS))
    if n >= 2:
        fit = 0.5 * np.minimum(arcs[:-1], arcs[1:])
        radii[1:n] = fit[:, None] * ladder
    codes = [1] if tolerance is None else [1, 2]  # 1 through blends, 2 cut blends
    w, a, j = limits.omega_max, limits.alpha_max, limits.jerk_max
    # per radius level, how fast the route can be at each node with blends of that level
    # everywhere (they shorten the arcs and are flown at constant speed)
    jj = 0.0 if j is None else j
    reach = np.column_stack(
        [
            reachable_speeds(np.maximum(arcs - radii[:-1, i] - radii[1:, i], 0.0), w, a, jj, forced)
            for i in range(RADIUS_HALVINGS)
        ]
    )
    rad, spd = [np.zeros(n + 1)], [np.zeros(n + 1)]
    ref = [(0, -1)]  # (code, radius level) of each state; state 0 stops
    approach = {}
    for code in codes:
        pk, valid, near = _candidates(nodes, tangents, arcs, radii, code, points)
        with np.errstate(divide="ignore"):
            cap = np.minimum(w / pk[..., 0], np.sqrt(a / pk[..., 1]))
            if j is not None:
                cap = np.minimum(cap, np.cbrt(j / pk[..., 2]))
        cap = np.where(valid, np.minimum(cap * (1.0 - MARGIN), reach), 0.0)
        if code == 2:
            approach[code] = near
            cap = np.where(near <= tolerance, cap, 0.0)
        for i in range(RADIUS_HALVINGS):
            for f in SPEED_FRACTIONS:
                rad.append(radii[:, i])
                spd.append(f * cap[:, i])
                ref.append((code, i))
    radius, speed = np.column_stack(rad), np.column_stack(spd)
    speed[forced, 1:] = 0.0
    states, total, at_rest = best_plan(
        np.ascontiguousarray(arcs), radius, speed, w, a, 0.0 if j is None else j
    )
    rows = np.arange(n + 1)
    code_of, level_of = (np.array(x)[states] for x in zip(*ref, strict=True))
    chosen_coef = np.zeros((n + 1, 2, 6, 4))
    close = np.zeros(n + 1)
    for code in codes:
        for lo, hi in _blocks(n):
            ks = lo + np.flatnonzero(code_of[lo:hi] == code)
            if len(ks):
                blends, first = _block_blends(nodes, tangents, arcs, radii, lo, hi, code)
                chosen_coef[ks] = blends.coef[ks - first, level_of[ks]]
        if code == 2:
            ks = np.flatnonzero(code_of == 2)
            close[ks] = approach[code][ks, level_of[ks]]
    return Plan(
        kind=code_of,
        radius=radius[rows, states],
        speed=speed[rows, states],
        coef=chosen_coef,
        approach=close,
        total=float(total),
        at_rest=at_rest,
    )


def _blocks(n: int) -> list[tuple[int, int]]:
    """Node rows [lo, hi) covering 0..n in blocks of :data:`BLEND_BLOCK`."""
    return [(lo, min(lo + BLEND_BLOCK, n + 1)) for lo in range(0, n + 1, BLEND_BLOCK)]


def _block_blends(nodes, tangents, arcs, radii, lo: int, hi: int, code: int):
    """The blend candidates of nodes ``lo..hi - 1`` and the row of the first one's neighbour:
    a node's candidates depend on it and its two neighbours only, so a block with one more node
    on either side gives them exactly."""
    first, last = max(lo - 1, 0), min(hi + 1, len(nodes))
    blends = Blends(
        nodes[first:last],
        tangents[first : last - 1],
        arcs[first : last - 1],
        radii[first:last],
        cut=code == 2,
    )
    return blends, first


def _candidates(nodes, tangents, arcs, radii, code: int, points: int):
    """Peaks (n + 1, R, 3), validity (n + 1, R) and, for cut blends, closest approach (n + 1, R)
    of every candidate, built block by block."""
    n = len(arcs)
    pk, valid = np.zeros(radii.shape + (3,)), np.zeros(radii.shape, dtype=bool)
    near = np.zeros(radii.shape) if code == 2 else None
    for lo, hi in _blocks(n):
        blends, first = _block_blends(nodes, tangents, arcs, radii, lo, hi, code)
        own = slice(lo - first, hi - first)
        pk[lo:hi], valid[lo:hi] = blends.peaks(points)[own], blends.valid[own]
        if near is not None:
            near[lo:hi] = blends.approach(nodes[first : first + len(blends.radii)], points)[own]
    return pk, valid, near


def repeated_nodes(quaternions, shortest, closed):
    """(the motion's nodes, the distinct nodes, the index of each node among them) when some
    node repeats the one before it (q or -q: a zero-length step), else None.

    A repeated node is passed with its twin: the motion is that of the distinct nodes.
    """
    nodes = motion_quaternions(quaternions, shortest=shortest, closed=closed)
    repeat = np.all(nodes[1:] == nodes[:-1], axis=1)
    if not repeat.any():
        return None
    keep = np.concatenate([[True], ~repeat])
    if keep.sum() < 2:
        raise InvalidInputError(
            "every node is the same orientation (q or -q): there is no motion to time; give "
            "two different orientations at least",
            param="quaternions",
        )
    return nodes, nodes[keep], np.cumsum(keep) - 1


def route_geometry(quaternions, shortest, closed):
    nodes = motion_quaternions(quaternions, shortest=shortest, closed=closed)
    nodes, _, half, tangents = great_arcs(nodes, False)
    if np.any(half <= 0):
        k = int(np.argmax(half <= 0))
        raise InvalidInputError(
            f"nodes {k} and {k + 1} are the same orientation; remove the repeated node",
            param="quaternions",
        )
    return nodes, tangents, 2.0 * half


def nonstop_times(
    quaternions,
    *,
    shortest: bool,
    closed: bool = False,
    omega_max: float,
    alpha_max: float,
    jerk_max: float | None = None,
    resolution: int = 16,
) -> np.ndarray:
    """Minimum traversal time (s) of the non-stop motion of each route, shape (batch,).

    ``quaternions`` has shape (batch, n, 4): the routes' orientations in route order.
    ``resolution``: grid intervals per step of the spline's retiming (coarse and fast; the time
    is then slightly longer, still admissible). The faster of the two motions of
    :class:`NonstopMotion` (the spline only without a jerk limit).

    Examples
    --------
    >>> q = [[1, 0, 0, 0], [np.cos(0.25), np.sin(0.25), 0, 0], [np.cos(0.5), np.sin(0.5), 0, 0]]
    >>> t = nonstop_times([q], shortest=True, omega_max=1.0, alpha_max=1.0)
    >>> round(float(t[0]), 2)  # one axis, 1 rad: bang-bang 2·sqrt(1/1) = 2 s, blends cost 0.1%
    2.0
    """
    limits = Limits(omega_max, alpha_max, jerk_max)
    grid = check_resolution(resolution)
    q = np.asarray(quaternions, dtype=np.float64)
    if q.ndim == 2:
        q = q[None]
    geometry = [route_geometry(route, shortest, closed) for route in q]
    out = _laid_end_to_end(geometry, limits)
    if jerk_max is None and q.shape[1] <= SPLINE_MAX_NODES:
        try:
            along = spline_times(
                np.stack([g[0] for g in geometry]),
                closed=closed,
                omega_max=limits.omega_max,
                alpha_max=limits.alpha_max,
                resolution=grid,
            )
        except InvalidInputError:  # nodes too far apart for the spline: blends only
            return out
        out = np.minimum(out, along)
    return out


def _laid_end_to_end(geometry, limits: Limits) -> np.ndarray:
    """The plan times of many routes in one pass: laid end to end with a zero-length step
    between them and rest forced where they meet (the plan then splits exactly there)."""
    nodes = np.concatenate([g[0] for g in geometry])
    zero = np.zeros((1, 4))
    tangents = np.concatenate([np.concatenate([g[1], zero]) for g in geometry])[:-1]
    arcs = np.concatenate([np.concatenate([g[2], [0.0]]) for g in geometry])[:-1]
    sizes = np.array([len(g[0]) for g in geometry])
    ends = np.cumsum(sizes) - 1
    forced = np.zeros(len(nodes), dtype=bool)
    forced[ends] = True
    forced[ends[:-1] + 1] = True
    forced[0] = True
    at_rest = nonstop_plan(nodes, tangents, arcs, limits, forced=forced).at_rest
    totals = at_rest[ends]
    return np.diff(np.concatenate([[0.0], totals]))


def unscale(out: list[np.ndarray], c: float) -> None:
    """Divide the m-th time derivative by c^m (the motion stretched c times in time)."""
    if c == 1.0:
        return
    div = 1.0
    for o in out[1:]:
        div *= c
        o /= div
