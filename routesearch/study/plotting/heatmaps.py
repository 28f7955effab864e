"""A matrix of angles as a heat map with a discrete colour scale: one colour per distance level.

Table 1 holds only a handful of distinct angles (0, π/3, π/2, 2π/3); a continuous colour bar
would suggest values in between. Here each distinct value (to ``1e-9``) gets its own colour and
the colour bar has one labelled box per value.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from routesearch.core.quaternions import TOL
from routesearch.study.plotting.style import pyplot

__all__ = ["angle_levels", "plot_angle_heatmap"]


def angle_levels(*matrices) -> np.ndarray:
    """The distinct angles of one or more matrices, ascending (values within 1e-9 merged).

    Examples
    --------
    >>> angle_levels(np.array([[0.0, 1.0], [1.0 + 1e-12, 0.0]])).tolist()
    [0.0, 1.0]
    """
    values = np.sort(np.concatenate([np.asarray(m, dtype=np.float64).ravel() for m in matrices]))
    keep = np.concatenate([[True], np.diff(values) > TOL])
    return values[keep]


def plot_angle_heatmap(
    angles,
    ax=None,
    *,
    labels: Sequence[str] | None = None,
    symbols=None,
    levels=None,
    level_labels: Sequence[str] | None = None,
    highlight: Sequence[tuple[int, int]] = (),
    title: str | None = None,
    colorbar: bool = True,
):
    """A matrix of angles (radians) as a heat map, one colour per level, cells annotated.

    Parameters
    ----------
    angles : array_like, shape (n, n)
    ax : Axes, optional
    labels : sequence of str, optional
        Row and column labels.
    symbols : n x n nested sequence of str or None, optional
        Cell annotations (e.g. ``"π/3"``); the angle in units of π where a symbol is None.
    levels : array_like, optional
        The distinct angles the colours stand for; give the same levels to panels compared side
        by side. Default: the distinct angles of ``angles``.
    level_labels : sequence of str, optional
        Text for each level on the colour bar (default: the angle in units of π).
    highlight : sequence of (row, col), 0-based
        Cells to outline (e.g. where two tables disagree).
    title : str, optional
    colorbar : bool

    Returns
    -------
    Axes

    Examples
    --------
    >>> ax = plot_angle_heatmap(np.array([[0, 1.0], [1.0, 0]]), labels=["a", "b"])
    >>> [t.get_text() for t in ax.get_xticklabels()]
    ['a', 'b']
    """
    plt = pyplot()
    from matplotlib.colors import BoundaryNorm, ListedColormap
    from matplotlib.patches import Rectangle

    a = np.asarray(angles, dtype=np.float64)
    n = a.shape[0]
    lv = angle_levels(a) if levels is None else np.asarray(levels, dtype=np.float64)
    if ax is None:
        fig, ax = plt.subplots(figsize=(7.5, 6.5))
    # Index of each cell's level: a categorical image, colours from viridis at even steps.
    idx = np.abs(a[..., None] - lv).argmin(axis=-1)
    k = len(lv)
    palette = plt.get_cmap("viridis")(np.linspace(0.0, 0.92, k) if k > 1 else [0.5])
    cmap = ListedColormap(palette)
    norm = BoundaryNorm(np.arange(-0.5, k), k)
    im = ax.imshow(idx, cmap=cmap, norm=norm)
    lum = palette[:, :3] @ np.array([0.2126, 0.7152, 0.0722])
    for i in range(n):
        for j in range(n):
            s = symbols[i][j] if symbols is not None else None
            text = s if s is not None else f"{a[i, j] / np.pi:.3f}π"
            colour = "k" if lum[idx[i, j]] > 0.45 else "w"
            ax.text(j, i, text, ha="center", va="center", fontsize=7.5, color=colour)
    for i, j in highlight:
        ax.add_patch(Rectangle((j - 0.5, i - 0.5), 1, 1, fill=False, edgecolor="red", lw=2.2))
    ticks = labels if labels is not None else [str(k + 1) for k in range(n)]
    ax.set_xticks(range(n), ticks, fontsize=8, rotation=90)
    ax.set_yticks(range(n), ticks, fontsize=8)
    ax.set_xlabel("orientation j")
    ax.set_ylabel("orientation i")
    if colorbar:
        cb = ax.figure.colorbar(im, ax=ax, shrink=0.8, ticks=np.arange(k))
        names = level_labels if level_labels is not None else [f"{v / np.pi:.3f}π" for v in lv]
        cb.ax.set_yticklabels(list(names))
        cb.set_label("angle (one colour per value)")
    if title is not None:
        ax.set_title(title, fontsize=10)
    return ax
