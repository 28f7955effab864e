"""``routesearch plot`` and ``routesearch animate`` on a user's own route file."""

from __future__ import annotations

import json
import re

import numpy as np
import pytest
from PIL import Image

from routesearch import route_from_labels, save_route
from routesearch.cli.main import main
from routesearch.study.plotting.animation import mp4_encoder

#: The paper's route: 11 steps, every one a 2π/3 rotation (as given: the paper's signs).
PAPER_ROUTE = [1, 12, 11, 3, 8, 10, 2, 7, 9, 6, 5, 4]


@pytest.fixture
def route_file(tmp_path):
    path = tmp_path / "paper.json"
    save_route(route_from_labels(PAPER_ROUTE, "24-cell", "paper"), path)
    return path


def _run(capsys, *argv) -> tuple[int, str, str]:
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


@pytest.mark.parametrize(("suffix", "magic"), [(".png", b"\x89PNG"), (".pdf", b"%PDF")])
def test_plot_writes_the_format_of_the_suffix(tmp_path, capsys, route_file, suffix, magic):
    out = tmp_path / f"fig{suffix}"
    code, stdout, err = _run(capsys, "plot", route_file, "-o", out, "--samples-per-step", 10)
    assert code == 0 and err == ""
    assert out.read_bytes().startswith(magic)
    assert stdout.count("\n") == 1 and "11 steps" in stdout and "t in [0, 11] s" in stdout


def test_plot_png_dpi_and_svg_reproducible(tmp_path, capsys, route_file):
    a, b = tmp_path / "a.png", tmp_path / "b.png"
    _run(capsys, "plot", route_file, "-o", a, "--dpi", 50, "--samples-per-step", 10)
    _run(capsys, "plot", route_file, "-o", b, "--dpi", 100, "--samples-per-step", 10)
    wa, wb = Image.open(a).size[0], Image.open(b).size[0]
    assert wb == pytest.approx(2 * wa, rel=0.02)
    svg1, svg2 = tmp_path / "1.svg", tmp_path / "2.svg"
    _run(capsys, "plot", route_file, "-o", svg1, "--samples-per-step", 10)
    _run(capsys, "plot", route_file, "-o", svg2, "--samples-per-step", 10)
    assert svg1.read_bytes() == svg2.read_bytes()


def test_step_bars_are_rotation_angles_twice_the_stored_arcs(route_file):
    import argparse

    from routesearch import load_route
    from routesearch.cli.route_motion import route_drawing
    from routesearch.study.plotting.profiles import plot_step_angles

    args = argparse.Namespace(route=str(route_file), duration=None, shortest=False)
    d = route_drawing(args)
    arcs = np.asarray(load_route(route_file).step_angles)  # S³ arcs, as the file stores them
    np.testing.assert_allclose(d.motion.rotation_angles, 2 * arcs, atol=1e-12)
    np.testing.assert_allclose(d.motion.rotation_angles, 2 * np.pi / 3, atol=1e-12)
    ax = plot_step_angles(d.motion.rotation_angles)
    heights = [p.get_height() for p in ax.patches]
    np.testing.assert_allclose(heights, d.motion.rotation_angles)
    assert d.labels == [str(x) for x in PAPER_ROUTE]


@pytest.mark.parametrize(
    ("name", "message"),
    [
        ("f.txt", r"expected a name ending in \.png, \.svg, \.pdf"),
        ("f", r"expected a name ending in \.png, \.svg, \.pdf"),
    ],
)
def test_plot_bad_output_name_one_line_exit_2(tmp_path, capsys, route_file, name, message):
    code, stdout, err = _run(capsys, "plot", route_file, "-o", tmp_path / name)
    assert code == 2 and stdout == ""
    assert len(err.strip().splitlines()) == 1 and re.search(message, err)
    assert not (tmp_path / name).exists()


def test_existing_output_needs_force(tmp_path, capsys, route_file):
    out = tmp_path / "f.png"
    out.write_bytes(b"mine")
    code, _, err = _run(capsys, "plot", route_file, "-o", out)
    assert code == 2 and "--force" in err and out.read_bytes() == b"mine"
    code, _, _ = _run(capsys, "plot", route_file, "-o", out, "--force", "--samples-per-step", 5)
    assert code == 0 and out.read_bytes().startswith(b"\x89PNG")


