"""Scene construction and bad input of ``motionlab.scenarios.viewer.scene``, checked on the recorded meshcat commands."""

from __future__ import annotations

import base64
import json
import math
import os
import re

import numpy as np
import pytest
import trimesh
import umsgpack
from hypothesis import given, settings
from hypothesis import strategies as st
from shapely.geometry import Polygon

from motionlab.geometry.shapes import ConvexPolygon, Disk, OrientedBox, Pose2, Rectangle
from motionlab.geometry.errors import InputError
from motionlab.scenarios.problems.robot_kinds import cspace_for
from motionlab.planning.result import PlannerGraph, checked_planner_graph
from motionlab.scenarios.disks.scene import add_planner_graph, add_scenario, animate_disk_path, plan_scene
from motionlab.scenarios.viewer.palette import COLLIDING_COLOR, robot_color
from motionlab.scenarios.viewer.scene import NOTEBOOK_HEIGHT, Viewer, add_cspace_mesh, add_grid_cloud, notebook_iframe, planar_transforms


def commands(viewer: Viewer) -> list[dict]:
    return [umsgpack.unpackb(c) for c in viewer.recorder.commands()]


def command_at(viewer: Viewer, kind: str, path: str) -> dict:
    found = [c for c in commands(viewer) if c["type"] == kind and c["path"] == "/meshcat/" + path]
    assert len(found) == 1, (kind, path)
    return found[0]


def unpack_array(value: object) -> np.ndarray:
    """A meshcat-packed float32 array, flat (meshcat writes (3, n) in Fortran order: x, y, z per point)."""
    return np.frombuffer(value.data, dtype=np.float32)


def column_major(matrix: list[float]) -> np.ndarray:
    return np.array(matrix, dtype=float).reshape(4, 4).T


@settings(max_examples=50, deadline=None)
@given(st.lists(st.tuples(*[st.floats(-10, 10)] * 3), min_size=1, max_size=5))
def test_planar_transforms_match_pose_apply(poses: list[tuple[float, float, float]]) -> None:
    transforms = planar_transforms(np.array(poses))
    local = np.array([[0.3, -0.7], [1.0, 2.0]])
    for (x, y, theta), transform in zip(poses, transforms):
        expected = Pose2(x, y, theta).apply(local)
        mapped = (transform @ np.column_stack([local, np.zeros(2), np.ones(2)]).T).T[:, :2]
        np.testing.assert_allclose(mapped, expected, atol=1e-12)
        assert transform[2, 3] == 0.0 and np.isclose(np.linalg.det(transform[:3, :3]), 1.0)


def test_disk_is_a_z_axis_cylinder_at_its_pose() -> None:
    viewer = Viewer()
    viewer.add_shape("workspace/d", Disk(0.3, Pose2(1.0, 2.0)), color=0x123456, z=0.5)
    obj = command_at(viewer, "set_object", "workspace/d")["object"]
    geometry = obj["geometries"][0]
    assert geometry["type"] == "CylinderGeometry" and geometry["radiusTop"] == 0.3
    local = column_major(obj["object"]["matrix"])
    np.testing.assert_allclose(local[:3, :3] @ [0, 1, 0], [0, 0, 1], atol=1e-12)  # three.js cylinder axis -> z
    np.testing.assert_allclose(local[:3, 3], [0, 0, 0.5])
    assert obj["materials"][0]["color"] == 0x123456
    pose = column_major(command_at(viewer, "set_transform", "workspace/d")["matrix"])
    np.testing.assert_allclose(pose[:3, 3], [1.0, 2.0, 0.0])


@pytest.mark.parametrize(
    "shape, size, centre, angle",
    [
        (Rectangle(0.0, 1.0, 2.0, 1.5), [2.0, 0.5], [1.0, 1.25], 0.0),
        (OrientedBox(0.4, 0.1, Pose2(-1.0, 0.5, 0.7)), [0.8, 0.2], [-1.0, 0.5], 0.7),
    ],
)
def test_rectangles_and_boxes_are_boxes(shape: Rectangle | OrientedBox, size: list[float], centre: list[float], angle: float) -> None:
    viewer = Viewer()
    viewer.add_shape("workspace/b", shape)
    geometry = command_at(viewer, "set_object", "workspace/b")["object"]["geometries"][0]
    assert geometry["type"] == "BoxGeometry"
    np.testing.assert_allclose([geometry["width"], geometry["height"]], size)
    pose = column_major(command_at(viewer, "set_transform", "workspace/b")["matrix"])
    np.testing.assert_allclose(pose[:2, 3], centre)
    assert math.isclose(math.atan2(pose[1, 0], pose[0, 0]), angle, abs_tol=1e-12)


