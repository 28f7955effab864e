"""One checker for the ends of a route: start, end and closed, the same rules everywhere.

:func:`routesearch.shortest_route`, the enumeration functions and the estimator all take the
same ``start``, ``end`` and ``closed`` options; they all check them here so that a request is
either accepted by every command or refused by every command with the same message.

Rules
    * ``start`` and ``end`` are 1-based labels ``1..n`` (an integer, or a string holding one).
    * A closed tour returns to its start: it takes ``start`` (where it is listed from) but no
      ``end``.
    * A closed tour needs at least 3 orientations. With ``n = 2`` the "tour" would take the one
      step there and back, joining the same pair twice, which is not a tour through distinct
      steps; with ``n = 1`` it has no step at all. Both are refused (ask for an open route).
    * An open route through ``n > 1`` orientations visits each once, so its ends differ:
      ``start == end`` is refused. With ``n = 1`` the single orientation is both ends.

Every violation raises :class:`routesearch.InvalidInputError` (a malformed request, not a
request that was searched and found impossible).
"""

from __future__ import annotations

from .errors import InvalidInputError

__all__ = ["check_route_ends"]

#: Fewest orientations a closed tour may have (see the module rules).
MIN_CLOSED = 3


def _label_index(label, n: int, name: str) -> int:
    accepted = f"{name} has labels 1..{n}"
    try:
        k = int(str(label).strip()) if isinstance(label, str) else int(label)
    except (TypeError, ValueError):
        raise InvalidInputError(f"label {label!r} is not an integer; {accepted}") from None
    if isinstance(label, bool) or (isinstance(label, float) and label != k):
        raise InvalidInputError(f"label {label!r} is not an integer; {accepted}")
    if not 1 <= k <= n:
        raise InvalidInputError(f"label {label!r} out of range; {accepted}")
    return k - 1


def check_route_ends(
    n: int, start, end, closed: bool, *, name: str = "the set"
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
    ...     print(str(err)[:29])
    start equals end (label 2); a
    """
    n = int(n)
    s = None if start is None else _label_index(start, n, name)
    e = None if end is None else _label_index(end, n, name)
    if closed:
        if e is not None:
            raise InvalidInputError(
                "a closed tour returns to its start and has no separate end; give start "
                "(--start) only, not end (--end), with closed (--closed)"
            )
        if n < MIN_CLOSED:
            raise InvalidInputError(
                f"a closed tour needs at least {MIN_CLOSED} orientations, got {n} (with 2 it "
                "would join the same pair twice); ask for an open route instead"
            )
    elif s is not None and s == e and n > 1:
        raise InvalidInputError(
            f"start equals end (label {s + 1}); an open route through {n} orientations visits "
            "each once, so its ends differ (for a tour that returns: closed=True, --closed)"
        )
    return s, e
