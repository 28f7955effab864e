"""Traces of the body axes on the unit sphere S² (the paper's Fig. 2), one panel or one per axis.

Where two traces run along the same arc (on the 24-cell route the axes take turns on the same
great circles), the later one would hide the earlier: the traces are drawn in fixed order with
decreasing widths (Ox1 widest, Ox3 thinnest), so every colour stays visible.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from routesearch.study.plotting.style import AXIS_COLOURS, AXIS_NAMES, check_matrices, pyplot

__all__ = ["TRACE_WIDTHS", "plot_axis_trace_panels", "plot_axis_traces"]

#: Line widths of the Ox1, Ox2, Ox3 traces (points): widest first, so overlaps show all three.
TRACE_WIDTHS = (3.4, 2.1, 1.0)


def _sphere_wireframe(ax) -> None:
    u = np.linspace(0, 2 * np.pi, 37)
    v = np.linspace(0, np.pi, 19)
    x = np.outer(np.cos(u), np.sin(v))
    y = np.outer(np.sin(u), np.sin(v))
    z = np.outer(np.ones_like(u), np.cos(v))
    ax.plot_wireframe(x, y, z, color="0.86", linewidth=0.3, rstride=2, cstride=2, zorder=0)


def _sphere_axes(ax, *, ticks: bool) -> None:
    ax.set(xlim=(-1, 1), ylim=(-1, 1), zlim=(-1, 1))
    ax.set_box_aspect((1, 1, 1))
    for axis, name in zip((ax.xaxis, ax.yaxis, ax.zaxis), "XYZ", strict=True):
        axis.set_ticks([-0.5, 0, 0.5] if ticks else [])
        axis.set_label_text(name)
        axis.labelpad = -4 if ticks else -12
    ax.tick_params(labelsize=8, pad=0)
    ax.view_init(elev=22, azim=40)


def plot_axis_traces(
    matrices,
    ax=None,
    *,
    node_matrices=None,
    title: str | None = None,
    axes_shown: Sequence[int] = (0, 1, 2),
    widths: Sequence[float] = TRACE_WIDTHS,
    node_size: float = 18,
    ticks: bool = True,
    legend: bool = True,
):
    """Traces of the body axes Ox1 (red), Ox2 (green), Ox3 (blue) on the unit sphere S².

    Parameters
    ----------
    matrices : array_like, shape (n, 3, 3)
        Rotation matrices sampled densely along the motion (body to space).
    ax : Axes3D, optional
    node_matrices : array_like, shape (m, 3, 3), optional
        Orientations at the route's nodes, marked with dots.
    title : str, optional
    axes_shown : sequence of int
        Which body axes to draw (0 = Ox1, 1 = Ox2, 2 = Ox3).
    widths : sequence of 3 floats
        Line width of each axis's trace.
    node_size : float
        Marker area of the node dots.
    ticks : bool
        Ticks at −½, 0, ½ (away from the box corners, where ±1 collide); False: none.
    legend : bool

    Returns
    -------
    Axes3D

    Examples
    --------
    >>> t = np.linspace(0, np.pi / 2, 20)
    >>> rz = np.array([[[np.cos(a), -np.sin(a), 0], [np.sin(a), np.cos(a), 0], [0, 0, 1]]
    ...                for a in t])
    >>> ax = plot_axis_traces(rz, title="about z")
    >>> [line.get_label() for line in ax.lines]
    ['Ox1', 'Ox2', 'Ox3']
    """
    plt = pyplot()
    m = check_matrices(matrices)
    if ax is None:
        fig = plt.figure(figsize=(7.2, 7.2))
        ax = fig.add_subplot(projection="3d")
    ax.computed_zorder = False  # draw in the order given: wide traces under narrow ones
    _sphere_wireframe(ax)
    for k in axes_shown:
        ax.plot(
            *m[:, :, k].T,
            color=AXIS_COLOURS[k],
            linewidth=widths[k],
            label=AXIS_NAMES[k],
            solid_capstyle="round",
            zorder=1 + k,
        )
    if node_matrices is not None:
        nm = check_matrices(node_matrices, "node_matrices")
        for k in axes_shown:
            ax.scatter(
                *nm[:, :, k].T,
                color=AXIS_COLOURS[k],
                s=node_size,
                depthshade=False,
                edgecolors="k",
                linewidths=0.4,
                zorder=5,
            )
    _sphere_axes(ax, ticks=ticks)
    if legend:
        ax.legend(loc="upper left", fontsize=9, frameon=False)
    if title is not None:
        ax.set_title(title, fontsize=10)
    return ax


def plot_axis_trace_panels(
    matrices, *, node_matrices=None, suptitle: str | None = None, fig=None, linewidth: float = 0.6
):
    """One sphere per body axis, side by side: readable where one panel would overplot.

    Parameters
    ----------
    matrices : array_like, shape (n, 3, 3)
    node_matrices : array_like, shape (m, 3, 3), optional
    suptitle : str, optional
    fig : matplotlib.figure.Figure, optional
    linewidth : float
        Width of every trace (long routes want thin lines).

    Returns
    -------
    ndarray of Axes3D, shape (3,)

    Examples
    --------
    >>> axes = plot_axis_trace_panels(np.stack([np.eye(3)] * 3))
    >>> [a.get_title() for a in axes]
    ['Ox1', 'Ox2', 'Ox3']
    """
    plt = pyplot()
    m = check_matrices(matrices)
    if fig is None:
        fig = plt.figure(figsize=(15, 5.6))
    axes = []
    for k in range(3):
        ax = fig.add_subplot(1, 3, k + 1, projection="3d")
        plot_axis_traces(
            m,
            ax,
            node_matrices=node_matrices,
            axes_shown=(k,),
            widths=(linewidth,) * 3,
            node_size=4,
            ticks=False,
            legend=False,
            title=AXIS_NAMES[k],
        )
        axes.append(ax)
    if suptitle:
        fig.suptitle(suptitle, fontsize=11)
    fig.subplots_adjust(left=0.0, right=1.0, bottom=0.0, top=0.88, wspace=0.0)
    return np.array(axes, dtype=object)