def test_polygon_is_an_extruded_prism() -> None:
    local = np.array([[0.0, 0.0], [2.0, 0.0], [2.5, 1.0], [0.5, 1.5]])
    viewer = Viewer()
    viewer.add_shape("workspace/p", ConvexPolygon(local, Pose2(3.0, 1.0, 0.2)), height=0.1)
    data = command_at(viewer, "set_object", "workspace/p")["object"]["geometries"][0]["data"]
    vertices = unpack_array(data["attributes"]["position"]["array"]).reshape(-1, 3)
    faces = np.frombuffer(data["index"]["array"].data, dtype=np.uint32).reshape(-1, 3)
    mesh = trimesh.Trimesh(vertices, faces)
    assert mesh.is_watertight
    assert math.isclose(mesh.volume, Polygon(local).area * 0.1, rel_tol=1e-5)  # shapely area oracle
    np.testing.assert_allclose(mesh.bounds, [[0, 0, -0.05], [2.5, 1.5, 0.05]], atol=1e-6)


def test_static_page_is_self_contained_and_animation_comes_last(big_circle, big_circle_plan) -> None:
    viewer = plan_scene(big_circle, big_circle_plan.path, big_circle_plan.graph)
    page = viewer.static_html()
    assert not re.search(r"<(script|link|img)[^>]+(src|href)=[\"']?(https?:)?//", page)
    blobs = json.loads(re.search(r"var commands = (\[.*?\]);", page).group(1))
    decoded = [umsgpack.unpackb(base64.b64decode(b)) for b in blobs]
    assert decoded[-1]["type"] == "set_animation"
    objects = {c["path"] for c in decoded if c["type"] == "set_object"}
    for track in decoded[-1]["animations"]:
        assert track["path"] in {p for p in objects}, track["path"]


def test_disk_path_animation_runs_from_start_to_goal(big_circle, big_circle_plan) -> None:
    viewer = Viewer()
    add_scenario(viewer, big_circle)
    frames = animate_disk_path(viewer, big_circle, big_circle_plan.path, fps=30.0, speed=0.5)
    assert frames == viewer.animation_frames >= 2
    animation = commands(viewer)[-1]
    assert animation["type"] == "set_animation"
    start, goal = big_circle.start.reshape(-1, 2), big_circle.goal.reshape(-1, 2)
    for k in range(big_circle.robot.count):
        (clip,) = [a["clip"] for a in animation["animations"] if a["path"] == f"/meshcat/workspace/robots/robot{k}"]
        (positions,) = [t["keys"] for t in clip["tracks"] if t["name"] == ".position"]
        assert len(positions) == frames and clip["fps"] == 30.0
        np.testing.assert_allclose(positions[0]["value"][:2], start[k], atol=1e-9)
        np.testing.assert_allclose(positions[-1]["value"][:2], goal[k], atol=1e-9)
        trace = command_at(viewer, "set_object", f"workspace/traces/robot{k}")["object"]
        assert trace["object"]["type"] == "Line" and trace["materials"][0]["color"] == robot_color(k)


def test_every_robot_has_its_own_colour(big_circle) -> None:
    viewer = Viewer()
    add_scenario(viewer, big_circle)
    colours = [command_at(viewer, "set_object", f"workspace/robots/robot{k}")["object"]["materials"][0]["color"] for k in range(4)]
    assert len(set(colours)) == 4 and COLLIDING_COLOR not in colours
    assert {f"workspace/start/robot{k}" for k in range(4)} <= viewer.nodes
    assert {f"workspace/goal/robot{k}" for k in range(4)} <= viewer.nodes
    assert "workspace/obstacles/big_circle" in viewer.nodes and "workspace/outline" in viewer.nodes


def _dense_edge_collides(scenario, q0: np.ndarray, q1: np.ndarray, steps: int = 2001) -> tuple[bool, float]:
    """Oracle: sample the motion densely; (collides, min clearance) against walls, the circle, other disks."""
    t = np.linspace(0.0, 1.0, steps)[:, None]
    centres = (q0 + t * (q1 - q0)).reshape(steps, -1, 2)
    radii = scenario.robot.radii
    ws = scenario.workspace
    walls = np.minimum.reduce([centres[..., 0] - ws.xmin, ws.xmax - centres[..., 0], centres[..., 1] - ws.ymin, ws.ymax - centres[..., 1]]) - radii
    (circle,) = scenario.obstacles
    obstacle = np.linalg.norm(centres - circle.center, axis=-1) - radii - circle.radius
    pair = np.linalg.norm(centres[:, :, None] - centres[:, None], axis=-1) - (radii[:, None] + radii[None])
    pair[:, np.arange(len(radii)), np.arange(len(radii))] = np.inf
    clearance = min(walls.min(), obstacle.min(), pair.min())
    return clearance < 0.0, clearance


