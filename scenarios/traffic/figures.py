"""Pictures of a traffic run: a PNG (one frame plus collisions per step), a GIF animation,
and a PNG of the spatial grid at work.

matplotlib ``Figure`` objects (no pyplot state, no global backend); files go where the caller says. Both show a
``window`` metres long stretch of the highway, by default the one around
the first collision, since a whole highway of thousands of vehicles is too
long to read at once. Colliding vehicles are red.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from matplotlib.animation import FuncAnimation, PillowWriter
from matplotlib.axes import Axes
from matplotlib.collections import LineCollection, PolyCollection
from matplotlib.figure import Figure
from matplotlib.patches import Circle, Rectangle
from numpy.typing import NDArray

from motionlab.geometry.broadphase import SpatialGrid
from motionlab.geometry.errors import InputError
from motionlab.geometry.types import ProgressCallback
from motionlab.geometry.validation import integer, positive_float, progress_callback
from motionlab.scenarios.traffic.simulation import TrafficRun, simulate_traffic

KIND_COLORS = ("tab:blue", "tab:olive")
"""Face colours of cars and trucks; colliding vehicles are drawn red."""

MAX_CELL_LINES = 300
"""Most cell boundaries a grid panel draws along an axis (~3 px apart); finer cells would only grey the picture."""


def focus_step(run: TrafficRun) -> int:
    """The step with the most colliding pairs (the first such step; 0 when nothing collides)."""
    return int(np.argmax(run.pairs_per_step))


def focus_window(run: TrafficRun, window: float) -> tuple[float, float]:
    """(x0, x1) of a ``window`` m stretch centred on the first collision at ``focus_step``."""
    length = min(positive_float(window, "window"), run.width)
    step = focus_step(run)
    pairs = run.pairs[step]
    center = run.poses[step, pairs[0, 0], 0] if len(pairs) else 0.5 * length
    x0 = float(np.clip(center - 0.5 * length, 0.0, run.width - length))
    return x0, x0 + length


def _colliding(run: TrafficRun, step: int) -> NDArray[np.bool_]:
    hit = np.zeros(len(run.fleet), dtype=bool)
    hit[run.pairs[step].ravel()] = True
    return hit


def _draw_road(ax: Axes, run: TrafficRun, x0: float, x1: float) -> PolyCollection:
    ax.axhspan(0.0, run.height, color="0.85", zorder=0)
    for lane in range(1, run.options.lanes):
        ax.axhline(lane * run.options.lane_width, color="white", lw=1, ls=(0, (6, 6)), zorder=1)
    for edge in (0.0, run.height):
        ax.axhline(edge, color="0.3", lw=1.5, zorder=1)
    vehicles = PolyCollection([], edgecolors="0.1", linewidths=0.5, zorder=2)
    ax.add_collection(vehicles)
    ax.set_xlim(x0, x1)
    ax.set_ylim(-1.0, run.height + 1.0)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    return vehicles


def _update_vehicles(vehicles: PolyCollection, run: TrafficRun, step: int, x0: float, x1: float) -> None:
    polygons = run.fleet.polygons(run.poses[step])
    shown = np.flatnonzero((run.poses[step, :, 0] > x0 - 10.0) & (run.poses[step, :, 0] < x1 + 10.0))
    hit = _colliding(run, step)
    vehicles.set_verts([polygons[n, : run.fleet.counts[n]] for n in shown])
    vehicles.set_facecolor(["tab:red" if hit[n] else KIND_COLORS[run.fleet.kinds[n] % 2] for n in shown])


def save_traffic_png(run: TrafficRun, path: str | Path, window: float = 160.0) -> Path:
    """Write a PNG: the highway stretch at ``focus_step`` above the colliding pairs per step."""
    x0, x1 = focus_window(run, window)
    step = focus_step(run)
    fig = Figure(figsize=(10, 4.4))
    (road, counts) = fig.subplots(2, 1, gridspec_kw={"height_ratios": [1, 1]})
    _update_vehicles(_draw_road(road, run, x0, x1), run, step, x0, x1)
    road.set_title(
        f"{len(run.fleet)} vehicles on a {run.width / 1000:.1f} km x {run.height:.1f} m highway, "
        f"t = {step * run.options.dt:.1f} s (red: colliding)"
    )
    time_axis = np.arange(len(run.pairs)) * run.options.dt
    counts.step(time_axis, run.pairs_per_step, where="post", color="tab:red")
    counts.set_xlabel("time (s)")
    counts.set_ylabel("colliding pairs")
    seconds = ", ".join(f"{m} {1000 * s / len(run.pairs):.2f} ms" for m, s in run.seconds.items())
    counts.set_title(f"collision detection per step: {seconds}; methods agree: {run.agree}", fontsize=9)
    fig.tight_layout()
    out = Path(path)
    fig.savefig(out, dpi=90)
    return out


def save_traffic_gif(
    run: TrafficRun,
    path: str | Path,
    window: float = 160.0,
    fps: int = 10,
    max_frames: int = 120,
    progress: ProgressCallback | None = None,
) -> Path:
    """Write a GIF of the stretch around the first collision (matplotlib ``PillowWriter``).

    At most ``max_frames`` frames, evenly subsampled from the run's steps;
    ``progress(done, total)`` is called after each frame is drawn.
    """
    integer(fps, "fps", 1)
    integer(max_frames, "max_frames", 1)
    progress_callback(progress)
    x0, x1 = focus_window(run, window)
    frames = np.unique(np.linspace(0, len(run.pairs) - 1, min(max_frames, len(run.pairs))).astype(int))
    fig = Figure(figsize=(10, 2.0))
    ax = fig.subplots()
    vehicles = _draw_road(ax, run, x0, x1)
    title = ax.set_title("")
    fig.tight_layout()

    def draw(step: int) -> tuple:
        _update_vehicles(vehicles, run, step, x0, x1)
        title.set_text(f"t = {step * run.options.dt:5.1f} s, colliding pairs: {len(run.pairs[step])}")
        return vehicles, title

    out = Path(path)
    def drawn(frame: int, total: int) -> None:
        if progress is not None:
            progress(frame + 1, total)

    FuncAnimation(fig, draw, frames=frames, blit=False).save(out, writer=PillowWriter(fps=fps), dpi=70, progress_callback=drawn)
    return out


def _draw_grid_panel(ax: Axes, run: TrafficRun, step: int, grid: SpatialGrid, x0: float, x1: float) -> None:
    """Cells, one vehicle's checked neighbourhood, and its candidate / colliding partners."""
    vehicles = _draw_road(ax, run, x0, x1)
    _update_vehicles(vehicles, run, step, x0, x1)
    d, k = grid.spacing, grid.reach
    drawn = _draw_cell_lines(ax, d, (x0, x1), (-1.0, run.height + 1.0))
    poses = run.poses[step]
    pairs = run.pairs[step]
    me = int(pairs[0, 0]) if len(pairs) else int(np.argmin(np.abs(poses[:, 0] - 0.5 * (x0 + x1))))
    ci, cj = grid.cells(poses[me : me + 1, :2])[0]
    ax.add_patch(Rectangle(((ci - k - 0.5) * d, (cj - k - 0.5) * d), (2 * k + 1) * d, (2 * k + 1) * d,
                           facecolor="gold", alpha=0.25, zorder=1.6))
    ax.add_patch(Circle(poses[me, :2], run.fleet.radii[me], fill=False, ls="--", color="black", lw=0.8, zorder=3))
    candidates = grid.candidate_pairs(poses[:, :2])
    partners = np.concatenate([candidates[candidates[:, 0] == me, 1], candidates[candidates[:, 1] == me, 0]])
    hits = set(pairs[pairs[:, 0] == me, 1].tolist()) | set(pairs[pairs[:, 1] == me, 0].tolist())
    segments = [(poses[me, :2], poses[p, :2]) for p in partners]
    colors = ["tab:red" if p in hits else "0.2" for p in partners]
    ax.add_collection(LineCollection(segments, colors=colors, linewidths=1.0, zorder=4))
    ax.set_title(
        f"d = {d:.4g} m: (2k+1)^2 = {grid.cells_checked:,} cells per vehicle; vehicle {me} has "
        f"{len(partners)} candidates, {len(hits)} collide"
        + (" (d < r*sqrt(2): one vehicle per cell)" if grid.single_occupancy else "")
        + ("" if drawn else "; cells too fine to draw"),
        fontsize=9,
        wrap=True,
    )


