"""Robot sizes below ``MIN_RELATIVE_SIZE`` of the body they belong to are refused, naming the field and the bound."""

from __future__ import annotations

import math

import numpy as np
import pytest

from motionlab.geometry.errors import InputError
from motionlab.geometry.validation import MIN_RELATIVE_SIZE
from motionlab.robots.diff_drive import DiffDrive
from motionlab.robots.gripper import PALM_HALF_LENGTH, Gripper
from motionlab.robots.pr_arm import PRArm

FOOTPRINT = np.array([[-0.25, -0.25], [0.3, -0.25], [0.35, 0.0], [0.3, 0.25], [-0.25, 0.25]])
DIAGONAL = math.hypot(0.6, 0.5)  # of the footprint's bounding box, by hand


def _bound(error: pytest.ExceptionInfo[InputError]) -> float:
    """The smallest accepted value an error names."""
    return float(str(error.value).split("at least ")[1].split(" ")[0])


@pytest.mark.parametrize("field", ["wheel_radius", "wheel_base"])
def test_a_wheel_size_of_1e300_is_refused_and_the_named_bound_is_usable(field: str) -> None:
    sizes = {"wheel_base": 0.4, "wheel_radius": 0.2, field: 1e-300}
    with pytest.raises(InputError, match=rf"^robot\.{field}: expected a length of at least .* of the footprint's diagonal") as error:
        DiffDrive(footprint=FOOTPRINT, **sizes)
    bound = _bound(error)
    assert MIN_RELATIVE_SIZE * DIAGONAL <= bound <= 1.01 * MIN_RELATIVE_SIZE * DIAGONAL
    robot = DiffDrive(footprint=FOOTPRINT, **{**sizes, field: bound})
    assert getattr(robot, field) == bound


@pytest.mark.parametrize("field", ["length_12", "length_23"])
def test_a_gripper_link_below_the_palm_scale_is_refused(field: str) -> None:
    lengths = {"length_12": 2.0, "length_23": 1.5, field: 1e-300}
    with pytest.raises(InputError, match=rf"^gripper\.{field}: expected a length of at least .* of the palm's width 1\)") as error:
        Gripper(0.0, 0.0, **lengths)
    assert _bound(error) == pytest.approx(MIN_RELATIVE_SIZE * 2.0 * PALM_HALF_LENGTH, rel=0.01)


def test_a_pr_bar_below_the_rail_scale_is_refused() -> None:
    with pytest.raises(InputError, match=r"^pr_arm\.bar_length: expected a length of at least 2\.5e-06 \(1e-07 of the rail's length 25\), got 1e-300$"):
        PRArm(0.0, 25.0, 1e-300)
    assert PRArm(0.0, 25.0, 2.5e-6).bar_length == 2.5e-6
