"""The traffic viewer page in headless chromium: colliding vehicles are drawn red at the focus step."""

from __future__ import annotations


from motionlab.scenarios.traffic.figures import focus_step
from motionlab.scenarios.traffic.scene import save_traffic_html, shown_frames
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


def test_viewer_page_shows_red_collisions_in_chromium(tmp_path, busy_run) -> None:
    page_path = save_traffic_html(busy_run, tmp_path / "traffic.html")
    frames = shown_frames(busy_run, 150)
    with chromium_page(900, 500) as (page, log):
        page.goto(page_path.as_uri())
        wait_for_nodes(page, ["workspace/road", "workspace/vehicles"])
        seek_animation(page, (focus_step(busy_run) - frames[0]) / (len(frames) - 1))
        page.wait_for_timeout(300)
        pixels = canvas_pixels(page)
    assert count_color(pixels, 0xD62728, 12) > 50  # colliding vehicles in red
    assert count_color(pixels, 0x1F77B4, 12) > 200  # cars
    assert distinct_colors(pixels) > 100
    assert not log.errors and not log.remote_requests()
