"""Saved pages are bounded: a scene whose page would pass ``max_page_bytes`` is refused before anything is written.

The oracle is the size of the file on disk.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from motionlab.geometry.errors import InputError
from motionlab.geometry.shapes import Disk, Pose2
from motionlab.scenarios.viewer.recorder import MAX_PAGE_BYTES
from motionlab.scenarios.viewer.scene import ANIMATION_KEY_BYTES, Viewer, planar_transforms

EMPTY_PAGE_BYTES = Viewer().recorder.page_bytes
ROOM = 200_000
"""Bytes of scene a test viewer may hold beyond the empty page."""


def small_viewer() -> Viewer:
    return Viewer(max_page_bytes=EMPTY_PAGE_BYTES + ROOM)


def moving(frames: int) -> np.ndarray:
    return planar_transforms(np.column_stack([np.linspace(0.0, 1.0, frames), np.zeros(frames), np.zeros(frames)]))


def test_page_bytes_is_the_size_of_the_written_page(tmp_path: Path) -> None:
    viewer = Viewer(title="θ size")  # a non-ASCII title counts in UTF-8 bytes
    for k in range(30):
        viewer.add_shape(f"d{k}", Disk(0.1, Pose2(0.01 * k, 0.0)))
    viewer.add_shape("d0", Disk(0.2))  # a replaced node counts once
    viewer.add_polyline("p", np.random.default_rng(1).random((500, 2)))
    viewer.animate({"d1": moving(50)})
    viewer.animate({"d2": moving(80)})  # the earlier animation is replaced
    written = viewer.save_html(tmp_path / "page.html").stat().st_size
    assert written <= viewer.recorder.page_bytes <= written + 1  # one comma counted too many


@pytest.mark.parametrize(
    "grow",
    [
        lambda v, k: v.add_shape(f"shapes/d{k}", Disk(0.1)),
        lambda v, k: v.add_point_cloud(f"clouds/c{k}", np.zeros((2000, 3)), np.zeros((2000, 3))),
        lambda v, k: v.animate({"a": moving(1000 * (k + 1))}),
    ],
    ids=["many shapes", "many points", "long animation"],
)
def test_a_growing_scene_is_refused_at_the_limit_and_the_page_stays_under_it(grow, tmp_path: Path) -> None:
    viewer = small_viewer()
    viewer.add_shape("a", Disk(0.1))
    with pytest.raises(InputError, match=rf"^page size: .* over the limit of {viewer.recorder.max_page_bytes} bytes \(max_page_bytes\)"):
        for k in range(10_000):
            grow(viewer, k)
    size = viewer.save_html(tmp_path / "page.html").stat().st_size
    assert EMPTY_PAGE_BYTES + ROOM // 2 < size <= viewer.recorder.max_page_bytes


def test_a_huge_animation_is_refused_by_its_frame_count_before_it_is_built() -> None:
    viewer = Viewer()
    viewer.add_shape("a", Disk(0.1))
    frames = MAX_PAGE_BYTES // ANIMATION_KEY_BYTES + 1  # over the limit, and a minute of meshcat encoding
    with pytest.raises(InputError, match=rf"an animation of {frames} frames of 1 nodes would make the page at least"):
        viewer.animate({"a": np.broadcast_to(np.eye(4), (frames, 4, 4))})
    assert viewer.animation_frames == 0


def test_aiming_the_camera_again_replaces_the_earlier_aim(tmp_path: Path) -> None:
    """Each set_property was kept (as meshcat's server keeps them), so a camera aimed in a loop grew the page."""
    viewer = Viewer()
    viewer.add_shape("a", Disk(0.1))
    viewer.set_camera((0.0, 0.0, 0.0), (1.0, 1.0, 1.0))
    once = viewer.save_html(tmp_path / "once.html").stat().st_size
    for k in range(1, 500):
        viewer.set_camera((0.0, 0.0, 0.0), (1.0, 1.0, 1.0 + k % 2))
    viewer.set_camera((0.0, 0.0, 0.0), (1.0, 1.0, 1.0))
    assert viewer.save_html(tmp_path / "often.html").stat().st_size == once
