"""Estimate the number of optimal routes where exact counting cannot reach (the public entry).

:func:`estimate_route_count` takes orientations like the rest of routesearch;
:func:`estimate_path_count` takes the graph itself (a boolean adjacency matrix). Both count
directed Hamiltonian paths (or cycles) of the graph of smallest steps, with the conventions of
the exact counter, by sequential Monte Carlo (:mod:`.smc`) over independent batches
(:mod:`.parallel`), and return an :class:`~.result.EstimateResult`.
"""

from __future__ import annotations

import math
import sys
import time
from dataclasses import replace
from typing import Any

import numpy as np

from routesearch.errors import InvalidInputError
from routesearch.search.estimate.frontier.guide import PILOT_BUDGET
from routesearch.search.estimate.frontier.plan import frontier_plan
from routesearch.search.estimate.frontier.setup import setup_frontier
from routesearch.search.estimate.parallel import BatchPlan, iter_batches
from routesearch.search.estimate.result import FRONTIER_METHOD, SMC_METHOD, EstimateResult
from routesearch.search.estimate.stats import BatchSummary, summarise_batches
from routesearch.search.estimate.target import hamilton_target

__all__ = ["DEFAULT_SAMPLES", "METHODS", "estimate_path_count", "estimate_route_count"]

#: Estimators accepted by ``method=``.
METHODS = ("auto", "smc", "frontier")
#: ``method="auto"`` takes the frontier method on graphs of at most this degree (the 120-cell's
#: is 4: there growing routes die and the smc estimate is far too low), smc above (the
#: 600-cell's is 12: smc reaches ±1 % in 10 s, the frontier method ±10 %).
AUTO_FRONTIER_DEGREE = 6
#: States kept per step by each frontier batch unless ``population`` says otherwise.
FRONTIER_BUDGET = 2000
#: Fewest states per step of the frontier method's pilot runs.
PILOT_MIN = 50
#: Largest frontier (slots) the frontier method takes: each state holds one code per slot.
MAX_FRONTIER_SLOTS = 2000
_METHOD_TEXT = {"smc": SMC_METHOD, "frontier": FRONTIER_METHOD}
#: Spawn keys of the pilots and of the frontier method's symmetry race (batches use keys
#: below :data:`MAX_BATCHES`).
PILOT_KEY = 10**7
RACE_KEY = PILOT_KEY + 1
#: Particles in all batches together when neither ``samples`` nor ``time_limit`` is given.
DEFAULT_SAMPLES = 20_000
#: Largest sample request.
MAX_SAMPLES = 10**10
#: Most particles per batch chosen automatically.
MAX_POPULATION = 1000
#: Batches run at most under a time limit alone.
MAX_BATCHES = 10**7
#: Most particles per batch that may be asked for (each holds its route: ~1e6 fit in memory
#: on the 120-cell; 1e12 ran out of memory).
MAX_GIVEN_POPULATION = 1_000_000
#: Most worker processes (as for the solver).
MAX_WORKERS = 256


def _check_budget(samples, time_limit, population, workers, confidence) -> None:
    def positive_int(name, v):
        if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < 1:
            raise InvalidInputError(f"{name} must be a positive integer, got {v!r}")

    if samples is not None:
        positive_int("samples", samples)
        if samples > MAX_SAMPLES:
            raise InvalidInputError(f"samples must be at most {MAX_SAMPLES:.0e}, got {samples}")
    if time_limit is not None and (
        isinstance(time_limit, bool)
        or not isinstance(time_limit, (int, float, np.number))
        or not math.isfinite(time_limit)
        or time_limit <= 0
    ):
        raise InvalidInputError(
            f"time_limit= must be a positive number of seconds, got {time_limit!r}"
        )
    if population is not None:
        positive_int("population", population)
        if population > MAX_GIVEN_POPULATION:
            raise InvalidInputError(
                f"population must be at most {MAX_GIVEN_POPULATION:,} particles per batch, "
                f"got {population:,}"
            )
        if samples is not None and samples < 2 * population:
            raise InvalidInputError(
                "samples must be at least twice the population (two batches give the "
                f"interval): got samples {samples:,}, population {population:,}"
            )
    if samples is not None and samples < 2:
        raise InvalidInputError(
            f"samples must be at least 2 (two batches give the interval), got {samples}"
        )
    positive_int("workers", workers)
    if workers > MAX_WORKERS:
        raise InvalidInputError(f"workers must be at most {MAX_WORKERS}, got {workers:,}")
    if not 0 < confidence < 1:
        raise InvalidInputError(f"confidence must be in (0, 1), got {confidence!r}")


