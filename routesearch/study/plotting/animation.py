"""The rigid body moving along a route as an animation: an animated GIF, or MP4 where an encoder is.

One frame per given orientation, drawn by :func:`.bodies.plot_rigid_body`. GIFs come out
byte-identical for the same input (Pillow, no timestamps). MP4 needs an
ffmpeg executable: the one the ``imageio-ffmpeg`` package ships, or ``ffmpeg`` on the PATH;
:func:`mp4_encoder` says which, or None.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import tempfile
from collections.abc import Sequence
from fractions import Fraction
from typing import IO

import numpy as np

from routesearch.errors import InvalidInputError, RouteSearchError, shown
from routesearch.study.plotting.bodies import plot_rigid_body
from routesearch.study.plotting.style import check_matrices, pyplot

__all__ = [
    "ANIMATION_FORMATS",
    "GIF_DELAY_S",
    "MP4_FPS",
    "frame_delays_ms",
    "mp4_encoder",
    "save_body_animation",
]

#: Formats :func:`save_body_animation` writes (``html`` is the interactive view, elsewhere).
ANIMATION_FORMATS = ("gif", "mp4")
#: Shortest and longest time a GIF frame is shown (s): the format counts whole centiseconds, at
#: most 65,535, and browsers show a delay under 20 ms as 100 ms.
GIF_DELAY_S = (0.02, 655.35)
#: Frame rates (frames per second) an MP4 is written at: below or above these players differ.
MP4_FPS = (0.1, 240.0)


def frame_delays_ms(frames: int, fps: float, fmt: str = "gif") -> list[int] | None:
    """How long each frame is shown so that frame k starts at ``k / fps`` s (GIF), or None (an
    MP4 has a constant rate).

    GIF delays are whole centiseconds: they are rounded on the running total, so that the
    animation lasts ``frames / fps`` to within 10 ms however many frames it has.

    Raises
    ------
    InvalidInputError
        ``fps`` is not a rate the format plays as asked (:data:`GIF_DELAY_S`, :data:`MP4_FPS`);
        ``param`` is ``"fps"``.

    Examples
    --------
    >>> frame_delays_ms(4, 40 / 3)  # 75 ms a frame: 70 or 80 ms, 300 ms in all
    [80, 70, 70, 80]
    """
    import math

    rate = float(fps)
    lo, hi = (1 / GIF_DELAY_S[1], 1 / GIF_DELAY_S[0]) if fmt == "gif" else MP4_FPS
    if not (math.isfinite(rate) and lo <= rate <= hi):
        what = (
            f"a GIF frame is shown {GIF_DELAY_S[0]:g} to {GIF_DELAY_S[1]:g} s"
            if fmt == "gif"
            else f"an MP4 plays {MP4_FPS[0]:g} to {MP4_FPS[1]:g} frames per second"
        )
        raise InvalidInputError(
            f"a frame every {1 / rate:.6g} s ({rate:.6g} frames per second) cannot be played "
            f"as asked: {what}",
            param="fps",
        )
    if fmt != "gif":
        return None
    starts = [round(k * 100 / rate) for k in range(frames + 1)]
    return [10 * (b - a) for a, b in zip(starts[:-1], starts[1:], strict=True)]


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
    target: str | os.PathLike | IO[bytes],
    *,
    fmt: str = "gif",
    fps: float = 16,
    size_px: int = 520,
    titles: Sequence[str] | None = None,
    suptitle: str | None = None,
) -> int:
    """Write an animation of the rigid body through the given orientations (one per frame).

    Parameters
    ----------
    matrices : array_like, shape (frames, 3, 3)
        Rotation matrices (body to space), one per frame.
    target : path or binary file object
        Where the bytes go (a file object lets the caller write atomically).
    fmt : {"gif", "mp4"}
    fps : float
        Frames per second, as played: a GIF's frame k starts at ``k / fps`` s (to within 10 ms,
        :func:`frame_delays_ms`), an MP4 runs at exactly this rate; a rate the format cannot
        play is refused, never rounded.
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
        ``fmt`` is not gif or mp4, ``fps`` cannot be played in it (:func:`frame_delays_ms`), or
        mp4 was asked for and no encoder exists (see :func:`mp4_encoder`).

    Examples
    --------
    >>> import io
    >>> buf = io.BytesIO()
    >>> save_body_animation(np.stack([np.eye(3)] * 2), buf, size_px=120)
    2
    >>> buf.getvalue()[:6]
    b'GIF89a'
    """
    if fmt not in ANIMATION_FORMATS:
        raise InvalidInputError(f"expected gif or mp4, got {shown(fmt)}", param="fmt")
    m = check_matrices(matrices)
    delays = frame_delays_ms(len(m), fps, fmt)  # refused before any frame is drawn
    if titles is not None and len(titles) != len(m):
        raise InvalidInputError("expected one title per frame", param="titles")
    exe = mp4_encoder() if fmt == "mp4" else None
    if fmt == "mp4" and exe is None:
        raise InvalidInputError(
            "no MP4 encoder: install the 'imageio-ffmpeg' package or ffmpeg, "
            "or write a .gif or .html instead",
            param="fmt",
        )
    frames = _frames(m, size_px=size_px, titles=titles, suptitle=suptitle)
    if fmt == "gif":
        frames[0].save(
            target,
            format="GIF",
            save_all=True,
            append_images=frames[1:],
            duration=delays,
            loop=0,
        )
    elif exe is not None:
        _write_mp4(frames, target, exe=exe, fps=fps)
    return len(frames)


def _frames(m: np.ndarray, *, size_px: int, titles, suptitle) -> list:
    """Each orientation drawn as an RGB picture (Pillow images)."""
    from PIL import Image

    plt = pyplot()
    dpi = 100
    fig = plt.figure(figsize=(size_px / dpi, 1.05 * size_px / dpi), dpi=dpi)
    ax = fig.add_subplot(projection="3d")
    if suptitle:
        fig.suptitle(suptitle, fontsize=10)
    frames = []
    try:
        for i in range(len(m)):
            ax.cla()
            plot_rigid_body(m[i], ax, title=None if titles is None else titles[i])
            fig.canvas.draw()
            rgba = np.asarray(fig.canvas.buffer_rgba())
            frames.append(Image.fromarray(rgba[..., :3].copy(), "RGB"))
    finally:
        plt.close(fig)
    return frames


def _write_mp4(frames: list, target, *, exe: str, fps: float) -> None:
    """H.264 in an MP4 container through ffmpeg (it needs a seekable file: a temporary one)."""
    w, h = frames[0].size
    w2, h2 = w - w % 2, h - h % 2  # yuv420p wants even sizes
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "a.mp4")
        cmd = [exe, "-loglevel", "error", "-y", "-f", "rawvideo", "-pix_fmt", "rgb24"]
        rate = Fraction(fps).limit_denominator(100_000)  # ffmpeg takes a rational rate
        cmd += ["-s", f"{w2}x{h2}", "-r", f"{rate.numerator}/{rate.denominator}", "-i", "pipe:0"]
        cmd += ["-c:v", "libx264", "-pix_fmt", "yuv420p", "-f", "mp4", out]
        raw = b"".join(f.crop((0, 0, w2, h2)).tobytes() for f in frames)
        proc = subprocess.run(cmd, input=raw, capture_output=True, check=False)
        if proc.returncode != 0:
            msg = proc.stderr.decode("utf-8", "replace").strip().splitlines()
            raise RouteSearchError(f"ffmpeg failed: {msg[-1] if msg else proc.returncode}")
        with open(out, "rb") as fh:
            data = fh.read()
    if hasattr(target, "write"):
        target.write(data)
    else:
        with open(target, "wb") as fh:
            fh.write(data)
