"""The interactive 3-D view in a real Chromium: loads offline, draws, the slider moves the body."""

from __future__ import annotations

import io

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from routesearch.study.plotting.viewer3d import BOX_HALF, viewer_html

N = 241


def _motion() -> tuple[np.ndarray, np.ndarray]:
    """A smooth turn about a tilted axis, then about z: two steps, sampled densely."""
    t = np.linspace(0.0, 2.0, N)
    r1 = Rotation.from_rotvec(np.outer(np.clip(t, 0, 1), [0.0, 0.6 * 2.0, 0.8 * 2.0]))
    r2 = Rotation.from_rotvec(np.outer(np.clip(t - 1, 0, 1), [0.0, 0.0, 1.5]))
    q_xyzw = (r2 * r1).as_quat()  # scipy is scalar-last
    return np.roll(q_xyzw, 1, axis=1), t  # (w, x, y, z)


@pytest.fixture(scope="module")
def viewer_page(tmp_path_factory):
    q, t = _motion()
    path = tmp_path_factory.mktemp("viewer") / "view.html"
    path.write_text(
        viewer_html(q, t, node_times=[0.0, 1.0, 2.0], node_labels=["A", "B", "C"]),
        encoding="utf-8",
    )
    return path, q, t


def _ready(page):
    page.wait_for_function("window.routesearchViewer !== undefined", timeout=20_000)


def _body_vertices(page) -> np.ndarray:
    xyz = page.evaluate(
        "() => { const v = document.getElementById('view');"
        " const b = v.data[window.routesearchViewer.bodyIndex];"
        " return [Array.from(b.x), Array.from(b.y), Array.from(b.z)]; }"
    )
    return np.array(xyz).T


def _expected_vertices(q_wxyz: np.ndarray) -> np.ndarray:
    """Box corners rotated by scipy (independent of the page's own arithmetic)."""
    hx, hy, hz = BOX_HALF
    corners = np.array(
        [[sx * hx, sy * hy, sz * hz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]
    )
    return Rotation.from_quat(np.roll(q_wxyz, -1)).apply(corners)


def _not_one_colour(png: bytes) -> int:
    from PIL import Image

    img = np.asarray(Image.open(io.BytesIO(png)).convert("RGB"))
    return len(np.unique(img.reshape(-1, 3), axis=0))


@pytest.mark.parametrize("screen", ["phone", "desktop"])
def test_viewer_loads_offline_and_draws(viewer_page, open_page, screen, shots):
    path, q, _ = viewer_page
    page, log = open_page(path, screen)
    _ready(page)
    assert log.console_errors == []
    assert log.page_errors == []
    assert log.outside_requests == []
    # The WebGL canvas holds a picture (not one flat colour).
    png = page.locator("#view").screenshot()
    assert _not_one_colour(png) > 20
    width = page.evaluate("document.documentElement.scrollWidth")
    assert width <= page.viewport_size["width"]
    shots(page, f"viewer-{screen}")
    # At frame 0 the body is at the first sample's orientation.
    np.testing.assert_allclose(_body_vertices(page), _expected_vertices(q[0]), atol=2e-5)


def test_slider_moves_the_body(viewer_page, open_page):
    path, q, t = viewer_page
    page, log = open_page(path)
    _ready(page)
    before = _body_vertices(page)
    page.locator("#slider").focus()
    page.keyboard.press("End")  # what a user does with the keyboard: the last frame
    page.wait_for_function("window.routesearchViewer.frame() > 0")
    after = _body_vertices(page)
    assert np.abs(after - before).max() > 0.1
    np.testing.assert_allclose(after, _expected_vertices(q[-1]), atol=2e-5)
    assert "2.00 s" in page.locator("#readout").inner_text()
    # Halfway through the slider: the sample at the middle frame, and step 2 (B → C) read out.
    frames = page.evaluate("window.routesearchViewer.frameCount")
    assert frames == N
    page.evaluate("window.routesearchViewer.setFrame(180)")
    np.testing.assert_allclose(_body_vertices(page), _expected_vertices(q[180]), atol=2e-5)
    assert "B → C" in page.locator("#readout").inner_text()
    assert log.console_errors == [] and log.page_errors == []


def test_play_button_advances_time(viewer_page, open_page):
    path, _, _ = viewer_page
    page, _ = open_page(path)
    _ready(page)
    page.locator("#play").click()
    page.wait_for_function("window.routesearchViewer.frame() >= 5", timeout=10_000)
    page.locator("#play").click()  # pause
    k = page.evaluate("window.routesearchViewer.frame()")
    page.wait_for_timeout(300)
    assert page.evaluate("window.routesearchViewer.frame()") == k
    assert page.locator("#play").inner_text() == "Play"
