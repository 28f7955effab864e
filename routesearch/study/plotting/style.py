"""What every figure shares: the backend, the body-axis colours, input checks, reproducible saving.

matplotlib is imported inside the functions (with the non-interactive Agg backend), so the rest
of routesearch never needs it. :func:`save_figure` writes PNG, SVG or PDF whose bytes depend only
on the drawing: no timestamps, no software tags, and SVG element ids from a fixed salt.
"""

from __future__ import annotations

import os
from typing import IO

import numpy as np

from routesearch.errors import InvalidInputError, shown

__all__ = [
    "AXIS_COLOURS",
    "AXIS_NAMES",
    "DEFAULT_DPI",
    "FIGURE_FORMATS",
    "check_matrices",
    "figure_format",
    "pyplot",
    "save_figure",
]

#: Colours of the body axes Ox1, Ox2, Ox3 (the paper's Fig. 2): red, green, blue.
AXIS_COLOURS: tuple[str, str, str] = ("tab:red", "tab:green", "tab:blue")
AXIS_NAMES: tuple[str, str, str] = ("Ox1", "Ox2", "Ox3")
#: Formats :func:`save_figure` writes.
FIGURE_FORMATS: tuple[str, ...] = ("png", "svg", "pdf")
#: PNG resolution: twice the usual 100 dpi, so figures stay sharp on high-density screens.
DEFAULT_DPI = 200
#: Salt of the ids in matplotlib's SVG output; fixed, so the same drawing gives the same bytes.
SVG_HASHSALT = "routesearch"

_METADATA = {
    "png": {"Software": None},
    "svg": {"Date": None, "Creator": None},
    "pdf": {"CreationDate": None, "ModDate": None, "Producer": None, "Creator": None},
}


def pyplot():
    """matplotlib.pyplot on the Agg backend (switched only if another one is active).

    Examples
    --------
    >>> pyplot().get_backend().lower()
    'agg'
    """
    import matplotlib

    if matplotlib.get_backend().lower() != "agg":
        matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    return plt


def check_matrices(m, name: str = "matrices") -> np.ndarray:
    """Rotation matrices as a float64 array of shape (n, 3, 3) (a single (3, 3) becomes n = 1).

    Examples
    --------
    >>> check_matrices(np.eye(3)).shape
    (1, 3, 3)
    """
    arr = np.asarray(m, dtype=np.float64)
    if arr.ndim == 2:
        arr = arr[None]
    if arr.ndim != 3 or arr.shape[1:] != (3, 3):
        raise InvalidInputError(f"expected shape (n, 3, 3), got {arr.shape}", param=name)
    return arr


def figure_format(path: str | os.PathLike) -> str:
    """The figure format named by a file's suffix (``png``, ``svg`` or ``pdf``).

    Examples
    --------
    >>> figure_format("route.SVG")
    'svg'
    """
    suffix = os.path.splitext(os.fspath(path))[1].lower().lstrip(".")
    if suffix not in FIGURE_FORMATS:
        raise InvalidInputError(
            f"figure file {shown(os.fspath(path))}: expected a name ending in "
            + ", ".join(f".{f}" for f in FIGURE_FORMATS),
            param="path",
        )
    return suffix


def save_figure(fig, target: str | os.PathLike | IO[bytes], *, fmt: str, dpi: int = DEFAULT_DPI):
    """Save ``fig`` reproducibly (same drawing, same bytes) and close it.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
    target : path or binary file object
    fmt : {"png", "svg", "pdf"}
    dpi : int
        Resolution of PNG output (SVG and PDF are vector graphics).

    Examples
    --------
    >>> import io
    >>> plt = pyplot()
    >>> fig, ax = plt.subplots()
    >>> _ = ax.plot([0, 1], [0, 1])
    >>> a, b = io.BytesIO(), io.BytesIO()
    >>> save_figure(fig, a, fmt="svg")
    >>> fig, ax = plt.subplots()
    >>> _ = ax.plot([0, 1], [0, 1])
    >>> save_figure(fig, b, fmt="svg")
    >>> a.getvalue() == b.getvalue()
    True
    """
    import matplotlib

    plt = pyplot()
    if fmt not in FIGURE_FORMATS:
        raise InvalidInputError(
            f"expected one of {', '.join(FIGURE_FORMATS)}, got {shown(fmt)}", param="fmt"
        )
    with matplotlib.rc_context({"svg.hashsalt": SVG_HASHSALT, "svg.fonttype": "path"}):
        fig.savefig(
            target,
            format=fmt,
            dpi=dpi,
            metadata=_METADATA[fmt],
            bbox_inches="tight",  # no empty margins (deterministic, like the drawing)
            pad_inches=0.06,
        )
    plt.close(fig)
