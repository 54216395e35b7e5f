"""Bug and C-obstacle viewer pages in headless chromium: nodes exist, colours show, the robot moves, nothing remote."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from motionlab.geometry.minkowski import DiskMinkowskiSum
from motionlab.planning.bug import run_bug
from motionlab.planning.cobstacles.rotating_disk import rotating_disk_cobstacle
from motionlab.scenarios.bug.scene import PATH_COLORS, bug_scene
from motionlab.scenarios.bug.worlds import builtin_world
from motionlab.scenarios.cobstacle.scene import COBSTACLE_COLOR, surface_scene
from tests.scenarios.browser_support import (
    BROWSER_TEST,
    canvas_pixels,
    chromium_page,
    count_color,
    distinct_colors,
    seek_animation,
    wait_for_nodes,
)

pytestmark = BROWSER_TEST


def test_bug_page_renders_and_animates_offline(tmp_path: Path) -> None:
    world = builtin_world("trap")
    results = [run_bug(world, name) for name in ("bug1", "bug2")]
    page_file = bug_scene(world, results, "browser test").save_html(tmp_path / "bug.html")
    with chromium_page() as (page, log):
        page.goto(page_file.resolve().as_uri())
        wait_for_nodes(page, ["workspace/obstacles/o0", "workspace/paths/bug1", "workspace/robots/bug2"])
        seek_animation(page, 0.0)
        first = canvas_pixels(page)
        seek_animation(page, 0.5)
        middle = canvas_pixels(page)
        assert count_color(first, PATH_COLORS["bug1"], tolerance=40) >= 30
        assert distinct_colors(first) > 100
        assert np.count_nonzero(np.any(first != middle, axis=-1)) > 100  # the robots moved
        assert log.remote_requests() == [] and log.errors == []


def test_rotating_disk_surface_page_renders(tmp_path: Path) -> None:
    grown = DiskMinkowskiSum(np.array([[0.0, 0.0], [4.0, 0.0], [4.0, 3.0], [2.0, 1.2], [0.0, 3.0]]), 0.6)
    grid = rotating_disk_cobstacle(grown, (-1.5, 5.5), (-1.5, 4.5), counts=(30, 25, 12))
    page_file = surface_scene(grid, [grown.vertices], "browser test").save_html(tmp_path / "surface.html")
    with chromium_page() as (page, log):
        page.goto(page_file.resolve().as_uri())
        wait_for_nodes(page, ["cspace/surface", "workspace/obstacles/o0"])
        page.evaluate("() => window.viewer.render()")
        pixels = canvas_pixels(page)
        orange = np.array([(COBSTACLE_COLOR >> 16) & 255, (COBSTACLE_COLOR >> 8) & 255, COBSTACLE_COLOR & 255])
        warm = np.count_nonzero((pixels[..., 0] > 150) & (pixels[..., 2] < 120) & (pixels[..., 0] > pixels[..., 2] + 60))
        assert warm >= 200, f"only {warm} orange-ish pixels of {orange.tolist()} (lit surface)"
        assert distinct_colors(pixels) > 100
        assert log.remote_requests() == [] and log.errors == []
