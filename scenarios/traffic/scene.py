"""A meshcat viewer page of a traffic run: the stretch around the worst collision, animated.

The page shows the road, the vehicles near ``focus_window`` at
``focus_step``, and ``max_frames`` consecutive steps centred on that step
(0.1 s each by default, played in real time). Colliding vehicles turn red:
each vehicle that collides in the shown frames has a red overlay that sits
on it while it collides and is parked far above the camera otherwise (the
viewer animates transforms, not colours).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from motionlab.geometry.shapes import ConvexPolygon, Rectangle
from motionlab.geometry.validation import integer
from motionlab.scenarios.traffic.simulation import TrafficRun
from motionlab.scenarios.traffic.figures import focus_step, focus_window
from motionlab.scenarios.viewer.palette import BLUE, COLLIDING_COLOR, OLIVE, ROAD_COLOR, WHITE
from motionlab.scenarios.viewer.scene import Viewer, planar_transforms

KIND_COLORS = (BLUE, OLIVE)
"""Cars blue, trucks olive (as in the PNG)."""

HIT_COLOR = COLLIDING_COLOR
SCENE_SIZE = 10.0
"""Length (viewer units) the shown stretch is scaled to, centred on the origin."""
PARKED_Z = 1.0e4
"""Height (m) where red overlays wait, out of view above the camera, while their vehicle is not colliding."""


def shown_frames(run: TrafficRun, max_frames: int) -> NDArray[np.int64]:
    """Up to ``max_frames`` consecutive step indices centred on ``focus_step``."""
    integer(max_frames, "max_frames", 1)
    steps = len(run.pairs)
    count = min(max_frames, steps)
    start = int(np.clip(focus_step(run) - count // 2, 0, steps - count))
    return np.arange(start, start + count)


def vehicle_tracks(
    run: TrafficRun, frames: NDArray[np.int64], vehicles: NDArray[np.int64]
) -> dict[str, NDArray[np.float64]]:
    """Per-frame (T, 4, 4) transforms of ``workspace/vehicles/v<n>`` and, for vehicles that
    collide in ``frames``, of their red overlay ``workspace/hits/v<n>`` (parked at PARKED_Z
    in the frames where they do not collide)."""
    colliding = np.zeros((len(frames), len(run.fleet)), dtype=bool)
    for row, step in enumerate(frames):
        colliding[row, run.pairs[step].ravel()] = True
    tracks = {}
    for n in vehicles:
        tracks[f"workspace/vehicles/v{n}"] = planar_transforms(run.poses[frames, n])
        if colliding[:, n].any():
            transforms = planar_transforms(run.poses[frames, n])
            transforms[~colliding[:, n], 2, 3] = PARKED_Z
            tracks[f"workspace/hits/v{n}"] = transforms
    return tracks


def traffic_viewer(run: TrafficRun, window: float = 160.0, max_frames: int = 150) -> Viewer:
    """A ``Viewer`` with the road, the vehicles near the focus window and their animation.

    Raises
    ------
    InputError
        If ``window`` or ``max_frames`` is not positive.
    """
    x0, x1 = focus_window(run, window)
    frames = shown_frames(run, max_frames)
    focus_x = run.poses[focus_step(run), :, 0]
    shown = np.flatnonzero((focus_x > x0 - 20.0) & (focus_x < x1 + 20.0))
    viewer = Viewer(title=f"motionlab traffic: {len(run.fleet)} vehicles")
    viewer.add_shape("workspace/road", Rectangle(x0 - 60.0, 0.0, x1 + 60.0, run.height), color=ROAD_COLOR, z=-0.05)
    lines = np.arange(1, run.options.lanes) * run.options.lane_width
    if len(lines):
        starts = np.column_stack([np.full(len(lines), x0 - 60.0), lines, np.full(len(lines), 0.01)])
        viewer.add_segments("workspace/lanes", starts, starts + [x1 - x0 + 120.0, 0.0, 0.0], color=WHITE)
    shapes = [ConvexPolygon(shape.local_vertices) for shape in run.fleet.shapes]
    tracks = vehicle_tracks(run, frames, shown)
    for path in tracks:
        n = int(path.rsplit("/v", 1)[1])
        kind = int(run.fleet.kinds[n])
        if path.startswith("workspace/hits/"):
            viewer.add_shape(path, shapes[kind], color=HIT_COLOR, z=0.03)
        else:
            viewer.add_shape(path, shapes[kind], color=KIND_COLORS[kind % 2])
    viewer.animate(tracks, fps=1.0 / run.options.dt)
    scale = SCENE_SIZE / (x1 - x0)  # meshcat's camera clips beyond ~100 units: shrink the stretch
    viewer.place_group("workspace", offset=(-0.5 * (x0 + x1) * scale, -0.5 * run.height * scale, 0.0), scale=scale)
    viewer.set_camera((0.0, 0.0, 0.0), (0.0, -0.15 * SCENE_SIZE, 0.55 * SCENE_SIZE))
    return viewer


def save_traffic_html(run: TrafficRun, path: str | Path, window: float = 160.0, max_frames: int = 150) -> Path:
    """Write the self-contained viewer page of ``traffic_viewer`` to ``path``."""
    return traffic_viewer(run, window, max_frames).save_html(path)
