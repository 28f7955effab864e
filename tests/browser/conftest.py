"""Browser tests: Playwright for Python driving Debian's Chromium (``/usr/bin/chromium``).

One browser per test session (the machine is shared); each test gets a fresh page. The page
records console errors, uncaught exceptions and every request that leaves ``file://`` or
``data:``, so a test can assert that a page works offline and cleanly.

Nothing here downloads a browser (``playwright install`` cannot reach its servers): Chromium is
Debian's package, which ``make test`` installs with apt-get when it is missing and it can. When
no browser can be had, every test in this folder is *skipped* with the reason, never passed.
"""

from __future__ import annotations

import os
import shutil
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path

import pytest

#: Where Debian's chromium package puts the browser; ROUTESEARCH_CHROMIUM overrides it.
CHROMIUM_CANDIDATES = ("/usr/bin/chromium", "/usr/bin/chromium-browser")

CHROMIUM_ARGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]

#: The two screens the report must read well on: a phone (420 CSS px) and a desktop.
VIEWPORTS = {"phone": {"width": 420, "height": 900}, "desktop": {"width": 1280, "height": 900}}


def chromium_path() -> str | None:
    """The Chromium executable to drive, or None."""
    env = os.environ.get("ROUTESEARCH_CHROMIUM")
    if env:
        return env if os.access(env, os.X_OK) else None
    for p in CHROMIUM_CANDIDATES:
        if os.access(p, os.X_OK):
            return p
    found = shutil.which("chromium")
    return found


@pytest.fixture(scope="session")
def browser() -> Iterator[object]:
    """One headless Chromium for the whole session, or a skip saying why there is none."""
    try:
        from playwright.sync_api import Error as PlaywrightError
        from playwright.sync_api import sync_playwright
    except ImportError:
        pytest.skip(
            "browser tests skipped: the Python package 'playwright' is not installed "
            "(make test installs it with the dev extras)"
        )
    exe = chromium_path()
    if exe is None and os.environ.get("ROUTESEARCH_CHROMIUM"):
        pytest.skip(
            "browser tests skipped: ROUTESEARCH_CHROMIUM="
            f"{os.environ['ROUTESEARCH_CHROMIUM']} is not an executable"
        )
    if exe is None:
        pytest.skip(
            "browser tests skipped: no Chromium found at "
            + " or ".join(CHROMIUM_CANDIDATES)
            + " (make test installs Debian's 'chromium' with apt-get when run as root and online;"
            " set ROUTESEARCH_CHROMIUM to use another)"
        )
    pw = sync_playwright().start()
    try:
        try:
            b = pw.chromium.launch(executable_path=exe, args=CHROMIUM_ARGS, headless=True)
        except PlaywrightError as exc:
            first = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
            pytest.skip(f"browser tests skipped: {exe} would not start: {first}")
        yield b
        b.close()
    finally:
        pw.stop()


@dataclass
class PageLog:
    """What a page did besides rendering: console errors, page errors, outside requests."""

    console_errors: list[str] = field(default_factory=list)
    page_errors: list[str] = field(default_factory=list)
    outside_requests: list[str] = field(default_factory=list)


@pytest.fixture
def open_page(browser):
    """``open_page(path, screen)`` -> (page, log): a fresh page with ``path`` loaded.

    ``screen`` is a key of :data:`VIEWPORTS` ("phone" or "desktop").

    Requests that would leave the machine are blocked and recorded in ``log.outside_requests``.
    """
    contexts = []

    def _open(path: Path, screen: str = "desktop", *, wait: str = "load"):
        ctx = browser.new_context(viewport=VIEWPORTS[screen], device_scale_factor=1)
        contexts.append(ctx)
        page = ctx.new_page()
        log = PageLog()

        def on_console(msg):
            if msg.type == "error":
                log.console_errors.append(msg.text)

        def on_route(route):
            url = route.request.url
            if url.startswith(("file:", "data:", "blob:", "about:")):
                route.continue_()
            else:
                log.outside_requests.append(url)
                route.abort()

        page.on("console", on_console)
        page.on("pageerror", lambda exc: log.page_errors.append(str(exc)))
        page.route("**/*", on_route)
        page.goto(Path(path).resolve().as_uri(), wait_until=wait)
        return page, log

    yield _open
    for ctx in contexts:
        ctx.close()


@pytest.fixture
def shots():
    """``shots(page, name)``: a full-page PNG in $ROUTESEARCH_SCREENSHOTS, if that is set.

    For looking at the pages by eye: ``ROUTESEARCH_SCREENSHOTS=shots pytest tests/browser``.
    """
    folder = os.environ.get("ROUTESEARCH_SCREENSHOTS")

    def _shot(page, name: str) -> None:
        if folder:
            Path(folder).mkdir(parents=True, exist_ok=True)
            page.screenshot(path=str(Path(folder) / f"{name}.png"), full_page=True)

    return _shot
