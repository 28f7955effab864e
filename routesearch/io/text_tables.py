"""Numeric text tables as orientation files hold them: CSV or whitespace columns, a header or none.

* Lines that are empty or start with ``#`` are comments, except a last ``#`` line before the data
  that names as many columns as the data has (TUM's ``# timestamp tx ty tz qx qy qz qw``).
* A line whose cells are not all numbers before the data is the header (``%time,field...`` of
  ``rostopic echo -p`` and MATLAB's ``% phi1 Phi phi2`` included); header names are cleaned by
  :func:`routesearch.io.csv_headers.clean`.
* Columns are separated by commas when the first data line holds one, else by whitespace.
* A header needs at least one data row under it; with a header every row holds as many values
  as the header names (an empty trailing cell is no value): a row with more or fewer is
  refused, naming its line.

Examples
--------
>>> t = read_table("# timestamp tx ty tz qx qy qz qw\\n1 0 0 0 0 0 0 1\\n", "f")
>>> t.header[4:], t.rows[0][4:], t.lines
(['qx', 'qy', 'qz', 'qw'], ['0', '0', '0', '1'], [2])
"""

from __future__ import annotations

import csv
import io
from dataclasses import dataclass

import numpy as np

from routesearch.errors import RouteFileError, shown
from routesearch.io.csv_headers import clean

__all__ = ["MAX_ROWS", "Table", "numbers", "read_table"]

#: Most data rows read from one file.
MAX_ROWS = 100_000


@dataclass(frozen=True)
class Table:
    """A text table: cleaned header names (or None), data rows as cells, their line numbers."""

    header: list[str] | None
    rows: list[list[str]]
    lines: list[int]


def _is_number(cell: str) -> bool:
    try:
        float(cell)
    except ValueError:
        return False
    return True


def _split(lines: list[str], comma: bool) -> list[list[str]]:
    if comma:
        return [[c.strip() for c in r] for r in csv.reader(io.StringIO("\n".join(lines)))]
    return [ln.split() for ln in lines]


def _comment_header(comments: list[str], width: int, comma: bool) -> list[str] | None:
    """The last comment line before the data, as a header, if it names ``width`` columns."""
    if not comments:
        return None
    cells = _split([comments[-1].lstrip().lstrip("#")], comma)[0]
    if len(cells) == width and not any(_is_number(c) for c in cells if c):
        return [clean(c) for c in cells]
    return None


def _check_widths(header: list[str], rows: list[list[str]], lines: list[int], name: str) -> None:
    width = len(header)
    for row, line in zip(rows, lines, strict=True):
        extra = [c for c in row[width:] if c]
        if extra or len(row) < width:
            count = len([c for c in row if c]) if extra else len(row)
            raise RouteFileError(
                f"{name} line {line}: {count} values where the header names {width} columns; "
                "give every row one value per named column"
            )


def read_table(text: str, name: str) -> Table:
    """Parse ``text`` (see the module docstring); ``name`` is the file as messages show it."""
    numbered = list(enumerate(text.splitlines(), 1))
    data = [(k, ln) for k, ln in numbered if ln.strip() and not ln.lstrip().startswith("#")]
    if not data:
        raise RouteFileError(f"{name} has no data rows")
    first = data[0][0]
    comments = [ln for k, ln in numbered[: first - 1] if ln.lstrip().startswith("#")]
    comma = any("," in ln for _, ln in data[:2])
    rows = _split([ln for _, ln in data], comma)
    lines = [k for k, _ in data]
    header = None
    if rows and not all(_is_number(c) for c in rows[0] if c):
        # MATLAB's "% phi1 Phi phi2": the mark split off as a cell of its own names no column
        cells = rows[0][1:] if rows[0] and rows[0][0] == "%" else rows[0]
        header = [clean(c) for c in cells]
        rows, lines = rows[1:], lines[1:]
    elif rows:
        header = _comment_header(comments, len(rows[0]), comma)
    if not rows:
        raise RouteFileError(f"{name} has a header and no data rows")
    if len(rows) > MAX_ROWS:
        raise RouteFileError(f"{name} has {len(rows):,} rows; at most {MAX_ROWS:,}")
    if header is not None:
        _check_widths(header, rows, lines, name)
    return Table(header, rows, lines)


def numbers(table: Table, cols: list[int], name: str) -> np.ndarray:
    """The columns ``cols`` of every row as float64, refusing cells that are not finite numbers."""
    out = np.empty((len(table.rows), len(cols)), dtype=np.float64)
    for r, (row, line) in enumerate(zip(table.rows, table.lines, strict=True)):
        try:
            out[r] = [float(row[c]) for c in cols]
        except (ValueError, IndexError):
            given = ",".join(row)[:60]
            raise RouteFileError(
                f"{name} line {line}: {shown(given)} is not {len(cols)} numbers where the columns "
                "are"
            ) from None
    if not np.all(np.isfinite(out)):
        r = int(np.argwhere(~np.isfinite(out))[0, 0])
        raise RouteFileError(f"{name} line {table.lines[r]}: not a finite number")
    return out
