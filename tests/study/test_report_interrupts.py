"""A signal stops a report build inside the section it arrives in, and leaves nothing behind.

The build took SIGINT/SIGTERM as a flag and looked at it between sections and figures only, so
one arriving early in a long section (the counting and ranking sections take about a minute on
a loaded machine) was answered after that section: 25 s in one outside run.
"""

from __future__ import annotations

import os
import signal
import types

import pytest

from routesearch.errors import SolveInterrupted, Terminated
from routesearch.study.report import build as report


def _first_section_replaced(monkeypatch, work) -> None:
    """The build with its first section doing ``work`` (the others keep their keys, which the
    introduction refers to; the first section's signal stops the build before them)."""
    (key, _), *rest = report.SECTIONS
    fake = types.SimpleNamespace(TITLE="A long section", build=work)
    monkeypatch.setattr(report, "SECTIONS", [(key, fake), *rest])


def _long_section(sig: int, reached: list[str]):
    def build(ctx) -> str:
        os.kill(os.getpid(), sig)
        for _ in range(10_000):  # seconds of pure Python work; the signal must stop it
            sum(range(2_000))
        reached.append("end")  # the whole section ran: the signal waited for it
        return "text"

    return build


@pytest.mark.parametrize(
    ("sig", "raised"), [(signal.SIGINT, KeyboardInterrupt), (signal.SIGTERM, Terminated)]
)
def test_a_signal_stops_the_section_it_arrives_in(tmp_path, monkeypatch, sig, raised):
    reached: list[str] = []
    _first_section_replaced(monkeypatch, _long_section(sig, reached))
    handlers = signal.getsignal(signal.SIGINT), signal.getsignal(signal.SIGTERM)
    with pytest.raises(raised):
        report.build_report(tmp_path / "rep", fast=True, progress=False)
    assert reached == [], "the section ran to its end after the signal"
    assert not (tmp_path / "rep").exists(), "an interrupted build left its directory"
    assert (signal.getsignal(signal.SIGINT), signal.getsignal(signal.SIGTERM)) == handlers


def test_an_interrupted_solve_inside_a_section_stops_the_build(tmp_path, monkeypatch):
    # shortest_route answers a signal with its best route (SolveInterrupted); inside a report
    # that route is not wanted: the build stops with the signal itself (143 for SIGTERM)
    def build(ctx) -> str:
        raise SolveInterrupted(types.SimpleNamespace(solve_time_s=0.5), Terminated(15))

    _first_section_replaced(monkeypatch, build)
    with pytest.raises(Terminated):
        report.build_report(tmp_path / "rep", fast=True, progress=False)
    assert not (tmp_path / "rep").exists()
