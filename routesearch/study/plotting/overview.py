"""One figure of a whole route's motion: axis traces on S², |ω| and |ε| against time, step angles.

What ``routesearch plot ROUTE -o FILE`` draws for any route file. The caller computes the
samples (from :class:`routesearch.motion` objects); this module only draws them.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from routesearch.study.plotting.profiles import plot_motion_profile, plot_step_angles
from routesearch.study.plotting.style import check_matrices, pyplot
from routesearch.study.plotting.traces import plot_axis_traces

__all__ = ["plot_route_overview"]


def plot_route_overview(
    times,
    matrices,
    speed,
    acceleration,
    *,
    node_times,
    step_rotation_angles,
    step_labels: Sequence[str] | None = None,
    title: str | None = None,
):
    """Axis traces (left), angular speed, angular acceleration and step angles (right).

    Parameters
    ----------
    times : array_like, shape (n,)
        Sample times (s).
    matrices : array_like, shape (n, 3, 3)
        Rotation matrices (body to space) at ``times``.
    speed, acceleration : array_like, shape (n,)
        |ω| (rad/s) and |ε| (rad/s²) at ``times``.
    node_times : array_like, shape (m,)
        Times of the route's nodes (the samples nearest to them are marked on the traces).
    step_rotation_angles : array_like, shape (m - 1,)
        SO(3) rotation angle of each step (rad).
    step_labels : sequence of str, optional
    title : str, optional

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> t = np.linspace(0, 1, 21)
    >>> rz = np.array([[[np.cos(a), -np.sin(a), 0], [np.sin(a), np.cos(a), 0], [0, 0, 1]]
    ...                for a in t])
    >>> fig = plot_route_overview(t, rz, np.ones(21), np.zeros(21), node_times=[0, 1],
    ...                           step_rotation_angles=[1.0])
    >>> len(fig.axes) >= 4
    True
    """
    plt = pyplot()
    t = np.asarray(times, dtype=np.float64)
    m = check_matrices(matrices)
    nt = np.asarray(node_times, dtype=np.float64)
    near = np.clip(np.searchsorted(t, nt), 0, len(t) - 1)
    fig = plt.figure(figsize=(13, 7.2))
    grid = fig.add_gridspec(3, 2, width_ratios=(1.05, 1.0), hspace=0.45, wspace=0.12)
    ax3 = fig.add_subplot(grid[:, 0], projection="3d")
    plot_axis_traces(m, ax3, node_matrices=m[near], title="body-axis traces on S²")
    speed_ax = fig.add_subplot(grid[0, 1])
    acc_ax = fig.add_subplot(grid[1, 1], sharex=speed_ax)
    plot_motion_profile(t, None, speed, acceleration, [speed_ax, acc_ax], node_times=nt)
    plot_step_angles(step_rotation_angles, fig.add_subplot(grid[2, 1]), step_labels=step_labels)
    if title:
        fig.suptitle(title, fontsize=11)
    fig.subplots_adjust(left=0.02, right=0.93, top=0.92, bottom=0.1)
    return fig
