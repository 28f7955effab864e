"""``shortest_route``'s time limit counts from the call: the exact solver is handed what is
left of it, never more, and the call spends none of it importing the solver's modules."""

from __future__ import annotations

import json
import subprocess
import sys
import textwrap

import pytest

from routesearch import RouteProblem, random_orientations, shortest_route
from routesearch.search.solve import dispatch


@pytest.mark.parametrize("time_limit", [0.02, 0.5])
@pytest.mark.parametrize("symmetry", [None, "432"])
def test_the_exact_solver_gets_at_most_the_time_left(time_limit, symmetry, monkeypatch):
    handed = []

    def record(*args, **kwargs):
        handed.append(kwargs["time_limit"])
        raise RuntimeError("stop here")

    monkeypatch.setattr(dispatch, "solve_exact", record)
    p = RouteProblem(random_orientations(40, seed=4), symmetry=symmetry)
    with pytest.raises(RuntimeError, match="stop here"):
        shortest_route(p, time_limit=time_limit)
    assert len(handed) == 1 and 0 <= handed[0] <= time_limit


# A fresh interpreter: the public import, then one solve; which modules did the call load?
SCRIPT = textwrap.dedent(
    """
    import json, sys
    from routesearch import RouteProblem, random_orientations, shortest_route

    p = RouteProblem(random_orientations(60, seed=1), symmetry=sys.argv[1] or None)
    before = set(sys.modules)
    shortest_route(p, time_limit=float(sys.argv[2]))
    print(json.dumps(sorted(set(sys.modules) - before)))
    """
)


@pytest.mark.parametrize("symmetry", ["", "432"])
def test_a_call_imports_none_of_the_libraries_the_solver_needs(symmetry):
    # scipy.sparse.csgraph alone took 0.24 s of a first call; the limit is the call's
    out = subprocess.run(
        [sys.executable, "-c", SCRIPT, symmetry, "0.05"],
        capture_output=True,
        check=True,
        timeout=120,
        text=True,
    )
    loaded = json.loads(out.stdout)
    libraries = [m for m in loaded if m.split(".")[0] in ("scipy", "highspy", "elkai")]
    assert libraries == [], libraries
