"""Minkowski sums against shapely (distance, buffer) and brute force (hull of pairwise differences)."""

from __future__ import annotations

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial import ConvexHull

from motionlab.geometry.minkowski import DiskMinkowskiSum, convex_minkowski_sum, disk_boundary_cost, polygon_distance, translating_cobstacle
from motionlab.geometry.shapes import ConvexPolygon
from motionlab.geometry.errors import InputError
from tests.conftest import traced_peak_bytes


def star_polygon(rng: np.random.Generator, k: int) -> np.ndarray:
    """Random star-shaped simple polygon (non-convex for most draws), k vertices around the origin."""
    angles = 2 * np.pi * (np.arange(k) + rng.uniform(0.0, 0.4, k)) / k
    radius = rng.uniform(0.2, 2.0, k)
    return radius[:, None] * np.column_stack([np.cos(angles), np.sin(angles)])


def convex_polygon(rng: np.random.Generator, count: int, center: np.ndarray) -> ConvexPolygon:
    points = center + rng.normal(size=(count, 2))
    return ConvexPolygon(points[ConvexHull(points).vertices])


def test_disk_sum_matches_shapely_distance_on_1e5_random_cases() -> None:
    rng = np.random.default_rng(7)
    cases = 0
    for _ in range(200):
        vertices = star_polygon(rng, int(rng.integers(3, 13)))
        radius = float(rng.uniform(0.05, 1.5))
        grown = DiskMinkowskiSum(vertices, radius)
        polygon = shapely.Polygon(vertices)
        points = rng.uniform(-3.6, 3.6, (400, 2))
        # Touching cases: points exactly R from a random edge point along its outward normal.
        i = rng.integers(0, len(vertices), 100)
        a, b = grown.vertices[i], np.roll(grown.vertices, -1, axis=0)[i]
        normal = np.column_stack([(b - a)[:, 1], -(b - a)[:, 0]]) / np.linalg.norm(b - a, axis=1)[:, None]
        on_edge = a + rng.uniform(0, 1, (100, 1)) * (b - a) + radius * normal
        points = np.vstack([points, on_edge])
        oracle = shapely.distance(polygon, shapely.points(points))
        np.testing.assert_allclose(grown.distance(points), oracle, atol=1e-12)
        clear = np.abs(oracle - radius) > 1e-9
        np.testing.assert_array_equal(grown.contains(points)[clear], oracle[clear] <= radius)
        cases += len(points)
    assert cases >= 100_000


@pytest.mark.parametrize("seed", range(20))
def test_disk_sum_boundary_lies_at_distance_r_and_covers_the_buffer(seed: int) -> None:
    rng = np.random.default_rng(seed)
    vertices = star_polygon(rng, int(rng.integers(3, 12)))
    radius = float(rng.uniform(0.05, 1.0))
    grown = DiskMinkowskiSum(vertices, radius)
    samples = np.vstack(grown.boundary(spacing=0.01))
    oracle = shapely.distance(shapely.Polygon(vertices), shapely.points(samples))
    np.testing.assert_allclose(oracle, radius, rtol=1e-8)
    buffer = shapely.Polygon(vertices).buffer(radius, quad_segs=256)
    rings = [buffer.exterior, *buffer.interiors]
    reference = np.vstack([np.asarray(r.coords) for r in rings])
    gaps = shapely.distance(shapely.MultiPoint(samples), shapely.points(reference))
    assert gaps.max() < 0.02  # every piece of the true boundary is sampled


def test_convex_polygon_boundary_is_one_closed_curve() -> None:
    grown = DiskMinkowskiSum(np.array([[0.0, 0.0], [3.0, 0.0], [0.0, 4.0]]), 0.5)
    (curve,) = grown.boundary(0.02)
    np.testing.assert_allclose(curve[0], curve[-1])
    area = shapely.Polygon(curve).area
    assert area == pytest.approx(6.0 + 12.0 * 0.5 + np.pi * 0.25, rel=1e-3)  # A + perimeter R + pi R^2


