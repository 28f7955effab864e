"""Exact solver for general orientation sets: Held-Karp bound, the subtour/2-matching LP of the
complete graph by pricing, reduced-cost elimination, branch-and-cut with real-arithmetic dual
bounds, LKH-3 or iterated 2-opt/Or-opt first routes."""

from routesearch.search.solve.exact.solver import (
    ENUMERATE_MAX,
    LENGTH_TOL,
    ExactInterrupted,
    ExactOutcome,
    solve_exact,
)

__all__ = ["ENUMERATE_MAX", "LENGTH_TOL", "ExactInterrupted", "ExactOutcome", "solve_exact"]
