"""The rigid body moving along a route as an animation: an animated GIF, or MP4 where an encoder is.

One frame per given orientation, drawn by :func:`.bodies.plot_rigid_body`.
GIF frames come out byte-identical for the same input (Pillow, no timestamps). MP4 needs an
ffmpeg executable: the one the ``imageio-ffmpeg`` package ships, or ``ffmpeg`` on the PATH;
:func:`mp4_encoder` says which, or None.
"""

from __future__ import annotations

import os
import shutil
from collections.abc import Sequence

from routesearch.errors import InvalidInputError
from routesearch.study.plotting.bodies import plot_rigid_body
from routesearch.study.plotting.style import check_matrices, pyplot

__all__ = ["ANIMATION_FORMATS", "mp4_encoder", "save_body_animation"]

#: Formats :func:`save_body_animation` writes (``html`` is the interactive view, elsewhere).
ANIMATION_FORMATS = ("gif", "mp4")


def mp4_encoder() -> str | None:
    """Path of an ffmpeg executable that can write MP4, or None if there is none.

    Examples
    --------
    >>> enc = mp4_encoder()
    >>> enc is None or os.path.exists(enc)
    True
    """
    try:
        import imageio_ffmpeg
    except ImportError:
        return shutil.which("ffmpeg")
    try:
        return imageio_ffmpeg.get_ffmpeg_exe()
    except RuntimeError:  # the package without its binary
        return shutil.which("ffmpeg")


def save_body_animation(
    matrices,
    path: str | os.PathLike,
    *,
    fmt: str = "gif",
    fps: int = 16,
    size_px: int = 520,
    titles: Sequence[str] | None = None,
    suptitle: str | None = None,
) -> int:
    """Write an animation of the rigid body through the given orientations (one per frame).

    The file is written exactly where ``path`` says (callers that want atomic replacement pass
    a temporary path).

    Parameters
    ----------
    matrices : array_like, shape (frames, 3, 3)
        Rotation matrices (body to space), one per frame.
    path : path-like
    fmt : {"gif", "mp4"}
    fps : int
        Frames per second.
    size_px : int
        Width of the picture in pixels (the height is 5 % more, for the title).
    titles : sequence of str, optional
        One title per frame.
    suptitle : str, optional

    Returns
    -------
    int
        Number of frames written.

    Raises
    ------
    InvalidInputError
        ``fmt`` is not gif or mp4, or mp4 was asked for and no encoder exists (see
        :func:`mp4_encoder`).
    """
    plt = pyplot()
    import matplotlib
    from matplotlib.animation import FFMpegWriter, FuncAnimation, PillowWriter

    if fmt not in ANIMATION_FORMATS:
        raise InvalidInputError(f"fmt: expected gif or mp4, got {fmt!r}")
    m = check_matrices(matrices)
    if titles is not None and len(titles) != len(m):
        raise InvalidInputError("titles: expected one title per frame")
    dpi = 100
    fig = plt.figure(figsize=(size_px / dpi, 1.05 * size_px / dpi))
    ax = fig.add_subplot(projection="3d")
    if suptitle:
        fig.suptitle(suptitle, fontsize=10)

    def draw(i):
        ax.cla()
        plot_rigid_body(m[i], ax, title=None if titles is None else titles[i])
        return ()

    anim = FuncAnimation(fig, draw, frames=len(m), blit=False)
    try:
        if fmt == "gif":
            anim.save(str(path), writer=PillowWriter(fps=fps), dpi=dpi)
        else:
            exe = mp4_encoder()
            if exe is None:
                raise InvalidInputError(
                    "no MP4 encoder: install the 'imageio-ffmpeg' package or ffmpeg, "
                    "or write a .gif or .html instead"
                )
            with matplotlib.rc_context({"animation.ffmpeg_path": exe}):
                writer = FFMpegWriter(fps=fps, codec="libx264", extra_args=["-pix_fmt", "yuv420p"])
                anim.save(str(path), writer=writer, dpi=dpi)
    finally:
        plt.close(fig)
    return len(m)
