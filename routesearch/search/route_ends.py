"""The route's ends: 1-based labels checked against the set, and the rules of open and closed
routes (see :mod:`routesearch.search.problem`).
"""

from __future__ import annotations

from routesearch.core.orientations import Label
from routesearch.errors import InvalidInputError

__all__ = ["MIN_CLOSED", "check_route_ends"]

#: Fewest orientations a closed tour may have (see the module rules).
MIN_CLOSED = 3


def _shown(label) -> str:
    """``label`` as an error message shows it: its repr, cut to 30 characters."""
    text = repr(label)
    return text if len(text) <= 30 else text[:27] + "..."


def _label_index(label, n: int, name: str, param: str) -> int:
    accepted = f"{name} has labels 1..{n}"
    try:
        k = int(str(label).strip()) if isinstance(label, str) else int(label)
    except (TypeError, ValueError, OverflowError):
        raise InvalidInputError(
            f"label {_shown(label)} is not an integer; {accepted}", param=param
        ) from None
    if isinstance(label, bool) or (isinstance(label, float) and label != k):
        raise InvalidInputError(f"label {_shown(label)} is not an integer; {accepted}", param=param)
    if not 1 <= k <= n:
        raise InvalidInputError(f"label {_shown(label)} out of range; {accepted}", param=param)
    return k - 1


def check_route_ends(
    n: int, start: Label | None, end: Label | None, closed: bool, *, name: str = "the set"
) -> tuple[int | None, int | None]:
    """Check ``start``, ``end`` and ``closed`` for a set of ``n`` orientations.

    Parameters
    ----------
    n : int
        Number of orientations.
    start, end : int or str, optional
        1-based labels of the first and last orientation.
    closed : bool
        A closed tour (returns to its start) instead of an open route.
    name : str
        The set's name, used in error messages ("24-cell has labels 1..12").

    Returns
    -------
    start_index, end_index : int or None
        0-based indices (None where not given).

    Raises
    ------
    InvalidInputError
        A label that is not an integer in ``1..n``; ``end`` with ``closed``; ``closed`` with
        fewer than 3 orientations; ``start == end`` on an open route through ``n > 1``.

    Examples
    --------
    >>> check_route_ends(12, 1, "4", False)
    (0, 3)
    >>> check_route_ends(12, None, None, True)
    (None, None)
    >>> check_route_ends(1, 1, 1, False)
    (0, 0)
    >>> try:
    ...     check_route_ends(12, 2, 2, False)
    ... except InvalidInputError as err:
    ...     print(err.param, "|", err.message[:23])
    end | start equals end (label
    """
    n = int(n)
    s = None if start is None else _label_index(start, n, name, "start")
    e = None if end is None else _label_index(end, n, name, "end")
    if closed:
        if e is not None:
            raise InvalidInputError(
                "a closed tour returns to its start and has no separate end; give a start "
                "only, or ask for an open route",
                param="end",
            )
        if n < MIN_CLOSED:
            raise InvalidInputError(
                f"a closed tour needs at least {MIN_CLOSED} orientations, got {n} (with 2 it "
                "would join the same pair twice); ask for an open route instead",
                param="closed",
            )
    elif s is not None and s == e and n > 1:
        raise InvalidInputError(
            f"start equals end (label {s + 1}); an open route through {n} orientations visits "
            "each once, so its ends differ (for a tour that returns: a closed tour)",
            param="end",
        )
    return s, e
