"""The HTML report in a real Chromium, on a phone (420 px) and a desktop (1280 px) screen."""

from __future__ import annotations

import pytest

SCREENS = ["phone", "desktop"]

#: For every <img>: its natural size and how many distinct colours a 64x64 sample of it has.
IMAGES_JS = """
() => Array.from(document.images).map(img => {
  const c = document.createElement('canvas');
  c.width = 64; c.height = 64;
  const g = c.getContext('2d');
  let colours = 0;
  if (img.naturalWidth > 0) {
    g.drawImage(img, 0, 0, 64, 64);
    const d = g.getImageData(0, 0, 64, 64).data, seen = new Set();
    for (let i = 0; i < d.length; i += 4) { seen.add((d[i] << 16) | (d[i+1] << 8) | d[i+2]); }
    colours = seen.size;
  }
  return {alt: img.alt, complete: img.complete, w: img.naturalWidth, h: img.naturalHeight,
          colours: colours, shownWidth: img.getBoundingClientRect().width};
})
"""


pytestmark = pytest.mark.xdist_group("report")


@pytest.fixture(scope="session")
def report_html(fast_report):
    return fast_report[0] / "index.html"


@pytest.mark.parametrize("screen", SCREENS)
def test_report_loads_without_errors_and_offline(report_html, open_page, screen, shots):
    page, log = open_page(report_html, screen)
    assert log.console_errors == []
    assert log.page_errors == []
    assert log.outside_requests == []
    shots(page, f"report-{screen}")


def test_every_figure_renders(report_html, open_page):
    page, _ = open_page(report_html, "desktop")
    images = page.evaluate(IMAGES_JS)
    assert len(images) >= 5  # the fast build's figures
    for im in images:
        assert im["complete"] and im["w"] > 0 and im["h"] > 0, im
        assert im["colours"] > 8, f"figure {im['alt']!r} is (nearly) one colour: {im}"


def test_nothing_overflows_on_a_phone(report_html, open_page):
    page, _ = open_page(report_html, "phone")
    assert page.evaluate("document.documentElement.scrollWidth") <= 420
    # No single element pokes out of the page either (a table is allowed to be wide only
    # inside its scrolling box, which itself fits).
    wide = page.evaluate(
        """() => Array.from(document.body.querySelectorAll('*'))
             .filter(e => !e.closest('.table-scroll') || e.classList.contains('table-scroll'))
             .filter(e => e.getBoundingClientRect().right > 420 + 0.5)
             .map(e => e.tagName + '.' + e.className).slice(0, 5)"""
    )
    assert wide == []


def test_wide_tables_scroll_inside_their_own_box(report_html, open_page):
    page, _ = open_page(report_html, "phone")
    boxes = page.evaluate(
        """() => Array.from(document.querySelectorAll('.table-scroll')).map(b => ({
             box: b.clientWidth, table: b.querySelector('table').scrollWidth,
             overflow: getComputedStyle(b).overflowX}))"""
    )
    assert len(boxes) > 10
    assert all(b["overflow"] == "auto" and b["box"] <= 420 for b in boxes)
    wide = [b for b in boxes if b["table"] > b["box"]]
    assert wide, "no table is wider than a phone: the test would not notice a regression"
    # Scrolling one box moves its table and not the page.
    page.evaluate(
        "() => { const b = Array.from(document.querySelectorAll('.table-scroll'))"
        ".find(b => b.scrollWidth > b.clientWidth); b.scrollLeft = 200; window.box = b; }"
    )
    assert page.evaluate("window.box.scrollLeft") > 0
    assert page.evaluate("window.scrollX") == 0


def test_toc_links_jump_to_their_sections(report_html, open_page):
    page, _ = open_page(report_html, "desktop")
    hrefs = page.evaluate(
        "() => Array.from(document.querySelectorAll('ul a[href^=\"#\"]')).map(a => a.hash)"
    )
    assert len(hrefs) >= 11
    for h in hrefs:
        assert page.evaluate(f"() => document.getElementById({h[1:]!r}) !== null"), h


def test_embedded_viewer_loads_in_its_frame(report_html, open_page):
    page, log = open_page(report_html, "desktop")
    page.locator("iframe.viewer").scroll_into_view_if_needed()
    frame = page.frame_locator("iframe.viewer")
    frame.locator("#slider").wait_for(timeout=20_000)
    inner = next(f for f in page.frames if f.url.endswith("viewer_24cell.html"))
    inner.wait_for_function("window.routesearchViewer !== undefined", timeout=20_000)
    assert inner.evaluate("window.routesearchViewer.frameCount") > 100
    assert log.console_errors == [] and log.page_errors == []
