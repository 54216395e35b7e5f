"""``meaningful_length``: one rule for the smallest size a user may give, and a bound printed as applied."""

from __future__ import annotations

import math
from decimal import Decimal

import pytest
from hypothesis import given
from hypothesis import strategies as st

from motionlab.geometry.errors import InputError
from motionlab.geometry.validation import MIN_RELATIVE_SIZE, MIN_SIZE, meaningful_length, rounded_up, smallest_size


@given(st.floats(1e-300, 1e300))
def test_rounded_up_is_the_next_three_digit_number(value: float) -> None:
    up = rounded_up(value)
    digits = Decimal(repr(up)).normalize().as_tuple().digits
    assert len(digits) <= 3
    assert up >= value * (1.0 - 1e-9)  # never below, beyond the rounding that repr(value) itself carries
    assert up <= value * (1.0 + 0.01) + 1e-300  # the first 3-digit number at or above: at most 1% more


@pytest.mark.parametrize(("extent", "floor"), [(None, MIN_SIZE), (5.0, 5.0 * MIN_RELATIVE_SIZE), (1e-6, MIN_SIZE)])
def test_the_floor_is_relative_to_the_extent_with_an_absolute_minimum(extent: float | None, floor: float) -> None:
    assert smallest_size(extent) == pytest.approx(floor)


def test_the_printed_bound_is_accepted_and_anything_below_is_refused_naming_the_field() -> None:
    extent = 0.781025  # the built-in robot's footprint diagonal
    with pytest.raises(InputError, match=r"^robot\.wheel_radius: expected a length of at least (\S+) \(1e-07 of the footprint's diagonal 0\.781025\), got 1e-300$") as caught:
        meaningful_length(1e-300, "robot.wheel_radius", extent, "the footprint's diagonal")
    printed = float(str(caught.value).split("at least ")[1].split(" ")[0])
    assert printed >= MIN_RELATIVE_SIZE * extent
    assert meaningful_length(printed, "robot.wheel_radius", extent) == printed
    with pytest.raises(InputError, match=r"^robot\.wheel_radius: "):
        meaningful_length(math.nextafter(printed, 0.0), "robot.wheel_radius", extent)


@pytest.mark.parametrize(("value", "message"), [(0.0, "expected a positive number"), (True, "expected a number"), (2e6, r"expected numbers within \+-1e6")])
def test_non_lengths_are_refused_naming_the_field(value: object, message: str) -> None:
    with pytest.raises(InputError, match=rf"^size: {message}"):
        meaningful_length(value, "size", 1.0)
