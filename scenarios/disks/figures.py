"""Matplotlib figures of disk-fleet problems (``Figure`` objects, no pyplot state; files at paths the caller picks).

``docs_pictures`` writes the README picture of the course-style families
(``python -m motionlab.scenarios.docs_pictures DIR --only disks``).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.patches import Circle, Polygon, Rectangle as RectanglePatch

from motionlab.geometry.errors import InputError
from motionlab.geometry.shapes import Disk, polygon_vertices
from motionlab.planning.problem import Scenario
from motionlab.robots.disk_fleet import DiskFleet
from motionlab.scenarios.disks.families import EVALUATION_SEEDS, FAMILIES, family_scenario
from motionlab.scenarios.viewer.palette import rgb01, robot_color

OBSTACLE = "0.55"
FAMILY_PICTURE_SEED = EVALUATION_SEEDS[0]
"""The seed the families picture shows (the first evaluation problem of each family)."""


def draw_disk_scenario(ax: Axes, scenario: Scenario) -> None:
    """The workspace, obstacles (grey), each disk at its start (filled) and goal (dashed outline), joined by a line."""
    if not isinstance(scenario.robot, DiskFleet):
        raise InputError(f"scenario {scenario.name!r}: expected a disk fleet, got {type(scenario.robot).__name__}")
    ws = scenario.workspace
    ax.add_patch(RectanglePatch((ws.xmin, ws.ymin), ws.xmax - ws.xmin, ws.ymax - ws.ymin, fill=False, color="k", lw=1))
    for shape in scenario.obstacles:
        if isinstance(shape, Disk):
            ax.add_patch(Circle(tuple(shape.center), shape.radius, color=OBSTACLE))
        else:
            ax.add_patch(Polygon(polygon_vertices(shape), closed=True, color=OBSTACLE))
    starts, goals = scenario.start.reshape(-1, 2), scenario.goal.reshape(-1, 2)
    for k, (radius, start, goal) in enumerate(zip(scenario.robot.radii, starts, goals)):
        color = rgb01(robot_color(k))
        ax.plot([start[0], goal[0]], [start[1], goal[1]], color=color, lw=0.8, alpha=0.5)
        ax.add_patch(Circle(tuple(start), radius, color=color))
        ax.add_patch(Circle(tuple(goal), radius, fill=False, color=color, lw=1.2, ls="--"))
    ax.set_xlim(ws.xmin, ws.xmax)
    ax.set_ylim(ws.ymin, ws.ymax)
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])


def save_families_figure(families: Sequence[str], seed: int, path: str | Path) -> Path:
    """One panel per family: problem ``seed`` of each, as ``draw_disk_scenario`` draws it."""
    if not families:
        raise InputError("families: expected at least one family")
    fig = Figure(figsize=(2.6 * len(families), 3.0), dpi=90)
    for ax, family in zip(fig.subplots(1, len(families), squeeze=False)[0], families):
        scenario = family_scenario(family, seed)
        draw_disk_scenario(ax, scenario)
        ax.set_title(scenario.name, fontsize=9)
    fig.suptitle("starts filled, goals dashed; every disk must cross", fontsize=9)
    fig.tight_layout()
    out = Path(path)
    fig.savefig(out)
    return out


def docs_pictures(directory: Path) -> list[Path]:
    """``disk_families.png``: the first evaluation problem of every feasible family."""
    feasible = [name for name, spec in FAMILIES.items() if not spec.infeasible]
    return [save_families_figure(feasible, FAMILY_PICTURE_SEED, directory / "disk_families.png")]
