"""Estimate the number of optimal routes where exact counting cannot reach (the public entry).

:func:`estimate_route_count` takes a :class:`~routesearch.search.problem.RouteProblem` like
every search; :func:`estimate_path_count` takes a graph itself (a boolean adjacency matrix).
Both count directed Hamiltonian paths (or cycles) of the graph of smallest steps, with the
conventions of the exact counter, in four short stages: the method is chosen and set up
(:mod:`.methods`), its batches run (:mod:`.parallel`), and the result is assembled from them
(:mod:`.stats`).
"""

from __future__ import annotations

import math
import sys
from contextlib import contextmanager
from dataclasses import asdict, dataclass, field, fields, replace

import numpy as np

from routesearch.core.angles import symbolic_angle
from routesearch.errors import InvalidInputError, mention
from routesearch.search.estimate.batches import Clock, Prepared, Request, batch_sizes
from routesearch.search.estimate.methods import REGISTRY, choose, prepare
from routesearch.search.estimate.options import EstimateOptions
from routesearch.search.estimate.parallel import Batches
from routesearch.search.estimate.result import BatchResult, Counted, EstimateResult
from routesearch.search.estimate.stats import BatchSummary, summarise_batches
from routesearch.search.estimate.steps import smallest_steps
from routesearch.search.estimate.target import HamiltonTarget, graph_target, hamilton_target
from routesearch.search.estimate.zero import no_route_proof
from routesearch.search.problem import ProblemInput, RouteProblem, as_problem

__all__ = ["estimate_path_count", "estimate_route_count"]

#: The parameters of the old call form ``estimate_route_count(orientations, metric, ...)``.
ROUTE_KEYS = ("metric", "start", "end", "closed")
_OPTION_KEYS = tuple(f.name for f in fields(EstimateOptions))


@dataclass(frozen=True)
class Subject:
    """What was counted, as the result shows it: the request and its smallest step."""

    counted: Counted
    smallest_step: float = 0.0
    smallest_step_symbol: str | None = None
    neighbours_per_orientation: list[int] = field(default_factory=list)


def _options(options: EstimateOptions | None, legacy: dict) -> EstimateOptions:
    """``options`` with the keyword options of the old call forms applied (validated again)."""
    unknown = sorted(set(legacy) - set(_OPTION_KEYS))
    if unknown:
        raise TypeError(
            f"unexpected keyword {unknown[0]!r}; the options are {', '.join(_OPTION_KEYS)}"
        )
    base = EstimateOptions() if options is None else options
    return replace(base, **legacy) if legacy else base


def estimate_route_count(
    problem: RouteProblem | ProblemInput,
    options: EstimateOptions | str | None = None,
    **legacy,
) -> EstimateResult:
    """Estimate the number of optimal (all-smallest-step) routes of ``problem``.

    Parameters
    ----------
    problem : RouteProblem
        The orientations, metric and ends. The old form, an orientation input followed by
        the metric (and ``start``, ``end``, ``closed`` as keywords), is accepted too.
    options : EstimateOptions, optional
        Method, budget, seed, workers, ... (:class:`~.options.EstimateOptions`). In the old
        form this place holds the metric (a string).
    **legacy
        Any field of :class:`~.options.EstimateOptions` as a keyword (``samples=4000``), on
        top of ``options``.

    Returns
    -------
    EstimateResult

    Examples
    --------
    >>> from routesearch import RouteProblem
    >>> r = estimate_route_count(RouteProblem("24-cell", metric="paper", start=1),
    ...                          EstimateOptions(samples=4000))
    >>> abs(r.estimate / 4848 - 1) < 0.05  # the exact count (enumerate --count-only)
    True
    """
    if isinstance(options, str):  # the old form: estimate_route_count(orientations, metric)
        legacy, options = {"metric": options, **legacy}, None
    route = {k: legacy.pop(k) for k in ROUTE_KEYS if k in legacy}
    p = as_problem(problem, **route)
    opts = _options(options, legacy)
    clock = Clock(opts.time_limit)  # the limit counts the graph's construction too
    steps = smallest_steps(p)
    target = graph_target(p.n, steps.rows, steps.cols, start=p.start, end=p.end, closed=p.closed)
    counted = Counted(p.name, p.metric, p.n, p.label(p.start), p.label(p.end), p.closed)
    degrees = sorted(set(steps.degrees.tolist()))
    subject = Subject(counted, steps.value, symbolic_angle(steps.value), degrees)
    return _estimate(target, opts, subject, clock)