def test_narrow_notch_fills_in() -> None:
    # A U with a 0.4-wide slot: grown by 0.3 the slot closes, so its middle is inside.
    u = np.array([[0, 0], [3, 0], [3, 3], [1.7, 3], [1.7, 1], [1.3, 1], [1.3, 3], [0, 3]], dtype=float)
    grown = DiskMinkowskiSum(u, 0.3)
    assert grown.contains(np.array([[1.5, 2.5]]))[0]
    assert not DiskMinkowskiSum(u, 0.1).contains(np.array([[1.5, 2.5]]))[0]


@pytest.mark.parametrize(
    ("vertices", "radius", "message"),
    [
        ([[0, 0], [1, 0]], 1.0, "at least 3 vertices"),
        ([[0, 0], [1, 1], [2, 2]], 1.0, "zero area"),
        ([[0, 0], [2, 2], [2, 0], [0, 2]], 1.0, "not simple"),
        ([[0, 0], [1, np.nan], [0, 1]], 1.0, "finite"),
        ([[0, 0], [1, 0], [0, 1]], 0.0, "radius"),
        ([[0, 0], [1, 0], [0, 1]], float("nan"), "radius"),
    ],
)
def test_disk_sum_rejects_bad_input(vertices: list, radius: float, message: str) -> None:
    with pytest.raises(InputError, match=message):
        DiskMinkowskiSum(np.array(vertices, dtype=float), radius)


def test_disk_sum_rejects_nan_points() -> None:
    grown = DiskMinkowskiSum(np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]), 0.5)
    with pytest.raises(InputError, match="points"):
        grown.contains(np.array([[np.nan, 0.0]]))


UNIT_TRIANGLE = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]])


@pytest.mark.parametrize(
    ("vertices", "radius", "message"),
    [
        (UNIT_TRIANGLE * 1e160, 1e158, r"^vertices: expected numbers within \+-1e6, got 1e\+160$"),  # answered NaN for an inside point
        (UNIT_TRIANGLE * 1e-200, 1e-201, r"^vertices: expected a bounding-box diagonal of at least 1e-09, got 1.41e-200$"),  # outside counted in
        (UNIT_TRIANGLE, 2e6, r"^radius: expected numbers within \+-1e6, got 2000000.0$"),
        (UNIT_TRIANGLE, 1e-12, r"^radius: expected a radius of at least 1.42e-07 \(1e-07 of the polygon's diagonal 1.41421\), got 1e-12$"),
    ],
    ids=["huge-polygon", "tiny-polygon", "huge-radius", "tiny-radius"],
)
def test_disk_sum_refuses_scales_its_squares_cannot_hold(vertices: np.ndarray, radius: float, message: str) -> None:
    with pytest.raises(InputError, match=message):
        DiskMinkowskiSum(vertices, radius)


def test_disk_sum_refuses_points_beyond_the_bound_and_answers_at_it() -> None:
    grown = DiskMinkowskiSum(UNIT_TRIANGLE * 1e6, 1e4)
    with pytest.raises(InputError, match=r"^points: expected numbers within \+-1e6, got 1e\+160$"):
        grown.distance(np.array([[1e160, 0.0]]))
    inside, outside = [2.5e5, 2.5e5], [1e6, 1e6]
    np.testing.assert_array_equal(grown.contains(np.array([inside, outside])), [True, False])
    np.testing.assert_allclose(grown.distance(np.array([inside, outside])), [0.0, 0.5e6 * np.sqrt(2.0)])


def test_polygon_distance_is_zero_inside() -> None:
    square = np.array([[0, 0], [2, 0], [2, 2], [0, 2]], dtype=float)
    np.testing.assert_allclose(polygon_distance(np.array([[1, 1], [3, 1], [3, 3]]), square), [0, 1, np.sqrt(2)])


