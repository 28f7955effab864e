"""Angles as symbols: multiples of π written exactly where they are, and read back."""

from __future__ import annotations

from fractions import Fraction

import numpy as np

from routesearch.errors import InvalidInputError, shown

__all__ = [
    "format_angle",
    "parse_angle_symbol",
    "significant",
    "symbolic_angle",
    "symbolic_angles",
]

#: Fewest significant figures a printed angle shows (see :func:`significant`).
MIN_FIGURES = 3


def symbolic_angle(theta: float, *, max_denominator: int = 12, tol: float = 1e-9) -> str | None:
    """``"π/3"``, ``"2π/3"``, ``"0"`` ... if ``theta`` is a simple rational multiple of π.

    Examples
    --------
    >>> symbolic_angle(np.pi / 3), symbolic_angle(2 * np.pi / 3), symbolic_angle(0.27)
    ('π/3', '2π/3', None)
    >>> symbolic_angle(float("nan")) is None  # no symbol for what is not a number
    True
    """
    if not np.isfinite(theta):
        return None
    r = Fraction(float(theta) / np.pi).limit_denominator(max_denominator)
    if abs(float(r) * np.pi - theta) > tol:
        return None
    if r == 0:
        return "0"
    num = "π" if r.numerator == 1 else f"{r.numerator}π"
    return num if r.denominator == 1 else f"{num}/{r.denominator}"


def symbolic_angles(theta, *, max_denominator: int = 12, tol: float = 1e-9) -> list[str | None]:
    """:func:`symbolic_angle` of every angle of an array, in O(n) numpy work.

    Only angles within ``tol`` (and rounding) of some multiple of π/d, d <= ``max_denominator``,
    can have a symbol; :func:`symbolic_angle` decides those, so the result is the same.

    Examples
    --------
    >>> symbolic_angles([np.pi / 3, 0.27, 0.0, 2 * np.pi / 3])
    ['π/3', None, '0', '2π/3']
    """
    x = np.asarray(theta, dtype=np.float64).ravel()
    out: list[str | None] = [None] * len(x)
    near = np.zeros(len(x), dtype=bool)
    with np.errstate(invalid="ignore"):
        for d in range(1, max_denominator + 1):
            t = x / np.pi * d
            near |= np.abs(t - np.round(t)) * np.pi / d <= tol * (1 + 1e-6) + 1e-15 * np.abs(x)
    for k in np.flatnonzero(near):
        out[k] = symbolic_angle(float(x[k]), max_denominator=max_denominator, tol=tol)
    return out


def parse_angle_symbol(symbol: str) -> float:
    """Inverse of :func:`symbolic_angle`: ``"2π/3"`` -> 2.0943951...

    Examples
    --------
    >>> round(parse_angle_symbol("2π/3"), 6), parse_angle_symbol("0")
    (2.094395, 0.0)
    """
    s = str(symbol).strip().replace("pi", "π").replace(" ", "")
    try:
        if "π" not in s:
            return float(Fraction(s)) * np.pi if s == "0" else float(s)
        head, _, den = s.partition("/")
        num = head.replace("π", "") or "1"
        return float(Fraction(int(num), int(den) if den else 1)) * np.pi
    except (ValueError, ZeroDivisionError):
        raise InvalidInputError(
            f"cannot read angle {shown(symbol)}; expected e.g. 0, π/3, 2π/3", param="symbol"
        ) from None


def significant(x: float, places: int) -> str:
    """``x`` with ``places`` decimals, or with :data:`MIN_FIGURES` significant figures where
    those decimals would show fewer: a small non-zero angle never prints as 0.

    Examples
    --------
    >>> significant(1320.0, 1), significant(0.0103, 1), significant(1.8e-4, 2)
    ('1320.0', '0.0103', '0.000180')
    >>> significant(2.5e-6, 6), significant(0.0, 6)
    ('2.50e-06', '0.000000')
    """
    x = float(x)
    if x == 0 or not np.isfinite(x) or abs(x) >= 10.0 ** (MIN_FIGURES - 1 - places):
        return f"{x:.{places}f}"
    return f"{x:#.{MIN_FIGURES}g}"


def format_angle(x: float) -> str:
    """An angle in radians for people: its symbol where it has one, and its value (six
    decimals, or three significant figures where those would show fewer).

    Examples
    --------
    >>> format_angle(11 * np.pi / 3)
    '11π/3 = 11.519173 rad'
    >>> format_angle(0.25), format_angle(4.5e-5)
    ('0.250000 rad', '4.50e-05 rad')
    """
    s = symbolic_angle(x, max_denominator=60)
    return f"{s} = {significant(x, 6)} rad" if s else f"{significant(x, 6)} rad"
