"""Batches on this process, on worker processes, or on a Dask cluster.

Every batch depends on the run's seed and its index only (:func:`.batches.batch_rng`). The
estimate is the mean over batches ``0 .. B-1`` taken in index order, hence identical for any
number of workers and on any scheduler for a given seed and sample count.

Under a time limit the batches are submitted in index order and the estimate uses the longest
run ``0 .. B-1`` of batches finished in time (a batch running at the deadline stops at its next
stage and is discarded); ``B`` then depends on the machine's speed, the batches themselves do not.

Without a number of workers, the cores this process may use run the batches (this process and
one worker process per further core) once the first batch, run here, shows that the rest (or
the time left) would take longer than :data:`POOL_AFTER` seconds, so that short estimates start
no processes.
"""

from __future__ import annotations

import logging
import os
import signal
import sys
import threading
import time
from collections.abc import Callable, Iterator
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from contextlib import contextmanager

from routesearch.errors import InvalidInputError, shown
from routesearch.search.estimate.batches import BatchRunner
from routesearch.search.estimate.options import available_cores
from routesearch.search.estimate.result import BatchResult

__all__ = ["CONNECT_TIMEOUT", "POOL_AFTER", "Batches", "run_batch"]

#: Seconds to wait for a remote Dask scheduler.
CONNECT_TIMEOUT = 10
#: Without a number of workers, processes start only when the batches left would take longer
#: than this on one core (process start-up costs a fraction of a second).
POOL_AFTER = 1.0

Stream = Iterator[tuple[int, BatchResult | None]]


def run_batch(runner: BatchRunner, index: int, deadline: float | None) -> BatchResult | None:
    """Batch ``index`` of ``runner`` (a module-level function: what the workers are sent)."""
    return runner.run(index, deadline)


def _context():
    """``fork`` when this process has one thread (workers start at once with the compiled
    kernels), else ``forkserver`` / ``spawn`` (forking a threaded process is unsafe)."""
    import multiprocessing
    import threading

    methods = multiprocessing.get_all_start_methods()
    if "fork" in methods and threading.active_count() == 1:
        return multiprocessing.get_context("fork")
    return multiprocessing.get_context("forkserver" if "forkserver" in methods else "spawn")


def _drive(submit: Callable, waiter: Callable, indices: range, deadline, slots: int) -> Stream:
    """Keep ``2 * slots`` batches in flight, in index order; yield them as they finish."""
    pending: dict = {}
    todo = iter(indices)
    exhausted = False
    while not exhausted or pending:
        while not exhausted and len(pending) < 2 * slots:
            if deadline is not None and time.time() >= deadline:
                exhausted = True  # submit nothing more
                break
            b = next(todo, None)
            if b is None:
                exhausted = True
                break
            pending[submit(b)] = b
        if not pending:
            break
        done, _ = waiter(list(pending), return_when=FIRST_COMPLETED)
        for f in done:
            yield pending.pop(f), f.result()


