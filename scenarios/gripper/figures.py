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
from mpl_toolkits.mplot3d.art3d import Poly3DCollection
from numpy.typing import NDArray

from motionlab.geometry.obb import shapes_from_boxes
from motionlab.planning.gripper.grid import FREE, SELF, CSpaceGrid, GripperEnv, cspace_grid
from motionlab.planning.gripper.surface import free_surface
from motionlab.robots.gripper import BOX_NAMES, FINGER_HALF_LENGTH, HALF_WIDTH, PALM_HALF_LENGTH, Gripper
from motionlab.scenarios.gripper.env import BUILTIN_ENVS, load_gripper_env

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


SLICE_COLORS = ListedColormap(["white", "tab:red", "0.45"])
"""Slice colours: free, self-collision, obstacle."""

SURFACE_POINTS = 32
"""Grid points per axis, at most, of the free-space surface drawn in ``cspace.png`` (drawing cost grows with its cube)."""


def _draw_workspace(ax: Axes, env: GripperEnv, q: Sequence[float] = (0.4, 0.9, -0.6)) -> None:
    draw_env(ax, env)
    draw_robot(ax, env.robot, q, labels=False)
    reach = env.robot.reach
    ax.set_xlim(env.robot.base_x - reach, env.robot.base_x + reach)
    ax.set_ylim(env.robot.base_y - reach, env.robot.base_y + reach)
    ax.set_aspect("equal")
    ax.set_title(f"{env.name}", fontsize=9)


def _draw_slice(ax: Axes, grid: CSpaceGrid, k: int) -> None:
    """The (q1, q2) label slice at q3 index ``k``: white free, red self-collision, grey obstacle."""
    kinds = np.where(grid.labels[:, :, k] == FREE, 0, np.where(grid.labels[:, :, k] == SELF, 1, 2))
    turn = 2 * math.pi
    ax.imshow(kinds.T, origin="lower", extent=(0, turn, 0, turn), cmap=SLICE_COLORS, vmin=0, vmax=2, interpolation="nearest")
    ax.set_xlabel("q1 (rad)")
    ax.set_ylabel("q2 (rad)")
    ax.set_title(f"q3 = {grid.axes()[2][k]:.2f}: white free, red self, grey obstacle", fontsize=8)


def save_slices_figure(path: str | Path, env: GripperEnv, grid: CSpaceGrid, q3_indices: Sequence[int]) -> Path:
    """Write a PNG: the workspace, then (q1, q2) label slices of ``grid`` at the given q3 indices."""
    out = Path(path)
    fig = Figure(figsize=(3.3 * (1 + len(q3_indices)), 3.4), dpi=80)
    axes = fig.subplots(1, 1 + len(q3_indices))
    _draw_workspace(axes[0], env)
    for ax, k in zip(axes[1:], q3_indices):
        _draw_slice(ax, grid, k)
    fig.tight_layout()
    fig.savefig(out)
    return out


def resampled_free(grid: CSpaceGrid, points: int = SURFACE_POINTS) -> NDArray[np.bool_]:
    """The free grid at no more than ``points`` evenly spaced angles per axis (nearest grid point).

    Point j of an axis with n grid points and m = min(n, points) samples is
    grid point round(j n / m), within half a grid step of the angle 2 pi j / m.
    """
    picks = [np.round(np.arange(min(n, points)) * n / min(n, points)).astype(int) % n for n in grid.resolution]
    return grid.free[np.ix_(*picks)]


def save_cspace_figure(path: str | Path, env: GripperEnv, grid: CSpaceGrid, slices: int = 3) -> Path:
    """Write ``cspace.png``: the workspace, ``slices`` (q1, q2) label slices, and the free-space surface.

    The surface is the marching-cubes boundary of free space
    (``motionlab.planning.gripper.surface.free_surface``) of the grid
    resampled to at most ``SURFACE_POINTS`` angles per axis, in the cube
    [0, 2 pi]^3 (rad).
    """
    out = Path(path)
    fig = Figure(figsize=(3.4 * (2.5 + slices), 3.9), dpi=80)
    cells = fig.add_gridspec(1, 2 + slices, width_ratios=[1.0] * (1 + slices) + [1.5])
    _draw_workspace(fig.add_subplot(cells[0]), env)
    n3 = grid.resolution[2]
    for i, k in enumerate(np.round(np.arange(slices) * n3 / slices).astype(int) % n3):
        _draw_slice(fig.add_subplot(cells[1 + i]), grid, int(k))
    ax3 = fig.add_subplot(cells[1 + slices], projection="3d")
    coarse = resampled_free(grid)
    mesh = free_surface(coarse) if min(coarse.shape) >= 2 else None
    if mesh is not None and len(mesh.faces):
        ax3.add_collection3d(
            Poly3DCollection(mesh.vertices[mesh.faces], facecolors="tab:cyan", alpha=0.6, shade=True)
        )
    turn = 2 * math.pi
    ax3.set(xlim=(0, turn), ylim=(0, turn), zlim=(0, turn), xlabel="q1 (rad)", ylabel="q2 (rad)", zlabel="q3 (rad)")
    ax3.set_box_aspect((1, 1, 1), zoom=0.85)
    ax3.set_title(f"free-space boundary ({'x'.join(str(n) for n in coarse.shape)} resampled grid)", fontsize=8)
    fig.tight_layout()
    fig.savefig(out)
    return out


def docs_pictures(directory: Path) -> list[Path]:
    """The README pictures: ``gripper_geometry.png`` and ``gripper_cspace_slices.png`` in ``directory``."""
    env = load_gripper_env(BUILTIN_ENVS["cluttered"])
    geometry = save_geometry_figure(directory / "gripper_geometry.png", env.robot, (0.5, 0.8, -0.6))
    grid = cspace_grid(env, (120, 120, 8))
    return [geometry, save_slices_figure(directory / "gripper_cspace_slices.png", env, grid, (0, 2, 4))]