@settings(max_examples=300, deadline=None)
@given(st.integers(0, 2**32 - 1), st.integers(3, 12), st.integers(3, 12))
def test_convex_sum_equals_hull_of_pairwise_sums(seed: int, m: int, n: int) -> None:
    rng = np.random.default_rng(seed)
    p, q = convex_polygon(rng, m, np.zeros(2)), convex_polygon(rng, n, np.array([3.0, 1.0]))
    total = convex_minkowski_sum(p, q)
    sums = (p.vertices()[:, None] + q.vertices()[None]).reshape(-1, 2)
    hull = sums[ConvexHull(sums).vertices]
    assert len(total.local_vertices) <= len(p.local_vertices) + len(q.local_vertices)
    ours, brute = shapely.Polygon(total.vertices()), shapely.Polygon(hull)
    assert ours.symmetric_difference(brute).area < 1e-9 * brute.area
    assert len(total.local_vertices) == len(hull)


def test_translating_cobstacle_is_where_the_robot_touches_the_obstacle() -> None:
    rng = np.random.default_rng(3)
    checked = 0
    for _ in range(100):
        obstacle = convex_polygon(rng, int(rng.integers(3, 9)), np.zeros(2))
        robot = ConvexPolygon(convex_polygon(rng, int(rng.integers(3, 9)), np.zeros(2)).local_vertices * 0.5)
        cobstacle = shapely.Polygon(translating_cobstacle(obstacle, robot).vertices())
        q = rng.uniform(-5, 5, (500, 2))
        robots = shapely.polygons(robot.local_vertices[None] + q[:, None])
        oracle = shapely.intersects(robots, shapely.Polygon(obstacle.vertices()))
        ours = shapely.intersects(cobstacle, shapely.points(q))
        clear = shapely.distance(cobstacle.boundary, shapely.points(q)) > 1e-9
        np.testing.assert_array_equal(ours[clear], oracle[clear])
        checked += int(clear.sum())
    assert checked > 49_000


def test_translating_cobstacle_square_against_square_by_hand() -> None:
    obstacle = ConvexPolygon(np.array([[3.0, 3.0], [5.0, 3.0], [5.0, 5.0], [3.0, 5.0]]))
    robot = ConvexPolygon(np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]))
    vertices = translating_cobstacle(obstacle, robot).vertices()
    assert shapely.Polygon(vertices).equals(shapely.box(2.0, 2.0, 5.0, 5.0))


def test_translating_cobstacle_rejects_non_convex_input() -> None:
    with pytest.raises(InputError, match="obstacle: expected a ConvexPolygon"):
        translating_cobstacle(np.zeros((3, 2)), ConvexPolygon(np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]])))  # type: ignore[arg-type]


@pytest.mark.parametrize("spacing", [1e-5, 1e-9])
def test_tiny_boundary_spacing_is_refused_naming_spacing(spacing: float) -> None:
    grown = DiskMinkowskiSum(np.array([[0.0, 0.0], [4.0, 0.0], [4.0, 3.0], [0.0, 3.0]]), 0.6)  # ~18 units of boundary
    with pytest.raises(InputError, match=r"^spacing: .* boundary samples, more than 1,000,000"):
        grown.boundary(spacing)
    assert sum(len(p) for p in grown.boundary(1e-4)) > 150_000  # ~1.8e5 samples within the cap are still drawn


def _random_convex(rng: np.random.Generator, scale: float, centre: np.ndarray) -> np.ndarray:
    """Vertices of the hull of 3-11 random points of size ``scale`` around ``centre * scale``; some are squares (parallel edges)."""
    if rng.random() < 0.2:
        return (centre + rng.uniform(0.1, 2.0) * np.array([[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]])) * scale
    points = (centre + rng.uniform(-1.0, 1.0, (int(rng.integers(3, 12)), 2))) * scale
    return points[ConvexHull(points).vertices]


def _assert_is_the_hull_of_differences(cobstacle: ConvexPolygon, obstacle: np.ndarray, robot: np.ndarray) -> None:
    """O - A against shapely's hull of all pairwise vertex differences: same region and no vertex missed or invented."""
    differences = (obstacle[:, None] - robot[None]).reshape(-1, 2)
    hull = shapely.MultiPoint(differences).convex_hull
    ours = shapely.Polygon(cobstacle.vertices())
    size = float(np.linalg.norm(np.ptp(differences, axis=0)))
    assert len(cobstacle.local_vertices) <= len(obstacle) + len(robot)
    assert ours.is_valid and ours.symmetric_difference(hull).area <= 1e-9 * hull.area
    assert shapely.hausdorff_distance(ours, hull) <= 1e-9 * size  # a missed vertex is far from our boundary