class Batches:
    """Where and how the batches of one estimate run.

    Parameters
    ----------
    runner : BatchRunner
        Runs any batch (:class:`~.batches.Prepared`'s).
    count : int
        Batches to run at most (large numbers are fine with a time limit).
    workers : int, optional
        Processes (or Dask workers of a local cluster); None: the available cores, when the
        run is long enough (module docstring).
    scheduler : str, optional
        Address of a Dask scheduler, or "local" for a local cluster (with ``use_dask``).
    use_dask : bool
        Run on Dask instead of a process pool.

    ``used`` is the number of processes that ran batches, once they ran.
    """

    def __init__(self, runner, count, *, workers=None, scheduler=None, use_dask=False):
        self.runner, self.count, self.workers = runner, count, workers
        self.scheduler, self.use_dask = scheduler, use_dask
        self.used = 1

    def stream(self, time_limit: float | None = None) -> Stream:
        """``(index, result)`` of the batches as they finish (any order); ``time_limit``:
        seconds from now, after which running batches stop and give None."""
        deadline = None if time_limit is None else time.time() + max(time_limit, 0.0)
        if self.use_dask:
            self.used = self.workers or available_cores()
            return self._dask(deadline)
        return self._local(deadline)

    def _sequential(self, indices: range, deadline) -> Stream:
        for b in indices:
            if deadline is not None and time.time() >= deadline:
                return
            yield b, self.runner.run(b, deadline)

    def _local(self, deadline) -> Stream:
        workers = self.workers or available_cores()
        if workers <= 1 or self.count <= 1:
            yield from self._sequential(range(self.count), deadline)
            return
        self.runner.warm()  # compiled once here, before the clock below and before any fork
        start = 0
        if self.workers is None:
            t0 = time.perf_counter()
            yield from self._sequential(range(1), deadline)
            start = 1
            if not self._worth_a_pool(time.perf_counter() - t0, deadline):
                yield from self._sequential(range(1, self.count), deadline)
                return
            self.used = workers
            yield from self._shared(range(1, self.count), deadline, workers)
            return
        self.used = workers
        yield from self._pool(range(start, self.count), deadline, workers)

    def _worth_a_pool(self, first: float, deadline: float | None) -> bool:
        """Whether the batches left (as long as the first, or the time left) pay for starting
        processes: :data:`POOL_AFTER` seconds of work, five times that where the processes must
        import everything anew (a process with threads cannot fork safely)."""
        work = first * (self.count - 1)
        if deadline is not None:
            work = min(work, deadline - time.time())
        fork = _context().get_start_method() == "fork"
        return work > POOL_AFTER * (1 if fork else 5)

    def _pool(self, indices: range, deadline, workers: int) -> Stream:
        with ProcessPoolExecutor(max_workers=workers, mp_context=_context()) as ex:
            submit = lambda b: ex.submit(run_batch, self.runner, b, deadline)  # noqa: E731
            yield from _drive(submit, wait, indices, deadline, workers)

    def _shared(self, indices: range, deadline, cores: int) -> Stream:
        """The batches on ``cores - 1`` processes and this one: whenever no result is in,
        this process runs the next batch itself, so that it neither idles while the workers
        start nor waits on them."""
        slots = cores - 1
        with ProcessPoolExecutor(max_workers=slots, mp_context=_context()) as ex:
            pending: dict = {}
            todo = iter(indices)
            nxt = next(todo, None)
            while nxt is not None or pending:
                if deadline is not None and time.time() >= deadline:
                    nxt = None  # submit nothing more, run nothing more here
                while nxt is not None and len(pending) < 2 * slots:
                    pending[ex.submit(run_batch, self.runner, nxt, deadline)] = nxt
                    nxt = next(todo, None)
                for f in [f for f in pending if f.done()]:
                    yield pending.pop(f), f.result()
                if nxt is not None:
                    here, nxt = nxt, next(todo, None)
                    yield here, self.runner.run(here, deadline)
                elif pending:
                    finished, _ = wait(list(pending), return_when=FIRST_COMPLETED)
                    for f in finished:
                        yield pending.pop(f), f.result()

    def _dask(self, deadline) -> Stream:
        held = _HeldSignals()  # a cluster interrupted while it starts is left half-built
        try:
            with held:
                client, cluster = _dask_client(self.scheduler, self.used)
        except Exception:
            held.deliver()  # Ctrl-C reached the starting workers too: it, not their failure
            raise
        try:
            held.deliver()
            from distributed import wait as dask_wait

            slots = max(self.used, sum(client.nthreads().values()))
            remote = client.scatter(self.runner, broadcast=True)

            def submit(b):
                return client.submit(
                    run_batch, remote, b, deadline, pure=False, key=f"rs-batch-{b}"
                )

            yield from _drive(submit, dask_wait, range(self.count), deadline, slots)
        finally:
            client.close()
            if cluster is not None:
                cluster.close()


class _HeldSignals:
    """SIGINT and SIGTERM held back while the block runs (main thread only), and delivered
    afterwards by :meth:`deliver` to the handlers there were before."""

    def __init__(self):
        self.got: list[int] = []
        self.previous: dict = {}

    def __enter__(self):
        if threading.current_thread() is threading.main_thread():
            for s in (signal.SIGINT, signal.SIGTERM):
                self.previous[s] = signal.signal(s, lambda signum, frame: self.got.append(signum))
        return self

    def __exit__(self, *exc) -> None:
        for s, handler in self.previous.items():
            signal.signal(s, handler)

    def deliver(self) -> None:
        """Raise the first signal held, now that its handler is back."""
        if self.got:
            signal.raise_signal(self.got[0])


@contextmanager
def _children_quiet():
    """Start processes with their standard error on the null device: a local cluster's workers
    share the terminal's process group, so Ctrl-C reached them too, and each printed its
    traceback and Dask its warnings besides the command's one line. This process keeps its own
    standard error (restored as soon as the cluster is up) and reports what happens; Dask
    reports a failing worker to it, and logs nothing below errors."""
    sys.stderr.flush()
    saved = os.dup(2)
    null = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(null, 2)
        yield
    finally:
        sys.stderr.flush()
        os.dup2(saved, 2)
        os.close(saved)
        os.close(null)


def _dask_client(scheduler: str | None, workers: int):
    """A client of ``scheduler`` (a local cluster of ``workers`` for None / "local")."""
    try:
        from distributed import Client, LocalCluster
    except ImportError:
        raise InvalidInputError(
            "needs dask.distributed: pip install 'routesearch[distributed]'", param="scheduler"
        ) from None
    if scheduler in (None, "local"):
        with _children_quiet():
            cluster = LocalCluster(
                n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None,
                silence_logs=logging.CRITICAL, preload=["routesearch.search.estimate.dask_worker"],
            )  # fmt: skip
        return Client(cluster), cluster
    try:
        return Client(scheduler, timeout=CONNECT_TIMEOUT), None
    except (OSError, TimeoutError, ValueError) as exc:
        raise InvalidInputError(
            f"cannot reach a Dask scheduler at {shown(scheduler)} ({exc}); give a running "
            "scheduler's address (tcp://host:port) or 'local'",
            param="scheduler",
        ) from None
