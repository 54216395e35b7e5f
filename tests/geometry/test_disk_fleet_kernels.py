"""The compiled disk kernels against python-fcl and shapely (independent oracles).

fcl decides collisions; its GJK distances converge from above and were seen up to
6e-5 too large, so distances are also compared with shapely's exact planar distance.
"""

from __future__ import annotations

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st

from motionlab.geometry import disk_fleet_kernels as kernels
from motionlab.geometry.fcl_shapes import fcl_collide, fcl_distance
from motionlab.geometry.obstacle_set import ObstacleSet
from motionlab.geometry.shapes import ConvexPolygon, Disk, OrientedBox, Pose2, Rectangle, Shape

POINTS_PER_CASE = 40
CONTACT_BAND = 1e-5
"""Cases nearer than this to contact are not compared with fcl."""
FCL_DISTANCE_TOLERANCE = 1e-3
SHAPELY_DISTANCE_TOLERANCE = 1e-9


def _random_obstacle(kind: str, rng: np.random.Generator) -> Shape:
    if kind == "disk":
        return Disk(rng.uniform(0.02, 0.4), Pose2(*rng.uniform(0.2, 0.8, 2)))
    if kind == "rect":
        lo = rng.uniform(0.0, 0.6, 2)
        return Rectangle(lo[0], lo[1], lo[0] + rng.uniform(0.01, 0.4), lo[1] + rng.uniform(0.01, 0.4))
    if kind == "box":
        return OrientedBox(*rng.uniform(0.005, 0.25, 2), Pose2(*rng.uniform(0.2, 0.8, 2), rng.uniform(-np.pi, np.pi)))
    angles = np.sort(rng.uniform(0.0, 2 * np.pi, rng.integers(3, 9)))
    radius = rng.uniform(0.05, 0.3)
    return ConvexPolygon(np.column_stack([np.cos(angles), np.sin(angles)]) * radius, Pose2(*rng.uniform(0.2, 0.8, 2), rng.uniform(-np.pi, np.pi)))


def _shapely_distance(shape: Shape, point: np.ndarray) -> float:
    """Exact planar distance from a point to a shape, by shapely."""
    if isinstance(shape, Disk):
        return shapely.Point(*shape.center).distance(shapely.Point(*point)) - shape.radius
    return shapely.Polygon(shape.vertices()).distance(shapely.Point(*point))


def _packed(shape: Shape) -> tuple[np.ndarray, np.ndarray]:
    packed = ObstacleSet.from_shapes([shape])
    return np.ascontiguousarray(packed.circles), np.ascontiguousarray(packed.polygons)


def _check_against_fcl(shape: Shape, centres: np.ndarray, radii: np.ndarray) -> None:
    circles, polygons = _packed(shape)
    for centre, radius in zip(centres, radii):
        gap = kernels.disk_obstacle_gaps(centre[None], np.array([radius]), circles, polygons)[0, 0]
        disk = Disk(float(radius), Pose2(*centre))
        if gap > CONTACT_BAND:
            assert not fcl_collide(disk, shape), (shape, centre, radius)
            assert abs(fcl_distance(disk, shape) - gap) < FCL_DISTANCE_TOLERANCE, (shape, centre, radius)
        elif gap < -CONTACT_BAND:
            assert fcl_collide(disk, shape), (shape, centre, radius)
        if gap > CONTACT_BAND:
            assert abs(_shapely_distance(shape, centre) - radius - gap) < SHAPELY_DISTANCE_TOLERANCE


@settings(max_examples=70, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), kind=st.sampled_from(["disk", "rect", "box", "polygon"]))
def test_disk_obstacle_gap_matches_fcl(seed: int, kind: str) -> None:
    """70 obstacles x 40 disks per kind draw: about 2,800 cases per run, 10^4 over 4 kinds x ~4 draws."""
    rng = np.random.default_rng(seed)
    shape = _random_obstacle(kind, rng)
    _check_against_fcl(shape, rng.uniform(-0.2, 1.2, (POINTS_PER_CASE, 2)), rng.uniform(0.01, 0.2, POINTS_PER_CASE))


def test_ten_thousand_cases_of_every_kind_match_fcl() -> None:
    """At least 10^4 random disk/obstacle cases of each kind, checked against fcl."""
    rng = np.random.default_rng(2026)
    for kind in ("disk", "rect", "box", "polygon"):
        for _ in range(250):
            shape = _random_obstacle(kind, rng)
            _check_against_fcl(shape, rng.uniform(-0.2, 1.2, (POINTS_PER_CASE, 2)), rng.uniform(0.01, 0.2, POINTS_PER_CASE))


def test_state_clearance_is_the_minimum_of_walls_obstacles_and_pairs() -> None:
    rng = np.random.default_rng(7)
    radii = np.array([0.1, 0.05, 0.08])
    shapes = [_random_obstacle(kind, rng) for kind in ("disk", "rect", "box", "polygon")]
    packed = ObstacleSet.from_shapes(shapes)
    bounds = np.array([0.0, 0.0, 1.0, 1.0])
    q = rng.uniform(0.0, 1.0, (500, 6))
    got = kernels.state_clearance(q, radii, bounds, packed.circles, packed.polygons, -np.inf)
    for row, value in zip(q, got):
        centres = row.reshape(3, 2)
        walls = min(min(c[0] - r, 1 - c[0] - r, c[1] - r, 1 - c[1] - r) for c, r in zip(centres, radii))
        pairs = min(np.linalg.norm(centres[i] - centres[j]) - radii[i] - radii[j] for i in range(3) for j in range(i + 1, 3))
        obstacles = kernels.disk_obstacle_gaps(centres, radii, packed.circles, packed.polygons).min()
        assert value == pytest.approx(min(walls, pairs, obstacles), abs=1e-12)


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
@pytest.mark.parametrize("coordinate", range(4))
def test_a_configuration_that_is_not_finite_collides_in_both_kernels(bad: float, coordinate: int) -> None:
    """``min`` drops a NaN, so the motion kernel passed ``q -> NaN`` as free; such a row is nowhere and scores -inf."""
    radii, bounds = np.array([0.1, 0.1]), np.array([0.0, 0.0, 1.0, 1.0])
    circles, polygons = np.array([[0.5, 0.5, 0.1]]), np.zeros((0, 4, 2))
    good = np.array([[0.2, 0.2, 0.8, 0.8]])
    broken = good.copy()
    broken[0, coordinate] = bad
    expected_good = min(0.1, np.hypot(0.3, 0.3) - 0.2, np.hypot(0.6, 0.6) - 0.2)  # walls, the circle, the pair
    assert kernels.state_clearance(good, radii, bounds, circles, polygons, -np.inf)[0] == pytest.approx(expected_good)
    assert kernels.state_clearance(broken, radii, bounds, circles, polygons, -np.inf)[0] == -np.inf
    for q0, q1 in ((good, broken), (broken, good)):
        assert kernels.motion_clearance(q0, q1, radii, bounds, circles, polygons, -np.inf)[0] == -np.inf
        assert kernels.motion_clearance(q0, q1, radii, bounds, circles, polygons, 0.0)[0] == -np.inf
    assert kernels.motion_clearance(good, good, radii, bounds, circles, polygons, -np.inf)[0] == pytest.approx(expected_good)
