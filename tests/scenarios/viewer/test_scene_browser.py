"""The viewer in a real browser: headless Debian chromium via Playwright, static page and live server.

Set ``MOTIONLAB_SCREENSHOT=path.png`` to also write the README screenshot
(``MOTIONLAB_SCREENSHOT=docs/viewer_screenshot.png pytest tests/scenarios/test_view_browser.py``).
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest

from motionlab.planning.problem import Scenario
from motionlab.planning.result import PlanResult
from motionlab.scenarios.viewer.live_server import LiveServer
from motionlab.scenarios.disks.scene import plan_scene
from motionlab.scenarios.viewer.palette import robot_color
from motionlab.scenarios.viewer.scene import Viewer
from tests.scenarios.browser_support import (
    BROWSER_TEST,
    canvas_pixels,
    chromium_page,
    count_color,
    distinct_colors,
    save_canvas,
    seek_animation,
    wait_for_nodes,
)

pytestmark = BROWSER_TEST

ROBOT_NODES = [f"workspace/robots/robot{k}" for k in range(4)]
NODES = ROBOT_NODES + ["workspace/obstacles/big_circle", "workspace/traces/robot0", "workspace/graph/robot0/free"]


@pytest.fixture(scope="module")
def scene(big_circle: Scenario, big_circle_plan: PlanResult) -> Viewer:
    return plan_scene(big_circle, big_circle_plan.path, big_circle_plan.graph, title="browser test")


def check_page(page, log, url: str) -> None:
    """The shared assertions: robots in colour, a real WebGL picture, a moving animation, no remote requests."""
    page.goto(url)
    check_scene(page, log)
    screenshot = os.environ.get("MOTIONLAB_SCREENSHOT")
    if screenshot and url.startswith("file:"):
        seek_animation(page, 0.45)
        save_canvas(page, Path(screenshot))


def check_scene(page, log) -> None:
    """``check_page``'s assertions on a loaded page, or on the frame holding the scene."""
    wait_for_nodes(page, NODES)
    seek_animation(page, 0.0)
    first = canvas_pixels(page)
    seek_animation(page, 1.0)
    last = canvas_pixels(page)
    for k in range(4):
        assert count_color(first, robot_color(k)) >= 30, f"robot {k} colour missing at the start"
        assert count_color(last, robot_color(k)) >= 30, f"robot {k} colour missing at the goal"
    assert distinct_colors(first) > 100  # a page whose WebGL failed has a single colour
    changed = np.count_nonzero(np.any(first != last, axis=-1))
    assert changed > 500, f"only {changed} pixels changed between the first and last frame"
    assert log.remote_requests() == []
    assert log.errors == []


def test_static_page_renders_and_animates_offline(scene: Viewer, tmp_path: Path) -> None:
    page_file = scene.save_html(tmp_path / "scene.html")
    with chromium_page() as (page, log):
        check_page(page, log, page_file.resolve().as_uri())
        assert log.requests == [page_file.resolve().as_uri()]


def test_live_server_page_renders_and_animates(scene: Viewer) -> None:
    with LiveServer(scene, port=7600) as server, chromium_page() as (page, log):
        check_page(page, log, server.url)
        assert all(url.startswith(f"{scheme}://127.0.0.1:{server.port}/") for url, scheme in zip(log.requests, ("http", "ws")))


def test_notebook_iframe_renders_and_scrubs(scene: Viewer, tmp_path: Path) -> None:
    """What a Jupyter notebook shows for a Viewer (its ``_repr_html_``), inside a host page."""
    host = tmp_path / "notebook.html"
    host.write_text(f"<!DOCTYPE html><html><body><p>cell output</p>{scene._repr_html_()}</body></html>", encoding="utf-8")
    with chromium_page(height=700) as (page, log):
        page.goto(host.resolve().as_uri())
        frame = page.wait_for_selector("iframe").content_frame()
        check_scene(frame, log)
