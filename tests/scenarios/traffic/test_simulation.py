"""Traffic simulator: collisions each step against shapely, driving invariants, pictures, bad input."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import shapely
from PIL import Image

from motionlab.geometry.broadphase import all_pairs_collisions
from motionlab.geometry.errors import InputError
from motionlab.geometry.broadphase import SpatialGrid
from motionlab.scenarios.traffic.simulation import HighwayOptions, grid_pairs, initial_traffic, poses, simulate_traffic, traffic_cost
from motionlab.scenarios.traffic.figures import focus_step, save_grid_png, save_traffic_gif, save_traffic_png
from motionlab.scenarios.traffic.scene import PARKED_Z, shown_frames, traffic_viewer, vehicle_tracks


def shapely_pair_counts(run) -> list[int]:
    """Colliding pairs per step by shapely's STRtree + intersects (independent of our geometry)."""
    counts = []
    for step_poses in run.poses:
        polygons = run.fleet.polygons(step_poses)
        geometries = [shapely.Polygon(p[:c]) for p, c in zip(polygons, run.fleet.counts)]
        left, right = shapely.STRtree(geometries).query(geometries, predicate="intersects")
        counts.append(int(np.count_nonzero(left < right)))
    return counts


def test_every_step_matches_shapely_and_all_methods_agree(busy_run) -> None:
    assert busy_run.agree
    assert busy_run.pairs_per_step == shapely_pair_counts(busy_run)
    assert sum(busy_run.pairs_per_step) > 0  # careless merges do collide
    assert set(busy_run.seconds) == {"grid", "fcl", "all_pairs"}


def test_vehicles_stay_on_the_road_with_small_headings(busy_run) -> None:
    x, y, theta = busy_run.poses[..., 0], busy_run.poses[..., 1], busy_run.poses[..., 2]
    assert np.all((0.0 <= x) & (x < busy_run.width))
    lane_width = busy_run.options.lane_width
    assert np.all((0.5 * lane_width - 1e-9 <= y) & (y <= busy_run.height - 0.5 * lane_width + 1e-9))
    assert np.abs(theta).max() < 0.25
    changing = np.abs(np.mod(y / lane_width, 1.0) - 0.5) > 1e-9  # lane centres are at (k + 1/2) lane_width
    assert changing.any()  # some vehicles are between lane centres: lane changes happen


def test_without_lane_changes_vehicles_keep_their_lanes_and_speed_limits() -> None:
    options = HighwayOptions(lane_change_rate=0.0, lanes=2)
    run = simulate_traffic(60, 80, seed=1, options=options, methods=("grid",))
    lanes = run.poses[..., 1] / options.lane_width - 0.5
    np.testing.assert_allclose(lanes, np.round(lanes[:1]).repeat(len(lanes), axis=0))
    np.testing.assert_array_equal(run.poses[..., 2], 0.0)
    speeds = np.mod(np.diff(run.poses[..., 0], axis=0), run.width) / options.dt
    assert speeds.min() >= -1e-9 and speeds.max() <= options.speed_range[1] + 1e-9


def test_initial_traffic_is_collision_free_and_deterministic() -> None:
    options = HighwayOptions()
    fleet, state, width = initial_traffic(800, options, np.random.default_rng(9))
    assert len(all_pairs_collisions(fleet, poses(state, options)).pairs) == 0
    assert width == pytest.approx(1000.0 * 800 / (options.lanes * options.density))
    first = simulate_traffic(40, 30, seed=12, methods=("grid",))
    second = simulate_traffic(40, 30, seed=12, methods=("grid",))
    np.testing.assert_array_equal(first.poses, second.poses)


def test_png_and_gif_are_written(tmp_path, busy_run) -> None:
    png = save_traffic_png(busy_run, tmp_path / "traffic.png")
    with Image.open(png) as image:
        colours = len(set(image.convert("RGB").getdata()))
        red = np.count_nonzero(np.all(np.asarray(image.convert("RGB")) == (214, 39, 40), axis=-1))
    assert colours > 100
    assert busy_run.pairs_per_step[focus_step(busy_run)] > 0 and red > 20  # colliding vehicles drawn red
    grid_png = save_grid_png(busy_run, tmp_path / "grid.png", spacings=(None, 2.0))
    with Image.open(grid_png) as image:
        assert image.size[1] > image.size[0] / 2  # two stacked panels
    with pytest.raises(InputError, match="spacings"):
        save_grid_png(busy_run, tmp_path / "none.png", spacings=())
    gif = save_traffic_gif(busy_run, tmp_path / "traffic.gif", max_frames=12)
    with Image.open(gif) as animation:
        assert animation.n_frames == 12
    with pytest.raises(InputError, match=r"^progress: expected None or a callable progress\(done, total\), got the number 5$"):
        save_traffic_gif(busy_run, tmp_path / "refused.gif", max_frames=12, progress=5)  # type: ignore[arg-type]
    assert not (tmp_path / "refused.gif").exists()  # refused before any frame was drawn


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"n": 0}, "n: expected a positive"),
        ({"steps": 0}, "steps: expected a positive"),
        ({"spacing": -1.0}, r"spacing \(d\)"),
        ({"methods": ("grid", "octree")}, "unknown"),
        ({"options": "dense"}, "options: expected a HighwayOptions"),
        ({"seed": -1}, r"^seed: expected a non-negative integer or None, got -1$"),
        ({"seed": 1.5}, r"^seed: expected a non-negative integer"),
        ({"progress": 5}, r"^progress: expected None or a callable progress\(done, total\), got the number 5$"),
    ],
)
def test_simulate_rejects_bad_arguments(kwargs, message) -> None:
    arguments = {"n": 20, "steps": 2, "methods": ("grid",), **kwargs}
    with pytest.raises(InputError, match=message):
        simulate_traffic(**arguments)


