"""Matplotlib figures for the report: rigid bodies, axis traces, motion profiles, heat maps, graphs.

Compute and render apart: every function takes data that other modules computed (rotation
matrices, angles, graphs) and only draws it. Each takes ``ax=None`` (or ``axes=None`` / ``fig=None``
for multi-panel figures), draws into it or into a new figure, and returns the axes. matplotlib is
imported inside the functions, with the non-interactive Agg backend, so the rest of routesearch
never needs it.

Body axes are coloured as in the paper's Fig. 2: Ox1 red, Ox2 green, Ox3 blue. A rotation matrix
``R`` maps body coordinates to space coordinates (``r = R r0``), so body axis ``k`` in space is the
column ``R[:, k]`` (the row ``k`` of the paper's direction-cosine matrix ``Q = Rᵀ``).
"""

from __future__ import annotations

import os
from collections.abc import Sequence

import numpy as np

__all__ = [
    "AXIS_COLOURS",
    "plot_angle_heatmap",
    "plot_axis_traces",
    "plot_body_grid",
    "plot_motion_profile",
    "plot_rigid_body",
    "plot_route_graph",
    "save_body_animation",
]

#: Colours of the body axes Ox1, Ox2, Ox3 (the paper's Fig. 2).
AXIS_COLOURS: tuple[str, str, str] = ("tab:red", "tab:green", "tab:blue")

#: Half-extents of the drawn box along the body axes: unequal so that no symmetry of the box
#: hides a rotation.
BOX_HALF = (0.75, 0.45, 0.22)


def _pyplot():
    import matplotlib

    # Only switch when nothing has been drawn yet; tests and notebooks may have chosen already.
    if matplotlib.get_backend().lower() != "agg":
        matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    return plt


def _check_matrices(m, name: str = "matrices") -> np.ndarray:
    arr = np.asarray(m, dtype=np.float64)
    if arr.ndim == 2:
        arr = arr[None]
    if arr.ndim != 3 or arr.shape[1:] != (3, 3):
        raise ValueError(f"Expected {name} of shape (n, 3, 3), got {arr.shape}")
    return arr


