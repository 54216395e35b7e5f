"""Viewer scene for the differential drive: the room, the robot driven by its wheel commands, C-obstacles.

Left, the room (``workspace/...``) with the robot (``workspace/robots/robot0``)
animated along the exact simulation of its wheel commands, not just the
waypoints, and its trace. Right, the C-space (``cspace/...``): each
obstacle's C-obstacle as a point cloud in its own colour, x and y as in the
room and theta as height, the path as a polyline with theta as height, and a
marker that moves with the robot.

The animation has one frame per 1 / fps s of execution time, up to
``MAX_FRAMES``; a longer run (a large room) is shown as a time lapse of
``MAX_FRAMES`` evenly spaced frames, played at the same fps. The C-obstacle
points are drawn at ``POINT_SIZE`` grid steps, so a coarse picture grid
(``picture_resolution``) still shows solid clouds.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from motionlab.geometry.shapes import ConvexPolygon, Disk, Pose2
from motionlab.planning.problem import Scenario, robot_of
from motionlab.planning.cobstacles.diff_drive import SE2CObstacles
from motionlab.planning.lattice.wheel_commands import follow_plan, path_poses
from motionlab.robots.diff_drive import Command, DiffDrive, wrap_angle
from motionlab.geometry.types import Array
from motionlab.geometry.validation import positive_float
from motionlab.scenarios.viewer.palette import BLUE, GREEN, RED, TAB10, rgb01
from motionlab.scenarios.viewer.scene import Viewer, add_workspace, frame_camera, planar_transforms

ROBOT_COLOR = BLUE
PATH_COLOR = RED
TRACE_COLOR = GREEN
THETA_HEIGHT = 0.5
"""Height (workspace units) of one radian of heading in the C-space group."""
CSPACE_GAP = 1.0
"""Distance between the room and the C-space group (workspace units)."""
MAX_FRAMES = 3000
"""Most animation frames (100 s at 30 fps): a run of an hour made 110k frames, a 31 MB page built in 40 s."""
POINT_SIZE = 0.3
"""C-obstacle point size, in (x) grid steps: 0.03 workspace units on the 0.1 grid."""


def theta_height(theta: Array) -> Array:
    """Height of headings (rad) in the C-space group: [-pi, pi) -> [0, 2 pi THETA_HEIGHT)."""
    return (wrap_angle(theta) + math.pi) * THETA_HEIGHT


def _lifted(poses: Array) -> Array:
    return np.column_stack([poses[:, 0], poses[:, 1], theta_height(poses[:, 2])])


def _seam_free_segments(poses: Array) -> tuple[Array, Array]:
    """Consecutive lifted poses as segments, leaving out jumps across the theta = +-pi seam."""
    lifted = _lifted(poses)
    keep = np.abs(wrap_angle(poses[1:, 2]) - wrap_angle(poses[:-1, 2])) < math.pi
    return lifted[:-1][keep], lifted[1:][keep]


def ddrive_scene(
    scenario: Scenario,
    path: Array,
    commands: Sequence[Command],
    cobstacles: SE2CObstacles | None = None,
    fps: float = 30.0,
) -> Viewer:
    """Build the scene (module notes).

    Parameters
    ----------
    scenario
        A differential-drive scenario.
    path
        (k, 3) planned poses.
    commands
        Wheel commands from ``path[0]`` (``motionlab.planning.lattice.wheel_commands``); the animation simulates them exactly.
    cobstacles
        Per-obstacle C-obstacles to show as point clouds, or None.
    fps
        Animation frame rate; one frame per 1 / fps s of execution time, at most ``MAX_FRAMES`` frames
        (a time lapse beyond; module notes).

    Raises
    ------
    InputError
        If the scenario's robot is not a differential drive, ``path`` is not finite poses
        (``path_poses``), or ``fps`` is not positive.
    """
    robot = robot_of(scenario, DiffDrive)
    path = path_poses(path)
    fps = positive_float(fps, "fps")
    viewer = Viewer(title=f"motionlab ddrive: {scenario.name}")
    add_workspace(viewer, scenario.workspace, scenario.obstacles, scenario.obstacle_names)
    duration = float(sum(c[2] for c in commands))
    times = np.linspace(0.0, duration, min(MAX_FRAMES, max(2, int(math.ceil(duration * fps)) + 1)))
    poses = robot.trajectory(path[0], commands, times)
    viewer.add_shape("workspace/robots/robot0", ConvexPolygon(robot.footprint), color=ROBOT_COLOR, z=0.02)
    viewer.add_polyline("workspace/traces/robot0", np.column_stack([poses[:, :2], np.full(len(poses), 0.03)]), color=TRACE_COLOR)

    ws = scenario.workspace
    if cobstacles is not None:
        for m, name in enumerate(cobstacles.names):
            points = cobstacles.points(m)
            if len(points):
                colour = np.tile(rgb01(TAB10[m % len(TAB10)]), (len(points), 1))
                viewer.add_point_cloud(f"cspace/cobstacles/{m}_{name}", _lifted(points), colour, point_size=POINT_SIZE * cobstacles.resolution[0])
    if len(path) >= 2:  # a one-pose path (a start at the goal) has no line to draw
        viewer.add_polyline("workspace/path", np.column_stack([path[:, :2], np.full(len(path), 0.035)]), color=PATH_COLOR)
        starts, ends = _seam_free_segments(path)
        if len(starts):
            viewer.add_segments("cspace/path", starts, ends, color=PATH_COLOR)
    viewer.add_shape("cspace/marker", Disk(0.06, Pose2()), color=ROBOT_COLOR)
    viewer.add_axis_labels("cspace/axes", ("x", "y", "theta"), (ws.xmax - ws.xmin, ws.ymax - ws.ymin, 2 * math.pi * THETA_HEIGHT))
    offset = ws.xmax - ws.xmin + CSPACE_GAP
    viewer.place_group("cspace", offset=(offset, 0.0, 0.0))
    frame_camera(viewer, ws.xmin, ws.ymin, ws.xmax + offset, ws.ymax)
    marker = np.repeat(np.eye(4)[None], len(poses), axis=0)
    marker[:, :3, 3] = _lifted(poses)
    viewer.animate({"workspace/robots/robot0": planar_transforms(poses), "cspace/marker": marker}, fps=fps)
    return viewer


def plan_scene(scenario: Scenario, path: object, graph: object = None, title: str | None = None) -> Viewer:
    """The scene of one plan (the robot-kind registry's builder): the robot driven by the path's wheel commands.

    ``graph`` is not drawn (a roadmap in SE(2) has no planar picture here). An
    empty path shows the room alone.
    """
    poses = np.asarray(path, dtype=float).reshape(-1, 3)
    if len(poses):
        viewer = ddrive_scene(scenario, poses, follow_plan(poses, robot_of(scenario, DiffDrive)).commands)
    else:
        viewer = Viewer()
        add_workspace(viewer, scenario.workspace, scenario.obstacles, scenario.obstacle_names)
    viewer.title = title or f"motionlab: {scenario.name}"
    return viewer
