"""What every method shares: its request, the batches it prepares, their sizes and seeds.

A method (:mod:`.methods` lists them) gets a :class:`Request` (the counting target, the
options, the clock and the run's entropy) and returns :class:`Prepared` batches: a picklable
runner with ``run(index, deadline)`` and ``warm()``, or the exact count when its set-up found
one. It raises :class:`DoesNotFit` when it cannot be used on this target in the time given
(``method="auto"`` then falls back, saying why).

Batch ``b`` draws its randomness from ``SeedSequence(entropy, spawn_key=(b,))``
(:func:`batch_rng`), so its result depends on the seed and its index only; pilots and races draw
from keys above every batch index (:data:`PILOT_KEY`, :data:`RACE_KEY`).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from routesearch.search.estimate.options import EstimateOptions
from routesearch.search.estimate.result import BatchResult
from routesearch.search.estimate.target import HamiltonTarget

__all__ = [
    "MAX_BATCHES",
    "PILOT_KEY",
    "RACE_KEY",
    "BatchRunner",
    "Clock",
    "DoesNotFit",
    "Method",
    "Prepared",
    "Request",
    "batch_rng",
    "batch_sizes",
]

#: Batches run at most under a time limit alone.
MAX_BATCHES = 10**7
#: Spawn keys of the pilots and of the frontier method's symmetry race (batches use keys
#: below :data:`MAX_BATCHES`).
PILOT_KEY = 10**7
RACE_KEY = PILOT_KEY + 1


def batch_rng(entropy: int, index: int) -> np.random.Generator:
    """The generator of batch ``index`` of a run with this ``entropy``."""
    return np.random.default_rng(np.random.SeedSequence(entropy, spawn_key=(index,)))


def batch_sizes(options: EstimateOptions, largest: int) -> tuple[int, int]:
    """``(population, batches)``: at least 20 batches when the sample budget allows it, at most
    ``largest`` per batch unless a population is given; :data:`MAX_BATCHES` without a budget.

    Examples
    --------
    >>> batch_sizes(EstimateOptions(samples=400), 1000), batch_sizes(EstimateOptions(), 1000)
    ((20, 20), (1000, 20))
    """
    samples, population = options.budget, options.population
    if samples is None:
        return population or largest, MAX_BATCHES
    p = population or min(largest, max(1, samples // 20))
    return p, max(2, math.ceil(samples / p))


@dataclass(frozen=True)
class Clock:
    """When the estimate started and how long it may take (``limit``: seconds, or None)."""

    limit: float | None
    started: float = field(default_factory=time.perf_counter)
    wall: float = field(default_factory=time.time)

    def deadline(self, share: float = 1.0) -> float | None:
        """``time.time()`` by which a set-up step given ``share`` of the limit must be done."""
        return None if self.limit is None else time.time() + share * self.limit

    @property
    def ends_at(self) -> float | None:
        """``time.time()`` when the whole estimate must end."""
        return None if self.limit is None else self.wall + self.limit

    def left(self) -> float | None:
        """Seconds left of the limit."""
        return None if self.limit is None else self.limit - self.elapsed()

    def elapsed(self) -> float:
        """Seconds since the estimate started."""
        return time.perf_counter() - self.started


@dataclass(frozen=True)
class Request:
    """What a method's set-up gets.

    ``fallback``: ``method="auto"`` may still fall back to another method, so a set-up under
    a time limit keeps part of it back.
    """

    target: HamiltonTarget
    options: EstimateOptions
    clock: Clock
    entropy: int
    fallback: bool = False

    def seed(self, key: int) -> np.random.SeedSequence:
        """The seed of a pilot or race (``key`` from :data:`PILOT_KEY`, :data:`RACE_KEY`)."""
        return np.random.SeedSequence(self.entropy, spawn_key=(key,))


class BatchRunner(Protocol):
    """Runs any batch of a prepared estimate (picklable, small: it goes to the workers)."""

    def run(self, index: int, deadline: float | None) -> BatchResult | None:
        """Batch ``index``; None if the wall clock passed ``deadline`` first."""

    def warm(self) -> None:
        """Compile (or load) the kernels in this process, before workers are forked."""


@dataclass(frozen=True)
class Prepared:
    """The batches of one estimate, decided before they run.

    Attributes
    ----------
    method : str
        The method's name.
    runner : BatchRunner or None
        None when ``exact`` holds the answer and no batch is run.
    population, count : int
        Particles (frontier: states per step) per batch, and batches to run at most.
    target : HamiltonTarget
        What the batches count (the routes from vertex 0 when symmetry fixed the start).
    exact : BatchResult, optional
        The set-up's run that is the exact count.
    factor : int
        Routes of the request per route the batches count.
    symmetry, note : str
        How symmetry was used (or why not); why ``"auto"`` chose as it did.
    """

    method: str
    runner: BatchRunner | None
    population: int
    count: int
    target: HamiltonTarget
    exact: BatchResult | None = None
    factor: int = 1
    symmetry: str = ""
    note: str = ""


class DoesNotFit(Exception):  # noqa: N818 - a verdict of a set-up, not an error of the caller
    """A method cannot be used here: ``message`` for a caller who asked for it (naming
    ``param``), ``note`` for ``method="auto"``'s fallback."""

    def __init__(self, message: str, note: str, param: str = "method"):
        super().__init__(message)
        self.message, self.note, self.param = message, note, param


@dataclass(frozen=True)
class Method:
    """An estimation method: its name, what it is in words, and its set-up.

    ``largest``: the most particles (frontier: states) per batch chosen automatically;
    ``prepare(request)`` returns :class:`Prepared` or raises :class:`DoesNotFit`.
    """

    name: str
    description: str
    largest: int
    prepare: Callable[[Request], Prepared]
