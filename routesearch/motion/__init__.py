"""Motion along a route: time laws, rest-to-rest slerp, non-stop motion, samples of R(t), ω, α.

Imports :mod:`routesearch.core` only; numpy is its one third-party dependency.
"""
