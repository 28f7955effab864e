"""The HTML report in a real Chromium, on a phone (420 px) and a desktop (1280 px) screen."""

from __future__ import annotations

import pytest

from routesearch import build_report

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


@pytest.fixture(scope="session")
def report_html(tmp_path_factory):
    out = tmp_path_factory.mktemp("report") / "r"
    build_report(out, fast=True, progress=False)
    return out / "index.html"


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


@pytest.mark.xfail(strict=True, reason="issue 14: the report has no viewport tag yet (phase B)")
def test_nothing_overflows_on_a_phone(report_html, open_page):
    page, _ = open_page(report_html, "phone")
    assert page.evaluate("document.documentElement.scrollWidth") <= 420
