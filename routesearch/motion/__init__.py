"""Motion along a route: time laws, rest-to-rest slerp, samples of R(t), Q(t), ω and α.

Imports :mod:`routesearch.core` only; numpy is its one third-party dependency.
"""
