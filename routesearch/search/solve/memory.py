"""What the exact solver will hold, estimated before it starts, and a refusal when it cannot fit.

Up to :data:`~.exact.costs.DENSE_LIMIT` orientations the solver keeps dense tables (the arcs,
the LP's reduced costs while pricing: a few ``n x n`` float arrays); above, only O(n k) arrays
(neighbour lists, the tour, the candidate graph and its 1-tree, the k-d tree over both signs of
each quaternion), and up to :data:`~.exact.solver.PRICED_LP_MAX` the root LP. The estimate is
generous; it is compared with the machine's physical memory.
"""

from __future__ import annotations

import os

from routesearch.errors import TooLargeError
from routesearch.search.solve.exact.costs import DENSE_LIMIT
from routesearch.search.solve.exact.solver import PRICED_LP_MAX

__all__ = ["BYTES_PER_NODE", "DENSE_COPIES", "LP_BYTES_PER_NODE", "check_memory", "estimate_bytes"]

#: n x n float64 arrays the dense path holds at its peak (arcs, LP pricing blocks, cost views).
DENSE_COPIES = 6
#: Bytes per orientation on the sparse path (measured peak at 36,864 orientations, doubled).
BYTES_PER_NODE = 20_000
#: Bytes per orientation of the root LP and its pricing blocks, up to ``PRICED_LP_MAX``
#: orientations (hopf:2: the LP alone peaked at 0.39 GB, 85 kB per orientation; rounded up).
LP_BYTES_PER_NODE = 100_000


def estimate_bytes(n: int) -> int:
    """Peak bytes the exact solver is estimated to hold for ``n`` orientations.

    Examples
    --------
    >>> estimate_bytes(1000) > 8 * 1000**2, estimate_bytes(10**5) < 8 * 10**10
    (True, True)
    """
    n = int(n)
    base = BYTES_PER_NODE * n + (LP_BYTES_PER_NODE * n if n <= PRICED_LP_MAX else 0)
    return base + (DENSE_COPIES * 8 * n * n if n <= DENSE_LIMIT else 0)


def _physical() -> int | None:
    try:
        return int(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES"))
    except (ValueError, OSError, AttributeError):
        return None


def check_memory(n: int) -> None:
    """Refuse (:class:`TooLargeError`, one line) when the estimate exceeds physical memory.

    Examples
    --------
    >>> check_memory(36_864)  # fits: nothing happens
    """
    need, have = estimate_bytes(n), _physical()
    if have is not None and need > have:
        raise TooLargeError(
            f"{n:,} orientations: the exact solver would hold about {need / 1e9:.3g} GB, more "
            f"than this machine's {have / 1e9:.3g} GB of memory"
        )