def _plan_size(samples, time_limit, population, largest=MAX_POPULATION) -> tuple[int, int]:
    """(population, batches): at least 20 batches when the sample budget allows it."""
    if samples is None:
        return population or largest, MAX_BATCHES
    p = population or min(largest, max(1, samples // 20))
    return p, max(2, math.ceil(samples / p))


def estimate_path_count(
    adjacency,
    *,
    start: int | None = None,
    end: int | None = None,
    closed: bool = False,
    samples: int | None = None,
    time_limit: float | None = None,
    population: int | None = None,
    seed: int | None = 0,
    beta: float = 1.0,
    threshold: float = 0.5,
    alpha: float = 0.0,
    lookahead: bool = False,
    method: str = "auto",
    confidence: float = 0.95,
    workers: int = 1,
    scheduler: str | None = None,
    dask: bool = False,
    progress: bool = False,
    use_symmetry: bool = True,
    name: str = "graph",
    metric: str = "",
) -> EstimateResult:
    """Estimate the number of directed Hamiltonian paths (or cycles) of a graph.

    Parameters
    ----------
    adjacency : array_like of bool, shape (n, n)
        Symmetric, False on the diagonal.
    start, end : int, optional
        0-based first / last vertex.
    closed : bool
        Directed Hamiltonian cycles listed from ``start`` (vertex 0 by default).
    samples : int, optional
        Particles over all batches (default 20000 unless ``time_limit`` is given). Batches of
        ``population`` particles: ``ceil(samples / population)`` of them, at least 2.
    time_limit : float, optional
        Wall-clock seconds; sampling stops then (with ``samples`` too: whichever comes first).
    population : int, optional
        Particles per batch (default ``min(1000, samples // 20)``, 1000 under a time limit).
    seed : int or None
        Root of the per-batch seeds; None draws fresh entropy (reported as ``entropy``).
    beta, threshold, alpha, lookahead
        Proposal exponent, resampling threshold and selection exponent, lookahead
        (:func:`~.smc.run_population`).
    method : {"auto", "smc", "frontier"}
        ``"auto"`` (default): ``"frontier"`` on graphs of degree at most
        :data:`AUTO_FRONTIER_DEGREE`, else ``"smc"`` (and ``"smc"`` when the frontier pilot
        does not fit into half of ``time_limit``; the result's ``note`` says so). ``"smc"``:
        moves scored by the degree rule; ``"frontier"``: frontier dynamic programming thinned
        to ``population`` states per step (default :data:`FRONTIER_BUDGET`), guided by a fit
        on pilot runs (:mod:`.frontier`, :mod:`.frontier_guide`); ``samples`` then counts
        batches times states.
    confidence : float
        Level of the t interval.
    workers : int
        Processes (``concurrent.futures``, spawn context), or Dask workers of a local cluster.
    scheduler : str, optional
        Address of a running Dask scheduler (implies ``dask``); "local" starts a local cluster.
    dask : bool
        Use ``dask.distributed`` (a local cluster of ``workers`` processes unless ``scheduler``).
    progress : bool
        A tqdm bar on stderr with the running estimate (only if stderr is a terminal).
    use_symmetry : bool
        The frontier method with free ends on a graph shown vertex-transitive
        (:mod:`.transitivity`): count ``n`` times the routes from vertex 0, each batch to a
        uniformly drawn last vertex (default True; the result's ``symmetry`` says so).
    name, metric : str
        Shown in the result.

    Returns
    -------
    EstimateResult

    Examples
    --------
    >>> k5 = np.ones((5, 5), dtype=bool) & ~np.eye(5, dtype=bool)
    >>> r = estimate_path_count(k5, seed=1)  # auto: the frontier method, nothing to thin
    >>> r.estimator, r.exact, r.estimate  # 5! = 120 directed paths
    ('frontier', True, 120.0)
    >>> r = estimate_path_count(k5, method="smc", samples=200, seed=1)
    >>> round(r.estimate), r.batches  # every weight exact here too
    (120, 20)
    """
    t0, t_wall = time.perf_counter(), time.time()
    _check_budget(samples, time_limit, population, workers, confidence)
    if not (math.isfinite(beta) and beta >= 0):
        raise InvalidInputError(f"beta must be a finite number >= 0, got {beta!r}")
    if not (0 <= threshold <= 1 and 0 <= alpha <= 1):
        raise InvalidInputError("threshold and alpha must be in [0, 1]")
    if samples is None and time_limit is None:
        samples = DEFAULT_SAMPLES
    if method not in ("auto", *_METHOD_TEXT):
        accepted = ", ".join(("auto", *_METHOD_TEXT))
        raise InvalidInputError(f"unknown method {method!r}; accepted: {accepted}")
    target = hamilton_target(adjacency, start=start, end=end, closed=closed)
    chosen = method
    if method == "auto":
        sparse = target.n > 0 and int(target.degrees.max()) <= AUTO_FRONTIER_DEGREE
        chosen = "frontier" if sparse and target.connected else "smc"
    ss = np.random.SeedSequence(seed)
    note = ""
    frontier, guide = None, None
    factor, symmetry, ends = 1, "", None
    exact_pops: list = []
    if chosen == "frontier" and target.connected:
        frontier = frontier_plan(target)
        if frontier.slots > MAX_FRONTIER_SLOTS:
            if method == "frontier":
                raise InvalidInputError(
                    f"the frontier method needs {frontier.slots} frontier slots here (at most "
                    f"{MAX_FRONTIER_SLOTS}); use method smc"
                )
            frontier, chosen = None, "smc"
            note = f"auto chose smc: the frontier would need more than {MAX_FRONTIER_SLOTS} slots"
    if frontier is not None:
        fallback = method == "auto"
        share = 0.5 if fallback else 1.0  # auto keeps half the time for smc if the pilot fails
        setup = setup_frontier(
            adjacency, target, frontier,
            budget=_plan_size(samples, time_limit, population, FRONTIER_BUDGET)[0],
            # at least PILOT_MIN states even for tiny populations: a fit needs rows
            pilot_budget=max(PILOT_MIN, min(PILOT_BUDGET, population or FRONTIER_BUDGET)),
            pilot_ss=np.random.SeedSequence(ss.entropy, spawn_key=(PILOT_KEY,)),
            race_ss=np.random.SeedSequence(ss.entropy, spawn_key=(RACE_KEY,)),
            deadline=None if time_limit is None else time.time() + share * time_limit,
            ends_at=None if time_limit is None else t_wall + time_limit,
            batches=None if samples is None else _plan_size(samples, None, population,
                                                            FRONTIER_BUDGET)[1],
            use_symmetry=use_symmetry,
        )  # fmt: skip
        if setup is None:
            if not fallback:
                raise InvalidInputError(
                    f"the frontier method's pilot did not finish within time_limit= "
                    f"{time_limit} s; give more time or use method smc"
                )
            frontier, chosen = None, "smc"
            note = "auto chose smc: the frontier method's pilot did not fit in half the time limit"
        else:
            target, frontier, guide = setup.target, setup.plan, setup.guide
            factor, ends, symmetry = setup.factor, setup.end_candidates, setup.symmetry
            exact_pops = [] if setup.exact is None else [setup.exact]
    method = chosen
    largest = FRONTIER_BUDGET if method == "frontier" else MAX_POPULATION
    pop, count = _plan_size(samples, time_limit, population, largest)
    left = None if time_limit is None else time_limit - (time.perf_counter() - t0)
    plan = BatchPlan(
        target, pop, int(ss.entropy), float(beta), threshold, alpha, lookahead,  # type: ignore[arg-type]
        frontier, guide, ends,
    )  # fmt: skip
    use_dask = dask or scheduler is not None
    found: dict[int, Any] = dict(enumerate(exact_pops))
    bar = None if exact_pops else _bar(progress, None if samples is None else count, time_limit)
    try:
        if not exact_pops:
            stream = iter_batches(
                plan, count, time_limit=left, workers=workers, scheduler=scheduler,
                use_dask=use_dask,
            )  # fmt: skip
            for b, res in stream:
                found[b] = res
                if bar is not None:
                    _tick(bar, found, confidence, factor)
    finally:
        if bar is not None:
            bar.close()
    done = 0
    while done in found and found[done] is not None:
        done += 1
    pops = [_scaled(found[b], factor) for b in range(done)]
    if done < 2 and not exact_pops:
        limit = time_limit if time_limit is None else f"{time_limit:.3g}"
        raise InvalidInputError(
            f"only {done} batch(es) of {pop} {'states' if method == 'frontier' else 'particles'} "
            f"finished within time_limit= {limit} s (method {method}"
            + (f"; {note}" if note else "")
            + "); an interval needs 2: give more time or a smaller population="
        )
    s = summarise_batches([p.log_estimate for p in pops], confidence)
    exact = all(p.exact_count is not None for p in pops)
    if exact:  # every batch is the exact count: no frontier state was thinned
        exact_total = float(pops[0].exact_count)
        s = BatchSummary(
            exact_total, 0.0, exact_total, exact_total,
            math.log10(exact_total) if exact_total else None, 0.0 if exact_total else None,
            float(len(pops)),
        )  # fmt: skip
    seconds = time.perf_counter() - t0
    positive = int(sum(bool(p.log_estimate > -math.inf) for p in pops))
    return EstimateResult(
        name=name,
        metric=metric,
        n=int(len(np.asarray(adjacency))),
        start=start,
        end=end,
        closed=bool(closed),
        estimate=s.estimate,
        ci_low=s.ci_low,
        ci_high=s.ci_high,
        confidence=confidence,
        std_error=s.std_error,
        relative_half_width=s.relative_half_width,
        log10_estimate=s.log10_estimate,
        batches=done,
        population=pop,
        samples=done * pop,
        ess=s.ess,
        mean_min_ess_fraction=float(np.mean([p.min_ess_fraction for p in pops])),
        batches_positive=int(positive),
        exists=bool(positive > 0),
        proved_zero=not bool(target.connected),
        exact=exact,
        seed=seed,
        entropy=int(ss.entropy),  # type: ignore[arg-type]
        workers=1 if exact_pops else workers,  # an exact count is one run in this process
        scheduler=("local" if scheduler is None else scheduler)
        if use_dask and not exact_pops
        else None,
        seconds=seconds,
        samples_per_second=done * pop / seconds,
        time_limit=time_limit,
        time_limited=not exact_pops and (samples is None or done < count),
        beta=float(beta),
        threshold=float(threshold),
        alpha=float(alpha),
        estimator=method,
        note=note,
        symmetry=symmetry,
        symmetry_factor=factor,
        method=_METHOD_TEXT[method],
        batch_log10=[
            None if p.log_estimate == -math.inf else p.log_estimate / math.log(10) for p in pops
        ],
    )


def _bar(progress: bool, total: int | None, time_limit: float | None):
    if not progress or not sys.stderr.isatty():
        return None
    from tqdm import tqdm

    return tqdm(total=total, unit="batch", desc="estimate", file=sys.stderr, leave=False)


def _scaled(result, factor: int):
    """A batch result counting ``factor`` times as many routes (a symmetry reduction)."""
    if factor == 1:
        return result
    exact = None if result.exact_count is None else result.exact_count * factor
    return replace(result, log_estimate=result.log_estimate + math.log(factor), exact_count=exact)


def _tick(bar, found: dict, confidence: float, factor: int) -> None:
    logs = [r.log_estimate + math.log(factor) for r in found.values() if r is not None]
    bar.update(1)
    if len(logs) >= 2:
        s = summarise_batches(logs, confidence)
        if s.log10_estimate is not None:
            bar.set_postfix_str(f"≈1e{s.log10_estimate:.3f} ±{100 * s.relative_half_width:.2g}%")  # type: ignore[operator]


def estimate_route_count(
    q,
    metric: str = "quotient",
    *,
    start=None,
    end=None,
    closed: bool = False,
    method: str = "auto",
    samples: int | None = None,
    seed: int | None = 0,
    confidence: float = 0.95,
    **options,
):
    """Estimate the number of optimal (all-smallest-step) routes through orientations.

    Parameters
    ----------
    q : OrientationSet or array_like, shape (n, 4)
        Unit quaternions ``(w, x, y, z)``, labels ``1..n``.
    metric : {"quotient", "paper"}
    start, end : int, optional
        1-based labels of the first / last orientation.
    closed : bool
        Closed tours, counted from ``start`` (label 1 by default) once per direction.
    method : {"auto", "smc", "frontier"}
        As in :func:`estimate_path_count`.
    samples, seed, confidence
        As in :func:`estimate_path_count`.
    **options
        Further keywords of :func:`estimate_path_count` (``time_limit``, ``workers``,
        ``scheduler``, ``population``, ...).

    Returns
    -------
    EstimateResult

    Examples
    --------
    >>> from routesearch import orientation_set
    >>> r = estimate_route_count(orientation_set("24-cell"), "paper", start=1, samples=4000)
    >>> abs(r.estimate / 4848 - 1) < 0.05  # the exact count (enumerate --count-only)
    True
    """
    from routesearch.core.angles import symbolic_angle
    from routesearch.search.problem import RouteProblem

    if isinstance(q, RouteProblem):  # a problem carries its own metric, ends and symmetry
        p = q
        metric, start, end, closed = p.metric, p.label(p.start), p.label(p.end), p.closed
    else:
        p = RouteProblem(q, metric=metric, start=start, end=end, closed=closed)
    i0, i1, values = p.start, p.end, p.level_values
    adj = p.levels == 0
    r = estimate_path_count(
        adj, start=i0, end=i1, closed=closed, samples=samples, seed=seed, method=method,
        confidence=confidence, name=p.name, metric=metric, **options,
    )  # fmt: skip
    r.start, r.end = start if start is None else i0 + 1, end if end is None else i1 + 1  # type: ignore[operator]
    r.smallest_step = float(values[0]) if len(values) else 0.0
    r.smallest_step_symbol = symbolic_angle(r.smallest_step)
    r.neighbours_per_orientation = sorted(set(adj.sum(axis=1).tolist()))
    return r
