"""A planner author's own scenes, built with the public ``Viewer`` API, seen in headless chromium.

Every scene accepted must show what was added, in its colour; the oracle is the
canvas pixels, never the recorded commands.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from motionlab.geometry.shapes import Disk, Pose2, Rectangle
from motionlab.scenarios.viewer.scene import Viewer, frame_camera, planar_transforms
from tests.scenarios.browser_support import BROWSER_TEST, canvas_pixels, chromium_page, count_color, distinct_colors, seek_animation, wait_for_nodes

pytestmark = BROWSER_TEST

COLOR, OTHER = 0xD62728, 0x1F77B4


def rendered(viewer: Viewer, nodes: list[str], tmp_path: Path, offline: bool = False, at: float | None = None) -> np.ndarray:
    """The canvas of ``viewer``'s saved page once ``nodes`` exist, its animation shown at fraction ``at``.

    With ``offline`` the browser has no network at all.
    """
    page_file = viewer.save_html(tmp_path / "scene.html")
    with chromium_page() as (page, log):
        if offline:
            page.context.set_offline(True)
            page.route("**/*", lambda route: route.continue_() if route.request.url.startswith("file:") else route.abort())
        page.goto(page_file.resolve().as_uri())
        wait_for_nodes(page, nodes) if nodes else page.wait_for_function("() => !!window.viewer")
        if at is not None:
            seek_animation(page, at)
        page.evaluate("() => window.viewer.render()")
        pixels = canvas_pixels(page)
        assert log.errors == [] and log.remote_requests() == []
    assert distinct_colors(pixels) > 100  # a page whose WebGL failed has a single colour
    return pixels


@pytest.mark.parametrize("aimed", [True, False], ids=["frame_camera", "default camera"])
@pytest.mark.parametrize("size", [1e-3, 1.0, 1e3, 1e5], ids=["1 mm", "1 m", "1 km", "100 km"])
def test_one_shape_is_seen_in_its_colour_at_any_scale(size: float, aimed: bool, tmp_path: Path) -> None:
    """meshcat's camera drew only 0.01 to 100 units away, and by default looked at the origin from 3 units:
    a 1 km or a 1 mm workspace was blank, framed or not, and so was a shape 3 sizes off the origin."""
    viewer = Viewer()
    viewer.add_shape("thing", Disk(0.3 * size, Pose2(3.5 * size, -2.5 * size)), color=COLOR, height=0.02 * size)
    if aimed:
        frame_camera(viewer, 3.0 * size, -3.0 * size, 4.0 * size, -2.0 * size)
    assert count_color(rendered(viewer, ["thing"], tmp_path), COLOR) > 2000


def test_thousands_of_shapes_are_all_drawn(tmp_path: Path) -> None:
    viewer = Viewer()
    for i in range(50):
        for j in range(40):
            color = COLOR if (i + j) % 2 else OTHER
            viewer.add_shape(f"grid/c{i}-{j}", Rectangle(i, j, i + 0.9, j + 0.9), color=color)
    frame_camera(viewer, 0.0, 0.0, 50.0, 50.0)
    pixels = rendered(viewer, ["grid/c0-0", "grid/c49-39"], tmp_path)
    assert count_color(pixels, COLOR) > 20000 and count_color(pixels, OTHER) > 20000


def test_an_animated_shape_far_from_the_origin_is_in_view(tmp_path: Path) -> None:
    viewer = Viewer()
    viewer.add_shape("mover", Disk(2.0), color=COLOR)
    poses = np.column_stack([np.linspace(500.0, 520.0, 20), np.full(20, 300.0), np.zeros(20)])
    viewer.animate({"mover": planar_transforms(poses)})
    for at in (0.0, 1.0):
        assert count_color(rendered(viewer, ["mover"], tmp_path, at=at), COLOR) > 500


def test_unusual_but_valid_names_are_drawn(tmp_path: Path) -> None:
    viewer = Viewer()
    viewer.add_shape("my.robot-1/part_2", Disk(0.5), color=COLOR)
    assert count_color(rendered(viewer, ["my.robot-1/part_2"], tmp_path), COLOR) > 500


def test_saved_page_renders_with_the_network_blocked(tmp_path: Path) -> None:
    viewer = Viewer()
    viewer.add_shape("thing", Disk(0.5), color=COLOR)
    viewer.add_polyline("line", [[-1.0, -1.0], [1.0, 1.0]], color=OTHER)
    assert count_color(rendered(viewer, ["thing", "line"], tmp_path, offline=True), COLOR) > 500


def test_an_empty_scene_renders(tmp_path: Path) -> None:
    rendered(Viewer(), [], tmp_path, offline=True)
