"""Line and segment intersection against closed forms, hand-made cases and shapely."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from hypothesis import given
from hypothesis import strategies as st

from motionlab.geometry.segments import DIRECTION_FLOOR, line_intersection, segments_collide, segments_collide_batch
from motionlab.geometry.errors import InputError


def _cross(p: np.ndarray, q: np.ndarray) -> float:
    return float(p[0] * q[1] - p[1] * q[0])


def _random_segment_cases(rng: np.random.Generator) -> tuple[np.ndarray, ...]:
    """120,000 segment pairs (a, b, c, d), each (M, 2): general, grid, collinear and touching."""
    general = rng.uniform(-1.0, 1.0, (40_000, 4, 2))
    grid = rng.integers(0, 4, (40_000, 4, 2)).astype(float)  # many touching, collinear, overlapping
    a, b = rng.integers(-3, 4, (2, 20_000, 2)).astype(float)
    t = rng.integers(-4, 9, (2, 20_000, 1)) / 4.0  # dyadic: c, d exactly on line ab
    collinear = np.stack([a, b, a + t[0] * (b - a), a + t[1] * (b - a)], axis=1)
    a, b, d = rng.integers(-3, 4, (3, 20_000, 2)).astype(float)
    k = rng.integers(0, 5, (20_000, 1)) / 4.0  # c on segment ab, endpoints included
    touching = np.stack([a, b, a + k * (b - a), d], axis=1)
    cases = np.concatenate([general, grid, collinear, touching])
    nondegenerate = np.any(cases[:, 0] != cases[:, 1], axis=1) & np.any(cases[:, 2] != cases[:, 3], axis=1)
    cases = cases[nondegenerate]
    return cases[:, 0], cases[:, 1], cases[:, 2], cases[:, 3]


def test_segments_collide_batch_matches_shapely_on_100k_cases() -> None:
    a, b, c, d = _random_segment_cases(np.random.default_rng(7))
    assert len(a) >= 100_000
    first = shapely.linestrings(np.stack([a, b], axis=1))
    second = shapely.linestrings(np.stack([c, d], axis=1))
    expected = shapely.intersects(first, second)
    got = segments_collide_batch(a, b, c, d)
    np.testing.assert_array_equal(got, expected)
    assert 0.2 < expected.mean() < 0.8  # both outcomes are well represented


@pytest.mark.parametrize("exponent", [-560, -300, 0, 300, 560])
def test_answers_do_not_depend_on_scale(exponent: int) -> None:
    # The oracle is shapely at unit scale; scaling by a power of two changes no real-number answer. Products of
    # coordinates near 2**-560 underflow and near 2**560 overflow, unless the points are rescaled first.
    a, b, c, d = (p[:20_000] for p in _random_segment_cases(np.random.default_rng(11)))
    expected = shapely.intersects(shapely.linestrings(np.stack([a, b], axis=1)), shapely.linestrings(np.stack([c, d], axis=1)))
    scaled = [np.ldexp(p, exponent) for p in (a, b, c, d)]
    np.testing.assert_array_equal(segments_collide_batch(*scaled), expected)
    crossing = line_intersection(*[np.ldexp(p, exponent) for p in ([0.0, 0.0], [1.0, 1.0], [0.0, 1.0], [1.0, 0.0])])
    assert crossing.kind == "point" and crossing.u == crossing.v == 0.5
    np.testing.assert_array_equal(crossing.point, np.ldexp([0.5, 0.5], exponent))


@pytest.mark.parametrize(
    ("a", "b", "c", "d", "expected"),
    [
        ((0, 0), (2, 2), (0, 2), (2, 0), True),  # proper crossing
        ((0, 0), (1, 0), (1, 0), (2, 0), True),  # collinear, touching endpoints
        ((0, 0), (2, 0), (1, 0), (3, 0), True),  # collinear overlap (u, v test alone misses it)
        ((0, 0), (1, 0), (2, 0), (3, 0), False),  # collinear, disjoint
        ((0, 0), (1, 0), (0, 1), (1, 1), False),  # parallel
        ((0, 0), (2, 0), (1, 0), (1, 5), True),  # T junction: endpoint on the other segment
        ((0, 0), (1, 1), (1, 1), (2, 0), True),  # touching endpoints at an angle
        ((0, 0), (1, 0), (2, -1), (2, 1), False),  # lines cross outside segment 1 (u = 2)
    ],
)
def test_segments_collide_hand_cases(a, b, c, d, expected) -> None:
    assert segments_collide(a, b, c, d) is expected
    assert segments_collide(c, d, a, b) is expected


def test_line_intersection_reports_point_parallel_and_coincident() -> None:
    hit = line_intersection((0, 0), (2, 2), (0, 2), (2, 0))
    assert hit.kind == "point"
    np.testing.assert_allclose(hit.point, (1.0, 1.0))
    assert hit.u == pytest.approx(0.5) and hit.v == pytest.approx(0.5)
    outside = line_intersection((0, 0), (1, 0), (3, -1), (3, 1))
    assert outside.kind == "point" and outside.u == pytest.approx(3.0) and outside.v == pytest.approx(0.5)
    assert line_intersection((0, 0), (1, 1), (0, 1), (1, 2)) == line_intersection((0, 0), (1, 1), (5, 6), (6, 7))
    assert line_intersection((0, 0), (1, 1), (0, 1), (1, 2)).kind == "parallel"
    assert line_intersection((0, 0), (1, 1), (3, 3), (-2, -2)).kind == "coincident"


coordinate = st.floats(-100.0, 100.0, allow_nan=False)
point = st.tuples(coordinate, coordinate)


@given(point, point, point, point)
def test_line_intersection_point_lies_on_both_lines(a, b, c, d) -> None:
    a, b, c, d = map(np.asarray, (a, b, c, d))
    if not (np.any(a != b) and np.any(c != d)):
        return
    try:
        result = line_intersection(a, b, c, d)
    except InputError as error:  # refused only for two points of a line closer than DIRECTION_FLOOR of the coordinates
        assert "rounding decides the line's direction" in str(error)
        assert min(np.hypot(*(b - a)), np.hypot(*(d - c))) < DIRECTION_FLOOR * np.abs(np.array([a, b, c, d])).max()
        return
    if result.kind != "point":
        assert result.point is None and result.u is None and result.v is None
        return
    on_line_1 = a + result.u * (b - a)
    on_line_2 = c + result.v * (d - c)
    size = np.abs(a) + np.abs(c) + abs(result.u) * np.abs(b - a) + abs(result.v) * np.abs(d - c) + 1.0
    assert np.all(np.abs(on_line_1 - on_line_2) <= 1e-9 * size)
    np.testing.assert_allclose(result.point, on_line_1)


@given(point, point, point, point)
def test_uv_in_unit_interval_agrees_with_segments_collide(a, b, c, d) -> None:
    a, b, c, d = map(np.asarray, (a, b, c, d))
    if not (np.any(a != b) and np.any(c != d)):
        return
    try:
        result = line_intersection(a, b, c, d)
    except InputError:
        assert min(np.hypot(*(b - a)), np.hypot(*(d - c))) < DIRECTION_FLOOR * np.abs(np.array([a, b, c, d])).max()
        return
    if result.kind == "point" and abs(_cross(b - a, d - c)) > 1e-3 * np.linalg.norm(b - a) * np.linalg.norm(d - c):
        margin = 1e-9
        inside = -margin <= result.u <= 1 + margin and -margin <= result.v <= 1 + margin
        clearly_inside = margin <= result.u <= 1 - margin and margin <= result.v <= 1 - margin
        collides = segments_collide(a, b, c, d)
        assert collides <= inside and clearly_inside <= collides


def test_line_intersection_refuses_a_line_whose_points_rounding_cannot_tell_apart() -> None:
    """c and d 2.2e-313 apart made v = inf (found by hypothesis): the point was right, its parameter not."""
    with pytest.raises(InputError, match=r"^d: expected a point farther from c to define line 2: they are 2.23e-313 of"):
        line_intersection((0.0, 1.0), (1.0, 0.0), (0.0, 0.0), (0.0, 2.2250738585e-313))
    near = line_intersection((0.0, 1.0), (1.0, 0.0), (0.0, 0.0), (0.0, 1e-9))  # far above the floor: still a point
    assert near.kind == "point" and np.allclose(near.point, (0.0, 1.0)) and math.isclose(near.v, 1e9)


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (((0, 0), (0, 0), (1, 0), (1, 1)), "a = b"),
        (((0, 0), (1, 0), (float("nan"), 0), (1, 1)), "c: expected finite"),
        (((0, 0), (1, 0), (0, 1)), None),
        (((0, 0, 0), (1, 0), (0, 1), (1, 1)), "a: expected an array of shape"),
    ],
)
def test_line_intersection_rejects_bad_input(args, message) -> None:
    if len(args) != 4:
        with pytest.raises(TypeError):
            line_intersection(*args)
        return
    with pytest.raises(InputError, match=message):
        line_intersection(*args)


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (([[0, 0]], [[0, 0]], [[1, 0]], [[1, 1]]), r"^b\[0\]: expected an endpoint different from a\[0\] .*, got a\[0\] = b\[0\] = \[0\.0, 0\.0\]$"),
        (([0, 0], [1, 0], [[2, 2], [3, 3]], [[2, 2], [4, 3]]), r"^d\[0\]: expected an endpoint different from c\[0\] "),
        (([0, 0], [1, 0], [np.inf, 0], [1, 1]), "c: expected finite"),
        ((np.zeros((3, 2)), np.ones((4, 2)), np.zeros((3, 2)), np.ones((3, 2))), "do not broadcast"),
        (([0, 0, 1], [1, 0, 1], [0, 1, 1], [1, 1, 1]), r"shape \(\.\.\., 2\)"),
    ],
)
def test_segments_collide_batch_rejects_bad_input(args, message) -> None:
    with pytest.raises(InputError, match=message):
        segments_collide_batch(*args)


@pytest.mark.parametrize(("args", "message"), [
    (([0.5, 0], [0.5, 0], [0, 0], [1, 0]), "b: expected an endpoint different from a (a segment of non-zero length), got a = b = [0.5, 0.0]"),
    (([0, 0], [1, 0], [2, 2], [2, 2]), "d: expected an endpoint different from c (a segment of non-zero length), got c = d = [2.0, 2.0]"),
])
def test_a_zero_length_segment_is_named_by_its_endpoint(args, message) -> None:
    """One pair of points names the repeated endpoint itself (the message used to read ``segment ()``)."""
    with pytest.raises(InputError) as error:
        segments_collide(*args)
    assert str(error.value) == message


def test_segments_collide_batch_broadcasts_one_against_many() -> None:
    c = np.array([[0.5, -1.0], [5.0, -1.0], [1.0, 0.0]])
    d = np.array([[0.5, 1.0], [5.0, 1.0], [1.0, 2.0]])
    np.testing.assert_array_equal(segments_collide_batch([0, 0], [1, 0], c, d), [True, False, True])


@pytest.mark.parametrize(
    ("args", "message"),
    [
        ((np.zeros((3, 2)), np.ones((3, 2)), [[0, 0], [1, 1], [2, float("nan")]], np.ones((3, 2))),
         r"^c: expected finite numbers, found NaN or inf \(nan at index 2, 1\)$"),
        (((0, 0), (1, 0, 2), (0, 1), (1, 1)), r"^b: expected an array of shape \(\.\.\., 2\), got shape \(3,\)$"),
        ((0.0, (1, 0), (0, 1), (1, 1)), r"^a: expected an array of shape \(\.\.\., 2\), got the number 0.0$"),
    ],
)
def test_batch_rejects_bad_points_naming_the_index(args, message) -> None:
    with pytest.raises(InputError, match=message):
        segments_collide_batch(*args)