def _draw_cell_lines(ax: Axes, d: float, x_range: tuple[float, float], y_range: tuple[float, float]) -> bool:
    """Draw the cell boundaries (i + 1/2) d across the panel, or nothing when more than ``MAX_CELL_LINES`` per axis; whether drawn."""
    first = [math.floor(low / d) - 1 for low in (x_range[0], y_range[0])]
    last = [math.ceil(high / d) for high in (x_range[1], y_range[1])]
    if max(b - a for a, b in zip(first, last)) > MAX_CELL_LINES:
        return False
    xs, ys = ((np.arange(a, b + 1) + 0.5) * d for a, b in zip(first, last))
    ax.vlines(xs, *y_range, color="0.5", lw=0.4, zorder=1.5)
    ax.hlines(ys, *x_range, color="0.5", lw=0.4, zorder=1.5)
    return True


def save_grid_png(
    run: TrafficRun, path: str | Path, spacings: tuple[float | None, ...] = (None,), window: float = 70.0
) -> Path:
    """Write a PNG of the spatial grid at ``focus_step``, one panel per grid spacing (None = 2R).

    Each panel shows the cells, the (2k+1)^2 neighbourhood checked for one
    colliding vehicle (shaded), its bounding circle, and lines to its
    candidate partners (red where they collide).
    """
    if not spacings:
        raise InputError("spacings: expected at least one grid spacing")
    x0, x1 = focus_window(run, window)
    step = focus_step(run)
    fig = Figure(figsize=(9, 2.4 * len(spacings)))
    axes = fig.subplots(len(spacings), 1, squeeze=False)
    for ax, spacing in zip(axes[:, 0], spacings):
        _draw_grid_panel(ax, run, step, SpatialGrid(run.grid.circumradius, run.grid.inradius, spacing), x0, x1)
    fig.tight_layout()
    out = Path(path)
    fig.savefig(out, dpi=90)
    return out


def docs_pictures(directory: Path) -> list[Path]:
    """The README pictures, from 300 vehicles over 400 steps with seed 1.

    ``traffic_highway.png``: the highway stretch at the step with the most
    collisions, and colliding pairs per step. ``traffic_grid.png``: the
    spatial grid at three spacings, the default d = 2R, d = 4 m and
    d < r sqrt(2).
    """
    run = simulate_traffic(300, 400, seed=1, methods=("grid", "fcl", "all_pairs"))
    fine = 0.99 * run.grid.inradius * math.sqrt(2.0)
    highway = save_traffic_png(run, directory / "traffic_highway.png")
    return [highway, save_grid_png(run, directory / "traffic_grid.png", spacings=(None, 4.0, fine))]
