"""Batches of populations on this process, on worker processes, or on a Dask cluster.

Batch ``b`` draws its randomness from ``numpy.random.SeedSequence(entropy, spawn_key=(b,))``
(the ``b``-th child of ``SeedSequence(entropy).spawn``), so its result depends on the seed and
its index only. The estimate is the mean over batches ``0 .. B-1`` taken in index order, hence
identical for any number of workers and on any scheduler for a given seed and sample count.

Under a time limit the batches are submitted in index order and the estimate uses the longest
run ``0 .. B-1`` of batches finished in time (a batch running at the deadline stops at its next
stage and is discarded); ``B`` then depends on the machine's speed, the batches themselves do not.
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable, Iterator
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from dataclasses import dataclass

import numpy as np

from routesearch.errors import InvalidInputError
from routesearch.search.estimate.frontier.kernel import run_frontier
from routesearch.search.estimate.frontier.plan import FrontierPlan
from routesearch.search.estimate.frontier.setup import run_frontier_batch
from routesearch.search.estimate.smc.population import PopulationResult, run_population
from routesearch.search.estimate.target import HamiltonTarget

__all__ = ["CONNECT_TIMEOUT", "BatchPlan", "default_workers", "iter_batches", "run_batch"]

#: Seconds to wait for a remote Dask scheduler.
CONNECT_TIMEOUT = 10


@dataclass(frozen=True)
class BatchPlan:
    """Everything a worker needs to run any batch (picklable, small)."""

    target: HamiltonTarget
    population: int
    entropy: int
    beta: float
    threshold: float
    alpha: float
    lookahead: bool
    #: Set for the frontier method: its plan and fitted guide (``population`` is its budget).
    frontier: FrontierPlan | None = None
    guide: list | None = None
    #: Frontier method on routes from vertex 0: each batch draws the last vertex from these
    #: (:func:`.transitivity.draw_end`).
    end_candidates: np.ndarray | None = None


def run_batch(plan: BatchPlan, index: int, deadline: float | None) -> PopulationResult | None:
    """Run batch ``index`` of ``plan``; None if the wall clock passed ``deadline`` first."""
    rng = np.random.default_rng(np.random.SeedSequence(plan.entropy, spawn_key=(index,)))
    if plan.frontier is not None:
        return run_frontier_batch(
            plan.target, plan.frontier, plan.population, rng, guide=plan.guide,
            end_candidates=plan.end_candidates, deadline=deadline,
        )  # fmt: skip
    return run_population(
        plan.target,
        plan.population,
        rng,
        beta=plan.beta,
        threshold=plan.threshold,
        alpha=plan.alpha,
        lookahead=plan.lookahead,
        deadline=deadline,
    )


def _sequential(plan, count, deadline) -> Iterator[tuple[int, PopulationResult | None]]:
    for b in range(count):
        if deadline is not None and time.time() >= deadline:
            return
        yield b, run_batch(plan, b, deadline)


def _context():
    """``fork`` when this process has one thread (workers start at once with the compiled
    kernels), else ``forkserver`` / ``spawn`` (forking a threaded process is unsafe)."""
    import multiprocessing
    import threading

    methods = multiprocessing.get_all_start_methods()
    if "fork" in methods and threading.active_count() == 1:
        return multiprocessing.get_context("fork")
    return multiprocessing.get_context("forkserver" if "forkserver" in methods else "spawn")


def _warm(plan: BatchPlan) -> None:
    """Compile (or load) the kernels here once, before workers are forked."""
    rng = np.random.default_rng(0)
    if plan.frontier is not None:
        run_frontier(plan.target, plan.frontier, 2, rng, guide=plan.guide)
        return
    run_population(plan.target, 2, rng, beta=plan.beta, lookahead=plan.lookahead)


def _pool(plan, count, deadline, workers) -> Iterator[tuple[int, PopulationResult | None]]:
    with ProcessPoolExecutor(max_workers=workers, mp_context=_context()) as ex:
        submit = lambda b: ex.submit(run_batch, plan, b, deadline)  # noqa: E731
        yield from _drive(submit, wait, count, deadline, workers)


def _dask(
    plan, count, deadline, workers, scheduler
) -> Iterator[tuple[int, PopulationResult | None]]:
    try:
        from distributed import Client, LocalCluster
        from distributed import wait as dask_wait
    except ImportError:
        raise InvalidInputError(
            "scheduler= needs dask.distributed: pip install 'routesearch[distributed]'"
        ) from None
    cluster = None
    if scheduler in (None, "local"):
        cluster = LocalCluster(
            n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None
        )
        client = Client(cluster)
    else:
        try:
            client = Client(scheduler, timeout=CONNECT_TIMEOUT)
        except (OSError, TimeoutError, ValueError) as exc:
            raise InvalidInputError(
                f"cannot reach a Dask scheduler at scheduler={scheduler!r} ({exc}); give a "
                "running scheduler's address (tcp://host:port) or 'local'"
            ) from None
    try:
        slots = max(workers, sum(client.nthreads().values()))
        remote = client.scatter(plan, broadcast=True)

        def submit(b):
            return client.submit(run_batch, remote, b, deadline, pure=False, key=f"rs-batch-{b}")

        yield from _drive(submit, dask_wait, count, deadline, slots)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def _drive(submit: Callable, waiter: Callable, count: int, deadline, slots: int):
    """Keep ``2 * slots`` batches in flight, in index order; yield them as they finish."""
    pending: dict = {}
    nxt = 0
    while nxt < count or pending:
        while nxt < count and len(pending) < 2 * slots:
            if deadline is not None and time.time() >= deadline:
                count = nxt  # submit nothing more
                break
            pending[submit(nxt)] = nxt
            nxt += 1
        if not pending:
            break
        done, _ = waiter(list(pending), return_when=FIRST_COMPLETED)
        for f in done:
            yield pending.pop(f), f.result()


def iter_batches(
    plan: BatchPlan,
    count: int,
    *,
    time_limit: float | None = None,
    workers: int = 1,
    scheduler: str | None = None,
    use_dask: bool = False,
) -> Iterator[tuple[int, PopulationResult | None]]:
    """Yield ``(index, result)`` for batches ``0 .. count-1`` as they finish (any order).

    Parameters
    ----------
    plan : BatchPlan
    count : int
        Batches to run at most (``math.inf``-like large numbers are fine with a time limit).
    time_limit : float, optional
        Seconds from now; batches still running then stop and give None.
    workers : int
        Processes (or Dask workers of a local cluster).
    scheduler : str, optional
        Address of a Dask scheduler, or "local" for a local cluster (with ``use_dask``).
    use_dask : bool
        Run on Dask instead of a process pool.
    """
    deadline = None if time_limit is None else time.time() + max(time_limit, 0.0)
    if use_dask:
        return _dask(plan, count, deadline, workers, scheduler)
    if workers <= 1:
        return _sequential(plan, count, deadline)
    _warm(plan)
    return _pool(plan, count, deadline, workers)


def default_workers() -> int:
    """Cores this process may use."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - not on Linux
        return os.cpu_count() or 1
