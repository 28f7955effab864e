"""What is counted: Hamiltonian paths of a graph, with the route's ends, as one plain object.

Every kind of route the estimator counts is reduced here to *directed Hamiltonian paths of a
graph from an allowed first vertex to an optional fixed last vertex*:

* free ends: paths from any vertex (each undirected path counted in both directions);
* a fixed start, a fixed end, or both: paths with those ends (a fixed end alone is counted as the
  reversed paths from it: the same number);
* a closed tour from ``s``: the graph gets a copy ``s*`` of ``s`` adjacent to the neighbours of
  ``s``, and the paths ``s -> ... -> s*`` are exactly the directed Hamiltonian cycles listed from
  ``s`` (one per direction), the convention of the exact counter.

The graph is held as neighbour lists (CSR), never as an n x n table: :func:`graph_target` builds
it from its edges; :func:`hamilton_target` from a boolean adjacency matrix, for small graphs
given that way.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from routesearch.errors import InvalidInputError, mention

__all__ = ["HamiltonTarget", "graph_target", "hamilton_target"]


@dataclass(frozen=True)
class HamiltonTarget:
    """A graph in CSR form with the allowed first vertices and the required last one.

    Attributes
    ----------
    indptr, indices : ndarray of int32
        Neighbours of vertex ``v``: ``indices[indptr[v]:indptr[v + 1]]``, increasing.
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

    @property
    def free_ends(self) -> bool:
        """Paths may start and end anywhere (no end fixed, not a tour)."""
        return self.roots.size == self.n and self.end < 0

    def with_start(self, vertex: int) -> HamiltonTarget:
        """The paths of this graph from ``vertex`` (free ends only).

        Examples
        --------
        >>> t = hamilton_target(np.ones((3, 3), dtype=bool) & ~np.eye(3, dtype=bool))
        >>> t.with_start(0).roots.tolist(), t.roots.tolist()
        ([0], [0, 1, 2])
        """
        assert self.free_ends, "only a free-ends target takes a start"
        return replace(self, roots=np.array([vertex], dtype=np.int64))


def _connected(n: int, indptr: np.ndarray, indices: np.ndarray) -> bool:
    from scipy.sparse import csr_matrix
    from scipy.sparse.csgraph import connected_components

    if n == 0:
        return False
    g = csr_matrix((np.ones(indices.size, dtype=np.int8), indices, indptr), shape=(n, n))
    return bool(connected_components(g, directed=False)[0] == 1)


def _check_ends(n: int, start: int | None, end: int | None, closed: bool) -> None:
    for name, v in (("start", start), ("end", end)):
        if v is not None and not 0 <= v < n:
            raise InvalidInputError(f"must be a vertex 0..{n - 1}, got {v}", param=name)
    if start is not None and end is not None and start == end and n > 1:
        raise InvalidInputError(
            f"the same vertex as the start ({start}); give different ones, or "
            f"{mention('closed')} for tours",
            param="end",
        )
    if closed and end is not None:
        raise InvalidInputError(
            f"a closed tour has no separate end; give {mention('start', None)} only", param="end"
        )
    if closed and n < 3:
        raise InvalidInputError(f"a closed tour needs at least 3 vertices, got {n}", param="closed")


def graph_target(
    n: int,
    rows: np.ndarray,
    cols: np.ndarray,
    *,
    start: int | None = None,
    end: int | None = None,
    closed: bool = False,
) -> HamiltonTarget:
    """The counting target of the graph on ``n`` vertices with the directed edges
    ``rows[k] -> cols[k]`` (both directions of every edge, no loops, no repeats).

    ``start`` and ``end`` are 0-based; ``closed`` counts the directed Hamiltonian cycles listed
    from ``start`` (vertex 0 by default).

    Examples
    --------
    >>> t = graph_target(3, np.array([0, 1, 1, 2]), np.array([1, 0, 2, 1]), start=0)
    >>> t.indptr.tolist(), t.indices.tolist(), t.roots.tolist(), t.connected
    ([0, 1, 3, 4], [1, 0, 2, 1], [0], True)
    """
    if n < 1:
        raise InvalidInputError("must have at least one vertex", param="adjacency")
    _check_ends(n, start, end, closed)
    rows, cols = np.asarray(rows, dtype=np.int64), np.asarray(cols, dtype=np.int64)
    if closed:
        s = 0 if start is None else int(start)
        nb = cols[rows == s]
        rows = np.concatenate([rows, np.full(nb.size, n), nb])
        cols = np.concatenate([cols, nb, np.full(nb.size, n)])
        n, start, end = n + 1, s, n
    elif start is None and end is not None:
        start, end = end, None  # paths ending at t are the reverses of paths starting at t
    order = np.lexsort((cols, rows))
    rows, cols = rows[order], cols[order]
    indptr = np.zeros(n + 1, dtype=np.int32)
    np.cumsum(np.bincount(rows, minlength=n), out=indptr[1:])
    indices = cols.astype(np.int32)
    roots = np.arange(n, dtype=np.int64) if start is None else np.array([start], dtype=np.int64)
    end_ = -1 if end is None else int(end)
    return HamiltonTarget(indptr, indices, roots, end_, n, _connected(n, indptr, indices))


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
        raise InvalidInputError(
            f"must be a square (n, n) matrix, got shape {a.shape}", param="adjacency"
        )
    a = a.astype(bool)
    if (a != a.T).any() or a.diagonal().any():
        raise InvalidInputError("must be symmetric with a False diagonal", param="adjacency")
    rows, cols = np.nonzero(a)
    return graph_target(a.shape[0], rows, cols, start=start, end=end, closed=closed)
