"""Matplotlib figures of C-obstacles (``Figure`` objects, no pyplot state; files at paths the caller picks).

``docs_pictures`` writes the README and ``docs/answers.md`` pictures of the
examples in ``motionlab.scenarios.cobstacle.examples``
(``python -m motionlab.scenarios.docs_pictures DIR --only cobstacle``).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.patches import Circle
from mpl_toolkits.mplot3d.art3d import Poly3DCollection

from motionlab.geometry.minkowski import DiskMinkowskiSum, translating_cobstacle
from motionlab.geometry.shapes import ConvexPolygon
from motionlab.planning.cobstacles.grid import CObstacleGrid, validated_obstacles
from motionlab.planning.cobstacles.pr_arm import pr_cobstacle
from motionlab.robots.pr_arm import PRArm
from motionlab.scenarios.cobstacle import examples
from motionlab.scenarios.cobstacle.mesh import grid_surface
from motionlab.scenarios.figure_shapes import OBSTACLE_GREY

OBSTACLE = OBSTACLE_GREY
COBSTACLE = "tab:orange"


def _fill(ax: Axes, vertices: np.ndarray, **style: Any) -> None:
    ax.fill(*np.vstack([vertices, vertices[:1]]).T, **style)


def _save(fig: Figure, path: str | Path) -> Path:
    out = Path(path)
    fig.tight_layout()
    fig.savefig(out)
    return out


def save_disk_figure(grown: DiskMinkowskiSum, path: str | Path) -> Path:
    """The polygon, its grown boundary (arcs at convex corners) and the disk touching it at a few places."""
    fig = Figure(figsize=(6, 6), dpi=90)
    ax = fig.subplots()
    _fill(ax, grown.vertices, color=OBSTACLE, label="obstacle O")
    pieces = grown.boundary(spacing=0.02 * grown.radius + 1e-3)
    for k, piece in enumerate(pieces):
        ax.plot(*piece.T, color=COBSTACLE, lw=2, label="O ⊕ disk(R)" if k == 0 else None)
    samples = np.vstack(pieces)
    for center in samples[:: max(1, len(samples) // 7)]:
        ax.add_patch(Circle(center, grown.radius, fill=False, color="tab:blue", lw=1))
        ax.plot(*center, ".", color="tab:blue")
    ax.set_aspect("equal")
    ax.legend(loc="upper right", fontsize=8)
    ax.set_title(f"C-obstacle of a translating disk, R = {grown.radius:g}")
    return _save(fig, path)


def save_polygon_figure(obstacle: ConvexPolygon, robot: ConvexPolygon, cobstacle: ConvexPolygon, path: str | Path) -> Path:
    """O, O ⊕ (−A), and the robot A placed at each C-obstacle vertex (touching O)."""
    fig = Figure(figsize=(6, 6), dpi=90)
    ax = fig.subplots()
    _fill(ax, cobstacle.vertices(), color=COBSTACLE, alpha=0.35, label="O ⊕ (−A)")
    _fill(ax, obstacle.vertices(), color=OBSTACLE, label="obstacle O")
    for k, q in enumerate(cobstacle.vertices()):
        _fill(ax, robot.local_vertices + q, fill=False, edgecolor="tab:blue", lw=1, label="robot A at a vertex" if k == 0 else None)
        ax.plot(*q, ".", color="tab:blue")
    ax.set_aspect("equal")
    ax.legend(loc="upper right", fontsize=8)
    ax.set_title(f"translating convex robot: {len(cobstacle.local_vertices)} vertices (m + n = "
                 f"{len(obstacle.local_vertices) + len(robot.local_vertices)})")
    return _save(fig, path)


def _surface_axes(fig: Figure, position: int, grid: CObstacleGrid, title: str) -> None:
    mesh = grid_surface(grid)
    ax = fig.add_subplot(position, projection="3d")
    triangles = mesh.vertices[mesh.faces]
    ax.add_collection3d(Poly3DCollection(triangles, facecolor=COBSTACLE, edgecolor="none", alpha=0.55))
    lo, hi = mesh.bounds
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_zlim(-np.pi, np.pi)
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.set_zlabel("θ (rad)")
    ax.set_title(title)


def save_surface_figure(
    grid: CObstacleGrid,
    obstacles: Sequence[np.ndarray],
    path: str | Path,
    title: str,
    outlines: Sequence[np.ndarray] = (),
) -> Path:
    """Workspace obstacles (and 2-D C-obstacle ``outlines``) beside the (x, y, theta) C-obstacle surface."""
    fig = Figure(figsize=(11, 5), dpi=72)
    ax = fig.add_subplot(121)
    for polygon in obstacles:
        _fill(ax, polygon, color=OBSTACLE)
    for outline in outlines:
        ax.plot(*outline.T, color=COBSTACLE, lw=2)
    ax.set_xlim(grid.values[2][0], grid.values[2][-1])
    ax.set_ylim(grid.values[1][0], grid.values[1][-1])
    ax.set_aspect("equal")
    ax.set_title("workspace")
    _surface_axes(fig, 122, grid, title)
    return _save(fig, path)


def save_pr_figure(arm: PRArm, obstacles: Sequence[np.ndarray], grid: CObstacleGrid, path: str | Path) -> Path:
    """The PR arm's workspace (rail, obstacles, a fan of bar poses) beside its (x, theta) C-obstacle."""
    fig = Figure(figsize=(12, 5), dpi=90)
    (left, right) = fig.subplots(1, 2)
    for polygon in obstacles:
        _fill(left, polygon, color=OBSTACLE)
    left.plot([arm.x_min, arm.x_max], [arm.base_y, arm.base_y], color="black", lw=3, label="prismatic rail")
    fan = np.column_stack([np.full(8, 0.5 * (arm.x_min + arm.x_max)), np.linspace(-np.pi, np.pi, 9)[:-1]])
    joint, tip = arm.bar_segments(fan)
    for a, b in zip(joint, tip):
        left.plot([a[0], b[0]], [a[1], b[1]], color="tab:blue", lw=1.5)
    left.set_aspect("equal")
    left.legend(loc="upper right", fontsize=8)
    left.set_title("workspace: bar of length %g" % arm.bar_length)
    thetas, xs = grid.values
    right.imshow(grid.occupied, origin="lower", aspect="auto", cmap="Oranges",
                 extent=(xs[0], xs[-1], thetas[0], thetas[-1]))
    right.set_xlabel("x (prismatic)")
    right.set_ylabel("θ (rad)")
    right.set_title(f"(x, θ) C-obstacle: {100 * grid.fraction:.1f} % of the grid")
    return _save(fig, path)


