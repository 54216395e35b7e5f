"""The viewer scene of disk-fleet plans: workspace, robots with start and goal ghosts, the path, the planner graph.

It turns a ``Scenario``, a path and a ``PlannerGraph`` into the plain shapes,
arrays and transforms that ``motionlab.scenarios.viewer`` draws.
"""

from __future__ import annotations

import logging
import math

import numpy as np
from numpy.typing import ArrayLike

from motionlab.geometry.types import Array, IntArray
from motionlab.geometry.errors import InputError
from motionlab.geometry.validation import finite_array, positive_float
from motionlab.planning.problem import Scenario
from motionlab.planning.result import PlannerGraph
from motionlab.robots.disk_fleet import DiskFleet
from motionlab.scenarios.viewer.palette import COLLIDING_COLOR, GHOST_OPACITY, lighten, rgb01, robot_color
from motionlab.scenarios.viewer.resample import resample_path
from motionlab.scenarios.viewer.scene import SHAPE_HEIGHT, Viewer, add_workspace, planar_transforms

logger = logging.getLogger(__name__)


def _circle(center: Array, radius: float, z: float, count: int = 64) -> Array:
    angles = np.linspace(0.0, 2.0 * math.pi, count + 1)
    return np.column_stack([center[0] + radius * np.cos(angles), center[1] + radius * np.sin(angles), np.full(count + 1, z)])


def _disk_fleet(scenario: Scenario) -> DiskFleet:
    if not isinstance(scenario, Scenario):
        raise InputError(f"scenario: expected a Scenario, got {type(scenario).__name__}")
    if not isinstance(scenario.robot, DiskFleet):
        raise InputError(
            f"scenario {scenario.name!r}: this view draws disk fleets, got a {type(scenario.robot).__name__} robot"
        )
    return scenario.robot


def add_scenario(viewer: Viewer, scenario: Scenario) -> None:
    """Draw a disk-fleet scenario: the viewer's ``add_workspace``, then robots and their start and goal ghosts.

    Nodes: ``workspace/robots/robot<k>`` (solid, at the start, the node
    ``animate_disk_path`` moves), ``workspace/start/robot<k>`` (translucent
    ghost) and ``workspace/goal/robot<k>`` plus ``workspace/goal/robot<k>_ring``
    (translucent ghost with an outline), robot k in ``robot_color(k)``.
    """
    fleet = _disk_fleet(scenario)
    add_workspace(viewer, scenario.workspace, scenario.obstacles, scenario.obstacle_names)
    ghost = dict(opacity=GHOST_OPACITY, z=-0.3 * SHAPE_HEIGHT, height=0.3 * SHAPE_HEIGHT)
    for k, (now, goal) in enumerate(zip(fleet.shapes(scenario.start), fleet.shapes(scenario.goal))):
        color = robot_color(k)
        viewer.add_shape(f"workspace/robots/robot{k}", now, color=color)
        viewer.add_shape(f"workspace/start/robot{k}", now, color=color, **ghost)
        viewer.add_shape(f"workspace/goal/robot{k}", goal, color=color, **ghost)
        ring = _circle(goal.center, goal.radius, 0.6 * SHAPE_HEIGHT)
        viewer.add_polyline(f"workspace/goal/robot{k}_ring", ring, color=color)


def _path_array(scenario: Scenario, path: ArrayLike) -> Array:
    d = _disk_fleet(scenario).dimension
    if np.ndim(path) == 2 and np.shape(path)[0] == 0:
        raise InputError("path: empty (0 waypoints); was the plan solved?")
    return finite_array(path, "path", (None, d))


