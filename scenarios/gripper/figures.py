"""Matplotlib pictures of the gripper (``Figure`` objects, no pyplot state; files at paths the caller picks).

``docs_pictures`` writes the README pictures (``python -m motionlab.scenarios.docs_pictures DIR --only gripper``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path

import numpy as np
from matplotlib.axes import Axes
from matplotlib.colors import ListedColormap
from matplotlib.figure import Figure
from matplotlib.patches import Polygon

from motionlab.geometry.obb import shapes_from_boxes
from motionlab.planning.gripper.grid import FREE, SELF, CSpaceGrid, GripperEnv, cspace_grid
from motionlab.robots.gripper import BOX_NAMES, FINGER_HALF_LENGTH, HALF_WIDTH, PALM_HALF_LENGTH, Gripper
from motionlab.scenarios.gripper.env import DATA_DIR, load_gripper_env

BOX_COLORS = {
    "link1": "tab:blue", "link2": "tab:orange", "palm": "tab:green", "finger_left": "tab:olive", "finger_right": "tab:olive"
}


def draw_robot(ax: Axes, robot: Gripper, q: Sequence[float], alpha: float = 0.8, labels: bool = True) -> None:
    """Draw the robot boxes at configuration ``q`` (radians) and its joints on ``ax``."""
    legend = {"link1": "link 1", "link2": "link 2", "palm": "palm (on joint 3)", "finger_left": "fingers"}
    for name, shape in zip(BOX_NAMES, robot.shapes(q)):
        label = legend.get(name) if labels else None
        patch = Polygon(shape.vertices(), closed=True, fc=BOX_COLORS[name], ec="black", lw=0.8, alpha=alpha, label=label)
        ax.add_patch(patch)
    joints = np.array([robot.base, robot.joint2(q[0]), robot.joint3(q[0], q[1])])
    ax.plot(*joints.T, "o", color="black", ms=5, zorder=5, label="joints 1, 2, 3" if labels else None)


def draw_env(ax: Axes, env: GripperEnv) -> None:
    """Draw the obstacle boxes of ``env`` on ``ax``."""
    for shape in shapes_from_boxes(env.obstacles):
        ax.add_patch(Polygon(shape.vertices(), closed=True, fc="0.65", ec="0.3", lw=0.8))


def save_geometry_figure(path: str | Path, robot: Gripper, q: Sequence[float]) -> Path:
    """Write a PNG of the robot at ``q`` with its box sizes in the title and legend."""
    out = Path(path)
    fig = Figure(figsize=(7, 5.2), dpi=80)
    ax = fig.subplots()
    draw_robot(ax, robot, q)
    ax.set_aspect("equal")
    ax.autoscale_view()
    ax.margins(0.15)
    ax.grid(True, lw=0.3)
    ax.legend(loc="lower right", fontsize=8)
    ax.set_title(
        f"gripper: links {robot.length_12:g} and {robot.length_23:g} long, half-width {HALF_WIDTH:g};\n"
        f"palm half-extents {HALF_WIDTH:g} x {PALM_HALF_LENGTH:g} on joint 3, "
        f"fingers {FINGER_HALF_LENGTH:g} x {HALF_WIDTH:g}; q = ({q[0]:.2f}, {q[1]:.2f}, {q[2]:.2f}) rad",
        fontsize=9,
    )
    fig.tight_layout()
    fig.savefig(out)
    return out


def save_slices_figure(path: str | Path, env: GripperEnv, grid: CSpaceGrid, q3_indices: Sequence[int]) -> Path:
    """Write a PNG: the workspace, then (q1, q2) label slices of ``grid`` at the given q3 indices."""
    out = Path(path)
    fig = Figure(figsize=(3.3 * (1 + len(q3_indices)), 3.4), dpi=80)
    axes = fig.subplots(1, 1 + len(q3_indices))
    draw_env(axes[0], env)
    draw_robot(axes[0], env.robot, (0.4, 0.9, -0.6), labels=False)
    reach = env.robot.reach
    axes[0].set_xlim(env.robot.base_x - reach, env.robot.base_x + reach)
    axes[0].set_ylim(env.robot.base_y - reach, env.robot.base_y + reach)
    axes[0].set_aspect("equal")
    axes[0].set_title(f"{env.name}", fontsize=9)
    # colour index: 0 free, 1 self, 2 obstacle
    kinds = np.where(grid.labels == FREE, 0, np.where(grid.labels == SELF, 1, 2))
    cmap = ListedColormap(["white", "tab:red", "0.45"])
    a3 = grid.axes()[2]
    for ax, k in zip(axes[1:], q3_indices):
        turn = 2 * math.pi
        ax.imshow(
            kinds[:, :, k].T, origin="lower", extent=(0, turn, 0, turn), cmap=cmap, vmin=0, vmax=2, interpolation="nearest"
        )
        ax.set_xlabel("q1 (rad)")
        ax.set_ylabel("q2 (rad)")
        ax.set_title(f"q3 = {a3[k]:.2f}: white free, red self, grey obstacle", fontsize=8)
    fig.tight_layout()
    fig.savefig(out)
    return out


def docs_pictures(directory: Path) -> list[Path]:
    """The README pictures: ``gripper_geometry.png`` and ``gripper_cspace_slices.png`` in ``directory``."""
    env = load_gripper_env(DATA_DIR / "gripper_cluttered.env")
    geometry = save_geometry_figure(directory / "gripper_geometry.png", env.robot, (0.5, 0.8, -0.6))
    grid = cspace_grid(env, (120, 120, 8))
    return [geometry, save_slices_figure(directory / "gripper_cspace_slices.png", env, grid, (0, 2, 4))]
