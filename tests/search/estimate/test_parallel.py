"""Where the batches run changes nothing but the time: the same estimate on any workers."""

from __future__ import annotations

import pytest

from routesearch.search.estimate import EstimateOptions, estimate_route_count, parallel
from routesearch.search.estimate.options import available_cores
from routesearch.search.problem import RouteProblem

CASE = RouteProblem("24-cell", metric="paper")


def _run(**kw):
    return estimate_route_count(CASE, EstimateOptions(method="smc", samples=1200, seed=4, **kw))


def test_the_default_shares_the_batches_between_this_process_and_workers(monkeypatch):
    one = _run(workers=1)
    monkeypatch.setattr(parallel, "POOL_AFTER", -1.0)  # every run is long enough for a pool
    shared = _run()
    assert shared.batch_log10 == one.batch_log10 and shared.estimate == one.estimate
    assert shared.workers == available_cores() and one.workers == 1


def test_a_short_run_starts_no_processes():
    assert _run().workers == 1  # 20 batches of 60 particles on 12 orientations: milliseconds


@pytest.mark.parametrize("workers", [2, 3])
def test_given_workers_give_the_same_estimate(workers):
    assert _run(workers=workers).batch_log10 == _run(workers=1).batch_log10
