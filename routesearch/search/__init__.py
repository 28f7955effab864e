"""Search: the route problem, shortest routes, counting, listing, symmetry and estimation.

Imports :mod:`routesearch.core` only (and :mod:`routesearch.errors`).
"""
