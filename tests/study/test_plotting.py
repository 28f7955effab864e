"""routesearch.study.plotting: reproducible bytes, what the figures show, the animation's size."""

from __future__ import annotations

import io

import networkx as nx
import numpy as np
import pytest
from PIL import Image
from scipy.spatial.transform import Rotation

from routesearch import orientation_set
from routesearch.core.graph import quotient_graph
from routesearch.core.metrics import angle_matrix
from routesearch.study.plotting.animation import save_body_animation
from routesearch.study.plotting.graphs import shortest_level_groups, structured_layout
from routesearch.study.plotting.heatmaps import angle_levels, plot_angle_heatmap
from routesearch.study.plotting.style import figure_format, pyplot, save_figure
from routesearch.study.plotting.traces import TRACE_WIDTHS, plot_axis_traces


def _turn(n: int = 30) -> np.ndarray:
    return Rotation.from_rotvec(np.outer(np.linspace(0, 2.0, n), [0.3, 0.5, 0.8])).as_matrix()


def _traces_bytes(fmt: str) -> bytes:
    buf = io.BytesIO()
    save_figure(plot_axis_traces(_turn()).figure, buf, fmt=fmt, dpi=60)
    return buf.getvalue()


@pytest.mark.parametrize("fmt", ["png", "svg", "pdf"])
def test_same_drawing_same_bytes(fmt):
    a, b = _traces_bytes(fmt), _traces_bytes(fmt)
    assert a == b
    assert len(a) > 1000


def test_no_dates_or_software_tags():
    svg = _traces_bytes("svg").decode("utf-8")
    assert "<dc:date>" not in svg and "Matplotlib v" not in svg
    png = Image.open(io.BytesIO(_traces_bytes("png")))
    assert "Software" not in png.info
    pdf = _traces_bytes("pdf")
    assert b"/CreationDate" not in pdf and b"/Producer" not in pdf


def test_png_resolution_follows_dpi():
    sizes = {}
    for dpi in (100, 200):
        fig, ax = pyplot().subplots(figsize=(4, 3))
        ax.plot([0, 1], [0, 1])
        buf = io.BytesIO()
        save_figure(fig, buf, fmt="png", dpi=dpi)
        sizes[dpi] = np.array(Image.open(buf).size)
    # Twice the dpi, twice the pixels (the tight bounding box scales with it).
    np.testing.assert_allclose(sizes[200] / sizes[100], 2.0, atol=0.01)
    assert sizes[200][0] > 700


@pytest.mark.parametrize("name", ["a.txt", "a", "a.png.bak"])
def test_figure_format_refuses_unknown_suffix(name):
    with pytest.raises(ValueError, match=r"expected a name ending in \.png, \.svg, \.pdf"):
        figure_format(name)


def test_trace_widths_decrease_so_overlaps_show_every_colour():
    ax = plot_axis_traces(_turn())
    widths = [line.get_linewidth() for line in ax.lines]
    assert widths == list(TRACE_WIDTHS)
    assert widths[0] > widths[1] > widths[2]
    # Drawn in that order: the narrow trace on top of the wide one.
    assert [line.get_zorder() for line in ax.lines] == sorted(
        line.get_zorder() for line in ax.lines
    )


def test_heatmap_has_one_colour_per_level():
    s = orientation_set("24-cell")
    a = angle_matrix(s.quaternions, "paper")
    levels = angle_levels(a)
    # Independent count of the distinct angles (rounded to 1e-6 rad).
    assert len(levels) == len(np.unique(np.round(a, 6)))
    ax = plot_angle_heatmap(a)
    (im,) = ax.get_images()
    rgba = im.cmap(im.norm(im.get_array()))
    colours = {tuple(np.round(c, 6)) for c in rgba.reshape(-1, 4)}
    assert len(colours) == len(levels)
    # The colour bar has one tick per level.
    cbar_ticks = ax.figure.axes[-1].get_yticks()
    assert len(cbar_ticks) == len(levels)


def test_24cell_quotient_groups_are_mutually_a_half_turn_apart():
    s = orientation_set("24-cell")
    g = quotient_graph(s.quaternions, "quotient")
    groups = shortest_level_groups(g)
    assert sorted(len(x) for x in groups) == [4, 4, 4]
    a = angle_matrix(s.quaternions, "quotient")
    label = {v: k for k, v in enumerate(sorted(g.nodes))}
    for grp in groups:
        for u in grp:
            for v in grp:
                if u != v:  # inside a group: S³ arc π/2 (rotation angle π), never π/3
                    assert a[label[u], label[v]] == pytest.approx(np.pi / 2)
    # Across groups every pair is on the shortest level: K_{4,4,4}, 3 x 16 edges.
    group_of = {v: k for k, grp in enumerate(groups) for v in grp}
    shortest = [(u, v) for u, v, e in g.edges(data=True) if e["level"] == 0]
    assert len(shortest) == 48
    assert all(group_of[u] != group_of[v] for u, v in shortest)


def test_layout_places_groups_apart():
    g = nx.complete_multipartite_graph(3, 3, 3)
    nx.set_edge_attributes(g, 0, "level")
    pos = structured_layout(g)
    groups = shortest_level_groups(g)
    centres = [np.mean([pos[v] for v in grp], axis=0) for grp in groups]
    inner = max(
        np.linalg.norm(pos[v] - c) for grp, c in zip(groups, centres, strict=True) for v in grp
    )
    apart = min(np.linalg.norm(centres[i] - centres[j]) for i in range(3) for j in range(i + 1, 3))
    assert apart > 2.5 * inner
    # Without groups (a cycle's complement is connected): one circle, label 0 at the top.
    c = nx.cycle_graph(7)
    nx.set_edge_attributes(c, 0, "level")
    pc = structured_layout(c)
    np.testing.assert_allclose(pc[0], [0.0, 1.0], atol=1e-12)
    np.testing.assert_allclose([np.linalg.norm(p) for p in pc.values()], 1.0)


def test_gif_size_and_frames(tmp_path):
    path = tmp_path / "a.gif"
    n = save_body_animation(_turn(4), path, size_px=480, fps=10)
    img = Image.open(path)
    assert n == 4 and img.n_frames == 4
    assert img.size[0] >= 480 and img.size[1] >= 480
    again = tmp_path / "b.gif"
    save_body_animation(_turn(4), again, size_px=480, fps=10)
    assert path.read_bytes() == again.read_bytes()


def test_animation_refuses_unknown_format(tmp_path):
    with pytest.raises(ValueError, match="expected gif or mp4"):
        save_body_animation(_turn(2), tmp_path / "a.avi", fmt="avi")
