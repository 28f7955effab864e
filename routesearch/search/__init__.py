"""Searching routes: the problem, solvers, counting, listing, ranking."""
