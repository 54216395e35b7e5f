"""Headless Debian chromium through Playwright, and pixel checks on meshcat screenshots.

The launch flags are the ones measured to give working WebGL here
(../shared/DESIGN.md): SwiftShader through ANGLE, no network services, and
every host name except 127.0.0.1 and localhost resolving to nothing.
"""

from __future__ import annotations

import io
import shutil
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pytest
from numpy.typing import NDArray

CHROMIUM_CANDIDATES = ("/usr/bin/chromium", "chromium", "chromium-browser")

CHROMIUM_FLAGS = (
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--use-angle=swiftshader",
    "--enable-unsafe-swiftshader",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--host-resolver-rules=MAP * ~NOTFOUND , EXCLUDE 127.0.0.1 , EXCLUDE localhost",
)

LOCAL_PREFIXES = ("file:", "data:", "blob:", "http://127.0.0.1:", "ws://127.0.0.1:")
"""Request URLs that stay on this machine: the page itself, inlined data, and our loopback server."""

SCENE_ROOT = "window.viewer.scene_tree.children.meshcat"


def find_chromium() -> str | None:
    """The chromium executable, or None when the machine has none."""
    for candidate in CHROMIUM_CANDIDATES:
        found = shutil.which(candidate)
        if found:
            return found
    return None


BROWSER_TEST = [
    pytest.mark.browser,
    pytest.mark.skipif(find_chromium() is None, reason="chromium is not installed (CI installs it with apt-get)"),
]
"""``pytestmark`` for a module of browser tests: marked ``browser``, skipped only without chromium."""


@dataclass
class PageLog:
    """Everything a page requested and every error it raised."""

    requests: list[str] = field(default_factory=list)
    errors: list[str] = field(default_factory=list)

    def remote_requests(self) -> list[str]:
        """Requests that would leave file:, inlined data or 127.0.0.1."""
        return [url for url in self.requests if not url.startswith(LOCAL_PREFIXES)]


@contextmanager
def chromium_page(width: int = 800, height: int = 600) -> Iterator[tuple[object, PageLog]]:
    """A fresh page in headless chromium with its request and error log."""
    from playwright.sync_api import sync_playwright

    executable = find_chromium()
    if executable is None:
        raise FileNotFoundError("chromium not found")
    with sync_playwright() as playwright:
        browser = playwright.chromium.launch(executable_path=executable, args=list(CHROMIUM_FLAGS), headless=True)
        try:
            page = browser.new_page(viewport={"width": width, "height": height})
            log = PageLog()
            page.on("request", lambda request: log.requests.append(request.url))
            page.on("websocket", lambda socket: log.requests.append(socket.url))
            page.on("pageerror", lambda error: log.errors.append(str(error)))
            page.on("console", lambda msg: log.errors.append(msg.text) if msg.type == "error" else None)
            yield page, log
        finally:
            browser.close()


def node_expression(path: str) -> str:
    """The JS expression of a scene node, e.g. ``workspace/robots/robot0``."""
    return SCENE_ROOT + "".join(f".children[{part!r}]" for part in path.split("/"))


def wait_for_nodes(page: object, paths: list[str], timeout_ms: float = 15000) -> None:
    """Wait until every node path exists in the page's scene tree."""
    checks = " && ".join(f"(function(){{try {{ return !!{node_expression(p)}; }} catch (e) {{ return false; }}}})()" for p in paths)
    page.wait_for_function(f"() => !!window.viewer && {checks}", timeout=timeout_ms)


def seek_animation(page: object, fraction: float) -> None:
    """Pause meshcat's animation and show it at ``fraction`` (0 = first frame, 1 = last)."""
    page.evaluate(
        """(fraction) => {
            const animator = window.viewer.animator;
            animator.pause();
            animator.seek(fraction * animator.duration);
            window.viewer.render();
        }""",
        fraction,
    )


def canvas_pixels(page: object) -> NDArray[np.uint8]:
    """A screenshot of the WebGL canvas as an (H, W, 3) RGB array."""
    from PIL import Image

    png = page.locator("canvas").first.screenshot()
    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB"))


def save_canvas(page: object, out: Path) -> None:
    """Write the canvas screenshot to ``out`` as PNG."""
    page.locator("canvas").first.screenshot(path=str(out))


def count_color(pixels: NDArray[np.uint8], color: int, tolerance: int = 6) -> int:
    """Pixels within ``tolerance`` (per channel, 0-255) of the 0xRRGGBB ``color``."""
    rgb = np.array([(color >> 16) & 255, (color >> 8) & 255, color & 255])
    return int(np.count_nonzero(np.all(np.abs(pixels.astype(int) - rgb) <= tolerance, axis=-1)))


def distinct_colors(pixels: NDArray[np.uint8]) -> int:
    """Number of distinct RGB values in the image."""
    return len(np.unique(pixels.reshape(-1, 3), axis=0))
