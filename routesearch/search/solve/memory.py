"""What the exact solver will hold, estimated before it starts, and a refusal when it cannot fit.

Up to :data:`~.exact.costs.DENSE_LIMIT` orientations the solver keeps dense tables (the arcs,
the LP's reduced costs while pricing: a few ``n x n`` float arrays); above, only O(n k) arrays
(neighbour lists, the tour, the candidate graph and its 1-tree, the k-d tree over both signs of
each quaternion), and up to :data:`~.exact.solver.PRICED_LP_MAX` the root LP. Under a symmetry
group of order m the k-d tree holds all 2 m n signed equivalents (:data:`GROUP_BYTES`). The
estimate is generous; it is compared with the machine's physical memory.
"""

from __future__ import annotations

import os

from routesearch.errors import TooLargeError
from routesearch.search.solve.exact.costs import DENSE_LIMIT
from routesearch.search.solve.exact.solver import PRICED_LP_MAX

__all__ = [
    "BYTES_PER_NODE",
    "DENSE_COPIES",
    "GROUP_BYTES",
    "LP_BYTES_PER_NODE",
    "check_memory",
    "estimate_bytes",
]

#: n x n float64 arrays the dense path holds at its peak (arcs, LP pricing blocks, cost views).
DENSE_COPIES = 6
#: Bytes per orientation on the sparse path (measured peak at 36,864 orientations, doubled).
BYTES_PER_NODE = 20_000
#: Bytes per orientation of the root LP and its pricing blocks, up to ``PRICED_LP_MAX``
#: orientations (hopf:2: the LP alone peaked at 0.39 GB, 85 kB per orientation; rounded up).
LP_BYTES_PER_NODE = 100_000
#: Bytes per orientation and group element of the k-d tree over the equivalents: two signed
#: points of 4 float64 and their tree index, 80 bytes, and as much again for the tree's nodes
#: and the query results over them.
GROUP_BYTES = 160


def estimate_bytes(n: int, group_order: int = 1) -> int:
    """Peak bytes the exact solver is estimated to hold for ``n`` orientations, with the
    misorientations of a group of ``group_order`` rotations computed on demand (1: none).

    Examples
    --------
    >>> estimate_bytes(1000) > 8 * 1000**2, estimate_bytes(10**5) < 8 * 10**10
    (True, True)
    >>> round(estimate_bytes(10**5, 24) / 1e9, 2)  # under 432: the tree of equivalents
    2.38
    """
    n = int(n)
    base = BYTES_PER_NODE * n + (LP_BYTES_PER_NODE * n if n <= PRICED_LP_MAX else 0)
    if group_order > 1:
        base += GROUP_BYTES * group_order * n
    return base + (DENSE_COPIES * 8 * n * n if n <= DENSE_LIMIT else 0)


def _physical() -> int | None:
    try:
        return int(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES"))
    except (ValueError, OSError, AttributeError):
        return None


def check_memory(n: int, group_order: int = 1) -> None:
    """Refuse (:class:`TooLargeError`, one line) when the estimate of :func:`estimate_bytes`
    exceeds physical memory.

    Examples
    --------
    >>> check_memory(36_864)  # fits: nothing happens
    >>> check_memory(36_864, 24)
    """
    need, have = estimate_bytes(n, group_order), _physical()
    if have is not None and need > have:
        raise TooLargeError(
            f"{n:,} orientations: the exact solver would hold about {need / 1e9:.3g} GB, more "
            f"than this machine's {have / 1e9:.3g} GB of memory"
        )
