"""Random seeds: the one check every seeded function (and the ``--seed`` option) shares.

A seed is an integer in ``0..MAX_SEED``: CP-SAT takes a 32-bit signed seed, numba's and LKH's
generators unsigned 32-bit ones, numpy any non-negative integer; the common range is the one
accepted, so that a seed means the same run everywhere.
"""

from __future__ import annotations

import numpy as np

from routesearch.errors import InvalidInputError, shown

__all__ = ["MAX_SEED", "check_seed"]

#: Largest random seed accepted (2^31 - 1).
MAX_SEED = 2**31 - 1


def check_seed(seed) -> int:
    """``seed`` as an int in ``0..MAX_SEED``, else :class:`InvalidInputError` naming ``seed``.

    Examples
    --------
    >>> check_seed(7), check_seed(np.int64(7))
    (7, 7)
    >>> try:
    ...     check_seed(-1)
    ... except InvalidInputError as err:
    ...     print(err)
    seed: must be an integer in 0..2,147,483,647, got -1
    """
    integral = isinstance(seed, (int, np.integer)) and not isinstance(seed, (bool, np.bool_))
    if not integral or not 0 <= int(seed) <= MAX_SEED:
        raise InvalidInputError(
            f"must be an integer in 0..{MAX_SEED:,}, got {shown(seed, 30)}", param="seed"
        )
    return int(seed)
