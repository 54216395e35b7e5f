"""The SAT footprint kernels against python-fcl and shapely, static and swept."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st

from motionlab.geometry.footprint_fcl import FclFootprint
from motionlab.geometry.footprint_kernels import FootprintKernel, hulls_hit_disk, hulls_hit_polygon, pair_normals, place
from motionlab.geometry.shapes import ConvexPolygon, Disk, OrientedBox, Pose2, Rectangle
from motionlab.geometry.errors import InputError

FOOTPRINTS = {
    "pentagon": np.array([[-0.25, -0.25], [0.3, -0.25], [0.35, 0.0], [0.3, 0.25], [-0.25, 0.25]]),
    "triangle": np.array([[0.0, -0.2], [0.5, 0.0], [0.0, 0.2]]),  # reference point on an edge
    "square": np.array([[-0.2, -0.2], [0.2, -0.2], [0.2, 0.2], [-0.2, 0.2]]),
}
OBSTACLES = [
    Rectangle(1.0, 1.0, 2.0, 1.5),
    OrientedBox(0.3, 0.05, Pose2(3.0, 2.0, 0.4)),
    Disk(0.3, Pose2(2.0, 0.5)),
    Disk(0.02, Pose2(4.0, 0.3)),
    ConvexPolygon(np.array([[0.0, 0.0], [0.5, 0.0], [0.2, 0.4]]), Pose2(4.0, 1.0, 0.2)),
]
NAMES = [f"o{i}" for i in range(len(OBSTACLES))]


def _shapely(shape):
    if isinstance(shape, Disk):
        return shapely.Point(*shape.center).buffer(shape.radius, quad_segs=256)
    return shapely.Polygon(shape.vertices())


def _random_poses(rng: np.random.Generator, n: int) -> np.ndarray:
    return np.column_stack([rng.uniform(0, 5, n), rng.uniform(0, 3, n), rng.uniform(-math.pi, math.pi, n)])


@pytest.mark.parametrize("name", FOOTPRINTS)
def test_pose_hits_agree_with_fcl(name):
    kernel = FootprintKernel(FOOTPRINTS[name], OBSTACLES)
    oracle = FclFootprint(FOOTPRINTS[name], OBSTACLES, NAMES)
    poses = _random_poses(np.random.default_rng(1), 4000)
    hits = kernel.pose_hits(poses)
    assert 100 < hits.sum() < hits.size
    np.testing.assert_array_equal(hits, oracle.collision_matrix(poses))


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 2**31))
def test_point_set_hulls_agree_with_shapely(seed):
    rng = np.random.default_rng(seed)
    points = rng.uniform(0, 2, size=(64, 7, 2))
    polygon = OBSTACLES[4].vertices() - [3.5, 0.3]
    disk = Disk(0.25, Pose2(1.0, 1.0))
    hulls = [shapely.MultiPoint(p).convex_hull for p in points]
    expected_polygon = [h.intersects(shapely.Polygon(polygon)) for h in hulls]
    np.testing.assert_array_equal(hulls_hit_polygon(points, pair_normals(points), polygon), expected_polygon)
    expected = [h.distance(shapely.Point(1.0, 1.0)) <= 0.25 for h in hulls]
    np.testing.assert_array_equal(hulls_hit_disk(points, pair_normals(points), disk.center, disk.radius), expected)


@pytest.mark.parametrize("name", FOOTPRINTS)
def test_translation_sweep_is_exact(name):
    """A translating convex footprint sweeps the hull of its end copies: compare with shapely's sweep union."""
    kernel = FootprintKernel(FOOTPRINTS[name], OBSTACLES)
    rng = np.random.default_rng(2)
    start = _random_poses(rng, 300)
    end = start + np.column_stack([rng.uniform(-0.8, 0.8, (300, 2)), np.zeros(300)])
    hits = kernel.translation_hits(start, end)
    for n in range(len(start)):
        a, b = place(FOOTPRINTS[name], np.vstack([start[n], end[n]]))
        swept = shapely.union_all([shapely.Polygon(a), shapely.Polygon(b), shapely.MultiPoint(np.vstack([a, b])).convex_hull])
        expected = [swept.intersects(_shapely(o)) for o in OBSTACLES]
        np.testing.assert_array_equal(hits[n], expected)


@pytest.mark.parametrize("name", FOOTPRINTS)
def test_rotation_sweep_never_misses_and_barely_overreaches(name):
    footprint = FOOTPRINTS[name]
    kernel = FootprintKernel(footprint, OBSTACLES)
    oracle = FclFootprint(footprint, OBSTACLES, NAMES)
    rng = np.random.default_rng(3)
    poses = _random_poses(rng, 400)
    turns = rng.uniform(-math.pi, math.pi, 400)
    hits = kernel.rotation_hits(poses, turns)
    fractions = np.linspace(0.0, 1.0, 721)
    dense = np.zeros_like(hits)
    for t in fractions:
        dense |= kernel.pose_hits(poses + np.column_stack([np.zeros((400, 2)), t * turns]))
    assert not np.any(dense & ~hits), "the conservative sweep missed a collision"
    reach = float(np.linalg.norm(footprint, axis=1).max()) * kernel.max_turn_step
    for n, m in np.argwhere(hits & ~dense):
        gaps = [oracle.distance(poses[n] + [0.0, 0.0, t * turns[n]]) for t in fractions[::8]]
        assert min(gaps) <= reach


def test_footprint_must_contain_the_reference_point():
    with pytest.raises(InputError, match="containing the origin"):
        FootprintKernel(np.array([[1.0, 0.0], [2.0, 0.0], [1.5, 1.0]]), OBSTACLES)
    with pytest.raises(InputError, match="max_turn_step"):
        FootprintKernel(FOOTPRINTS["square"], OBSTACLES, max_turn_step=0.0)
