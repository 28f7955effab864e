"""The exact solver's time budgets: what each phase needs at least, measured on this project's
2-core machine with a margin, so that a phase starts only when it can end within the limit.

Examples
--------
>>> from routesearch.core.grids import random_orientations
>>> from routesearch.search.solve.exact.costs import tour_costs
>>> c = tour_costs(n=200, closed=True, start=None, end=None, q=random_orientations(200, 1))
>>> round(lp_seconds(c), 4)  # the LP phase on 200 orientations (no stored table here)
0.03
"""

from __future__ import annotations

__all__ = [
    "BOUND_SECONDS_PER_NODE",
    "DEADLINE_RESERVE",
    "LP_SECONDS_PER_NODE",
    "LP_SECONDS_PER_PAIR",
    "PROVE_SECONDS_PER_NODE",
    "RESERVE_PER_NODE",
    "SECONDS_PER_EDGE",
    "SECONDS_PER_NODE",
    "lp_seconds",
    "setup_seconds",
]

#: Time kept for the priced root LP of a set too large for branch-and-cut, after the local
#: search: seconds per pair of tour nodes (hopf:2:
#: 30 s CPU for 21 million pairs, so 1.4e-6, rounded up).
LP_SECONDS_PER_PAIR = 1.5e-6
#: Share of the time limit kept back after the search's deadline.
DEADLINE_RESERVE = 0.005
#: Seconds kept back per orientation for what follows the search: the result's steps and
#: levels, the summary and the interpreter's exit (0.35 s at random 32,000 and 0.7 s at random
#: 100,000 measured, 1.1e-5 and 7e-6 s per orientation), with a margin. The search's own phases
#: keep their deadlines (the sparse bound's proof is budgeted, :data:`PROVE_SECONDS_PER_NODE`).
RESERVE_PER_NODE = 1.5e-5
#: Time per orientation that the sparse path needs before it can improve on the quick answer
#: (neighbour lists, greedy route, loading the compiled local search, candidate edges, a
#: subgradient step and the sparse bound proved for its penalties): 7.3e-5 s at random 32,000
#: and 8.3e-5 s at random 100,000 measured (phases timed in the process, the other core busy),
#: with a margin for a loaded machine.
SECONDS_PER_NODE = 1e-4
#: Time per orientation that proving the sparse bound (:mod:`.sparsebound`) for the ascent's
#: penalties takes, kept back from the ascent: 2.9e-5 s at random 32,000, 4.5e-5 s at random
#: 100,000 (the radius queries return more pairs once the penalties spread), with a margin.
PROVE_SECONDS_PER_NODE = 6e-5
#: The same without penalties (the quick answer's bound, else the degree bound): 1.7e-5 s at
#: random 32,000, 2.8e-5 s at random 100,000, with a margin.
BOUND_SECONDS_PER_NODE = 4e-5
#: Time per edge of the complete graph that the priced LP and its elimination need (O(N^2) arrays;
#: twice what it took at N = 2000 on the shared 2-core machine): with less time left than that
#: the Held-Karp bound is the answer, so that the time limit holds.
SECONDS_PER_EDGE = 2.5e-7
#: ... plus this per node: the root LP's first solve and its bounds, whatever the time limit
#: (19 ms at 200 orientations, under load 2), which would otherwise overrun short limits.
LP_SECONDS_PER_NODE = 1e-4


def setup_seconds(costs) -> float:
    """Time the search needs before it can improve on its quick answer (a first route and a
    bound): O(N^2) with a stored matrix (the LP prices every pair), O(N k log N) without."""
    if costs.dense is not None:
        return lp_seconds(costs)
    return SECONDS_PER_NODE * costs.size


def lp_seconds(costs) -> float:
    """Time the LP phase needs at least (the first root LP, pricing every pair)."""
    return SECONDS_PER_EDGE * costs.size**2 + LP_SECONDS_PER_NODE * costs.size