def estimate_path_count(
    adjacency,
    options: EstimateOptions | None = None,
    *,
    start: int | None = None,
    end: int | None = None,
    closed: bool = False,
    name: str = "graph",
    **legacy,
) -> EstimateResult:
    """Estimate the number of directed Hamiltonian paths (or cycles) of a graph.

    Parameters
    ----------
    adjacency : array_like of bool, shape (n, n)
        Symmetric, False on the diagonal.
    options : EstimateOptions, optional
        As for :func:`estimate_route_count`; ``**legacy`` too.
    start, end : int, optional
        0-based first / last vertex.
    closed : bool
        Directed Hamiltonian cycles listed from ``start`` (vertex 0 by default).
    name : str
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
    >>> r = estimate_path_count(k5, EstimateOptions(method="smc", samples=200, seed=1))
    >>> round(r.estimate), r.batches  # every weight exact here too
    (120, 20)
    """
    opts = _options(options, legacy)
    clock = Clock(opts.time_limit)
    target = hamilton_target(adjacency, start=start, end=end, closed=closed)
    n = int(len(np.asarray(adjacency)))
    subject = Subject(Counted(name, "", n, start, end, bool(closed)))
    return _estimate(target, opts, subject, clock)


def _interrupt_behind(exc: BaseException) -> BaseException | None:
    """The interrupt (KeyboardInterrupt, a termination: a BaseException that is no Exception)
    chained behind ``exc``, if any."""
    seen = exc
    for _ in range(8):
        nxt = seen.__cause__ or seen.__context__
        if nxt is None:
            return None
        if not isinstance(nxt, Exception):
            return nxt
        seen = nxt
    return None


@contextmanager
def _interrupts_surface():
    """Let a signal that interrupts a compiled kernel come out as itself.

    A signal handler that raises (Ctrl-C, or SIGTERM where the command line makes it raise)
    while numba's dispatcher is calling or returning from a kernel makes CPython report
    ``SystemError: CPUDispatcher(...) returned a result with an exception set``, with the
    handler's exception chained behind it; it is that exception which stopped the run.
    """
    try:
        yield
    except SystemError as exc:
        cause = _interrupt_behind(exc)
        if cause is None:
            raise
        raise cause from None


def _estimate(
    target: HamiltonTarget, options: EstimateOptions, subject: Subject, clock: Clock
) -> EstimateResult:
    """The estimate of ``target``'s count: prove it 0, or choose and set up the method, run
    its batches, assemble the result."""
    with _interrupts_surface():
        return _estimate_now(target, options, subject, clock)


def _estimate_now(
    target: HamiltonTarget, options: EstimateOptions, subject: Subject, clock: Clock
) -> EstimateResult:
    entropy = int(np.random.SeedSequence(options.seed).entropy)  # type: ignore[arg-type]
    proof = no_route_proof(target)  # linear in the graph: before any pilot or batch
    if proof is not None:
        method = choose(target, options.method)
        prepared = Prepared(method, None, _population(target, options), 0, target)
    else:
        prepared = prepare(Request(target, options, clock, entropy))
    batches, used = _run(prepared, options, clock)
    return _assemble(subject, options, prepared, (batches, used, proof or ""), clock, entropy)


def _population(target: HamiltonTarget, options: EstimateOptions) -> int:
    return batch_sizes(options, REGISTRY[choose(target, options.method)].largest)[0]


def _run(
    prepared: Prepared, options: EstimateOptions, clock: Clock
) -> tuple[list[BatchResult], int]:
    """The batches in index order up to the first one missing (scaled by the symmetry
    factor), and the processes that ran them."""
    if prepared.runner is None:
        return ([] if prepared.exact is None else [_scaled(prepared.exact, prepared.factor)]), 1
    batches = Batches(
        prepared.runner, prepared.count, workers=options.workers, scheduler=options.scheduler,
        use_dask=options.use_dask,
    )  # fmt: skip
    found: dict[int, BatchResult | None] = {}
    bar = _bar(options.progress, prepared.count if options.budget is not None else None)
    try:
        for b, res in batches.stream(clock.left()):
            found[b] = res
            if bar is not None:
                _tick(bar, found, options.confidence, prepared.factor)
    finally:
        if bar is not None:
            bar.close()
    done = 0
    while found.get(done) is not None:
        done += 1
    if done < 2:
        raise _too_few(done, prepared, options)
    return [_scaled(found[b], prepared.factor) for b in range(done)], batches.used  # type: ignore[arg-type]


