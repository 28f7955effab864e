"""Motion along a route: time laws, rest-to-rest slerp, non-stop motion, samples of R(t), ω, α.

Imports :mod:`routesearch.core` only; numpy and numba (the non-stop plan's compiled kernels,
IEEE arithmetic without fast-math) are its third-party dependencies.
"""