def test_planner_graph_colliding_edges_match_dense_sampling(big_circle) -> None:
    rng = np.random.default_rng(7)
    ws = big_circle.workspace
    vertices = np.vstack([big_circle.start, big_circle.goal, rng.uniform(0.1, 0.9, size=(30, 8))])
    edges = rng.integers(0, len(vertices), size=(60, 2))
    edges = np.vstack([edges[edges[:, 0] != edges[:, 1]], [[0, 1], [1, 0]]])
    viewer = Viewer()
    add_scenario(viewer, big_circle)
    graph = checked_planner_graph(cspace_for(big_circle), vertices, edges)
    mask = graph.colliding
    add_planner_graph(viewer, big_circle, graph)
    checked = 0
    for (a, b), flagged in zip(edges, mask):
        collides, clearance = _dense_edge_collides(big_circle, vertices[a], vertices[b])
        if abs(clearance) > 1e-3:
            assert flagged == collides
            checked += 1
    assert checked > 40 and mask.any() and ws.xmin == 0.0
    unique = len(np.unique(np.sort(edges, axis=1), axis=0))
    drawn = 0
    for k in range(4):
        for name in ("free", "colliding"):
            if f"workspace/graph/robot{k}/{name}" in viewer.nodes:
                obj = command_at(viewer, "set_object", f"workspace/graph/robot{k}/{name}")["object"]
                drawn += len(unpack_array(obj["geometries"][0]["data"]["attributes"]["position"]["array"])) // 6
    assert drawn == 4 * unique


def test_planner_graph_draws_the_planners_mask(big_circle, big_circle_plan) -> None:
    graph = big_circle_plan.graph
    assert not graph.colliding.any()  # RRTConnect only keeps collision-free edges
    viewer = Viewer()
    add_planner_graph(viewer, big_circle, graph)
    assert "workspace/graph/robot0/colliding" not in viewer.nodes
    flagged = np.zeros(len(graph.edges), dtype=bool)
    flagged[0] = True
    viewer = Viewer()
    add_planner_graph(viewer, big_circle, PlannerGraph(graph.vertices, graph.edges, flagged))
    assert "workspace/graph/robot0/colliding" in viewer.nodes


def test_grid_cloud_has_one_point_per_cell_and_one_colour_per_label() -> None:
    labels = np.full((4, 5, 6), -1, dtype=np.int32)
    labels[1, 2, 3], labels[0, 0, 0], labels[3, 4, 5] = 0, 2, 2
    viewer = Viewer()
    add_grid_cloud(viewer, "cspace/grid", labels, (0, 0, 0), (4, 10, 12), colors={2: 0xFF0000})
    geometry = command_at(viewer, "set_object", "cspace/grid")["object"]["geometries"][0]["data"]["attributes"]
    points = unpack_array(geometry["position"]["array"]).reshape(-1, 3)
    rgb = unpack_array(geometry["color"]["array"]).reshape(-1, 3)
    expected = {(1.0, 4.0, 6.0): 0, (0.0, 0.0, 0.0): 2, (3.0, 8.0, 10.0): 2}
    assert {tuple(p) for p in points.tolist()} == set(expected)
    for p, c in zip(points.tolist(), rgb.tolist()):
        if expected[tuple(p)] == 2:
            np.testing.assert_allclose(c, [1, 0, 0])
        else:
            assert not np.allclose(c, [1, 0, 0])


def test_cspace_mesh_has_labelled_axes() -> None:
    viewer = Viewer()
    add_cspace_mesh(viewer, "cspace", trimesh.creation.box(extents=(1, 2, 3)), ("q1", "q2", "q3"))
    assert {"cspace/surface", "cspace/axes/lines", "cspace/axes/q1", "cspace/axes/q2", "cspace/axes/q3"} <= viewer.nodes
    viewer.place_group("cspace", offset=(2, 0, 0), scale=0.5)
    transform = column_major(command_at(viewer, "set_transform", "cspace")["matrix"])
    np.testing.assert_allclose(transform, [[0.5, 0, 0, 2], [0, 0.5, 0, 0], [0, 0, 0.5, 0], [0, 0, 0, 1]])


def _viewer_with_robot() -> Viewer:
    viewer = Viewer()
    viewer.add_shape("workspace/robots/robot0", Disk(0.1))
    return viewer