def _too_few(done: int, prepared: Prepared, options: EstimateOptions) -> InvalidInputError:
    unit = "states" if prepared.method == "frontier" else "particles"
    limit = "the time limit" if options.time_limit is None else f"{options.time_limit:.3g} s"
    note = f"; {prepared.note}" if prepared.note else ""
    return InvalidInputError(
        f"only {done} batch(es) of {prepared.population:,} {unit} finished within {limit} "
        f"(method {prepared.method}{note}); an interval needs 2: give more time or a smaller "
        f"{mention('population', None)}",
        param="time_limit",
    )


def _scaled(result: BatchResult, factor: int) -> BatchResult:
    """A batch result counting ``factor`` times as many routes (a symmetry reduction)."""
    if factor == 1:
        return result
    exact = None if result.exact_count is None else result.exact_count * factor
    return replace(result, log_estimate=result.log_estimate + math.log(factor), exact_count=exact)


def _figures(batches: list[BatchResult], confidence: float) -> dict:
    """The batches' mean and interval (the exact count when every batch is it: nothing was
    thinned), and what they say about existence."""
    s = summarise_batches([b.log_estimate for b in batches], confidence)
    exact = bool(batches) and all(b.exact_count is not None for b in batches)
    if exact:
        total = float(batches[0].exact_count)  # type: ignore[arg-type]
        log10 = math.log10(total) if total else None
        s = BatchSummary(total, 0.0, total, total, log10, 0.0 if total else None, len(batches))
    positive = sum(b.log_estimate > -math.inf for b in batches)
    kept = ("estimate", "ci_low", "ci_high", "std_error", "relative_half_width", "log10_estimate")
    return {
        **{k: getattr(s, k) for k in kept},
        "ess": float(s.ess),
        "exact": exact,
        "batches_positive": int(positive),
        "exists": bool(positive > 0),
        "mean_min_ess_fraction": (
            float(np.mean([b.min_ess_fraction for b in batches])) if batches else 0.0
        ),
        "batch_log10": [
            None if b.log_estimate == -math.inf else b.log_estimate / math.log(10) for b in batches
        ],
    }


def _how(options: EstimateOptions, prepared: Prepared, used: int) -> dict:
    """How the estimate was made: options, method and where the batches ran."""
    sampled = prepared.runner is not None
    dask = options.use_dask and sampled
    kept = ("confidence", "seed", "time_limit", "beta", "threshold", "alpha")
    return {
        **{k: getattr(options, k) for k in kept},
        "workers": used,
        "scheduler": (options.scheduler or "local") if dask else None,
        "estimator": prepared.method,
        "method": REGISTRY[prepared.method].description,
        "note": prepared.note,
        "symmetry": prepared.symmetry,
        "symmetry_factor": prepared.factor,
    }


def _assemble(
    subject: Subject,
    options: EstimateOptions,
    prepared: Prepared,
    ran: tuple[list[BatchResult], int, str],
    clock: Clock,
    entropy: int,
) -> EstimateResult:
    """The result; ``ran``: the batches, the processes that ran them, and a proof that no route
    exists ("" for none)."""
    batches, used, proof = ran
    proved_zero = bool(proof)
    figures = _figures(batches, options.confidence)
    done, pop, seconds = len(batches), prepared.population, clock.elapsed()
    budgeted = options.budget is not None and done >= prepared.count
    return EstimateResult(
        **asdict(subject.counted),
        **{**figures, "exact": figures["exact"] or proved_zero},
        **_how(options, prepared, used),
        batches=done,
        population=pop,
        samples=done * pop,
        proved_zero=proved_zero,
        proof=proof,
        entropy=entropy,
        seconds=seconds,
        samples_per_second=done * pop / seconds,
        time_limited=prepared.runner is not None and not budgeted,
        smallest_step=subject.smallest_step,
        smallest_step_symbol=subject.smallest_step_symbol,
        neighbours_per_orientation=subject.neighbours_per_orientation,
    )


def _bar(progress: bool, total: int | None):
    if not progress or not sys.stderr.isatty():
        return None
    from tqdm import tqdm

    # no monitor thread: a process with threads cannot fork its workers (:mod:`.parallel`)
    tqdm.monitor_interval = 0
    return tqdm(total=total, unit="batch", desc="estimate", file=sys.stderr, leave=False)


def _tick(bar, found: dict, confidence: float, factor: int) -> None:
    logs = [r.log_estimate + math.log(factor) for r in found.values() if r is not None]
    bar.update(1)
    if len(logs) >= 2:
        s = summarise_batches(logs, confidence)
        if s.log10_estimate is not None:
            bar.set_postfix_str(f"≈1e{s.log10_estimate:.3f} ±{100 * s.relative_half_width:.2g}%")  # type: ignore[operator]
