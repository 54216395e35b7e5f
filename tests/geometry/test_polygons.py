"""Simple-polygon validation, point in polygon and polygon collision against shapely."""

from __future__ import annotations

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st

from motionlab.geometry.polygons import (
    point_in_polygon,
    polygons_collide,
    polygons_collide_batch,
    validate_simple_polygon,
    validate_simple_polygons,
)
from motionlab.geometry.errors import InputError

MAX_VERTICES = 10


def _star_polygons(rng: np.random.Generator, n: int, convex: bool) -> tuple[np.ndarray, np.ndarray]:
    """n random star-shaped polygons (non-convex unless ``convex``), padded to MAX_VERTICES, around the origin."""
    counts = rng.integers(3, MAX_VERTICES + 1, n)
    gaps = rng.uniform(0.2, 1.0, (n, MAX_VERTICES)) * (np.arange(MAX_VERTICES) < counts[:, None])
    angles = np.cumsum(gaps, axis=1) / gaps.sum(axis=1, keepdims=True) * 2 * np.pi  # every gap < pi
    radii = np.ones((n, MAX_VERTICES)) if convex else rng.uniform(0.2, 1.0, (n, MAX_VERTICES))
    vertices = np.stack([radii * np.cos(angles), radii * np.sin(angles)], axis=-1)
    return vertices, counts


def _integer_star_polygons(rng: np.random.Generator, n: int) -> tuple[np.ndarray, np.ndarray]:
    """Star-shaped polygons with integer vertices in [-3, 3]^2 (exact touching and collinear edges)."""
    counts = rng.integers(3, 7, n)
    grid = np.array([(x, y) for x in range(-3, 4) for y in range(-3, 4) if (x, y) != (0, 0)], dtype=float)
    picks = np.argsort(rng.random((n, len(grid))), axis=1)[:, :MAX_VERTICES]
    points = grid[picks]
    used = np.arange(MAX_VERTICES) < counts[:, None]
    angles = np.where(used, np.arctan2(points[..., 1], points[..., 0]), 10.0)
    order = np.argsort(angles, axis=1)
    points = np.take_along_axis(points, order[..., None], axis=1)
    sorted_angles = np.take_along_axis(angles, order, axis=1)
    last = np.take_along_axis(sorted_angles, counts[:, None] - 1, axis=1)[:, 0]
    steps = np.where(used[:, 1:], np.diff(sorted_angles, axis=1), 0.0)
    wrap = sorted_angles[:, 0] + 2 * np.pi - last
    ok = (np.min(np.where(used[:, 1:], steps, np.inf), axis=1) > 1e-9) & (np.max(steps, axis=1) < np.pi - 1e-9)
    ok &= wrap < np.pi - 1e-9
    return points[ok], counts[ok]


def _shapely_polygons(vertices: np.ndarray, counts: np.ndarray) -> np.ndarray:
    result = np.empty(len(counts), dtype=object)
    for count in np.unique(counts):
        mask = counts == count
        result[mask] = shapely.polygons(vertices[mask, :count])
    return result


