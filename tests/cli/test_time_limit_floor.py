"""``--time-limit`` counts from the process's start."""

from __future__ import annotations

import argparse
import sys
import time
from types import SimpleNamespace

from routesearch.cli import guard


def test_the_clock_starts_when_the_process_started_counted_once(monkeypatch):
    # the process's age is read after the parser is built (its subcommands imported): the
    # start is that moment less the age, not the moment main() was entered less the age
    monkeypatch.setattr(guard, "process_age", lambda: 5.0)
    monkeypatch.setattr(sys, "argv", ["routesearch"])
    seen = []

    def slow_parser():
        time.sleep(0.3)  # as importing the subcommands takes time
        args = argparse.Namespace(func=lambda a: seen.append(a.started))
        return SimpleNamespace(parse_args=lambda argv: args)

    called = time.perf_counter()
    assert guard.run_guarded(None, called, slow_parser) == 0
    assert seen and seen[0] >= called + 0.3 - 5.0