@pytest.mark.parametrize(
    ("field", "value", "message"),
    [
        ("lanes", 0, "lanes"),
        ("density", -3.0, "density"),
        ("truck_share", 1.5, "truck_share"),
        ("speed_range", (30.0, 20.0), "speed_range"),
        ("dt", float("nan"), "dt"),
        ("density", 400.0, None),
    ],
)
def test_highway_options_reject_bad_values(field, value, message) -> None:
    if message is None:  # too dense to place the vehicles
        with pytest.raises(InputError, match="density"):
            initial_traffic(100, dataclasses.replace(HighwayOptions(), density=value), np.random.default_rng(0))
        return
    with pytest.raises(InputError, match=f"highway.{message}"):
        dataclasses.replace(HighwayOptions(), **{field: value})


def test_viewer_overlays_sit_on_vehicles_exactly_while_they_collide(busy_run) -> None:
    frames = shown_frames(busy_run, 50)
    assert len(frames) == 50 and frames[0] <= focus_step(busy_run) <= frames[-1]
    tracks = vehicle_tracks(busy_run, frames, np.arange(len(busy_run.fleet)))
    overlays = [path for path in tracks if path.startswith("workspace/hits/")]
    assert overlays
    for path in overlays:
        n = int(path.rsplit("/v", 1)[1])
        colliding = np.array([n in busy_run.pairs[step] for step in frames])
        np.testing.assert_array_equal(tracks[path][:, 2, 3] != PARKED_Z, colliding)
        vehicle = tracks[f"workspace/vehicles/v{n}"]
        np.testing.assert_allclose(tracks[path][colliding], vehicle[colliding])
        np.testing.assert_allclose(vehicle[:, :2, 3], busy_run.poses[frames, n, :2])
    viewer = traffic_viewer(busy_run, max_frames=50)
    assert viewer.animation_frames == 50 and "workspace/road" in viewer.nodes


@pytest.mark.parametrize("spacing", [None, 1e-4, 0.5, 5.0, 30.0, 300.0, 1e4])
def test_grid_pairs_estimate_bounds_the_pairs_the_grid_examines(spacing) -> None:
    """Brute force: the grid examines every pair in the same or adjacent super-cells of k x k cells."""
    options = HighwayOptions()
    fleet, state, _ = initial_traffic(500, options, np.random.default_rng(3))
    grid = SpatialGrid.for_fleet(fleet, spacing)
    supers = grid.cells(poses(state, options)[:, :2]) // grid.reach
    i, j = np.triu_indices(len(fleet), 1)
    examined = np.count_nonzero(np.abs(supers[i] - supers[j]).max(axis=1) <= 1)
    assert examined <= grid_pairs(500, spacing, options) <= 1.5 * examined


def test_grid_cost_names_the_spacing_and_grows_only_with_coarse_cells() -> None:
    setup, run, grid = traffic_cost(20_000, 400, ["grid"], 1e5)
    assert grid.field == "grid.spacing (d)" and grid.work_s > 3600  # every pair of 20,000 vehicles, 400 times
    fine = traffic_cost(20_000, 400, ["grid"], 1e-4)[2]
    default = traffic_cost(20_000, 400, ["grid"])[2]
    assert fine.work_s == pytest.approx(default.work_s, rel=0.05) and fine.work_s < 0.1 * run.work_s


@pytest.mark.parametrize("spacing", [None, 0.01, 1e-5])
def test_grid_panel_keeps_the_road_visible_for_fine_cells(tmp_path, busy_run, spacing) -> None:
    """Cells finer than ~3 px are not drawn: at d = 1 cm their lines turned the road grey, at 1e-5 m there were 7 million."""
    with Image.open(save_grid_png(busy_run, tmp_path / "grid.png", spacings=(spacing,))) as image:
        pixels = np.asarray(image.convert("RGB"))
    road = np.count_nonzero(np.all(pixels == (217, 217, 217), axis=-1))  # the road's light grey, matplotlib "0.85"
    assert road > 0.1 * pixels.shape[0] * pixels.shape[1]  # ~19 % at d = 2R
