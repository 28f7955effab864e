"""``--time-limit`` counts from the process's start: a limit that the start-up, the time kept
for printing and exiting and the quickest answer do not fit in is refused in one line (exit
2) that names the option and what is accepted, never answered late; an accepted one holds
for the whole process."""

from __future__ import annotations

import argparse
import re
import sys
import time
from types import SimpleNamespace

import pytest
from cli_harness import assert_contract, case, run_forked, run_process, snapshot

from routesearch.cli import guard
from routesearch.cli.output import EXIT_RESERVE

GRID = ["--grid", "random:200:1"]


def _accepted(line: str) -> float:
    """The least limit the refusal names."""
    m = re.search(r"accepted: more than ([\d.]+) s and time for ", line)
    assert m, line
    return float(m.group(1))


@pytest.mark.parametrize(
    "argv",
    [
        case(["solve", *GRID, "--time-limit", "0.01"], "solve"),
        case(["solve", *GRID, "--symmetry", "432", "--time-limit", "0.01"], "solve-432"),
        case(["solve", "-p", "24-cell", "--time-limit", "0.1"], "solve-polytope"),
        case(["estimate", "-p", "24-cell", "--time-limit", "0.1"], "estimate"),
        case(["enumerate", "-p", "120-cell", "--rank", "turning", "--time-limit", "0.1"], "rank"),
    ],
)
def test_a_limit_the_command_cannot_keep_is_refused_in_one_line(tmp_path, argv):
    before = snapshot(tmp_path)
    o = run_forked(argv, tmp_path)  # called in-process: the clock starts at main()
    assert_contract(o, 2)
    line = o.err_lines[0]
    assert line.startswith("routesearch: error: --time-limit: "), line
    assert EXIT_RESERVE <= _accepted(line) < 5.0, line
    assert snapshot(tmp_path) == before


def test_the_refusal_comes_before_the_input_is_read(tmp_path):
    o = run_forked(["solve", "-q", "missing.csv", "--time-limit", "0.01"], tmp_path)
    assert_contract(o, 2)
    assert "--time-limit" in o.err_lines[0] and "missing.csv" not in o.err_lines[0], o.describe()


def test_a_fresh_process_counts_its_start_up_once(tmp_path):
    # more than the kept EXIT_RESERVE, less than an interpreter's start-up with numpy
    limit = EXIT_RESERVE + 0.02
    o = run_process(["solve", *GRID, "--time-limit", str(limit)], tmp_path)
    assert_contract(o, 2)
    line = o.err_lines[0]
    assert "had passed" in line and _accepted(line) > limit, line
    # what it says had passed is no more than the process lived (timed from outside it)
    passed = float(re.search(r"([\d.]+) s of it had passed", line).group(1))
    assert passed <= o.seconds, (passed, o.seconds)


def test_a_limit_too_short_for_the_set_says_by_how_much_to_raise_it(tmp_path):
    # left after the reserve: less than the exact solver's quickest answer at 2,000 (~1.2 s)
    o = run_forked(["solve", "--grid", "random:2000:1", "--time-limit", "0.6"], tmp_path)
    assert_contract(o, 2)
    line = o.err_lines[0]
    assert "too short for the exact solver on 2,000 orientations" in line, line
    assert re.search(r"raise it by at least [\d.]+ s$", line), line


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