def animate_disk_path(viewer: Viewer, scenario: Scenario, path: ArrayLike, fps: float = 30.0, speed: float = 0.25) -> int:
    """Animate all robots of ``add_scenario``'s scene along ``path`` together and draw each robot's trace.

    Parameters
    ----------
    viewer
        A viewer that ``add_scenario`` drew ``scenario`` into.
    scenario
        The planned scenario.
    path : array_like (k, 2N)
        Waypoints, k >= 1, robot k's centre in columns 2k, 2k + 1 (workspace units).
    fps
        Frames per second.
    speed
        Speed of the robot that moves furthest between waypoints (workspace units per second).

    Returns
    -------
    int
        Number of animation frames.
    """
    q = _path_array(scenario, path)
    count = _disk_fleet(scenario).count
    frames = resample_path(q, count, fps / positive_float(speed, "speed"))
    tracks = {}
    for k in range(count):
        if len(q) > 1:
            viewer.add_polyline(f"workspace/traces/robot{k}", q[:, 2 * k : 2 * k + 2], color=robot_color(k))
        poses = np.column_stack([frames[:, 2 * k], frames[:, 2 * k + 1], np.zeros(len(frames))])
        tracks[f"workspace/robots/robot{k}"] = planar_transforms(poses)
    viewer.animate(tracks, fps=fps)
    return len(frames)


def _graph_arrays(scenario: Scenario, graph: PlannerGraph) -> tuple[Array, IntArray]:
    if not isinstance(graph, PlannerGraph):
        raise InputError(f"graph: expected a PlannerGraph, got {type(graph).__name__}")
    vertices = finite_array(graph.vertices, "graph.vertices", (None, _disk_fleet(scenario).dimension))
    edges = np.asarray(graph.edges)
    if edges.size == 0:
        return vertices, np.zeros((0, 2), dtype=np.int64)
    if edges.ndim != 2 or edges.shape[1] != 2 or not np.issubdtype(edges.dtype, np.integer):
        raise InputError(f"graph.edges: expected (E, 2) integer vertex indices, got {edges.dtype} {edges.shape}")
    if edges.min() < 0 or edges.max() >= len(vertices):
        raise InputError(f"graph.edges: vertex indices must lie in [0, {len(vertices)}), got [{edges.min()}, {edges.max()}]")
    return vertices, edges.astype(np.int64)


def add_planner_graph(
    viewer: Viewer,
    scenario: Scenario,
    graph: PlannerGraph,
    group: str = "workspace/graph",
) -> None:
    """Draw a roadmap or tree projected into the workspace, one layer per robot.

    For robot k, each edge becomes the segment its centre sweeps, under
    ``<group>/robot<k>/free`` (robot colour, lightened) and
    ``<group>/robot<k>/colliding`` (``COLLIDING_COLOR``); the vertices become
    points under ``<group>/robot<k>/vertices``. An edge stored in both
    directions is drawn once.

    Colliding edges are those in ``graph.colliding`` (computed by planning,
    see ``planning.checked_planner_graph``); the viewer only draws them.
    """
    vertices, edges = _graph_arrays(scenario, graph)
    mask = np.asarray(graph.colliding)
    if mask.dtype != bool or mask.shape != (len(edges),):
        raise InputError(f"graph.colliding: expected a bool mask of shape ({len(edges)},), got {mask.dtype} {mask.shape}")
    if len(vertices) == 0:
        logger.info("planner graph is empty; nothing drawn")
        return
    _, first = np.unique(np.sort(edges, axis=1), axis=0, return_index=True)
    drawn, drawn_mask = edges[np.sort(first)], mask[np.sort(first)]
    z = 0.55 * SHAPE_HEIGHT
    for k in range(_disk_fleet(scenario).count):
        xy = vertices[:, 2 * k : 2 * k + 2]
        points = np.column_stack([xy, np.full(len(xy), z)])
        color = robot_color(k)
        viewer.add_point_cloud(f"{group}/robot{k}/vertices", points, np.tile(rgb01(color), (len(points), 1)), point_size=0.008)
        for name, keep, edge_color in (("free", ~drawn_mask, lighten(color)), ("colliding", drawn_mask, COLLIDING_COLOR)):
            if np.any(keep):
                viewer.add_segments(f"{group}/robot{k}/{name}", points[drawn[keep, 0]], points[drawn[keep, 1]], color=edge_color)


def plan_scene(scenario: Scenario, path: ArrayLike, graph: PlannerGraph | None = None, title: str | None = None) -> Viewer:
    """The scene of one plan: the scenario, the planner graph when given, and the path animated when not empty."""
    viewer = Viewer(title=title or f"motionlab: {scenario.name}")
    add_scenario(viewer, scenario)
    if graph is not None:
        add_planner_graph(viewer, scenario, graph)
    if np.size(path):
        animate_disk_path(viewer, scenario, path)
    return viewer