@settings(max_examples=300, deadline=None)
@given(st.integers(0, 2**32 - 1), st.integers(-6, 6))
def test_translating_cobstacle_is_the_hull_of_differences_at_every_scale(seed: int, exponent: int) -> None:
    """From 1e-6 to 1e6: the parallel-edge test is relative to the polygons' size (it was absolute below 1 and
    compared the end-of-ring marker with a tolerance that reached 1 above 1e6)."""
    rng = np.random.default_rng(seed)
    scale = 10.0**exponent
    obstacle = _random_convex(rng, scale, rng.uniform(-3.0, 3.0, 2))
    robot = _random_convex(rng, scale, np.zeros(2))
    _assert_is_the_hull_of_differences(translating_cobstacle(ConvexPolygon(obstacle), ConvexPolygon(robot)), obstacle, robot)


@pytest.mark.parametrize(
    ("obstacle", "robot"),
    [
        ([[0, 0], [1e6, 0], [0, 1e6]], [[0, 0], [1, 0], [0, 1]]),  # an edge of 1e6: was an IndexError
        ([[1.3e-6, 3.3e-6], [6.1e-6, 7.3e-6], [6.9e-6, 3.3e-6]], [[4.9e-6, -4.6e-6], [3.3e-6, 4.4e-6], [4.4e-6, 4.7e-6]]),  # lost a vertex
        ([[0, 0], [2e-7, 0], [2e-7, 1e-7], [0, 1e-7]], [[0, 0], [1e-7, 0], [1e-7, 1e-7], [0, 1e-7]]),  # parallel edges merge
    ],
    ids=["huge-edge", "micrometre-triangles", "tiny-rectangles"],
)
def test_reported_cobstacles_are_the_hull_of_differences(obstacle: list, robot: list) -> None:
    o, a = np.array(obstacle, dtype=float), np.array(robot, dtype=float)
    cobstacle = translating_cobstacle(ConvexPolygon(o), ConvexPolygon(a))
    _assert_is_the_hull_of_differences(cobstacle, o, a)
    assert len(cobstacle.local_vertices) == len(shapely.MultiPoint((o[:, None] - a[None]).reshape(-1, 2)).convex_hull.exterior.coords) - 1


def test_nearly_flat_vertices_are_dropped_so_the_sum_is_a_valid_polygon() -> None:
    # The robot's vertex at (1, -1e-9) turns by ~2e-9 rad: strictly convex at its own size (2), but within
    # ConvexPolygon's tolerance at the size of the sum (1e6), where it is a bump of 1e-9 on an edge of 1e6.
    robot = ConvexPolygon(np.array([[0.0, 0.0], [1.0, -1e-9], [2.0, 0.0], [1.0, 1.0]]))
    obstacle = ConvexPolygon(np.array([[0.0, 0.0], [1e6, 0.0], [1e6, 1e6], [0.0, 1e6]]))
    total = convex_minkowski_sum(obstacle, robot)
    sums = (obstacle.vertices()[:, None] + robot.vertices()[None]).reshape(-1, 2)
    hull = shapely.MultiPoint(sums).convex_hull
    assert shapely.hausdorff_distance(shapely.Polygon(total.vertices()), hull) <= 1e-9 * 1e6
    assert len(total.local_vertices) == 6  # the exact sum's 8 less the two 1e-9 below its bottom edge
    assert total.vertices()[:, 1].min() == 0.0


SMALL_SQUARE = [[-1e-8, -1e-8], [1e-8, -1e-8], [1e-8, 1e-8], [-1e-8, 1e-8]]
BIG_TRIANGLE = [[0.0, 0.0], [1e6, 0.0], [0.0, 1e6]]


