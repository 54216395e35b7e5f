"""Viewer scenes of C-obstacles: the robot sliding along the C-obstacle boundary, and 3-D C-space surfaces."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from motionlab.geometry.minkowski import DiskMinkowskiSum
from motionlab.geometry.shapes import ConvexPolygon, Disk, Rectangle
from motionlab.planning.cobstacles.grid import CObstacleGrid
from motionlab.robots.pr_arm import PRArm
from motionlab.scenarios.cobstacle.mesh import grid_surface
from motionlab.scenarios.viewer.meshes import wall_mesh
from motionlab.scenarios.viewer.palette import BLACK, BLUE, OBSTACLE_COLOR, ORANGE, rgb01
from motionlab.scenarios.viewer.resample import resample
from motionlab.scenarios.viewer.scene import (
    Viewer,
    add_cspace_mesh,
    frame_camera,
    place_beside_workspace,
    planar_transforms,
)

ROBOT_COLOR = BLUE
COBSTACLE_COLOR = ORANGE
FRAMES = 240


def _walls(viewer: Viewer, obstacles: Sequence[np.ndarray], height: float) -> None:
    for k, polygon in enumerate(obstacles):
        viewer.add_mesh(f"workspace/obstacles/o{k}", wall_mesh([polygon], height), color=OBSTACLE_COLOR)


def _frame(viewer: Viewer, points: np.ndarray) -> None:
    lo, hi = points.min(axis=0), points.max(axis=0)
    frame_camera(viewer, lo[0], lo[1], hi[0], hi[1])


def disk_scene(grown: DiskMinkowskiSum) -> Viewer:
    """The obstacle, its grown boundary, and the disk rolling around the outer boundary piece."""
    viewer = Viewer(title="motionlab cobstacle: disk")
    _walls(viewer, [grown.vertices], 0.2 * grown.radius)
    pieces = grown.boundary(spacing=0.02 * grown.radius + 1e-3)
    for k, piece in enumerate(pieces):
        viewer.add_polyline(f"workspace/cobstacle/piece{k}", piece, color=COBSTACLE_COLOR)
    viewer.add_shape("workspace/robot", Disk(grown.radius), color=ROBOT_COLOR, opacity=0.7)
    track = resample(max(pieces, key=len), FRAMES)
    viewer.animate({"workspace/robot": planar_transforms(np.column_stack([track, np.zeros(FRAMES)]))})
    _frame(viewer, np.vstack(pieces))
    return viewer


def polygon_scene(obstacle: ConvexPolygon, robot: ConvexPolygon, cobstacle: ConvexPolygon) -> Viewer:
    """The obstacle, O ⊕ (−A), and the robot's reference point sliding along its boundary (always touching O)."""
    viewer = Viewer(title="motionlab cobstacle: polygon")
    viewer.add_shape("workspace/obstacle", obstacle, color=OBSTACLE_COLOR)
    ring = cobstacle.vertices()
    viewer.add_polyline("workspace/cobstacle", np.vstack([ring, ring[:1]]), color=COBSTACLE_COLOR)
    viewer.add_shape("workspace/robot", ConvexPolygon(robot.local_vertices), color=ROBOT_COLOR, opacity=0.7, z=0.01)
    track = resample(np.vstack([ring, ring[:1]]), FRAMES)
    viewer.animate({"workspace/robot": planar_transforms(np.column_stack([track, np.zeros(FRAMES)]))})
    _frame(viewer, ring)
    return viewer


def _workspace_of(grid: CObstacleGrid) -> Rectangle:
    ys, xs = grid.values[1], grid.values[2]
    return Rectangle(float(xs[0]), float(ys[0]), float(xs[-1]), float(ys[-1]))


def surface_scene(grid: CObstacleGrid, obstacles: Sequence[np.ndarray], title: str) -> Viewer:
    """Workspace obstacles and, beside them, the (x, y, theta) C-obstacle surface with labelled axes."""
    viewer = Viewer(title=title)
    workspace = _workspace_of(grid)
    _walls(viewer, obstacles, 0.05 * (workspace.ymax - workspace.ymin))
    mesh = grid_surface(grid)
    origin = np.array([workspace.xmin, workspace.ymin, -np.pi])
    mesh.apply_translation(-origin)
    add_cspace_mesh(viewer, "cspace", mesh, ("x", "y", "theta"), color=COBSTACLE_COLOR)
    place_beside_workspace(viewer, "cspace", workspace, mesh.bounds[1])
    return viewer


def pr_scene(arm: PRArm, obstacles: Sequence[np.ndarray], grid: CObstacleGrid) -> Viewer:
    """The PR arm sliding along the rail while its bar turns twice, the obstacles, and the (x, theta) C-obstacle as a
    cloud beside them (no cloud when the grid has no occupied cell)."""
    viewer = Viewer(title="motionlab cobstacle: pr")
    points = np.vstack([*obstacles, [[arm.x_min, arm.base_y - arm.bar_length], [arm.x_max, arm.base_y + arm.bar_length]]])
    _walls(viewer, obstacles, 1.0)
    viewer.add_polyline("workspace/rail", [[arm.x_min, arm.base_y], [arm.x_max, arm.base_y]], color=BLACK)
    bar = np.array([[0.0, -0.15], [arm.bar_length, -0.15], [arm.bar_length, 0.15], [0.0, 0.15]])
    viewer.add_shape("workspace/robot/bar", ConvexPolygon(bar), color=ROBOT_COLOR)
    sweep = np.linspace(arm.x_min, arm.x_max, FRAMES)
    poses = np.column_stack([sweep, np.full(FRAMES, arm.base_y), np.linspace(-np.pi, np.pi, FRAMES) * 2])
    viewer.animate({"workspace/robot/bar": planar_transforms(poses)})
    thetas, xs = grid.values
    index = np.argwhere(grid.occupied)
    cloud = np.column_stack([xs[index[:, 1]] - xs[0], thetas[index[:, 0]] + np.pi, np.zeros(len(index))])
    if len(cloud):  # empty when every obstacle is out of the bar's reach
        viewer.add_point_cloud("cspace/cobstacle", cloud, np.tile(rgb01(COBSTACLE_COLOR), (len(cloud), 1)), point_size=0.15)
    viewer.add_axis_labels("cspace/axes", ("x", "theta", "-"), extent=(xs[-1] - xs[0], 2 * np.pi, 0.5))
    lo, hi = points.min(axis=0), points.max(axis=0)
    place_beside_workspace(viewer, "cspace", Rectangle(lo[0], lo[1], hi[0], hi[1]), (xs[-1] - xs[0], 2 * np.pi, 1.0))
    return viewer
