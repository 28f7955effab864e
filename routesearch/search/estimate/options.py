"""The knobs of an estimate in one frozen dataclass, each validated once, where it is built.

Every check here raises :class:`~routesearch.errors.InvalidInputError` naming the parameter
(``param="population"``), so the command line names its flag. The limits sit beside the check
that enforces them.
"""

from __future__ import annotations

import math
import numbers
import os
from dataclasses import dataclass

from routesearch.errors import InvalidInputError

__all__ = [
    "DEFAULT_SAMPLES",
    "MAX_GIVEN_POPULATION",
    "MAX_SAMPLES",
    "MAX_WORKERS",
    "METHODS",
    "EstimateOptions",
    "available_cores",
]

#: Estimators accepted by ``method=``: ``"auto"`` chooses between the other two.
METHODS = ("auto", "smc", "frontier")
#: Particles (or frontier states) in all batches together when neither ``samples`` nor
#: ``time_limit`` is given.
DEFAULT_SAMPLES = 20_000
#: Largest sample request.
MAX_SAMPLES = 10**10
#: Most particles per batch that may be asked for (each holds its route: ~1e6 fit in memory
#: on the 120-cell; 1e12 ran out of memory).
MAX_GIVEN_POPULATION = 1_000_000
#: Most worker processes.
MAX_WORKERS = 256


def available_cores() -> int:
    """Cores this process may use (its CPU affinity where the system tells it).

    Examples
    --------
    >>> available_cores() >= 1
    True
    """
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - not on Linux
        return os.cpu_count() or 1


def _shown(value) -> str:
    """``value`` as a message shows it: numpy scalars as Python numbers, cut to 30 characters."""
    text = repr(value.item() if hasattr(value, "item") and hasattr(value, "dtype") else value)
    return text if len(text) <= 30 else text[:27] + "..."


def _integer(value, param: str, *, least: int = 1, most: int | None = None, why: str = "") -> int:
    """``value`` as an int in ``least..most``, else refused naming ``param`` (``why``: the
    reason for ``least``, in parentheses)."""
    whole = isinstance(value, numbers.Integral) and not isinstance(value, bool)
    if not whole or value < min(least, 1):
        what = "a positive integer" if least >= 1 else "a non-negative integer"
        raise InvalidInputError(f"must be {what}, got {_shown(value)}", param=param)
    if value < least:
        reason = f" ({why})" if why else ""
        raise InvalidInputError(f"must be at least {least}{reason}, got {int(value)}", param=param)
    if most is not None and value > most:
        raise InvalidInputError(f"must be at most {most:,}, got {int(value):,}", param=param)
    return int(value)


