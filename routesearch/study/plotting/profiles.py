"""Curves against time and per step: angle, angular speed, angular acceleration, step angles."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from routesearch.study.plotting.style import pyplot

__all__ = ["plot_motion_profile", "plot_step_angles"]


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
        Time samples (s).
    angle, speed, acceleration : array_like, shape (n,)
        Angle (rad), |ω| (rad/s) and |ε| (rad/s²) at ``t``; ``angle`` may be None (two panels
        are then enough: pass two axes).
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
    ndarray of Axes

    Examples
    --------
    >>> t = np.linspace(0, 1, 11)
    >>> axes = plot_motion_profile(t, t, np.ones(11), np.zeros(11))
    >>> axes[2].get_xlabel()
    'time t (s)'
    """
    plt = pyplot()
    t = np.asarray(t, dtype=np.float64)
    series = [
        (angle, angle_label, "tab:purple"),
        (speed, "angular speed |ω| (rad/s)", "tab:orange"),
        (acceleration, "angular acceleration |ε| (rad/s²)", "tab:cyan"),
    ]
    series = [s for s in series if s[0] is not None]
    if axes is None:
        fig, axes = plt.subplots(len(series), 1, figsize=(8, 2.4 * len(series)), sharex=True)
    axes = np.atleast_1d(np.asarray(axes, dtype=object))
    for ax, (y, label, colour) in zip(axes, series, strict=True):
        ax.plot(t, np.asarray(y, dtype=np.float64), color=colour, linewidth=1.4, label=label)
        ax.set_ylabel(label, fontsize=8)
        ax.grid(True, linewidth=0.3)
        if node_times is not None:
            for tk in np.asarray(node_times):
                ax.axvline(tk, color="0.8", linewidth=0.5, zorder=0)
    if extra_angle is not None and angle is not None:
        axes[0].plot(t, extra_angle, "--", color="tab:gray", linewidth=1.0, label=extra_angle_label)
        axes[0].legend(fontsize=7, loc="upper left")
    axes[-1].set_xlabel("time t (s)")
    if title is not None:
        axes[0].set_title(title, fontsize=10)
    return axes


def plot_step_angles(
    rotation_angles,
    ax=None,
    *,
    step_labels: Sequence[str] | None = None,
    title: str | None = None,
):
    """The SO(3) rotation angle of each step of a route, as bars (degrees on the right axis).

    Parameters
    ----------
    rotation_angles : array_like, shape (n_steps,)
        Rotation angle of each step in radians (twice the S³ arc).
    ax : Axes, optional
    step_labels : sequence of str, optional
        A label per step (e.g. ``"3→7"``); step numbers otherwise.
    title : str, optional

    Returns
    -------
    Axes

    Examples
    --------
    >>> ax = plot_step_angles([np.pi / 3, np.pi / 2])
    >>> ax.get_ylabel()
    'rotation angle of the step (rad)'
    """
    plt = pyplot()
    a = np.asarray(rotation_angles, dtype=np.float64).ravel()
    if ax is None:
        fig, ax = plt.subplots(figsize=(8, 2.6))
    x = np.arange(1, len(a) + 1)
    ax.bar(x, a, color="tab:gray", width=0.8 if len(a) < 60 else 1.0)
    ax.set_ylabel("rotation angle of the step (rad)", fontsize=8)
    ax.set_xlabel("step")
    if step_labels is not None and len(a) <= 40:
        ax.set_xticks(x, list(step_labels), fontsize=7, rotation=90)
    ax.set_ylim(0, max(1e-9, float(a.max())) * 1.15)
    right = ax.secondary_yaxis("right", functions=(np.degrees, np.radians))
    right.set_ylabel("degrees", fontsize=8)
    ax.grid(True, axis="y", linewidth=0.3)
    if title is not None:
        ax.set_title(title, fontsize=10)
    return ax
