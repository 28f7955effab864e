"""JSON text exactly as ``json.dumps(value, indent=2, ensure_ascii=False)`` writes it, fast for
long arrays.

With an indent, the standard library encodes in Python, one call per value: a route file of
10^5-10^6 nodes (millions of numbers) takes seconds to minutes. Here the long arrays route files
hold go through the C encoder whole and are laid out by string replacement, which is exact for
what they hold (numbers, booleans, null: no text in which a separator could appear); a list of
objects with the same keys (the steps) is encoded one key at a time and laid out by one
template. Anything else takes the general, recursive path, which lays out as ``json.dumps`` does.

Examples
--------
>>> value = {"labels": [3, 1], "q": [[1.0, 0.0]], "steps": [{"a": 1, "s": "π"}], "e": []}
>>> indented(value) == json.dumps(value, indent=2, ensure_ascii=False)
True
"""

from __future__ import annotations

import functools
import json

__all__ = ["indented"]

_dumps = functools.partial(json.dumps, ensure_ascii=False)
#: Values whose C encoding holds no separator, quote or bracket but its own.
_PLAIN = {int, float, bool, type(None)}


def indented(value, indent: int = 0) -> str:
    """``value`` as ``json.dumps(value, indent=2, ensure_ascii=False)`` writes it, nested
    ``indent`` spaces deep (its first line unindented, as inside a parent)."""
    pad = " " * indent
    if isinstance(value, dict) and value:
        inner = [f"{pad}  {_dumps(k)}: {indented(v, indent + 2)}" for k, v in value.items()]
        return "{\n" + ",\n".join(inner) + f"\n{pad}}}"
    if not isinstance(value, list) or not value:
        return _dumps(value)
    kinds = set(map(type, value))
    if kinds <= _PLAIN:
        return _plain_list(value, indent)
    if kinds == {list} and all(value) and set(map(type, _flat(value))) <= _PLAIN:
        return _rows(value, indent)
    if kinds == {dict}:
        return _records(value, indent)
    return "[\n" + ",\n".join(f"{pad}  {indented(v, indent + 2)}" for v in value) + f"\n{pad}]"


def _flat(rows: list):
    for row in rows:
        yield from row


def _plain_list(value: list, indent: int) -> str:
    pad = " " * indent
    return f"[\n{pad}  " + _dumps(value)[1:-1].replace(", ", f",\n{pad}  ") + f"\n{pad}]"


def _rows(value: list, indent: int) -> str:
    """A list of non-empty lists of plain values."""
    pad, inner = " " * indent, " " * (indent + 4)
    text = _dumps(value)[2:-2]  # '1, 2], [3, 4'
    rows = text.split("], [")
    body = f"\n{inner[:-2]}],\n{inner[:-2]}[\n{inner}".join(
        r.replace(", ", f",\n{inner}") for r in rows
    )
    return f"[\n{pad}  [\n{inner}{body}\n{pad}  ]\n{pad}]"


def _records(value: list, indent: int) -> str:
    """A list of objects: one template when they share their keys and hold plain values or
    text, else the general path."""
    pad, inner = " " * indent, " " * (indent + 4)
    keys = list(value[0])
    columns = [[v.get(k) for v in value] for k in keys]
    if not keys or any(list(v) != keys for v in value) or not all(map(_scalars, columns)):
        return "[\n" + ",\n".join(f"{pad}  {indented(v, indent + 2)}" for v in value) + f"\n{pad}]"
    lines = ",\n".join(f"{inner}{_dumps(k).replace('%', '%%')}: %s" for k in keys)
    template = f"{pad}  {{\n{lines}\n{pad}  }}"
    rows = zip(*map(_encoded, columns), strict=True)
    return "[\n" + ",\n".join(template % row for row in rows) + f"\n{pad}]"


def _scalars(values: list) -> bool:
    return set(map(type, values)) <= _PLAIN | {str}


def _encoded(values: list) -> list[str]:
    """Each scalar's JSON text."""
    if set(map(type, values)) <= _PLAIN:
        return _dumps(values)[1:-1].split(", ")
    return list(map(_dumps, values))