def _box_faces(matrix: np.ndarray, half=BOX_HALF) -> list[np.ndarray]:
    """The six faces of the body box rotated into space, each a (4, 3) array of corners."""
    hx, hy, hz = half
    corners = np.array(
        [[sx * hx, sy * hy, sz * hz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]
    )
    world = corners @ matrix.T
    # Corner index = 4*ix + 2*iy + iz; each face fixes one coordinate, corners in cyclic order.
    faces = [
        [0, 1, 3, 2],
        [4, 5, 7, 6],  # x = -hx, +hx
        [0, 1, 5, 4],
        [2, 3, 7, 6],  # y = -hy, +hy
        [0, 2, 6, 4],
        [1, 3, 7, 5],  # z = -hz, +hz
    ]
    return [world[f] for f in faces]


def plot_rigid_body(matrix, ax=None, *, title: str | None = None, half=BOX_HALF):
    """Draw a box with its body axes Ox1, Ox2, Ox3 at the orientation ``matrix``.

    Parameters
    ----------
    matrix : array_like, shape (3, 3)
        Rotation matrix ``R`` (body to space, ``r = R r0``).
    ax : mpl_toolkits.mplot3d.Axes3D, optional
        Axes to draw into; a new figure is made if omitted.
    title : str, optional
    half : tuple of 3 floats
        Half-extents of the box along the body axes.

    Returns
    -------
    Axes3D

    Examples
    --------
    >>> ax = plot_rigid_body(np.eye(3), title="identity")
    >>> ax.get_title()
    'identity'
    """
    plt = _pyplot()
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    r = _check_matrices(matrix, "matrix")[0]
    if ax is None:
        fig = plt.figure(figsize=(3, 3))
        ax = fig.add_subplot(projection="3d")
    # Faces coloured by the body axis they are normal to, so the body's own frame is readable
    # even where the arrows are hidden behind it.
    face_colours = [AXIS_COLOURS[k // 2] for k in range(6)]
    poly = Poly3DCollection(
        _box_faces(r, half), facecolors=face_colours, edgecolors="k", linewidths=0.5, alpha=0.25
    )
    ax.add_collection3d(poly)
    for k in range(3):
        tip = r[:, k] * 1.15
        ax.quiver(0, 0, 0, *tip, color=AXIS_COLOURS[k], linewidth=2, arrow_length_ratio=0.15)
        ax.text(*(tip * 1.12), f"x{k + 1}", color=AXIS_COLOURS[k], fontsize=8)
    # Fixed space axes as faint lines, so consecutive panels compare against the same frame.
    for k in range(3):
        e = np.zeros(3)
        e[k] = 1.3
        ax.plot(*np.stack([-e, e]).T, color="0.75", linewidth=0.6)
    lim = 1.3
    ax.set(xlim=(-lim, lim), ylim=(-lim, lim), zlim=(-lim, lim))
    ax.set_box_aspect((1, 1, 1))
    ax.set_xlabel("X", fontsize=7, labelpad=-12)
    ax.set_ylabel("Y", fontsize=7, labelpad=-12)
    ax.set_zlabel("Z", fontsize=7, labelpad=-12)
    ax.tick_params(labelsize=0, length=0)
    ax.set_xticklabels([])
    ax.set_yticklabels([])
    ax.set_zticklabels([])
    ax.view_init(elev=20, azim=35)
    if title is not None:
        ax.set_title(title, fontsize=9)
    return ax


def plot_body_grid(
    matrices, *, titles: Sequence[str] | None = None, ncols: int = 4, fig=None, suptitle=None
):
    """The rigid body at each of several orientations, one 3D panel each (the paper's Fig. 1).

    Parameters
    ----------
    matrices : array_like, shape (n, 3, 3)
        Rotation matrices, one per panel, in reading order.
    titles : sequence of str, optional
        Panel titles (e.g. ``"k=0: λ(1)"``).
    ncols : int
        Panels per row.
    fig : matplotlib.figure.Figure, optional
    suptitle : str, optional

    Returns
    -------
    ndarray of Axes3D, shape (n,)

    Examples
    --------
    >>> axes = plot_body_grid(np.stack([np.eye(3)] * 2), titles=["a", "b"], ncols=2)
    >>> [a.get_title() for a in axes]
    ['a', 'b']
    """
    plt = _pyplot()
    m = _check_matrices(matrices)
    n = len(m)
    nrows = -(-n // ncols)
    if fig is None:
        fig = plt.figure(figsize=(2.6 * ncols, 2.7 * nrows + 0.4))
    axes = []
    for i in range(n):
        ax = fig.add_subplot(nrows, ncols, i + 1, projection="3d")
        plot_rigid_body(m[i], ax, title=None if titles is None else titles[i])
        axes.append(ax)
    if suptitle:
        fig.suptitle(suptitle, fontsize=11)
    fig.subplots_adjust(left=0.01, right=0.99, bottom=0.01, top=0.9, wspace=0.02, hspace=0.12)
    return np.array(axes, dtype=object)


def _sphere_wireframe(ax) -> None:
    u = np.linspace(0, 2 * np.pi, 37)
    v = np.linspace(0, np.pi, 19)
    x = np.outer(np.cos(u), np.sin(v))
    y = np.outer(np.sin(u), np.sin(v))
    z = np.outer(np.ones_like(u), np.cos(v))
    ax.plot_wireframe(x, y, z, color="0.85", linewidth=0.3, rstride=2, cstride=2)


def plot_axis_traces(
    matrices,
    ax=None,
    *,
    node_matrices=None,
    title: str | None = None,
    linewidth: float = 1.2,
    axes_shown: Sequence[int] = (0, 1, 2),
    node_size: float = 12,
):
    """Traces of the body axes Ox1 (red), Ox2 (green), Ox3 (blue) on the unit sphere S².

    Parameters
    ----------
    matrices : array_like, shape (n, 3, 3)
        Rotation matrices sampled densely along the motion.
    ax : Axes3D, optional
    node_matrices : array_like, shape (m, 3, 3), optional
        Orientations at the route's nodes, marked with dots.
    title : str, optional
    linewidth : float
    axes_shown : sequence of int
        Which body axes to draw (0 = Ox1, 1 = Ox2, 2 = Ox3); one per panel helps on long routes.
    node_size : float
        Marker size of the node dots.

    Returns
    -------
    Axes3D

    Examples
    --------
    >>> t = np.linspace(0, np.pi / 2, 20)
    >>> rz = np.array([[[np.cos(a), -np.sin(a), 0], [np.sin(a), np.cos(a), 0], [0, 0, 1]]
    ...                for a in t])
    >>> ax = plot_axis_traces(rz, title="about z")
    >>> len(ax.lines)
    3
    """
    plt = _pyplot()
    m = _check_matrices(matrices)
    if ax is None:
        fig = plt.figure(figsize=(6, 6))
        ax = fig.add_subplot(projection="3d")
    _sphere_wireframe(ax)
    for k in axes_shown:
        ax.plot(*m[:, :, k].T, color=AXIS_COLOURS[k], linewidth=linewidth, label=f"Ox{k + 1}")
    if node_matrices is not None:
        nm = _check_matrices(node_matrices, "node_matrices")
        for k in axes_shown:
            ax.scatter(*nm[:, :, k].T, color=AXIS_COLOURS[k], s=node_size, depthshade=False)
    ax.set(xlim=(-1, 1), ylim=(-1, 1), zlim=(-1, 1), xlabel="X", ylabel="Y", zlabel="Z")
    ax.set_box_aspect((1, 1, 1))
    ax.view_init(elev=22, azim=40)
    ax.legend(loc="upper left", fontsize=8)
    if title is not None:
        ax.set_title(title, fontsize=10)
    return ax


def plot_motion_profile(
    t,
    angle,
    speed,
    acceleration,
    axes=None,
    *,
    node_times=None,
    angle_label: str = "rotation angle (rad)",
    extra_angle=None,
    extra_angle_label: str | None = None,
    title: str | None = None,
):
    """Angle, angular speed and angular acceleration against time, three stacked panels.

    Parameters
    ----------
    t : array_like, shape (n,)
        Time samples.
    angle, speed, acceleration : array_like, shape (n,)
        Angle (rad), |ω| (rad/s) and |ε| (rad/s²) at ``t`` (s).
    axes : sequence of 3 Axes, optional
    node_times : array_like, optional
        Times of the route's nodes, drawn as faint vertical lines.
    angle_label : str
    extra_angle : array_like, shape (n,), optional
        A second angle curve drawn dashed in the first panel.
    extra_angle_label : str, optional
    title : str, optional

    Returns
    -------
    ndarray of Axes, shape (3,)

    Examples
    --------
    >>> t = np.linspace(0, 1, 11)
    >>> axes = plot_motion_profile(t, t, np.ones(11), np.zeros(11))
    >>> axes[2].get_xlabel()
    'time t (s)'
    """
    plt = _pyplot()
    t = np.asarray(t, dtype=np.float64)
    if axes is None:
        fig, axes = plt.subplots(3, 1, figsize=(8, 7), sharex=True)
    axes = np.asarray(axes, dtype=object)
    series = [
        (angle, angle_label, "tab:purple"),
        (speed, "angular speed |ω| (rad/s)", "tab:orange"),
        (acceleration, "angular acceleration |ε| (rad/s²)", "tab:cyan"),
    ]
    for ax, (y, label, colour) in zip(axes, series, strict=True):
        ax.plot(t, np.asarray(y, dtype=np.float64), color=colour, linewidth=1.3, label=label)
        ax.set_ylabel(label, fontsize=8)
        ax.grid(True, linewidth=0.3)
        if node_times is not None:
            for tk in np.asarray(node_times):
                ax.axvline(tk, color="0.8", linewidth=0.5, zorder=0)
    if extra_angle is not None:
        axes[0].plot(t, extra_angle, "--", color="tab:gray", linewidth=1.0, label=extra_angle_label)
        axes[0].legend(fontsize=7, loc="upper left")
    axes[-1].set_xlabel("time t (s)")
    if title is not None:
        axes[0].set_title(title, fontsize=10)
    return axes


def plot_angle_heatmap(
    angles,
    ax=None,
    *,
    labels: Sequence[str] | None = None,
    symbols=None,
    highlight: Sequence[tuple[int, int]] = (),
    title: str | None = None,
    colorbar: bool = True,
    vmax: float | None = None,
):
    """A matrix of angles (radians) as a heat map, annotated with symbols like ``π/3``.

    Parameters
    ----------
    angles : array_like, shape (n, n)
    ax : Axes, optional
    labels : sequence of str, optional
        Row and column labels.
    symbols : n x n nested sequence of str or None, optional
        Cell annotations; numbers in units of π are shown where a symbol is None.
    highlight : sequence of (row, col), 0-based
        Cells to outline (e.g. where two tables disagree).
    title : str, optional
    colorbar : bool
    vmax : float, optional
        Angle (radians) at the top of the colour scale; give the same value to panels that are
        compared side by side. Default: the largest angle.

    Returns
    -------
    Axes

    Examples
    --------
    >>> ax = plot_angle_heatmap(np.array([[0, 1.0], [1.0, 0]]), labels=["a", "b"])
    >>> [t.get_text() for t in ax.get_xticklabels()]
    ['a', 'b']
    """
    plt = _pyplot()
    from matplotlib.patches import Rectangle

    a = np.asarray(angles, dtype=np.float64)
    n = a.shape[0]
    if ax is None:
        fig, ax = plt.subplots(figsize=(7.5, 6.5))
    top = max(1e-12, float((a.max() if vmax is None else vmax) / np.pi))
    im = ax.imshow(a / np.pi, cmap="viridis", vmin=0.0, vmax=top)
    rgba = im.cmap(im.norm(a / np.pi))
    # Black text on light cells, white on dark ones (relative luminance of the cell colour).
    lum = rgba[..., :3] @ np.array([0.2126, 0.7152, 0.0722])
    for i in range(n):
        for j in range(n):
            s = symbols[i][j] if symbols is not None else None
            text = s if s is not None else f"{a[i, j] / np.pi:.3f}π"
            colour = "k" if lum[i, j] > 0.45 else "w"
            ax.text(j, i, text, ha="center", va="center", fontsize=7, color=colour)
    for i, j in highlight:
        ax.add_patch(Rectangle((j - 0.5, i - 0.5), 1, 1, fill=False, edgecolor="red", lw=2))
    ticks = labels if labels is not None else [str(k + 1) for k in range(n)]
    ax.set_xticks(range(n), ticks, fontsize=8, rotation=90)
    ax.set_yticks(range(n), ticks, fontsize=8)
    ax.set_xlabel("orientation j")
    ax.set_ylabel("orientation i")
    if colorbar:
        cb = ax.figure.colorbar(im, ax=ax, shrink=0.8)
        cb.set_label("angle / π")
    if title is not None:
        ax.set_title(title, fontsize=10)
    return ax


def plot_route_graph(
    graph,
    route: Sequence,
    ax=None,
    *,
    edge_sets: Sequence[tuple[Sequence[tuple], dict, str]] = (),
    title: str | None = None,
    node_labels: dict | None = None,
):
    """A graph on a circle (nodes in label order) with a route drawn on top as numbered arrows.

    Parameters
    ----------
    graph : networkx.Graph
        Nodes to place (in ``sorted`` order round the circle).
    route : sequence of nodes
        Visiting order; drawn thick, with its step numbers.
    ax : Axes, optional
    edge_sets : sequence of (edges, style, legend label)
        Background edges with matplotlib line styles, e.g. the shortest-level edges.
    title : str, optional
    node_labels : dict, optional
        Text for each node (default: the node itself).

    Returns
    -------
    Axes

    Examples
    --------
    >>> import networkx as nx
    >>> ax = plot_route_graph(nx.complete_graph([1, 2, 3]), [1, 2, 3], title="K3")
    >>> ax.get_title()
    'K3'
    """
    plt = _pyplot()
    nodes = sorted(graph.nodes)
    n = len(nodes)
    # Label 1 at the top, clockwise: a fixed layout, the same on every machine.
    ang = np.pi / 2 - 2 * np.pi * np.arange(n) / n
    pos = {v: np.array([np.cos(a), np.sin(a)]) for v, a in zip(nodes, ang, strict=True)}
    if ax is None:
        fig, ax = plt.subplots(figsize=(7, 7))
    for edges, style, label in edge_sets:
        first = True
        for u, v in edges:
            ax.plot(*np.stack([pos[u], pos[v]]).T, **style, label=label if first else None)
            first = False
    first = True
    for k, (u, v) in enumerate(zip(route[:-1], route[1:], strict=True)):
        p, q = pos[u], pos[v]
        ax.annotate(
            "",
            xy=q,
            xytext=p,
            arrowprops={
                "arrowstyle": "-|>",
                "color": "tab:red",
                "lw": 2.2,
                "shrinkA": 14,
                "shrinkB": 14,
            },
        )
        mid = (p + q) / 2
        ax.text(
            *mid,
            str(k + 1),
            color="tab:red",
            fontsize=8,
            ha="center",
            va="center",
            bbox={"boxstyle": "round,pad=0.15", "fc": "w", "ec": "none", "alpha": 0.8},
        )
        if first:
            ax.plot([], [], color="tab:red", lw=2.2, label="route (step numbers)")
            first = False
    xy = np.array([pos[v] for v in nodes])
    colours = ["gold" if v == route[0] else "lightsteelblue" for v in nodes]
    ax.scatter(xy[:, 0], xy[:, 1], s=760, c=colours, edgecolors="k", zorder=3)
    for v in nodes:
        text = node_labels.get(v, str(v)) if node_labels else str(v)
        ax.text(*pos[v], text, ha="center", va="center", fontsize=8, zorder=4)
    ax.set_aspect("equal")
    ax.set_xlim(-1.25, 1.25)
    ax.set_ylim(-1.25, 1.25)
    ax.set_xticks([])
    ax.set_yticks([])
    ax.legend(loc="lower center", bbox_to_anchor=(0.5, -0.1), fontsize=8, ncol=2, frameon=False)
    if title is not None:
        ax.set_title(title, fontsize=10)
    return ax


def save_body_animation(
    matrices,
    path: str | os.PathLike,
    *,
    fps: int = 12,
    dpi: int = 60,
    titles: Sequence[str] | None = None,
    suptitle: str | None = None,
) -> int:
    """Write an animated GIF of the rigid body through the given orientations (one per frame).

    The file is written exactly where ``path`` says (callers wanting atomic replacement pass a
    temporary path; the format is chosen from the ``.gif`` suffix).

    Parameters
    ----------
    matrices : array_like, shape (frames, 3, 3)
    path : path-like ending in ``.gif``
    fps : int
    dpi : int
        Resolution; 60 keeps a 60-frame GIF well under a megabyte.
    titles : sequence of str, optional
        One title per frame.
    suptitle : str, optional

    Returns
    -------
    int
        Number of frames written.
    """
    plt = _pyplot()
    from matplotlib.animation import FuncAnimation, PillowWriter

    m = _check_matrices(matrices)
    fig = plt.figure(figsize=(4, 4.2))
    ax = fig.add_subplot(projection="3d")
    if suptitle:
        fig.suptitle(suptitle, fontsize=9)

    def draw(i):
        ax.cla()
        plot_rigid_body(m[i], ax, title=None if titles is None else titles[i])
        return ()

    anim = FuncAnimation(fig, draw, frames=len(m), blit=False)
    anim.save(str(path), writer=PillowWriter(fps=fps), dpi=dpi)
    plt.close(fig)
    return len(m)
