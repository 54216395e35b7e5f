"""Gripper forward kinematics against closed forms and frame composition."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from motionlab.geometry.obb import place_boxes
from motionlab.geometry.errors import InputError
from motionlab.robots.gripper import BOX_NAMES, GRIPPER_BOXES, GRIPPER_LOCAL, HALF_WIDTH, Gripper

ROBOT = Gripper(0.5, -0.25, 2.0, 1.5)
angles = st.tuples(*[st.floats(-2 * math.pi, 2 * math.pi)] * 3).map(np.array)


def test_fk_at_zero_is_the_stretched_chain() -> None:
    boxes = ROBOT.fk([0.0, 0.0, 0.0])
    x0, y0 = 0.5, -0.25
    expected = np.array(
        [
            [x0 + 1.0, y0, 1.0, 0.1, 0.0],  # link 1: from the base, 2.0 long
            [x0 + 2.75, y0, 0.75, 0.1, 0.0],  # link 2: from joint 2, 1.5 long
            [x0 + 3.5, y0, 0.1, 0.5, 0.0],  # palm centred on joint 3
            [x0 + 3.9, y0 + 0.4, 0.3, 0.1, 0.0],  # fingers forward from the palm's ends
            [x0 + 3.9, y0 - 0.4, 0.3, 0.1, 0.0],
        ]
    )
    np.testing.assert_allclose(boxes, expected, atol=1e-12)


def test_fk_folded_arm_closed_form() -> None:
    boxes = ROBOT.fk([math.pi / 2, math.pi / 2, -math.pi / 2])
    # link 1 points up, link 2 points left, the gripper points up again
    np.testing.assert_allclose(boxes[0, :2], [0.5, -0.25 + 1.0], atol=1e-12)
    np.testing.assert_allclose(boxes[1, :2], [0.5 - 0.75, -0.25 + 2.0], atol=1e-12)
    np.testing.assert_allclose(boxes[2, :2], [0.5 - 1.5, -0.25 + 2.0], atol=1e-12)
    np.testing.assert_allclose(boxes[3, :2], [0.5 - 1.5 - 0.4, -0.25 + 2.0 + 0.4], atol=1e-12)
    np.testing.assert_allclose(boxes[:, 4], [math.pi / 2, math.pi, math.pi / 2, math.pi / 2, math.pi / 2], atol=1e-12)


@settings(max_examples=100, deadline=None)
@given(angles)
def test_links_meet_at_the_joints(q: np.ndarray) -> None:
    boxes = ROBOT.fk(q)

    def end(box: np.ndarray, sign: float) -> np.ndarray:
        return box[:2] + sign * box[2] * np.array([math.cos(box[4]), math.sin(box[4])])

    np.testing.assert_allclose(end(boxes[0], -1), ROBOT.base, atol=1e-9)
    np.testing.assert_allclose(end(boxes[0], 1), ROBOT.joint2(q[0]), atol=1e-9)
    np.testing.assert_allclose(end(boxes[1], -1), ROBOT.joint2(q[0]), atol=1e-9)
    np.testing.assert_allclose(end(boxes[1], 1), ROBOT.joint3(q[0], q[1]), atol=1e-9)
    np.testing.assert_allclose(boxes[2, :2], ROBOT.joint3(q[0], q[1]), atol=1e-9)


def test_batched_fk_equals_single_fk() -> None:
    q = np.random.default_rng(1).uniform(-7, 7, (200, 3))
    batched = ROBOT.fk_batch(q)
    assert batched.shape == (200, len(BOX_NAMES), 5)
    for row, boxes in zip(q, batched):
        np.testing.assert_allclose(boxes, ROBOT.fk(row), atol=1e-12)


@settings(max_examples=100, deadline=None)
@given(angles)
def test_gripper_in_link1_frame_is_the_world_gripper_seen_from_link1(q: np.ndarray) -> None:
    world = ROBOT.fk(q)[GRIPPER_BOXES]
    local = ROBOT.gripper_in_link1_frame(q[1], q[2])
    np.testing.assert_allclose(place_boxes(local, ROBOT.base, q[0]), world, atol=1e-9)


def test_box_sizes_follow_the_spec() -> None:
    boxes = ROBOT.fk([0.3, 0.2, 0.1])
    assert np.all(np.min(boxes[:, 2:4], axis=1) == HALF_WIDTH)
    areas = np.prod(GRIPPER_LOCAL[:, 2:4], axis=1)
    assert np.argmax(areas) == 0  # the palm is the gripper's biggest box


def test_gripper_radius_is_the_farthest_corner() -> None:
    farthest = 0.0
    for q in np.random.default_rng(2).uniform(-7, 7, (200, 3)):
        joint3 = ROBOT.joint3(q[0], q[1])
        for shape in ROBOT.shapes(q)[GRIPPER_BOXES]:
            farthest = max(farthest, float(np.max(np.linalg.norm(shape.vertices() - joint3, axis=1))))
    assert farthest == pytest.approx(ROBOT.gripper_radius)
    assert ROBOT.gripper_radius == pytest.approx(math.hypot(0.7, 0.5))


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"length_12": 0.0}, "length_12"),
        ({"length_23": -1.0}, "length_23"),
        ({"base_x": float("nan")}, "base_x"),
        ({"base_y": float("inf")}, "base_y"),
    ],
)
def test_bad_robot_rejected(kwargs: dict[str, float], field: str) -> None:
    values = {"base_x": 0.0, "base_y": 0.0, "length_12": 1.0, "length_23": 1.0, **kwargs}
    with pytest.raises(InputError, match=field):
        Gripper(**values)


@pytest.mark.parametrize("q", [[0.0, 1.0], [0.0, float("nan"), 1.0], "abc"])
def test_bad_configuration_rejected(q: object) -> None:
    with pytest.raises(InputError, match="configuration"):
        ROBOT.fk(q)  # type: ignore[arg-type]
