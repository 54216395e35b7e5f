"""Matplotlib figures of bug-algorithm runs (``Figure`` objects, no pyplot state; files at paths the caller picks)."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.patches import PathPatch
from matplotlib.path import Path as MplPath

from motionlab.planning.bug import ALGORITHMS, BugResult, BugWorld, run_bug
from motionlab.scenarios.bug.worlds import WORLDS, builtin_world

COLORS = {"bug_a": "tab:red", "bug1": "tab:blue", "bug2": "tab:green"}


def _obstacle_patch(rings: Sequence) -> PathPatch:
    vertices, codes = [], []
    for k, ring in enumerate(rings):
        ring = ring if k == 0 else ring[::-1]  # holes opposite to the outer boundary
        vertices.extend([*ring, ring[0]])
        codes.extend([MplPath.MOVETO] + [MplPath.LINETO] * (len(ring) - 1) + [MplPath.CLOSEPOLY])
    return PathPatch(MplPath(vertices, codes), facecolor="0.7", edgecolor="0.3", linewidth=1.0)


def draw_world(ax: Axes, world: BugWorld) -> None:
    """Draw bounds, obstacles (with holes), start and goal on ``ax``."""
    b = world.bounds
    ax.plot([b.xmin, b.xmax, b.xmax, b.xmin, b.xmin], [b.ymin, b.ymin, b.ymax, b.ymax, b.ymin], color="0.2", lw=1)
    for obstacle in world.obstacles:
        ax.add_patch(_obstacle_patch(obstacle.rings()))
    ax.plot(*world.start, "o", color="black", ms=7, label="start")
    ax.plot(*world.goal, "*", color="gold", mec="black", ms=14, label="goal")
    ax.set_aspect("equal")
    ax.set_xlim(b.xmin - 0.5, b.xmax + 0.5)
    ax.set_ylim(b.ymin - 0.5, b.ymax + 0.5)


def save_bug_figure(world: BugWorld, results: Sequence[BugResult], path: str | Path, title: str = "") -> Path:
    """Write a PNG of ``world`` with every result's path (and Bug A's cycle, dashed) to ``path``."""
    out = Path(path)
    fig = Figure(figsize=(8, 8 * (world.bounds.half_y / world.bounds.half_x) + 0.8), dpi=90)
    ax = fig.subplots()
    draw_world(ax, world)
    for result in results:
        color = COLORS.get(result.algorithm, "tab:purple")
        ax.plot(*result.path.T, "-", color=color, lw=1.8, label=f"{result.algorithm}: {result.status}, L={result.length:.1f}")
        if result.cycle is not None:
            ax.plot(*result.cycle.T, "--", color="black", lw=1.0, label="repeating cycle")
    ax.legend(loc="upper left", fontsize=8, framealpha=0.85)
    ax.set_title(title)
    fig.tight_layout()
    fig.savefig(out)
    return out


def docs_pictures(directory: Path) -> list[Path]:
    """One PNG per built-in world with Bug A, Bug1 and Bug2 overlaid (``bug_<world>.png``), and
    ``bug_trap_counterexample.png``: Bug A and the circumnavigating Bug1 alone on the trap world."""
    written = []
    for name in WORLDS:
        world = builtin_world(name)
        results = [run_bug(world, algorithm) for algorithm in ALGORITHMS]
        written.append(save_bug_figure(world, results, directory / f"bug_{name}.png", f"{name}: Bug A, Bug1, Bug2"))
    trap = builtin_world("trap")
    title = "trap: Bug A cycles although a path exists; Bug1 (circumnavigating) reaches the goal"
    written.append(save_bug_figure(trap, [run_bug(trap, "bug_a"), run_bug(trap, "bug1")], directory / "bug_trap_counterexample.png", title))
    return written