@pytest.mark.parametrize(
    "action, message",
    [
        (lambda v, s: animate_disk_path(v, s, np.zeros((0, 8))), "path: empty"),
        (lambda v, s: animate_disk_path(v, s, np.full((3, 8), np.nan)), "NaN"),
        (lambda v, s: animate_disk_path(v, s, np.zeros((3, 6))), r"shape \(Nx8\)"),
        (lambda v, s: v.add_mesh("cspace/m", trimesh.Trimesh(np.zeros((3, 3)), np.zeros((0, 3), dtype=int))), "no faces"),
        (lambda v, s: v.animate({"workspace/robots/robot9": np.tile(np.eye(4), (2, 1, 1))}), "unknown node path"),
        (lambda v, s: v.animate({"workspace/robots/robot0": np.zeros((0, 4, 4))}), "non-zero frame count"),
        (lambda v, s: v.animate({"workspace/robots/robot0": np.full((2, 4, 4), np.inf)}), "NaN or inf"),
        (lambda v, s: v.add_shape("workspace/x y", Disk(0.1)), "node path"),
        (lambda v, s: v.add_shape("workspace/x", Disk(0.1), color=-3), "0xRRGGBB"),
        (lambda v, s: v.add_shape("workspace/x", Disk(0.1), opacity=0.0), "opacity"),
        (lambda v, s: v.add_polyline("workspace/x", [[0.0, 0.0]]), "at least 2 points"),
        (lambda v, s: v.add_segments("workspace/x", np.zeros((2, 3)), np.zeros((3, 3))), "differ in shape"),
        (lambda v, s: v.add_point_cloud("cspace/x", np.zeros((2, 3)), np.full((2, 3), 2.0)), r"\[0, 1\]"),
        (lambda v, s: v.add_axis_labels("cspace/a", ("q1", "q2"), (1, 1, 1)), "three non-empty strings"),
        (lambda v, s: v.place_group("cspace"), "no node under 'cspace'"),
        (lambda v, s: add_grid_cloud(v, "cspace/g", np.zeros((2, 2, 2), bool), (0, 0, 0), (1, 1, 1)), "every cell is free"),
        (lambda v, s: add_planner_graph(v, s, PlannerGraph(np.zeros((2, 8)), np.array([[0, 5]]), np.zeros(1, dtype=bool))), r"\[0, 2\)"),
        (lambda v, s: v.save_html("/nonexistent-dir/x.html"), "does not exist"),
    ],
)
def test_bad_input_raises_a_clear_error(big_circle, action, message: str) -> None:
    with pytest.raises((InputError, ValueError, FileNotFoundError), match=message):
        action(_viewer_with_robot(), big_circle)


def test_plan_cli_writes_the_view(cli, tmp_path) -> None:
    out = tmp_path / "plan.html"
    completed = cli("plan", "--scenario", "big_circle", "--seed", "1", "--time", "5", "--view", str(out))
    assert completed.returncode == 0, completed.stderr
    assert re.search(rf"^wrote page +{re.escape(str(out))}$", completed.stdout, re.MULTILINE), completed.stdout
    page = out.read_text(encoding="utf-8")
    blobs = json.loads(re.search(r"var commands = (\[.*?\]);", page).group(1))
    kinds = [umsgpack.unpackb(base64.b64decode(b))["type"] for b in blobs]
    assert kinds[-1] == "set_animation" and "<title>motionlab plan: big_circle / rrtconnect</title>" in page


def test_notebook_repr_is_an_iframe_holding_the_whole_page() -> None:
    import html as html_module
    import re

    viewer = Viewer(title='a "quoted" <title>')
    viewer.add_polyline("trace", [[0, 0, 0], [1, 1, 0]])
    markup = viewer._repr_html_()
    match = re.fullmatch(r'<iframe srcdoc="([^"]*)" title="([^"]*)" style="[^"]*height: (\d+)px[^"]*"></iframe>', markup)
    assert match is not None
    assert html_module.unescape(match.group(1)) == viewer.static_html()
    assert html_module.unescape(match.group(2)) == 'a "quoted" <title>'
    assert int(match.group(3)) == NOTEBOOK_HEIGHT
    with pytest.raises(InputError, match="height"):
        notebook_iframe("<html></html>", "t", height=0)


@pytest.mark.parametrize("kind", ["directory", "fifo"])
def test_save_html_refuses_what_is_not_a_regular_file_before_writing(tmp_path, kind: str) -> None:
    """A directory raised IsADirectoryError from pathlib, and a FIFO blocked the write until a reader came."""
    target = tmp_path / "view.html"
    target.mkdir() if kind == "directory" else os.mkfifo(target)
    with pytest.raises(InputError, match=rf"^path: {target} is not a regular file .*; expected a regular file there, or nothing$"):
        _viewer_with_robot().save_html(target)
    assert not target.is_file()


def test_axis_labels_draw_greek_letters_arrows_and_accents_not_boxes() -> None:
    from io import BytesIO

    from PIL import Image

    from motionlab.scenarios.viewer.scene import _label_texture

    def drawn(text: str) -> bytes:
        texture, _ = _label_texture(text, 0x000000)
        return Image.open(BytesIO(texture.image.data)).tobytes()

    # A font without these glyphs draws each as the same box ("tofu"): PIL's built-in font drew θ, → and ü alike.
    glyphs = {text: drawn(text) for text in ("θ", "→", "ü", "u")}
    assert len(set(glyphs.values())) == len(glyphs)
