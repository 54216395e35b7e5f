"""Viewer scenes for the gripper: workspace and free C-space surface side by side, animated.

The workspace shows the obstacles, the robot at a chosen configuration (solid)
and an animated copy (translucent) that first sweeps one joint through a full
turn with the other two held, then follows the ``--connect`` grid path if
there is one. Beside it the free-space surface sits in the cube
[0, 2 pi]^3 (axes q1, q2, q3), with a marker that moves with the animated robot.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import trimesh

from motionlab.geometry.obb import shapes_from_boxes
from motionlab.geometry.shapes import OrientedBox
from motionlab.geometry.errors import InputError
from motionlab.planning.gripper.grid import CSpaceGrid, GripperEnv
from motionlab.planning.gripper.components import GridPath
from motionlab.robots.gripper import BOX_NAMES
from motionlab.geometry.types import Array
from motionlab.scenarios.viewer.palette import BLUE, GREEN, OLIVE, ORANGE, PATH_COLOR, SHAPE_COLOR, SURFACE_COLOR
from motionlab.scenarios.viewer.scene import Viewer, planar_transforms

SWEEP_FRAMES = 90
"""Frames of the one-joint sweep (a full turn)."""

FPS = 30
OBSTACLE_COLOR = SHAPE_COLOR
ROBOT_COLORS = {"link1": BLUE, "link2": ORANGE, "palm": GREEN, "finger_left": OLIVE, "finger_right": OLIVE}
FREE_COLOR = SURFACE_COLOR


def sweep_configurations(q: Array, joint: int, frames: int = SWEEP_FRAMES) -> Array:
    """``frames`` configurations turning joint ``joint`` (0, 1 or 2) once from ``q[joint]``, radians."""
    if joint not in (0, 1, 2):
        raise InputError(f"sweep joint: expected 0, 1 or 2, got {joint!r}")
    sweep = np.repeat(np.asarray(q, dtype=float)[None, :], frames, axis=0)
    sweep[:, joint] += 2.0 * math.pi * np.arange(frames) / frames
    return np.mod(sweep, 2.0 * math.pi)


def _path_segments(configs: Array) -> tuple[Array, Array]:
    """Consecutive path points as segments, leaving out the jumps across a 2 pi seam."""
    starts, ends = configs[:-1], configs[1:]
    keep = np.all(np.abs(ends - starts) < math.pi, axis=1)
    return starts[keep], ends[keep]


def _translations(points: Array) -> Array:
    transforms = np.repeat(np.eye(4)[None], len(points), axis=0)
    transforms[:, :3, 3] = points
    return transforms


def gripper_scene(
    env: GripperEnv,
    grid: CSpaceGrid,
    mesh: trimesh.Trimesh,
    q: Array,
    path: GridPath | None = None,
    sweep_joint: int = 2,
) -> Viewer:
    """Build the viewer scene (see the module docstring).

    Parameters
    ----------
    env : GripperEnv
        Robot and obstacles.
    grid : CSpaceGrid
        The grid the surface and path came from.
    mesh : trimesh.Trimesh
        Free-space surface, vertices in radians.
    q : array_like (3,)
        Configuration of the solid robot and start of the sweep, radians.
    path : GridPath, optional
        A grid path to animate after the sweep (ignored when not connected).
    sweep_joint : int
        Joint swept in the animation: 0, 1 or 2.
    """
    viewer = Viewer(title=f"motionlab cspace: {env.name}")
    robot = env.robot
    for k, box in enumerate(shapes_from_boxes(env.obstacles)):
        viewer.add_shape(f"workspace/obstacles/{k}", box, color=OBSTACLE_COLOR)
    for name, box in zip(BOX_NAMES, robot.shapes(q)):
        viewer.add_shape(f"workspace/robot/{name}", box, color=ROBOT_COLORS[name])
    frames = sweep_configurations(np.asarray(q, dtype=float), sweep_joint)
    if path is not None and path.connected:
        configs = path.configurations(grid.resolution)
        frames = np.vstack([frames, configs])
        starts, ends = _path_segments(configs)
        if len(starts):  # none when start and goal share one cell, or every step jumps a 2 pi seam
            viewer.add_segments("cspace/path", starts, ends, color=PATH_COLOR)
    boxes = robot.fk_batch(frames)  # (T, 5, 5)
    tracks = {}
    for b, name in enumerate(BOX_NAMES):
        shape = OrientedBox(float(boxes[0, b, 2]), float(boxes[0, b, 3]))
        viewer.add_shape(f"workspace/moving/{name}", shape, color=ROBOT_COLORS[name], opacity=0.45, z=0.05)
        tracks[f"workspace/moving/{name}"] = planar_transforms(boxes[:, b, [0, 1, 4]])
    if len(mesh.faces):
        viewer.add_mesh("cspace/free", mesh, color=FREE_COLOR, opacity=0.6)
    turn = 2.0 * math.pi
    viewer.add_axis_labels("cspace/axes", ("q1", "q2", "q3"), extent=(turn, turn, turn))
    viewer.add_point_cloud("cspace/marker", np.zeros((1, 3)), np.array([[0.85, 0.1, 0.1]]), point_size=0.25)
    tracks["cspace/marker"] = _translations(frames)
    side = 1.2 * robot.reach  # the C-space cube's side in the scene, workspace units
    offset = (robot.base_x + 1.2 * robot.reach, robot.base_y - 0.5 * side, 0.0)
    viewer.place_group("cspace", offset=offset, scale=side / turn)
    centre = (robot.base_x + 0.8 * robot.reach, robot.base_y, 0.3 * robot.reach)
    viewer.set_camera(centre, (centre[0], robot.base_y - 2.4 * robot.reach, 1.9 * robot.reach))
    viewer.animate(tracks, fps=FPS)
    return viewer


def default_configuration(grid: CSpaceGrid, path: GridPath | None) -> Array:
    """The ``--connect`` start cell when there is a query, connected or not (a student asking why not wants to
    see their own start), else the first free grid point (else all zeros), radians."""
    if path is not None:
        return 2.0 * math.pi * np.asarray(path.start_cell, dtype=float) / np.asarray(grid.resolution, dtype=float)
    free = np.argwhere(grid.free)
    cell = free[0] if len(free) else np.zeros(3)
    return 2.0 * math.pi * cell / np.asarray(grid.resolution, dtype=float)


def cspace_view_html(
    env: GripperEnv, grid: CSpaceGrid, mesh: trimesh.Trimesh, path: GridPath | None, out: str | Path
) -> Path:
    """Write the self-contained viewer page for ``gripper_scene`` to ``out``; returns its path."""
    viewer = gripper_scene(env, grid, mesh, default_configuration(grid, path), path)
    return viewer.save_html(Path(out))