def _number(value, param: str) -> float:
    """``value`` as a float (bool and non-numbers refused)."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise InvalidInputError(f"must be a number, got {_shown(value)}", param=param)
    return float(value)


def _seconds(value, param: str) -> float:
    v = _number(value, param)
    if not (math.isfinite(v) and v > 0):
        raise InvalidInputError(
            f"must be a positive finite number of seconds, got {v:g}", param=param
        )
    return v


def _exponent(value, param: str) -> float:
    v = _number(value, param)
    if not (math.isfinite(v) and v >= 0):
        raise InvalidInputError(f"must be a finite number >= 0, got {v:g}", param=param)
    return v


def _unit(value, param: str) -> float:
    v = _number(value, param)
    if not 0 <= v <= 1:
        raise InvalidInputError(f"must be in [0, 1], got {v:g}", param=param)
    return v


def _level(value, param: str) -> float:
    v = _number(value, param)
    if not 0 < v < 1:
        raise InvalidInputError(f"must be in (0, 1), e.g. 0.95; got {v:g}", param=param)
    return v


def _flag(value, param: str) -> bool:
    if not isinstance(value, (bool, int)) or value not in (0, 1):
        raise InvalidInputError(f"must be True or False, got {_shown(value)}", param=param)
    return bool(value)


def _address(value, param: str) -> str:
    if not isinstance(value, str) or not value.strip():
        raise InvalidInputError(
            f"must be a scheduler address (tcp://host:port) or 'local', got {_shown(value)}",
            param=param,
        )
    return value


#: The check of every field (fields that may be None are checked only when given).
_CHECKS = {
    "samples": lambda v, p: _integer(
        v, p, least=2, most=MAX_SAMPLES, why="two batches give the interval"
    ),
    "time_limit": _seconds,
    "population": lambda v, p: _integer(v, p, most=MAX_GIVEN_POPULATION),
    "seed": lambda v, p: _integer(v, p, least=0),
    "confidence": _level,
    "workers": lambda v, p: _integer(v, p, most=MAX_WORKERS),
    "scheduler": _address,
    "dask": _flag,
    "progress": _flag,
    "use_symmetry": _flag,
    "beta": _exponent,
    "threshold": _unit,
    "alpha": _unit,
    "lookahead": _flag,
}


@dataclass(frozen=True)
class EstimateOptions:
    """How to estimate: method, budget, randomness, parallelism (validated when built).

    Attributes
    ----------
    method : {"auto", "smc", "frontier"}
        ``"auto"`` (default) takes the frontier method on graphs of smallest steps with few
        neighbours per vertex and smc on denser ones (:mod:`.methods`).
    samples : int, optional
        Particles (frontier: states per step) over all batches; default 20,000 unless
        ``time_limit`` is given. At least 2 (two batches give the interval).
    time_limit : float, optional
        Wall-clock seconds; sampling stops then (with ``samples`` too: whichever comes first).
    population : int, optional
        Particles per batch (frontier: states kept per step); chosen from the budget if not
        given.
    seed : int or None
        Root of every random stream (a non-negative integer); None draws fresh entropy, which
        the result reports so that the run can be repeated.
    confidence : float
        Level of the Student t interval, in (0, 1).
    workers : int, optional
        Processes (or Dask workers of a local cluster); default: the cores this process may
        use, once a first batch shows the run is long enough to pay for them. The estimate is
        the same for any number.
    scheduler : str, optional
        Address of a running Dask scheduler, or ``"local"`` for a local cluster (implies
        ``dask``).
    dask : bool
        Run the batches on ``dask.distributed``.
    progress : bool
        A progress bar on stderr (only when stderr is a terminal).
    use_symmetry : bool
        Frontier method with free ends on a graph shown vertex-transitive: race fixing both
        ends against free ends and keep the steadier (:mod:`.frontier.setup`).
    beta, threshold, alpha, lookahead
        smc's degree exponent (>= 0), resampling threshold and selection exponent (in
        [0, 1]) and two-step lookahead (:func:`.smc.population.run_population`).

    Examples
    --------
    >>> EstimateOptions(samples=4000, seed=1).population is None
    True
    >>> try:
    ...     EstimateOptions(samples=100, population=1000)
    ... except InvalidInputError as err:
    ...     print(err.param, "|", err.message[:37])
    samples | must be at least twice the population
    """

    method: str = "auto"
    samples: int | None = None
    time_limit: float | None = None
    population: int | None = None
    seed: int | None = 0
    confidence: float = 0.95
    workers: int | None = None
    scheduler: str | None = None
    dask: bool = False
    progress: bool = False
    use_symmetry: bool = True
    beta: float = 1.0
    threshold: float = 0.5
    alpha: float = 0.0
    lookahead: bool = False

    def __post_init__(self) -> None:
        if self.method not in METHODS:
            raise InvalidInputError(
                f"unknown method {_shown(self.method)}; accepted: {', '.join(METHODS)}",
                param="method",
            )
        for name, check in _CHECKS.items():
            value = getattr(self, name)
            if value is not None:
                object.__setattr__(self, name, check(value, name))
        pair = (self.samples, self.population)
        if None not in pair and pair[0] < 2 * pair[1]:  # type: ignore[operator]
            raise InvalidInputError(
                "must be at least twice the population (two batches give the interval): "
                f"got samples {self.samples:,}, population {self.population:,}",
                param="samples",
            )

    @property
    def use_dask(self) -> bool:
        """Batches go to Dask (``dask``, or a ``scheduler`` given)."""
        return self.dask or self.scheduler is not None

    @property
    def budget(self) -> int | None:
        """The sample budget: ``samples``, or :data:`DEFAULT_SAMPLES` without a time limit."""
        if self.samples is None and self.time_limit is None:
            return DEFAULT_SAMPLES
        return self.samples
