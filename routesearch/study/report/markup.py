"""Markdown pieces of the report: fixed number formats, tables from DataFrames, anchors, notices.

Every number in the text goes through one of these formatters, so the bytes of the report do not
depend on the platform's float printing. Tables are pandas DataFrames rendered by
:func:`frame_markdown` (GitHub-flavoured Markdown; ``|`` inside a cell escaped).
"""

from __future__ import annotations

import re

import numpy as np
import pandas as pd

from routesearch.core.angles import symbolic_angle

__all__ = [
    "fmt_angle",
    "fmt_fixed",
    "fmt_int",
    "fmt_sci",
    "frame_markdown",
    "heading_slug",
    "not_computed",
    "symbol_grid",
]


def fmt_fixed(x: float, digits: int = 6) -> str:
    """Fixed-point text, the same bytes on every run, never ``-0.000000``.

    Examples
    --------
    >>> fmt_fixed(-1e-12), fmt_fixed(np.pi, 3)
    ('0.000000', '3.142')
    """
    s = f"{float(x):.{digits}f}"
    return s[1:] if s.startswith("-") and float(s) == 0 else s


def fmt_sci(x: float, digits: int = 2) -> str:
    """Scientific notation for tiny numerical errors ('0' for an exact zero).

    Examples
    --------
    >>> fmt_sci(0.0), fmt_sci(1.234e-15)
    ('0', '1.23e-15')
    """
    x = float(x)
    return "0" if x == 0 else f"{x:.{digits}e}"


def fmt_angle(x: float, *, max_denominator: int = 12) -> str:
    """An angle as ``symbol = value`` where it is a simple multiple of π, else the value.

    Examples
    --------
    >>> fmt_angle(np.pi / 3)
    'π/3 = 1.047198'
    """
    s = symbolic_angle(float(x), max_denominator=max_denominator)
    return f"{s} = {fmt_fixed(x)}" if s and s != "0" else fmt_fixed(x)


def fmt_int(n: int) -> str:
    """An integer with thousands separators.

    Examples
    --------
    >>> fmt_int(39916800)
    '39,916,800'
    """
    return f"{int(n):,}"


def _cell(value) -> str:
    if value is None or (isinstance(value, float) and np.isnan(value)):
        return ""
    return str(value).replace("|", "\\|").replace("\n", " ")


def frame_markdown(frame: pd.DataFrame) -> str:
    """A DataFrame as a GitHub-flavoured Markdown table (columns as header, index dropped).

    Examples
    --------
    >>> print(frame_markdown(pd.DataFrame({"a": [1, None], "b|c": ["x", "y"]})))
    | a | b\\|c |
    | --- | --- |
    | 1.0 | x |
    |  | y |
    """
    header = [_cell(c) for c in frame.columns]
    lines = ["| " + " | ".join(header) + " |", "|" + " --- |" * len(header)]
    for row in frame.itertuples(index=False, name=None):
        lines.append("| " + " | ".join(_cell(c) for c in row) + " |")
    return "\n".join(lines)


def heading_slug(text: str, separator: str = "-") -> str:
    """The anchor GitHub gives a heading: lower case, punctuation dropped, spaces to ``-``.

    Used for the table of contents and, through Python-Markdown's ``toc`` extension, for the ids
    in ``index.html``, so the same links work in both.

    Examples
    --------
    >>> heading_slug("3. Table 1: computed next to printed")
    '3-table-1-computed-next-to-printed'
    """
    s = re.sub(r"<[^>]+>", "", text).strip().lower()
    s = re.sub(r"[^\w\- ]", "", s)
    return s.replace(" ", separator)


def not_computed(what: str, why: str) -> str:
    """A visible notice in place of a result this build did not compute.

    Examples
    --------
    >>> not_computed("The 120-cell figure", "it needs the 120-cell solve (fast build)")[:20]
    '> **Not computed.** '
    """
    return f"> **Not computed.** {what}: {why}.\n"


def symbol_grid(a) -> list[list[str]]:
    """Each angle of a matrix as its symbol (``π/3``) or, failing that, fixed-point text.

    Examples
    --------
    >>> symbol_grid(np.array([[0.0, np.pi / 3]]))
    [['0', 'π/3']]
    """
    return [[symbolic_angle(float(x)) or fmt_fixed(x) for x in row] for row in np.asarray(a)]
