"""The rigid body drawn as a box with its body axes: one orientation, or a grid of them (Fig. 1).

A rotation matrix ``R`` maps body coordinates to space coordinates (``r = R r0``), so body axis
``k`` in space is the column ``R[:, k]`` (the row ``k`` of the paper's direction-cosine matrix
``Q = Rᵀ``). Box faces are coloured by the body axis they are normal to (Ox1 red, Ox2 green,
Ox3 blue), so the body's own frame reads even where an arrow is hidden behind the box.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from routesearch.study.plotting.style import AXIS_COLOURS, check_matrices, pyplot

__all__ = ["BOX_HALF", "box_faces", "plot_body_grid", "plot_rigid_body"]

#: Half-extents of the drawn box along the body axes: unequal so that no symmetry of the box
#: hides a rotation.
BOX_HALF = (0.75, 0.45, 0.22)


def box_faces(matrix, half=BOX_HALF) -> list[np.ndarray]:
    """The six faces of the body box rotated into space, each a (4, 3) array of corners.

    Faces come in the order x−, x+, y−, y+, z−, z+ (body axes).

    Examples
    --------
    >>> faces = box_faces(np.eye(3), half=(1.0, 2.0, 3.0))
    >>> faces[1][:, 0].tolist()  # the x+ face
    [1.0, 1.0, 1.0, 1.0]
    """
    r = check_matrices(matrix, "matrix")[0]
    hx, hy, hz = half
    corners = np.array(
        [[sx * hx, sy * hy, sz * hz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]
    )
    world = corners @ r.T
    # Corner index = 4*ix + 2*iy + iz; each face fixes one coordinate, corners in cyclic order.
    faces = [[0, 1, 3, 2], [4, 5, 7, 6], [0, 1, 5, 4], [2, 3, 7, 6], [0, 2, 6, 4], [1, 3, 7, 5]]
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
    plt = pyplot()
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    r = check_matrices(matrix, "matrix")[0]
    if ax is None:
        fig = plt.figure(figsize=(3, 3))
        ax = fig.add_subplot(projection="3d")
    face_colours = [AXIS_COLOURS[k // 2] for k in range(6)]
    poly = Poly3DCollection(
        box_faces(r, half), facecolors=face_colours, edgecolors="k", linewidths=0.5, alpha=0.25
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
    plt = pyplot()
    m = check_matrices(matrices)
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
