"""Matplotlib figures of disk-fleet problems (``Figure`` objects, no pyplot state; files at paths the caller picks).

``docs_pictures`` writes the README picture of the course-style families
(``python -m motionlab.scenarios.docs_pictures DIR --only disks``).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.patches import Circle, Rectangle as RectanglePatch

from motionlab.geometry.errors import InputError
from motionlab.planning.problem import Scenario
from motionlab.robots.disk_fleet import DiskFleet
from motionlab.scenarios.disks.families import EVALUATION_SEEDS, FAMILIES, family_scenario
from motionlab.scenarios.figure_shapes import draw_obstacles
from motionlab.scenarios.viewer.palette import rgb01, robot_color

FAMILY_PICTURE_SEED = EVALUATION_SEEDS[0]
"""The seed the families picture shows (the first evaluation problem of each family)."""


def draw_disk_scenario(ax: Axes, scenario: Scenario) -> None:
    """The workspace, obstacles (grey), each disk at its start (filled) and goal (dashed outline), joined by a line.

    Raises
    ------
    InputError
        If the scenario's robot is not a disk fleet.
    """
    if not isinstance(scenario.robot, DiskFleet):
        raise InputError(f"robot: scenario {scenario.name!r} needs a DiskFleet, got {type(scenario.robot).__name__}")
    ws = scenario.workspace
    ax.add_patch(RectanglePatch((ws.xmin, ws.ymin), ws.xmax - ws.xmin, ws.ymax - ws.ymin, fill=False, color="k", lw=1))
    draw_obstacles(ax, scenario.obstacles)
    starts, goals = scenario.start.reshape(-1, 2), scenario.goal.reshape(-1, 2)
    for k, (radius, start, goal) in enumerate(zip(scenario.robot.radii, starts, goals)):
        color = rgb01(robot_color(k))
        ax.plot([start[0], goal[0]], [start[1], goal[1]], color=color, lw=0.8, alpha=0.5, zorder=0.5)  # under the obstacles
        ax.add_patch(Circle(tuple(goal), radius, fill=False, color=color, lw=1.2, ls="--", zorder=3))
        ax.add_patch(Circle(tuple(start), radius, color=color, zorder=4))
    ax.set_xlim(ws.xmin, ws.xmax)
    ax.set_ylim(ws.ymin, ws.ymax)
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])


def families_figure(families: Sequence[str], seed: int) -> tuple[Figure, list[Scenario]]:
    """One panel per family, left to right: problem ``seed`` of each (four disks), and the scenarios drawn.

    Raises
    ------
    InputError
        If ``families`` is empty or a single string, or names an unknown family.
    """
    if isinstance(families, str) or not families:
        raise InputError(f"families: expected a non-empty list of family names, got {families!r}")
    scenarios = [family_scenario(family, seed) for family in families]
    fig = Figure(figsize=(2.6 * len(scenarios), 3.0), dpi=90)
    for ax, scenario in zip(fig.subplots(1, len(scenarios), squeeze=False)[0], scenarios):
        draw_disk_scenario(ax, scenario)
        ax.set_title(scenario.name, fontsize=9)
    fig.suptitle("starts filled, goals dashed; every disk must reach its goal, but a parked one (its start is its goal)", fontsize=9)
    fig.tight_layout()
    return fig, scenarios


def docs_pictures(directory: Path) -> list[Path]:
    """``disk_families.png``: the first evaluation problem of every feasible family."""
    feasible = [name for name, spec in FAMILIES.items() if not spec.infeasible]
    fig, _ = families_figure(feasible, FAMILY_PICTURE_SEED)
    out = directory / "disk_families.png"
    fig.savefig(out)
    return [out]
