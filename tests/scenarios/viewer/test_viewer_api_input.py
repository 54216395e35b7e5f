"""A planner author's bad input to the public ``Viewer`` API: an ``InputError`` naming the argument, never a wrong page."""

from __future__ import annotations

import re

import numpy as np
import pytest
import trimesh
import umsgpack
from scipy.spatial.transform import Rotation

from motionlab.geometry.errors import InputError
from motionlab.geometry.shapes import ConvexPolygon, Disk, Pose2
from motionlab.scenarios.viewer.resample import MAX_FRAMES, resample, resample_path
from motionlab.scenarios.viewer.scene import Viewer, notebook_iframe, planar_transforms, unique_node_names

BEYOND_FLOAT32 = 1e39
"""Finite in float64, inf in the float32 arrays the browser draws."""


def with_node() -> Viewer:
    viewer = Viewer()
    viewer.add_shape("a", Disk(0.1))
    return viewer


def still(count: int = 2) -> np.ndarray:
    return np.tile(np.eye(4), (count, 1, 1))


def scaled(factor: float) -> np.ndarray:
    transforms = still()
    transforms[:, :3, :3] *= factor
    return transforms


@pytest.mark.parametrize(
    "action, message",
    [
        (lambda v: v.add_shape("a\n", Disk(0.1)), r"^node path: .*got 'a\\n'$"),
        (lambda v: v.add_polyline("p", [[0.0, 0.0], [BEYOND_FLOAT32, 0.0]]), r"^polyline points: expected numbers within \+-1e6, got 1e\+39$"),
        (lambda v: v.add_polyline("p", [[0.0, 0.0], [1.0]]), r"^polyline points: expected numbers"),
        (lambda v: v.add_polyline("p", np.zeros((3, 1))), r"^polyline points: expected an array of shape \(N, 2\) or \(N, 3\), got shape \(3, 1\)$"),
        (lambda v: v.add_segments("s", [[0.0, 0.0]], [[0.0, BEYOND_FLOAT32]]), r"^segment ends: expected numbers within"),
        (lambda v: v.add_point_cloud("c", [[0.0, 0.0, BEYOND_FLOAT32]], [[0.0, 0.0, 0.0]]), r"^point cloud points: expected numbers within"),
        (lambda v: v.add_point_cloud("c", [[0.0, 0.0, 0.0]], [[0.0, 0.0, 0.0]], point_size=1e-300), r"^point_size: expected a length of at least"),
        (lambda v: v.add_shape("d", Disk(1e300)), r"^disk radius: expected numbers within \+-1e6"),
        (lambda v: v.add_shape("d", Disk(1e-300)), r"^disk radius: expected a length of at least 1e-09"),
        (lambda v: v.add_shape("d", Disk(0.1, Pose2(BEYOND_FLOAT32, 0.0))), r"^shape pose: expected numbers within"),
        (lambda v: v.add_shape("d", ConvexPolygon(np.array([[0.0, 0.0], [2e6, 0.0], [0.0, 2e6]]))), r"^polygon vertices: expected numbers within"),
        (lambda v: v.add_shape("d", Disk(0.1), z=BEYOND_FLOAT32), r"^z: expected numbers within"),
        (lambda v: v.add_shape("d", Disk(0.1), height=1e-300), r"^height: expected a length of at least"),
        (lambda v: v.add_mesh("m", trimesh.Trimesh(np.eye(3), [[0, 1, 7]], process=False)), r"^mesh faces: expected vertex indices in \[0, 3\), got 0 to 7$"),
        (lambda v: v.add_mesh("m", trimesh.Trimesh(np.eye(3) * BEYOND_FLOAT32, [[0, 1, 2]], process=False)), r"^mesh vertices: expected numbers within"),
        (lambda v: v.animate([("a", still())]), r"^animate: expected a mapping"),
        (lambda v: v.animate({"a": still()}, play="no"), r"^play: expected True or False, got 'no'$"),
        (lambda v: v.animate({"a": still()}, fps=1e-300), r"^fps: expected a frame rate in \[0.001, 1e\+06\]"),
        (lambda v: v.animate({"a": scaled(2.0)}), r"^animate\['a'\]: expected rigid transforms .*frame 0 is not"),
        (lambda v: v.animate({"a": scaled(-1.0)}), r"^animate\['a'\]: expected rigid transforms"),  # a reflection: R^T R = I, det -1
        (lambda v: v.animate({"a": planar_transforms([[BEYOND_FLOAT32, 0.0, 0.0]])}), r"^poses: expected numbers within"),
        (lambda v: v.set_camera((0.0, 0.0, 0.0), (0.0, 0.0, 1e-300)), r"^camera: expected an eye-to-target distance of at least"),
        (lambda v: v.place_group("a", offset=(BEYOND_FLOAT32, 0.0, 0.0)), r"^offset: expected numbers within"),
        (lambda v: v.save_html(3), r"^path: expected a file path \(str or Path\), got int$"),
    ],
)
def test_bad_input_is_an_input_error_naming_the_argument(action, message: str) -> None:
    viewer = with_node()
    before = viewer.recorder.commands()
    with pytest.raises(InputError, match=message):
        action(viewer)
    assert viewer.recorder.commands() == before  # nothing half-recorded