def docs_pictures(directory: Path) -> list[Path]:
    """``cobstacle_{disk,polygon,rotating_disk,pr,sampled}.png`` of the examples, in ``directory``."""
    grown = DiskMinkowskiSum(examples.parse_polygon(examples.DISK_OBSTACLE, "disk obstacle"), examples.DISK_RADIUS)
    obstacle = ConvexPolygon(examples.parse_polygon(examples.CONVEX_OBSTACLE, "convex obstacle"))
    robot = ConvexPolygon(examples.parse_polygon(examples.CONVEX_ROBOT, "convex robot"))
    arm = PRArm()
    pr_obstacles = list(validated_obstacles([examples.parse_polygon(o, "pr obstacle") for o in examples.PR_OBSTACLES]))
    l_robot = examples.parse_polygon(examples.SAMPLED_ROBOT, "sampled robot")
    sampled_obstacles = list(validated_obstacles([examples.parse_polygon(o, "sampled obstacle") for o in examples.SAMPLED_OBSTACLES]))
    return [
        save_disk_figure(grown, directory / "cobstacle_disk.png"),
        save_polygon_figure(obstacle, robot, translating_cobstacle(obstacle, robot), directory / "cobstacle_polygon.png"),
        save_surface_figure(
            examples.rotating_disk_grid(grown, examples.ROTATING_DISK_COUNTS), [grown.vertices], directory / "cobstacle_rotating_disk.png",
            "rotating disk: the 2-D C-obstacle extruded along θ", grown.boundary(0.05 * grown.radius),
        ),
        save_pr_figure(arm, pr_obstacles, pr_cobstacle(arm, pr_obstacles, *examples.PR_COUNTS), directory / "cobstacle_pr.png"),
        save_surface_figure(
            examples.sampled_grid(l_robot, sampled_obstacles, examples.SAMPLED_COUNTS), sampled_obstacles,
            directory / "cobstacle_sampled.png", "sampled C-obstacle of a polygonal robot",
        ),
    ]