def _random_pairs(rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """>= 100,000 polygon pairs: convex, non-convex, nested, touching (integer) and far apart."""
    n = 36_000
    p, p_counts = _star_polygons(rng, n, convex=False)
    q, q_counts = _star_polygons(rng, n, convex=bool(rng.integers(2)))
    q = q * rng.uniform(0.1, 1.5, (n, 1, 1)) + rng.uniform(-2.2, 2.2, (n, 1, 2))
    convex_p, convex_p_counts = _star_polygons(rng, n // 3, convex=True)
    nested = convex_p * 0.25 + rng.uniform(-0.2, 0.2, (n // 3, 1, 2))  # inside the unit-ish convex polygon
    pool, pool_counts = _integer_star_polygons(rng, 200_000)
    half = len(pool) // 2
    grid_p, grid_p_counts = pool[:half], pool_counts[:half]
    grid_q, grid_q_counts = pool[half : 2 * half], pool_counts[half : 2 * half]
    grid_q = grid_q + rng.integers(-6, 7, (len(grid_q), 1, 2))
    grid_nested = grid_q[: len(grid_q) // 4] / 4.0 + grid_p[: len(grid_q) // 4, :1]  # dyadic, exact
    first = np.concatenate([p, convex_p, grid_p, grid_p[: len(grid_nested)]])
    first_counts = np.concatenate([p_counts, convex_p_counts, grid_p_counts, grid_p_counts[: len(grid_nested)]])
    second = np.concatenate([q, nested, grid_q, grid_nested])
    second_counts = np.concatenate([q_counts, convex_p_counts, grid_q_counts, grid_q_counts[: len(grid_nested)]])
    return first, first_counts, second, second_counts


def test_polygons_collide_batch_matches_shapely_on_100k_pairs() -> None:
    p, p_counts, q, q_counts = _random_pairs(np.random.default_rng(11))
    assert len(p) >= 100_000
    assert np.all(shapely.is_valid(_shapely_polygons(p, p_counts)))
    expected = shapely.intersects(_shapely_polygons(p, p_counts), _shapely_polygons(q, q_counts))
    got = np.concatenate(
        [
            polygons_collide_batch(p[s], q[s], p_counts[s], q_counts[s])
            for s in (slice(i, i + 20_000) for i in range(0, len(p), 20_000))
        ]
    )
    np.testing.assert_array_equal(got, expected)
    assert 0.2 < expected.mean() < 0.8


@pytest.mark.parametrize("exponent", [-560, 560])
def test_validation_and_collision_do_not_depend_on_scale(exponent: int) -> None:
    # The oracle is shapely at unit scale: scaling by a power of two changes no answer, but products of
    # coordinates near 2**-560 underflow and near 2**560 overflow unless the polygons are rescaled first.
    p, p_counts, q, q_counts = (part[:4000] for part in _random_pairs(np.random.default_rng(13)))
    expected = shapely.intersects(_shapely_polygons(p, p_counts), _shapely_polygons(q, q_counts))
    scaled_p, scaled_q = np.ldexp(p, exponent), np.ldexp(q, exponent)
    validated, _ = validate_simple_polygons(scaled_p, p_counts)  # none refused, each turned as at unit scale
    at_unit_scale, _ = validate_simple_polygons(p, p_counts)
    np.testing.assert_array_equal(validated, np.ldexp(at_unit_scale, exponent))
    np.testing.assert_array_equal(polygons_collide_batch(scaled_p, scaled_q, p_counts, q_counts), expected)
    first = [polygons_collide(scaled_p[n, : p_counts[n]], scaled_q[n, : q_counts[n]]).collides for n in range(50)]
    assert first == expected[:50].tolist()


def test_point_in_polygon_matches_shapely_on_boundary_vertex_rays_and_interior() -> None:
    rng = np.random.default_rng(3)
    polygons, counts = _integer_star_polygons(rng, 400)
    points = np.array([(x / 2, y / 2) for x in range(-8, 9) for y in range(-8, 9)])  # rays through vertices
    for vertices, count in zip(polygons, counts):
        polygon = vertices[:count]
        expected = shapely.covers(shapely.Polygon(polygon), shapely.points(points))
        np.testing.assert_array_equal(point_in_polygon(points, polygon), expected)


def test_point_in_polygon_non_convex_hand_cases() -> None:
    comb = [(0, 0), (4, 0), (4, 3), (3, 3), (3, 1), (1, 1), (1, 3), (0, 3)]  # a U shape
    points = [(2, 2), (0.5, 2), (2, 1), (3, 3), (2, 0.5), (5, 1), (2, 3)]
    np.testing.assert_array_equal(point_in_polygon(points, comb), [False, True, True, True, True, False, False])
    assert point_in_polygon((2, 1), comb).shape == ()


def test_polygons_collide_counts_tests_within_the_bound() -> None:
    square = [(0, 0), (4, 0), (4, 4), (0, 4)]
    triangle = [(1, 1), (2, 1), (1, 2)]
    crossing = polygons_collide(square, [(3, 3), (6, 3), (6, 6)])
    assert crossing.collides and crossing.segment_tests == 12 and crossing.containment_tests == 0
    nested = polygons_collide(triangle, square)  # triangle's vertex is inside the square
    assert nested.collides and nested.containment_tests == 1
    outer = polygons_collide(square, triangle)  # square's vertex is outside; the triangle's is inside
    assert outer.collides and outer.segment_tests == 12 and outer.containment_tests == 2
    apart = polygons_collide(square, [(5, 5), (6, 5), (6, 6)])
    assert not apart.collides and apart.containment_tests == 2
    touching = polygons_collide(square, [(4, 4), (5, 4), (5, 5)])
    assert touching.collides and touching.containment_tests == 0


coordinate = st.integers(-4, 4)


@settings(max_examples=300, deadline=None)
@given(st.lists(st.tuples(coordinate, coordinate), min_size=3, max_size=6), st.tuples(coordinate, coordinate))
def test_validate_simple_polygon_agrees_with_shapely_validity(vertices, offset) -> None:
    polygon = shapely.Polygon(vertices)
    repeated = any(vertices[i] == vertices[(i + 1) % len(vertices)] for i in range(len(vertices)))
    simple = shapely.is_valid(polygon) and not repeated and polygon.area > 0
    if not simple:
        with pytest.raises(InputError, match="polygon"):
            validate_simple_polygon(vertices)
        return
    checked = validate_simple_polygon(vertices)
    assert shapely.Polygon(checked).equals(polygon)
    assert shapely.Polygon(checked).exterior.is_ccw
    square = np.array([(0, 0), (2, 0), (2, 2), (0, 2)]) + np.asarray(offset)
    expected = polygon.intersects(shapely.Polygon(square))
    assert polygons_collide(vertices, square).collides == expected


@pytest.mark.parametrize(
    ("vertices", "message"),
    [
        ([(0, 0), (1, 0)], "at least 3 vertices"),
        ([(0, 0), (1, 0), (2, 0)], "zero area"),
        ([(0, 0), (1, 1), (1, 0), (0, 1)], "edges 0 and 2 intersect"),
        ([(0, 0), (2, 0), (1, 0), (1, 1)], "not simple"),
        ([(0, 0), (1, 0), (1, 0), (0, 1)], "zero-length edge"),
        ([(0, 0), (float("nan"), 0), (0, 1)], "finite"),
        ([[0, 0, 0], [1, 0, 0], [0, 1, 0]], "shape"),
    ],
)
def test_validate_simple_polygon_rejects_degenerate_input(vertices, message) -> None:
    with pytest.raises(InputError, match=f"^wheel: .*{message}"):
        validate_simple_polygon(vertices, field="wheel")


def test_batch_validation_names_the_bad_polygon_and_counts() -> None:
    good = [(0, 0), (1, 0), (0, 1), (9, 9)]
    bowtie = [(0, 0), (1, 1), (1, 0), (0, 1)]
    with pytest.raises(InputError, match=r"cars\[1\]: not simple"):
        validate_simple_polygons([good, bowtie], [3, 4], field="cars")
    with pytest.raises(InputError, match="at most 4 vertices"):
        validate_simple_polygons([good], [5], field="cars")
    with pytest.raises(InputError, match="same number of polygons"):
        polygons_collide_batch([good], [good, good], [3], [3, 3])
    with pytest.raises(InputError, match=r"q\[0\]: .*at least 3"):
        polygons_collide_batch([good], [good], [3], [2])


@pytest.mark.parametrize(
    ("points", "message"),
    [([[0, 0], [1]], "points: expected numbers"), ([1.0, 2.0, 3.0], r"shape \(\.\.\., 2\)"),
     (np.zeros((2, 2, 2)), r"shape \(2,\) or \(M, 2\)"), ([np.nan, 0.0], "finite")],
)
def test_point_in_polygon_rejects_bad_points(points, message) -> None:
    with pytest.raises(InputError, match=message):
        point_in_polygon(points, [(0, 0), (1, 0), (0, 1)])


def _brute_first_crossing(polygon: np.ndarray) -> tuple[int, int] | None:
    """The first crossing edge pair (i, j), j >= i + 2, in row order, testing every pair with shapely."""
    k = len(polygon)
    for i in range(k):
        for j in range(i + 2, k):
            if i == 0 and j == k - 1:
                continue
            first = shapely.LineString([polygon[i], polygon[(i + 1) % k]])
            if first.intersects(shapely.LineString([polygon[j], polygon[(j + 1) % k]])):
                return i, j
    return None


def test_blocked_pair_tests_find_what_testing_every_pair_finds(monkeypatch: pytest.MonkeyPatch) -> None:
    import motionlab.geometry.polygons as polygons

    monkeypatch.setattr(polygons, "PAIR_BLOCK", 7)  # many small blocks, so crossings fall in different blocks
    rng = np.random.default_rng(3)
    batch = rng.uniform(0.0, 10.0, size=(6, 9, 2))  # random 9-gons: most self-intersect somewhere
    expected = [(n, _brute_first_crossing(p)) for n, p in enumerate(batch)]
    first = next((n, pair) for n, pair in expected if pair is not None)
    with pytest.raises(InputError, match=rf"^polygons\[{first[0]}\]: not simple: edges {first[1][0]} and {first[1][1]} intersect$"):
        validate_simple_polygons(batch)
    i, j = np.concatenate([np.stack(b) for b in polygons._edge_pair_blocks(9, 3)], axis=1)
    reference = np.triu_indices(9, 2)
    assert np.array_equal(i, reference[0]) and np.array_equal(j, reference[1])


def test_a_ring_closed_by_hand_is_named_as_such() -> None:
    """shapely's exterior coordinates repeat the first vertex at the end; passed as they are, the message says so."""
    closed = np.asarray(shapely.Polygon([(0, 0), (4, 0), (4, 3), (2, 1.2), (0, 3)]).exterior.coords)
    with pytest.raises(InputError) as error:
        validate_simple_polygon(closed, "robot")
    assert str(error.value) == "robot: the last vertex repeats the first, [0.0, 0.0]; expected each vertex once (rings close themselves)"
    ccw = validate_simple_polygon(closed[:-1], "robot")
    assert shapely.Polygon(ccw).area == pytest.approx(shapely.Polygon(closed).area)
