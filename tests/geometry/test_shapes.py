"""Shape construction and validation."""

from __future__ import annotations

import math

import numpy as np
import pytest

from motionlab.geometry.shapes import ConvexPolygon, Disk, OrientedBox, Pose2, Rectangle
from motionlab.geometry.errors import InputError


@pytest.mark.parametrize(
    ("build", "field"),
    [
        (lambda: Disk(0.0), "disk.radius"),
        (lambda: Disk(-1.0), "disk.radius"),
        (lambda: Disk(math.nan), "disk.radius"),
        (lambda: Disk(1.0, Pose2(math.inf, 0.0)), "pose.x"),
        (lambda: Disk(1.0, pose="x"), r"disk\.pose: expected a Pose2, got str"),
        (lambda: OrientedBox(0.1, 0.2, (0.0, 0.0, 0.0)), r"box\.pose: expected a Pose2, got tuple"),
        (lambda: ConvexPolygon([[0, 0], [1, 0], [0, 1]], None), r"polygon\.pose: expected a Pose2, got NoneType"),
        (lambda: OrientedBox(0.1, 0.0), "box.half_y"),
        (lambda: Rectangle(1.0, 0.0, 0.0, 1.0), "rect"),
        (lambda: ConvexPolygon([[0, 0], [1, 0]]), "polygon"),
        (lambda: ConvexPolygon([[0, 0], [1, 0], [2, 0]]), "polygon"),
        (lambda: ConvexPolygon([[0, 0], [2, 0], [1, 0.2], [1, 2]]), "polygon"),
        (lambda: ConvexPolygon([[0, 0], [1, math.nan], [0, 1]]), "polygon"),
    ],
)
def test_bad_shapes_name_their_field(build, field: str) -> None:
    with pytest.raises(InputError, match=field):
        build()


def test_polygon_is_stored_counter_clockwise() -> None:
    clockwise = ConvexPolygon([[0, 0], [0, 1], [1, 0]])
    v = clockwise.local_vertices
    signed_area = 0.5 * np.sum(v[:, 0] * np.roll(v[:, 1], -1) - np.roll(v[:, 0], -1) * v[:, 1])
    assert signed_area == pytest.approx(0.5)


def test_box_vertices_follow_the_pose() -> None:
    box = OrientedBox(2.0, 1.0, Pose2(1.0, 1.0, math.pi / 2))
    expected = {(2.0, -1.0), (2.0, 3.0), (0.0, 3.0), (0.0, -1.0)}
    assert {tuple(np.round(p, 12)) for p in box.vertices()} == expected


@pytest.mark.parametrize("scale", [1e-6, 1.0, 1e6])
def test_convex_polygon_tolerances_are_relative_to_its_size(scale: float) -> None:
    triangle = scale * np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]])
    assert ConvexPolygon(triangle).vertices().shape == (3, 2)  # a tiny triangle is a triangle, not "zero area"
    flat = scale * np.array([[0.0, 0.0], [1.0, 0.0], [2.0, 1e-14]])  # collinear up to rounding at any size
    with pytest.raises(InputError, match="zero area|strictly convex"):
        ConvexPolygon(flat)
