"""OBB separating-axis overlap and point distance against fcl, shapely and hand-computed cases."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st

from motionlab.geometry.fcl_shapes import fcl_collide
from motionlab.geometry.obb import (
    as_boxes,
    box_corners,
    box_distance,
    boxes_from_shapes,
    obb_overlap,
    place_boxes,
    point_box_distance,
    shapes_from_boxes,
)
from motionlab.geometry.shapes import OrientedBox, Pose2
from motionlab.geometry.errors import InputError


def random_boxes(rng: np.random.Generator, n: int) -> np.ndarray:
    return np.column_stack(
        [
            rng.uniform(-2, 2, n),
            rng.uniform(-2, 2, n),
            rng.uniform(0.05, 1.5, n),
            rng.uniform(0.05, 1.5, n),
            rng.uniform(-math.pi, math.pi, n),
        ]
    )


def shapely_box(row: np.ndarray) -> shapely.Polygon:
    return shapely.Polygon(shapes_from_boxes(row[None])[0].vertices())


def test_overlap_matches_fcl_on_random_pairs() -> None:
    rng = np.random.default_rng(7)
    a, b = random_boxes(rng, 3000), random_boxes(rng, 3000)
    sat = obb_overlap(a, b)
    oracle = np.array([fcl_collide(x, y) for x, y in zip(shapes_from_boxes(a), shapes_from_boxes(b))])
    assert 0.2 < sat.mean() < 0.8  # both outcomes well represented
    np.testing.assert_array_equal(sat, oracle)


box_rows = st.tuples(
    st.floats(-3, 3), st.floats(-3, 3), st.floats(0.05, 2), st.floats(0.05, 2), st.floats(-4, 4)
).map(np.array)


@settings(max_examples=300, deadline=None)
@given(box_rows, box_rows)
def test_overlap_matches_shapely_away_from_contact(a: np.ndarray, b: np.ndarray) -> None:
    pa, pb = shapely_box(a), shapely_box(b)
    if pa.distance(pb) < 1e-9 and pa.intersection(pb).area < 1e-9:
        return  # touching within rounding: either answer is acceptable
    assert bool(obb_overlap(a, b)) == pa.intersects(pb)
    assert bool(obb_overlap(a, b)) == bool(obb_overlap(b, a))


@pytest.mark.parametrize(
    ("b", "expected"),
    [
        ((2.0, 0.0, 1.0, 1.0, 0.0), True),  # faces touch exactly: closed boxes overlap
        ((2.001, 0.0, 1.0, 1.0, 0.0), False),
        ((1.0 + math.sqrt(2) - 1e-9, 0.0, 1.0, 1.0, math.pi / 4), True),  # corner reaches the face
        ((1.0 + math.sqrt(2) + 1e-9, 0.0, 1.0, 1.0, math.pi / 4), False),
        ((0.0, 0.0, 5.0, 0.1, 1.0), True),  # crossing bars, no corner inside the other box
    ],
)
def test_overlap_hand_computed(b: tuple[float, ...], expected: bool) -> None:
    unit = np.array([0.0, 0.0, 1.0, 1.0, 0.0])
    assert bool(obb_overlap(unit, np.array(b))) is expected


def test_overlap_broadcasts() -> None:
    rng = np.random.default_rng(3)
    a, b = random_boxes(rng, 6), random_boxes(rng, 4)
    grid = obb_overlap(a[:, None, :], b[None, :, :])
    assert grid.shape == (6, 4)
    for i in range(6):
        for j in range(4):
            assert grid[i, j] == obb_overlap(a[i], b[j])


@settings(max_examples=200, deadline=None)
@given(box_rows, st.floats(-4, 4), st.floats(-4, 4))
def test_point_distance_matches_shapely(box: np.ndarray, x: float, y: float) -> None:
    expected = shapely_box(box).distance(shapely.Point(x, y))
    assert point_box_distance(np.array([x, y]), box) == pytest.approx(expected, abs=1e-9)


def test_box_corners_are_the_shape_vertices() -> None:
    rows = random_boxes(np.random.default_rng(3), 20)
    for row, corners in zip(rows, box_corners(rows)):
        np.testing.assert_allclose(corners, shapes_from_boxes(row[None])[0].vertices(), atol=1e-12)


@settings(max_examples=300, deadline=None)
@given(box_rows, box_rows)
def test_box_distance_matches_shapely(a: np.ndarray, b: np.ndarray) -> None:
    expected = shapely_box(a).distance(shapely_box(b))
    assert box_distance(a, b) == pytest.approx(expected, abs=1e-9)


def test_box_distance_broadcasts_and_is_zero_on_overlap() -> None:
    rng = np.random.default_rng(11)
    a, b = random_boxes(rng, 5), random_boxes(rng, 4)
    grid = box_distance(a[:, None, :], b[None, :, :])
    assert grid.shape == (5, 4)
    expected = [[shapely_box(x).distance(shapely_box(y)) for y in b] for x in a]
    np.testing.assert_allclose(grid, expected, atol=1e-9)
    np.testing.assert_array_equal(grid == 0.0, obb_overlap(a[:, None, :], b[None, :, :]))


def test_place_boxes_matches_pose_composition() -> None:
    local = np.array([[1.0, 0.5, 0.3, 0.2, 0.4]])
    placed = place_boxes(local, np.array([2.0, -1.0]), np.array(math.pi / 2))[0]
    np.testing.assert_allclose(placed, [2.0 - 0.5, -1.0 + 1.0, 0.3, 0.2, math.pi / 2 + 0.4], atol=1e-12)


def test_shapes_round_trip() -> None:
    boxes = [OrientedBox(0.3, 0.7, Pose2(1.0, 2.0, 0.5)), OrientedBox(1.0, 0.1, Pose2(-1.0, 0.0, -2.0))]
    assert shapes_from_boxes(boxes_from_shapes(boxes)) == boxes


@pytest.mark.parametrize(
    ("boxes", "message"),
    [
        ([1.0, 2.0, 3.0], r"shape \(\.\.\., 5\)"),
        ([0.0, 0.0, 1.0, float("nan"), 0.0], r"^boxes: expected finite numbers, found NaN or inf \(nan at index 3\)$"),
        ([[0.0, 0.0, 1.0, 1.0, 0.0], [0.0, float("inf"), 1.0, 1.0, 0.0]], r"\(inf at index 1, 1\)$"),
        ([0.0, 0.0, True, 1.0, 0.0], "boxes: expected numbers, got a boolean"),
        ([0.0, 0.0, 0.0, 1.0, 0.0], "positive half-extents"),
        ([0.0, 0.0, 1.0, -1.0, 0.0], "positive half-extents"),
        ("abc", "expected numbers"),
    ],
)
def test_bad_boxes_rejected(boxes: object, message: str) -> None:
    with pytest.raises(InputError, match=message):
        as_boxes(boxes)  # type: ignore[arg-type]