def test_accepted_animation_frames_are_what_the_page_plays() -> None:
    """meshcat keeps a position and a quaternion per frame; a rigid transform is rebuilt from them exactly (scipy oracle)."""
    rotation = Rotation.from_euler("zyx", [[0.3, -0.2, 1.1], [2.0, 0.5, -0.4]])
    transforms = still()
    transforms[:, :3, :3] = rotation.as_matrix()
    transforms[:, :3, 3] = [[1.0, 2.0, 3.0], [-4.0, 5.0, 0.5]]
    viewer = with_node()
    viewer.animate({"a": transforms})
    (clip,) = [a["clip"] for a in umsgpack.unpackb(viewer.recorder.commands()[-1])["animations"]]
    keys = {track["name"]: [key["value"] for key in track["keys"]] for track in clip["tracks"]}
    np.testing.assert_allclose(keys[".position"], transforms[:, :3, 3], atol=1e-12)
    played = Rotation.from_quat(keys[".quaternion"]).as_matrix()  # three.js order: x, y, z, w
    np.testing.assert_allclose(played, transforms[:, :3, :3], atol=1e-9)


def test_axis_labels_that_sanitise_alike_are_all_kept() -> None:
    """'θ', 'φ', 'ψ' all became the node '_': each label replaced the one before, and two of three vanished."""
    viewer = Viewer()
    viewer.add_axis_labels("axes", ("θ", "φ", "ψ"), (1.0, 1.0, 1.0))
    sprites = [c for c in map(umsgpack.unpackb, viewer.recorder.commands()) if c["type"] == "set_object" and c["object"]["object"]["type"] == "Sprite"]
    assert len({c["path"] for c in sprites}) == 3


@pytest.mark.parametrize("names", [("θ", "φ", "ψ"), ("a_2", "a", "a"), ("x y", "x_y", "x.y")])
def test_unique_node_names_are_distinct_and_valid(names: tuple[str, ...]) -> None:
    nodes = unique_node_names(names)
    assert len(set(nodes)) == len(names) and all(re.fullmatch(r"[A-Za-z0-9_.-]+", node) for node in nodes)


SQUARE_PATH = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]])


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda: resample(SQUARE_PATH, 10**12), r"^frames: expected an integer from 1 to 3600, got 1000000000000$"),  # was a MemoryError
        (lambda: resample(SQUARE_PATH, -1), r"^frames: expected an integer from 1 to 3600, got -1$"),
        (lambda: resample(SQUARE_PATH, 2.0), r"^frames: expected an integer from 1 to 3600, got the number 2.0$"),
        (lambda: resample(np.zeros((0, 2)), 10), r"^path: expected at least one waypoint, got none$"),
        (lambda: resample([[0.0, np.nan]], 10), r"^path: expected finite numbers"),
        (lambda: resample(SQUARE_PATH * 1e160, 10), r"^path: expected numbers within \+-1e6"),
        (lambda: resample_path(SQUARE_PATH, 1, float("nan")), r"^frames_per_unit: expected a finite number, got nan$"),
        (lambda: resample_path(SQUARE_PATH, 1, -2.0), r"^frames_per_unit: expected a positive number, got -2.0$"),
        (lambda: resample_path(SQUARE_PATH, 2, 30.0), r"^path: expected 4 columns \(x, y of each of robot_count = 2 robots\), got 2$"),
        (lambda: resample_path(SQUARE_PATH, 0, 30.0), r"^robot_count: expected a positive integer, got 0$"),
        (lambda: resample_path(SQUARE_PATH, "1", 30.0), r"^robot_count: expected a positive integer, got the string '1'$"),
        (lambda: resample_path(np.zeros(4), 2, 30.0), r"^path: expected an array of shape \(NxN\), got shape \(4,\)$"),
    ],
)
def test_resampling_refuses_bad_input_naming_the_argument(call: object, message: str) -> None:
    with pytest.raises(InputError, match=message):
        call()  # type: ignore[operator]


def test_resampling_at_the_limits_stays_within_max_frames() -> None:
    assert resample(SQUARE_PATH, MAX_FRAMES).shape == (MAX_FRAMES, 2)
    np.testing.assert_allclose(resample(SQUARE_PATH, 3), [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]])
    fast = resample_path(SQUARE_PATH, 1, 1e308)  # length x rate overflows to inf: was an OverflowError in math.ceil
    assert fast.shape == (MAX_FRAMES, 2)
    np.testing.assert_allclose(fast[[0, -1]], SQUARE_PATH[[0, -1]])
    assert resample_path(SQUARE_PATH[:1], 1, 30.0).shape == (2, 2)  # one waypoint: two equal frames


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda: unique_node_names([1, 2]), r"^names\[0\]: expected a string, got int$"),
        (lambda: unique_node_names("ab"), r"^names: expected a sequence of strings, got 'ab'$"),
        (lambda: notebook_iframe(None, "t"), r"^page: expected a string, got NoneType$"),
        (lambda: notebook_iframe("<html></html>", 3), r"^title: expected a string, got int$"),
    ],
)
def test_node_names_and_the_notebook_frame_name_a_wrong_argument(call, message: str) -> None:
    """[1, 2] raised TypeError from re.sub, a string became one node per character, and None an AttributeError from html.escape."""
    with pytest.raises(InputError, match=message):
        call()
