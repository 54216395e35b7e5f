"""PNG figures for the differential drive (matplotlib ``Figure`` objects, no pyplot state): the room with a path, and C-obstacle slices."""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path

import matplotlib
import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.patches import Polygon

from motionlab.geometry.errors import InputError
from motionlab.geometry.footprint_kernels import place
from motionlab.geometry.types import Array
from motionlab.geometry.validation import finite_array
from motionlab.planning.problem import Scenario, robot_of
from motionlab.planning.cobstacles.diff_drive import SE2CObstacles
from motionlab.planning.lattice.wheel_commands import path_poses
from motionlab.robots.diff_drive import Command, DiffDrive
from motionlab.scenarios.figure_shapes import draw_obstacles


def _draw_room(ax: Axes, scenario: Scenario) -> None:
    ws = scenario.workspace
    ax.add_patch(Polygon(ws.vertices(), closed=True, fill=False, edgecolor="black", linestyle="--", linewidth=0.8))
    draw_obstacles(ax, scenario.obstacles, scenario.obstacle_names)
    ax.set_aspect("equal")
    ax.set_xlim(ws.xmin - 0.4, ws.xmax + 0.4)
    ax.set_ylim(ws.ymin - 0.4, ws.ymax + 0.4)


def save_path_figure(scenario: Scenario, path: Array, commands: Sequence[Command], out: str | Path, title: str = "") -> Path:
    """The room, the planned path (k, 3), the simulated trajectory and footprints along it, as a PNG at ``out``.

    Raises
    ------
    InputError
        If the scenario's robot is not a differential drive, or ``path`` is not finite poses (``path_poses``).
    """
    robot = robot_of(scenario, DiffDrive)
    path = path_poses(path)
    fig = Figure(figsize=(7.5, 4.8), dpi=100)
    ax = fig.subplots()
    _draw_room(ax, scenario)
    duration = float(sum(c[2] for c in commands))
    poses = robot.trajectory(path[0], commands, np.linspace(0.0, duration, 600))
    for outline in place(robot.footprint, poses[:: max(1, len(poses) // 30)]):
        ax.add_patch(Polygon(outline, closed=True, fill=False, edgecolor="tab:blue", linewidth=0.5, alpha=0.6))
    if commands:
        ax.plot(poses[:, 0], poses[:, 1], color="tab:green", linewidth=1.5, label="simulated wheel commands")
        ax.plot(path[:, 0], path[:, 1], "o", color="tab:red", markersize=2.5, label="path vertices")
    else:  # nothing to drive: the robot stays where the path starts (at the goal, or with no path found)
        ax.plot(*path[0, :2], "o", color="tab:blue", markersize=4, label="robot (no motion)")
    ax.plot(*scenario.goal[:2], marker="*", color="gold", markersize=14, markeredgecolor="black", label="goal")
    ax.legend(loc="lower right", fontsize=7)
    ax.set_title(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(out)
    return Path(out)


def resolution_text(cobstacles: SE2CObstacles) -> str:
    """The grid's steps in words, e.g. ``C-obstacle grid: 0.1 x 0.1 workspace units, 15 deg``."""
    dx, dy, dtheta = cobstacles.resolution
    return f"C-obstacle grid: {dx:.3g} x {dy:.3g} workspace units, {math.degrees(dtheta):.3g} deg"


def save_cobstacle_figure(cobstacles: SE2CObstacles, out: str | Path, headings: Sequence[float] = (0.0, math.pi / 4, math.pi / 2)) -> Path:
    """Slices of the per-obstacle C-obstacles at a few headings (rad), one colour per obstacle, as a PNG
    whose title states the grid's steps.

    Raises
    ------
    InputError
        If ``headings`` is not one or more finite numbers (rad).
    """
    slices = finite_array(headings, "headings", (None,))
    if len(slices) == 0:
        raise InputError("headings: expected at least one heading (rad), got none")
    fig = Figure(figsize=(4.0 * len(slices), 3.2), dpi=100)
    axes = fig.subplots(1, len(slices), squeeze=False)
    palette = matplotlib.colormaps["tab10"]
    extent = (cobstacles.xs[0], cobstacles.xs[-1], cobstacles.ys[0], cobstacles.ys[-1])
    for ax, heading in zip(axes[0], slices):
        k = int(np.argmin(np.abs(np.angle(np.exp(1j * (cobstacles.thetas - heading))))))
        for m, name in enumerate(cobstacles.names):
            layer = np.zeros((*cobstacles.occupied.shape[2:], 4))
            layer[cobstacles.occupied[m, k]] = (*palette(m % 10)[:3], 0.55)
            ax.imshow(layer, origin="lower", extent=extent, interpolation="nearest")
            ax.plot([], [], "s", color=palette(m % 10), label=name)
        ax.set_title(f"theta = {math.degrees(cobstacles.thetas[k]):.0f} deg", fontsize=9)
        ax.set_aspect("equal")
    if cobstacles.names:  # a room without obstacles has no legend (matplotlib refuses ncol=0)
        axes[0][0].legend(loc="upper left", fontsize=6, bbox_to_anchor=(0.0, -0.12), ncol=len(cobstacles.names))
    fig.suptitle(resolution_text(cobstacles), fontsize=9)
    fig.tight_layout()
    fig.savefig(out)
    return Path(out)
