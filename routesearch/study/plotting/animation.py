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
from typing import IO

import numpy as np

from routesearch.errors import InvalidInputError, RouteSearchError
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
    target: str | os.PathLike | IO[bytes],
    *,
    fmt: str = "gif",
    fps: int = 16,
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
        raise InvalidInputError(f"fmt: expected gif or mp4, got {fmt!r}")
    m = check_matrices(matrices)
    if titles is not None and len(titles) != len(m):
        raise InvalidInputError("titles: expected one title per frame")
    exe = mp4_encoder() if fmt == "mp4" else None
    if fmt == "mp4" and exe is None:
        raise InvalidInputError(
            "no MP4 encoder: install the 'imageio-ffmpeg' package or ffmpeg, "
            "or write a .gif or .html instead"
        )
    frames = _frames(m, size_px=size_px, titles=titles, suptitle=suptitle)
    if fmt == "gif":
        frames[0].save(
            target,
            format="GIF",
            save_all=True,
            append_images=frames[1:],
            duration=round(1000 / fps),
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


def _write_mp4(frames: list, target, *, exe: str, fps: int) -> None:
    """H.264 in an MP4 container through ffmpeg (it needs a seekable file: a temporary one)."""
    w, h = frames[0].size
    w2, h2 = w - w % 2, h - h % 2  # yuv420p wants even sizes
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "a.mp4")
        cmd = [exe, "-loglevel", "error", "-y", "-f", "rawvideo", "-pix_fmt", "rgb24"]
        cmd += ["-s", f"{w2}x{h2}", "-r", str(fps), "-i", "pipe:0"]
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
