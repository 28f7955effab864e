"""Which quaternion of ±q the motion uses at each node (the double cover made explicit).

q and -q are one rotation, but a motion along great arcs of S³ depends on the signs: between q_k
and q_{k+1} it turns the body by 2 arccos(q_k · q_{k+1}), which exceeds π when the dot is negative.

* ``shortest=True`` (what the quotient metric means): each node after the first takes the sign
  with q_k · q_{k+1} >= 0, so every step is the smaller of the two rotations.
* ``shortest=False`` (the paper metric): the representatives are used as given.

For a closed tour the closing node is the first one again, with the sign the alignment gives it:
it may end as -q_0 (the same orientation).
"""

from __future__ import annotations

import numpy as np

from routesearch.core.quaternions import check_quaternions
from routesearch.errors import InvalidInputError, shown

__all__ = ["motion_quaternions", "sign_alignment"]


def sign_alignment(quaternions) -> np.ndarray:
    """Signs (±1, shape (n,)) making consecutive dots non-negative, the first sign +1.

    Examples
    --------
    >>> sign_alignment([[1, 0, 0, 0], [-0.6, 0.8, 0, 0], [0, 1, 0, 0]]).tolist()
    [1.0, -1.0, -1.0]
    """
    q = np.asarray(quaternions, dtype=np.float64)
    dots = np.einsum("...ij,...ij->...i", q[..., :-1, :], q[..., 1:, :])
    step = np.where(dots < 0, -1.0, 1.0)
    first = np.ones(q.shape[:-2] + (1,))
    return np.concatenate([first, np.cumprod(step, axis=-1)], axis=-1)


def motion_quaternions(quaternions, *, shortest: bool, closed: bool = False) -> np.ndarray:
    """The node quaternions ``(w, x, y, z)`` the motion interpolates, in route order.

    Parameters
    ----------
    quaternions : array_like, shape (n, 4)
        The route's orientations (any representatives).
    shortest : bool
        True: sign-aligned (every step the short rotation); False: as given.
    closed : bool
        Append the first orientation as the closing node (shape (n + 1, 4)).

    Examples
    --------
    >>> motion_quaternions([[1, 0, 0, 0], [-0.6, 0.8, 0, 0]], shortest=True).tolist()
    [[1.0, 0.0, 0.0, 0.0], [0.6, -0.8, -0.0, -0.0]]
    """
    if not isinstance(shortest, (bool, np.bool_)):
        raise InvalidInputError(f"must be True or False, got {shown(shortest)}", param="shortest")
    q = check_quaternions(quaternions)
    if closed:
        q = np.vstack([q, q[:1]])
    if shortest:
        q = q * sign_alignment(q)[:, None]
    return q
