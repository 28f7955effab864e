"""What is counted: Hamiltonian paths of a graph, with the route's ends, as one plain object.

Every kind of route the estimator counts is reduced here to *directed Hamiltonian paths of a
graph from an allowed first vertex to an optional fixed last vertex*:

* free ends: paths from any vertex (each undirected path counted in both directions);
* a fixed start, a fixed end, or both: paths with those ends (a fixed end alone is counted as the
  reversed paths from it: the same number);
* a closed tour from ``s``: the graph gets a copy ``s*`` of ``s`` adjacent to the neighbours of
  ``s``, and the paths ``s -> ... -> s*`` are exactly the directed Hamiltonian cycles listed from
  ``s`` (one per direction), the convention of the exact counter.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from routesearch.errors import InvalidInputError

__all__ = ["HamiltonTarget", "hamilton_target"]


@dataclass(frozen=True)
class HamiltonTarget:
    """A graph in CSR form with the allowed first vertices and the required last one.

    Attributes
    ----------
    indptr, indices : ndarray of int32
        Neighbours of vertex ``v``: ``indices[indptr[v]:indptr[v + 1]]``.
    roots : ndarray of int64
        Allowed first vertices.
    end : int
        Required last vertex, or -1.
    n : int
        Vertices of the (possibly augmented) graph: every path visits all of them.
    connected : bool
        The graph is connected (otherwise no Hamiltonian path exists, a proof of 0).
    """

    indptr: np.ndarray
    indices: np.ndarray
    roots: np.ndarray
    end: int
    n: int
    connected: bool

    @property
    def degrees(self) -> np.ndarray:
        """Number of neighbours of every vertex."""
        return np.diff(self.indptr).astype(np.int32)


def _is_connected(adj: np.ndarray) -> bool:
    n = len(adj)
    if n == 0:
        return False
    seen = np.zeros(n, dtype=bool)
    seen[0] = True
    frontier = seen.copy()
    while frontier.any():
        reach = adj[frontier].any(axis=0) & ~seen
        seen |= reach
        frontier = reach
    return bool(seen.all())


def hamilton_target(
    adjacency, *, start: int | None = None, end: int | None = None, closed: bool = False
) -> HamiltonTarget:
    """Build the counting target of a symmetric boolean adjacency matrix.

    Parameters
    ----------
    adjacency : array_like of bool, shape (n, n)
        Symmetric, False on the diagonal (the graph of smallest steps).
    start, end : int, optional
        0-based first / last vertex.
    closed : bool
        Count directed Hamiltonian cycles listed from ``start`` (vertex 0 by default).

    Returns
    -------
    HamiltonTarget

    Examples
    --------
    >>> t = hamilton_target(np.ones((4, 4), dtype=bool) & ~np.eye(4, dtype=bool), closed=True)
    >>> t.n, t.roots.tolist(), t.end
    (5, [0], 4)
    """
    a = np.asarray(adjacency)
    if a.ndim != 2 or a.shape[0] != a.shape[1]:
        raise InvalidInputError(f"adjacency must be a square (n, n) matrix, got shape {a.shape}")
    a = a.astype(bool)
    n = a.shape[0]
    if n == 0:
        raise InvalidInputError("adjacency must have at least one vertex")
    if (a != a.T).any() or a.diagonal().any():
        raise InvalidInputError("adjacency must be symmetric with a False diagonal")
    for name, v in (("start", start), ("end", end)):
        if v is not None and not 0 <= v < n:
            raise InvalidInputError(f"{name} must be a vertex 0..{n - 1}, got {v}")
    if start is not None and end is not None and start == end and n > 1:
        raise InvalidInputError(
            f"start and end are the same vertex ({start}); give different ones, or closed=True "
            "for tours"
        )
    if closed:
        if end is not None:
            raise InvalidInputError("a closed tour has no separate end; give start only")
        if n < 3:
            raise InvalidInputError(f"a closed tour needs at least 3 vertices, got {n}")
        s = 0 if start is None else int(start)
        big = np.zeros((n + 1, n + 1), dtype=bool)
        big[:n, :n] = a
        big[n, :n] = a[s]
        big[:n, n] = a[s]
        a, start, end = big, s, n
    elif start is None and end is not None:
        start, end = end, None  # paths ending at t are the reverses of paths starting at t
    n = a.shape[0]
    rows, cols = np.nonzero(a)
    indptr = np.zeros(n + 1, dtype=np.int32)
    np.cumsum(np.bincount(rows, minlength=n), out=indptr[1:])
    roots = np.arange(n, dtype=np.int64) if start is None else np.array([start], dtype=np.int64)
    return HamiltonTarget(
        indptr=indptr,
        indices=cols.astype(np.int32),
        roots=roots,
        end=-1 if end is None else int(end),
        n=n,
        connected=_is_connected(a),
    )
