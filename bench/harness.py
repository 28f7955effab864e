"""Timing, machine facts and report writers shared by every benchmark case.

A benchmark *row* puts one piece of work done by routesearch next to the same work done by a
baseline a user would otherwise reach for. Both sides are timed in the same process, one after the
other, and the ratio is computed from those two medians only (never across runs or machines).

Rows are plain dicts so they go to JSON unchanged; :func:`row` builds them with every field
present, and :func:`skipped_side` records a side that could not run, with the reason.
"""

from __future__ import annotations

import json
import os
import platform
import statistics
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from importlib import metadata
from pathlib import Path
from typing import Any

from routesearch.io.outputs import atomic_output

__all__ = [
    "Budget",
    "Timing",
    "fmt_seconds",
    "machine_facts",
    "measure",
    "row",
    "side",
    "skipped_side",
    "write_json",
    "write_study",
    "write_text",
]

#: Library versions listed in the machine facts.
LIBRARIES = ("routesearch", "numpy", "scipy", "networkx", "ortools", "matplotlib", "pandas")


@dataclass
class Timing:
    """Wall-clock seconds of repeated runs of one callable."""

    times: list[float]
    result: Any = None
    stopped_early: bool = False

    @property
    def median(self) -> float:
        return float(statistics.median(self.times))

    @property
    def runs(self) -> int:
        return len(self.times)


def measure(
    fn: Callable[[], Any],
    *,
    runs: int = 5,
    warmup: int = 0,
    max_seconds: float | None = None,
) -> Timing:
    """Run ``fn`` ``runs`` times (after ``warmup`` untimed runs) and keep every wall time.

    ``max_seconds`` caps the total time spent: after any run that takes the total over it, no
    further run starts (at least one run always happens). The number of runs actually made is
    recorded, so a report never claims more repetitions than took place.
    """
    for _ in range(warmup):
        fn()
    times: list[float] = []
    result = None
    stopped = False
    for i in range(runs):
        t0 = time.perf_counter()
        result = fn()
        times.append(time.perf_counter() - t0)
        if max_seconds is not None and sum(times) > max_seconds and i + 1 < runs:
            stopped = True
            break
    return Timing(times, result, stopped)


@dataclass
class Budget:
    """Wall-clock budget of the whole benchmark, so `make bench` stays under its limit."""

    total_seconds: float
    start: float = field(default_factory=time.perf_counter)

    def elapsed(self) -> float:
        return time.perf_counter() - self.start

    def remaining(self) -> float:
        return self.total_seconds - self.elapsed()


def side(
    name: str,
    timing: Timing | None = None,
    *,
    median_s: float | None = None,
    runs: int | None = None,
    proved_optimal: bool | str | None = None,
    extrapolated: bool = False,
    note: str = "",
    short: str | None = None,
    **extra: Any,
) -> dict:
    """One side of a row: what ran (``name``: a command or a function call) and how long it took.

    ``proved_optimal`` is True/False where optimality is at stake, a short string where the notion
    needs qualifying, None where it does not apply (e.g. interpolation). ``short`` is the label
    used in the summary table (default: ``name``).
    """
    if timing is not None:
        median_s = timing.median
        runs = timing.runs
        extra.setdefault("times_s", [round(t, 6) for t in timing.times])
    return {
        "name": name,
        "short": short or name,
        "ran": median_s is not None,
        "median_s": median_s,
        "runs": runs,
        "proved_optimal": proved_optimal,
        "extrapolated": bool(extrapolated),
        "note": note,
        **extra,
    }


def skipped_side(name: str, reason: str, *, short: str | None = None) -> dict:
    """A side that could not run; ``reason`` says why (it is printed in the report)."""
    return side(name, note=f"could not run: {reason}", reason=reason, short=short)


def row(case: str, work: str, ours: dict, baseline: dict, *, note: str = "") -> dict:
    """A benchmark row; ``ratio`` = baseline median / routesearch median (> 1: ours faster)."""
    ratio = None
    if ours.get("median_s") and baseline.get("median_s"):
        ratio = baseline["median_s"] / ours["median_s"]
    return {
        "case": case,
        "work": work,
        "routesearch": ours,
        "baseline": baseline,
        "ratio": ratio,
        "note": note,
    }


def _cpu_model() -> str:
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as fh:
            for line in fh:
                if line.lower().startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def _version(dist: str) -> str | None:
    try:
        return metadata.version(dist)
    except metadata.PackageNotFoundError:
        return None


def machine_facts() -> dict:
    """CPU model, core counts, memory, OS, Python and library versions of this run."""
    try:
        affinity = len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        affinity = None
    mem_gb = None
    try:
        with open("/proc/meminfo", encoding="utf-8") as fh:
            for line in fh:
                if line.startswith("MemTotal:"):
                    mem_gb = round(int(line.split()[1]) / 2**20, 1)
                    break
    except OSError:
        pass
    try:
        load = [round(x, 2) for x in os.getloadavg()]
    except OSError:
        load = None
    return {
        "cpu_model": _cpu_model(),
        "logical_cores": os.cpu_count(),
        "usable_cores": affinity,
        "memory_gb": mem_gb,
        "load_average_at_start": load,
        "os": platform.platform(),
        "python": sys.version.split()[0],
        "python_implementation": platform.python_implementation(),
        "libraries": {lib: _version(lib) for lib in LIBRARIES},
        "env": {k: os.environ[k] for k in sorted(os.environ) if k.endswith("NUM_THREADS")},
    }


def fmt_seconds(s: float | None) -> str:
    """Seconds with a unit that keeps three significant figures readable."""
    if s is None:
        return "—"
    if s >= 100:
        return f"{s:.0f} s"
    if s >= 1:
        return f"{s:.2f} s"
    if s >= 1e-3:
        return f"{s * 1e3:.3g} ms"
    return f"{s * 1e6:.3g} µs"


def write_text(path: str | os.PathLike, text: str) -> Path:
    """Write a regenerated text artifact atomically (overwriting the previous run's file)."""
    with atomic_output(path, force=True) as fh:
        fh.write(text)
    return Path(path)


def write_json(path: str | os.PathLike, obj: Any) -> Path:
    """Write ``obj`` as indented JSON atomically (overwriting the previous run's file)."""
    return write_text(path, json.dumps(obj, indent=2, ensure_ascii=False) + "\n")


def write_study(path: str | os.PathLike | None, obj: Any) -> None:
    """A study's result as indented JSON: written atomically to ``path``, or printed."""
    text = json.dumps(obj, indent=2) + "\n"
    if path is None:
        print(text)
    else:
        write_text(path, text)
