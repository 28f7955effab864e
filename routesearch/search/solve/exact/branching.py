"""Which edge to branch on: reliability branching (pseudocosts, strong branching to start them).

The choice of branching edge only decides how fast the search closes, never what it proves:
every child is bounded in real arithmetic by the branch-and-cut itself.

A pseudocost is the LP bound's rise per unit change of an edge's value when it was fixed to 0
(down) or 1 (up), averaged over the children seen so far. An edge with no observation in a
direction is *unreliable*: up to :data:`STRONG_CANDIDATES` of those, the most fractional, are
tried with a few dual simplex iterations per child (strong branching), which also starts their
pseudocosts. The edge with the largest product of estimated rises is chosen (Achterberg, Koch
& Martin 2005). Measured on random 150-200 and Hopf r = 1 sets, this needs a few times less CPU
than strong branching on every node (each HiGHS run costs milliseconds) for about as many nodes.
"""

from __future__ import annotations

import math
import time

import numpy as np

__all__ = ["Pseudocosts", "STRONG_CANDIDATES", "choose_edge"]

#: Unreliable candidates tried by strong branching per node. 8, not 3: on symmetric sets many
#: edges look alike and 3 probes pick badly (Hopf r=0 closed: 430 nodes, 1.9-2.3 s; with 8:
#: 108 nodes, 0.6 s), while random sets of 100-200 stay within noise (measured 2026-12-13,
#: 13 sets, total 5.2 s -> 3.7 s).
STRONG_CANDIDATES = 8
#: Dual simplex iterations per strong-branching child (enough to rank, not to solve).
STRONG_ITERATIONS = 30
#: Observations in each direction after which an edge's pseudocosts are trusted.
RELIABLE = 1
#: Fractional candidates scored per node (the most fractional).
SCORED = 20


class Pseudocosts:
    """Per-edge sums and counts of the bound's rise per unit change, down (0) and up (1)."""

    def __init__(self, m: int):
        self.total = np.zeros((2, m))
        self.count = np.zeros((2, m), dtype=np.int64)

    def record(self, e: int, val: float, x_e: float, rise: float) -> None:
        """A child with edge ``e`` fixed to ``val`` raised the bound by ``rise``."""
        change = x_e if val == 0.0 else 1.0 - x_e
        if change > 1e-9 and np.isfinite(rise):
            d = int(val)
            self.total[d, e] += max(rise, 0.0) / change
            self.count[d, e] += 1

    def estimate(self, idx: np.ndarray, x: np.ndarray) -> np.ndarray:
        """Estimated (down, up) rises of the edges ``idx``; unobserved ones get the mean."""
        out = np.empty((2, len(idx)))
        for d in (0, 1):
            seen = self.count[d] > 0
            mean = float((self.total[d][seen] / self.count[d][seen]).mean()) if seen.any() else 1.0
            c = self.count[d, idx]
            per = np.where(c > 0, self.total[d, idx] / np.maximum(c, 1), mean)
            out[d] = per * (x[idx] if d == 0 else 1.0 - x[idx])
        return out


def _strong(lp, lo, hi, e: int, base: float, deadline: float) -> tuple[float, float]:
    """The LP value's rises with ``e`` fixed to 0 and to 1 (a few iterations each, none past
    ``deadline``)."""
    rises = []
    for val in (0.0, 1.0):
        clo, chi = lo.copy(), hi.copy()
        clo[e] = chi[e] = val
        lp.set_bounds(clo, chi)
        left = max(0.001, deadline - time.perf_counter())
        lp.h.setOptionValue("time_limit", lp.h.getRunTime() + left)
        lp.h.run()
        rises.append(float(lp.h.getInfo().objective_function_value) - base)
    return rises[0], rises[1]


def choose_edge(lp, x, lo, hi, pc: Pseudocosts, base: float, deadline: float = math.inf) -> int:
    """The branching edge at a node with LP solution ``x``, edge bounds ``lo``, ``hi`` and
    bound ``base`` (the rises of strong branching are measured from it); strong branching
    stops at ``deadline``, the estimates then standing for the candidates left."""
    free = np.nonzero((lo < hi) & (x > 1e-6) & (x < 1 - 1e-6))[0]
    if len(free) == 0:
        return int(np.nonzero(lo < hi)[0][0])
    cand = free[np.argsort(np.abs(x[free] - 0.5), kind="stable")][:SCORED]
    est = pc.estimate(cand, x)
    unreliable = [k for k, e in enumerate(cand.tolist()) if pc.count[:, e].min() < RELIABLE]
    if unreliable and len(cand) > 1:
        lp.h.setOptionValue("simplex_iteration_limit", STRONG_ITERATIONS)
        for k in unreliable[:STRONG_CANDIDATES]:
            if time.perf_counter() > deadline:
                break
            e = int(cand[k])
            down, up = _strong(lp, lo, hi, e, base, deadline)
            pc.record(e, 0.0, float(x[e]), down)
            pc.record(e, 1.0, float(x[e]), up)
            est[:, k] = (down, up)
        lp.h.setOptionValue("simplex_iteration_limit", 2**31 - 1)
        lp.h.setOptionValue("time_limit", lp.inf)  # solves after this one set their own
    score = np.maximum(est[0], 1e-9) * np.maximum(est[1], 1e-9)
    return int(cand[int(np.argmax(score))])
