"""What every result object shares: it prints, serialises and tabulates itself.

A result is a dataclass with

* ``summary()`` -> str: the text the command line prints, nothing assembled in the CLI;
* ``to_dict()`` -> dict: JSON-ready (numpy arrays become lists, numpy scalars Python numbers),
  what ``--json`` prints;
* ``to_frame()`` -> :class:`pandas.DataFrame`: one row per item where the result is tabular,
  else one row of its scalar fields. pandas is imported only when a frame is asked for.

Like :mod:`routesearch.errors`, this module sits below every layer and imports none of them.
"""

from __future__ import annotations

import dataclasses
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:  # pragma: no cover
    import pandas as pd

__all__ = ["Result", "jsonable"]


def jsonable(obj: Any) -> Any:
    """``obj`` with numpy arrays, numpy scalars, tuples and dataclasses made JSON-ready.

    Examples
    --------
    >>> jsonable({"a": np.arange(3), "b": np.float64(0.5), "c": (1, 2)})
    {'a': [0, 1, 2], 'b': 0.5, 'c': [1, 2]}
    """
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        return jsonable(dataclasses.asdict(obj))
    if isinstance(obj, dict):
        return {(k if isinstance(k, str) else str(k)): jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return jsonable(obj.tolist())
    if isinstance(obj, np.generic):
        return obj.item()
    return obj


class Result:
    """Mixin for result dataclasses: ``summary``, ``to_dict``, ``to_frame`` and ``str``."""

    def summary(self) -> str:
        """The text the command line prints for this result."""
        raise NotImplementedError(f"{type(self).__name__} does not define summary()")

    def to_dict(self) -> dict:
        """JSON-ready dictionary of the result's fields."""
        return jsonable(dataclasses.asdict(self))  # type: ignore[call-overload]

    def rows(self) -> list[dict]:
        """The rows of :meth:`to_frame`; tabular results override this."""
        d = self.to_dict()
        return [{k: v for k, v in d.items() if not isinstance(v, (list, dict))}]

    def to_frame(self) -> pd.DataFrame:
        """The result as a :class:`pandas.DataFrame` (one row per item, see :meth:`rows`)."""
        import pandas as pd

        return pd.DataFrame(self.rows())

    def __str__(self) -> str:
        return self.summary()