def test_missing_route_file_one_line(tmp_path, capsys):
    code, _, err = _run(capsys, "plot", tmp_path / "none.json", "-o", tmp_path / "f.png")
    assert code == 2 and len(err.strip().splitlines()) == 1


def test_animate_gif_frames_and_size(tmp_path, capsys, route_file):
    out = tmp_path / "a.gif"
    code, stdout, _ = _run(
        capsys, "animate", route_file, "-o", out, "--frames-per-step", 2, "--size", 200
    )
    assert code == 0
    img = Image.open(out)
    assert img.n_frames == 2 * 11 + 1 and img.size[0] == 200
    assert "23 frames over 11 steps" in stdout


@pytest.mark.parametrize("speed", [0.05, 0.37, 3.0])
def test_animate_gif_plays_the_motion_at_the_speed_asked(tmp_path, capsys, route_file, speed):
    # --speed is motion seconds per real second: frame k, at motion time t_k, must be shown at
    # t_k / speed (the frame rate was rounded to an integer and never below 1: at 0.05 this
    # 11-s motion played 23 s instead of 220 s)
    out = tmp_path / "a.gif"
    argv = ["animate", route_file, "-o", out, "-T", 11, "--speed", speed]
    code, _, _ = _run(capsys, *argv, "--frames-per-step", 2, "--size", 80)
    assert code == 0
    img = Image.open(out)
    delays = []
    for k in range(img.n_frames):
        img.seek(k)
        delays.append(img.info["duration"] / 1000)
    assert img.n_frames == 23
    t = np.linspace(0.0, 11.0, 23)  # the frames' motion times (-T 11, nodes equally spaced)
    shown = np.concatenate([[0.0], np.cumsum(delays)[:-1]])
    assert np.max(np.abs(shown - t / speed)) <= 0.01  # GIF delays are whole centiseconds


def test_animate_html_is_the_interactive_view(tmp_path, capsys, route_file):
    out = tmp_path / "a.html"
    code, _, _ = _run(capsys, "animate", route_file, "-o", out, "--frames-per-step", 3)
    assert code == 0
    page = out.read_text(encoding="utf-8")
    assert "routesearchViewer" in page and "<script src=" not in page
    data = json.loads(re.search(r"var ROUTESEARCH_DATA = (\{.*?\});\n", page).group(1))
    assert len(data["times"]) == 3 * 11 + 1
    assert data["nodeLabels"] == [str(x) for x in PAPER_ROUTE]


def test_animate_mp4_or_a_clear_message(tmp_path, capsys, route_file):
    out = tmp_path / "a.mp4"
    code, _, err = _run(
        capsys, "animate", route_file, "-o", out, "--frames-per-step", 1, "--size", 160
    )
    if mp4_encoder() is None:
        assert code == 2 and "no MP4 encoder" in err and len(err.strip().splitlines()) == 1
        assert not out.exists()
    else:
        assert code == 0 and out.read_bytes()[4:8] == b"ftyp"


def test_animate_unknown_format(tmp_path, capsys, route_file):
    code, _, err = _run(capsys, "animate", route_file, "-o", tmp_path / "a.avi")
    assert code == 2 and "use .gif, .mp4 or .html" in err


def test_long_way_steps_are_noted(tmp_path, capsys):
    # The 24-cell representatives under the quotient metric: some steps have q_k·q_(k+1) < 0.
    path = tmp_path / "q.json"
    save_route(route_from_labels([1, 5, 2, 6, 3], "24-cell", "quotient"), path)
    from routesearch import orientation_set

    q = orientation_set("24-cell").quaternions[[0, 4, 1, 5, 2]]
    dots = np.einsum("ij,ij->i", q[:-1], q[1:])
    # a quotient-metric route moves the short way by default; --as-given keeps the signs
    code, _, err = _run(capsys, "plot", path, "-o", tmp_path / "f.png", "--samples-per-step", 5)
    assert code == 0 and err == ""
    code, _, err = _run(
        capsys, "plot", path, "-o", tmp_path / "f.png", "--samples-per-step", 5, "--as-given",
        "--force",
    )  # fmt: skip
    assert code == 0
    assert np.sum(dots < 0) == 1  # the route really has a long-way step (λ2·λ6 = -1/2)
    assert "1 of 4 steps" in err and "--shortest" in err
    code, _, err = _run(
        capsys, "plot", path, "-o", tmp_path / "g.png", "--samples-per-step", 5, "--shortest"
    )
    assert code == 0 and err == ""