@pytest.mark.parametrize(
    ("build", "small", "large"),
    [
        (lambda: convex_minkowski_sum(ConvexPolygon(BIG_TRIANGLE), ConvexPolygon(SMALL_SQUARE)), "q", "p"),
        (lambda: convex_minkowski_sum(ConvexPolygon(SMALL_SQUARE), ConvexPolygon(BIG_TRIANGLE)), "p", "q"),
        (lambda: translating_cobstacle(ConvexPolygon(BIG_TRIANGLE), ConvexPolygon(SMALL_SQUARE)), "robot", "obstacle"),
        (lambda: translating_cobstacle(ConvexPolygon(SMALL_SQUARE), ConvexPolygon(BIG_TRIANGLE)), "obstacle", "robot"),
    ],
)
def test_sums_of_polygons_too_different_in_size_name_the_smaller(build: object, small: str, large: str) -> None:
    """A 1e-8 square on a 1e6 triangle is lost in the rounding of the sum: it raised "polygon: expected a strictly convex polygon", naming neither."""
    message = rf"^{small}: expected a bounding-box diagonal of at least 0\.142 \(1e-07 of {large}'s bounding-box diagonal 1\.41421e\+06\), got 2\.83e-08$"
    with pytest.raises(InputError, match=message):
        build()  # type: ignore[operator]


@settings(max_examples=200, deadline=None)
@given(st.integers(0, 2**32 - 1), st.floats(1.0, 100.0))
def test_sums_just_within_the_size_ratio_are_valid_and_within_the_small_polygon_of_the_hull(seed: int, factor: float) -> None:
    """At 1e-7 to 1e-5 of the obstacle's size, the robot's own corners fall under ``FLAT_TURN`` and merge: the sum is
    then off by at most the robot's size, and always a valid polygon (no error naming neither input)."""
    rng = np.random.default_rng(seed)
    obstacle = _random_convex(rng, 1e6, rng.uniform(-3.0, 3.0, 2))
    robot = _random_convex(rng, 1.0, np.zeros(2))
    robot *= factor * 1.02e-7 * np.linalg.norm(np.ptp(obstacle, axis=0)) / np.linalg.norm(np.ptp(robot, axis=0))  # 1.02 to 102 times the floor
    ours = shapely.Polygon(translating_cobstacle(ConvexPolygon(obstacle), ConvexPolygon(robot)).vertices())
    hull = shapely.MultiPoint((obstacle[:, None] - robot[None]).reshape(-1, 2)).convex_hull
    assert ours.is_valid and ours.symmetric_difference(hull).area <= 1e-9 * hull.area
    assert shapely.hausdorff_distance(ours, hull) <= np.linalg.norm(np.ptp(robot, axis=0))


def test_polygon_distance_in_small_blocks_matches_shapely(monkeypatch: pytest.MonkeyPatch) -> None:
    import motionlab.geometry.minkowski as minkowski

    rng = np.random.default_rng(11)
    polygon = star_polygon(rng, 40)
    points = rng.uniform(-3.0, 3.0, (500, 2))
    monkeypatch.setattr(minkowski, "DISTANCE_BLOCK", 7)  # fewer pairs than one point's edges: one point per block
    shape = shapely.Polygon(polygon)
    expected = np.array([shape.distance(shapely.Point(p)) for p in points])
    np.testing.assert_allclose(polygon_distance(points, polygon), expected, atol=1e-12)
    assert polygon_distance(np.zeros((0, 2)), polygon).shape == (0,)


def test_disk_boundary_estimate_bounds_the_measured_peak_memory() -> None:
    rng = np.random.default_rng(5)
    angles = np.linspace(0.0, 2 * np.pi, 800, endpoint=False)
    polygon = (2.0 + 0.02 * rng.uniform(size=800))[:, None] * np.column_stack([np.cos(angles), np.sin(angles)])
    grown = DiskMinkowskiSum(polygon, 0.6)
    queries = rng.uniform(-3.0, 3.0, (1000, 2))
    cost = disk_boundary_cost(grown.vertices, grown.radius, [0.05 * grown.radius], len(queries), "--polygon")
    def boundary_and_distances() -> None:
        grown.boundary(0.05 * grown.radius)
        grown.distance(queries)

    assert traced_peak_bytes(boundary_and_distances) <= cost.memory_bytes  # all at once (samples x edges) it took several hundred MB
