"""PR arm kinematics against hand-computed closed forms, and its input checks."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from motionlab.geometry.errors import InputError
from motionlab.robots.pr_arm import PRArm


def test_default_limits_match_the_exercise() -> None:
    arm = PRArm()
    assert (arm.x_min, arm.x_max, arm.bar_length) == (0.0, 25.0, 10.0)
    np.testing.assert_allclose(arm.low, [0.0, -math.pi])
    np.testing.assert_allclose(arm.high, [25.0, math.pi])


@pytest.mark.parametrize(
    ("q", "tip"),
    [((0.0, 0.0), (10.0, 0.0)), ((5.0, math.pi / 2), (5.0, 10.0)), ((25.0, math.pi), (15.0, 0.0)), ((12.0, -math.pi / 2), (12.0, -10.0))],
)
def test_tip_by_hand(q: tuple[float, float], tip: tuple[float, float]) -> None:
    joint, end = PRArm().bar_segments(np.array(q))
    np.testing.assert_allclose(joint, [[q[0], 0.0]])
    np.testing.assert_allclose(end, [tip], atol=1e-12)


@given(st.floats(0, 25), st.floats(-10, 10), st.floats(0.1, 20), st.floats(-5, 5))
def test_bar_has_its_length_and_angle(x: float, theta: float, length: float, base_y: float) -> None:
    arm = PRArm(bar_length=length, base_y=base_y)
    joint, tip = arm.bar_segments(np.array([[x, theta]]))
    delta = tip[0] - joint[0]
    assert np.hypot(*delta) == pytest.approx(length)
    assert math.cos(math.atan2(delta[1], delta[0]) - theta) == pytest.approx(1.0)
    assert joint[0, 1] == base_y


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [({"bar_length": 0.0}, "bar_length"), ({"x_min": 5.0, "x_max": 1.0}, "x_max"), ({"base_y": float("nan")}, "base_y")],
)
def test_bad_parameters(kwargs: dict, message: str) -> None:
    with pytest.raises(InputError, match=message):
        PRArm(**kwargs)


@pytest.mark.parametrize(("q", "message"), [([[26.0, 0.0]], r"q\[0\]: expected x in \[0.0, 25.0\]"), ([[1.0, np.nan]], "finite"), ([1.0, 2.0, 3.0], "shape")])
def test_bad_configurations(q: list, message: str) -> None:
    with pytest.raises(InputError, match=message):
        PRArm().bar_segments(np.array(q))
