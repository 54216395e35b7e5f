"""The viewer scene of bug-algorithm runs: walls, paths, the robot animated along each path."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from motionlab.geometry.shapes import Disk, Pose2
from motionlab.planning.bug import BugResult, BugWorld
from motionlab.scenarios.viewer.meshes import ribbon_mesh, wall_mesh
from motionlab.scenarios.viewer.palette import BLACK, BLUE, FLOOR_COLOR, GOLD, GREEN, OBSTACLE_COLOR, OUTLINE_COLOR, PURPLE, RED
from motionlab.scenarios.viewer.resample import resample
from motionlab.scenarios.viewer.scene import SHAPE_HEIGHT, Viewer, frame_camera, planar_transforms

PATH_COLORS = {"bug_a": RED, "bug1": BLUE, "bug2": GREEN}
CYCLE_COLOR = BLACK


def bug_scene(world: BugWorld, results: Sequence[BugResult], title: str, frames: int = 300) -> Viewer:
    """Walls for the obstacles, one polyline per result (Bug A's cycle in black), robots animated."""
    viewer = Viewer(title=title)
    b = world.bounds
    viewer.add_shape("workspace/floor", b, color=FLOOR_COLOR, z=-SHAPE_HEIGHT, height=0.25 * SHAPE_HEIGHT)
    corners = b.vertices()
    viewer.add_polyline("workspace/outline", np.vstack([corners, corners[:1]]), color=OUTLINE_COLOR)
    height = 0.05 * max(b.xmax - b.xmin, b.ymax - b.ymin)
    for k, obstacle in enumerate(world.obstacles):
        viewer.add_mesh(f"workspace/obstacles/o{k}", wall_mesh(obstacle.rings(), height), color=OBSTACLE_COLOR)
    radius = 0.015 * max(b.xmax - b.xmin, b.ymax - b.ymin)
    viewer.add_shape("workspace/goal", Disk(1.5 * radius, Pose2(*world.goal)), color=GOLD)
    tracks = {}
    for k, result in enumerate(results):
        name, color = result.algorithm, PATH_COLORS.get(result.algorithm, PURPLE)
        lift = 0.002 * height * (k + 1)  # overlapping paths stay visible
        if result.length > 0.0:  # a run that starts at its goal has nothing to draw but the robot
            viewer.add_mesh(f"workspace/paths/{name}", ribbon_mesh(result.path, 0.6 * radius, lift), color=color)
        if result.cycle is not None:
            viewer.add_mesh(f"workspace/paths/{name}_cycle", ribbon_mesh(result.cycle, 0.3 * radius, 2 * lift), color=CYCLE_COLOR)
        viewer.add_shape(f"workspace/robots/{name}", Disk(radius), color=color, z=0.5 * height, height=height)
        positions = resample(result.path, frames)
        tracks[f"workspace/robots/{name}"] = planar_transforms(np.column_stack([positions, np.zeros(frames)]))
    if tracks:
        viewer.animate(tracks, fps=30.0)
    frame_camera(viewer, b.xmin, b.ymin, b.xmax, b.ymax)
    return viewer
