"""``finite_points``: (..., k) arrays of any leading shape, with the same messages as ``finite_array``."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pytest

from motionlab.geometry.errors import InputError

from motionlab.geometry.validation import decimal_number, finite_array, finite_float, finite_points, integer, meaningful_length


@pytest.mark.parametrize("shape", [(2,), (4, 2), (3, 5, 2)])
def test_any_leading_shape_is_accepted_without_a_copy(shape: tuple[int, ...]) -> None:
    array = np.arange(np.prod(shape), dtype=float).reshape(shape)
    assert finite_points(array, "points", 2) is array


def test_nan_message_matches_finite_array() -> None:
    value = [[1.0, 2.0], [3.0, float("nan")]]
    with pytest.raises(InputError) as fixed:
        finite_array(value, "points", (None, 2))
    with pytest.raises(InputError) as batch:
        finite_points(value, "points", 2)
    assert str(batch.value) == str(fixed.value) == "points: expected finite numbers, found NaN or inf (nan at index 1, 1)"


@pytest.mark.parametrize(
    ("value", "message"),
    [
        ([1.0, 2.0, 3.0], r"^boxes: expected an array of shape \(\.\.\., 5\), got shape \(3,\)$"),
        (7.0, r"got the number 7.0$"),
        ("abc", "boxes: expected numbers"),
        ([[1, 2, 3, 4, False]], "boxes: expected numbers, got a boolean"),
    ],
)
def test_bad_values_are_refused_naming_the_field(value: object, message: str) -> None:
    with pytest.raises(InputError, match=message):
        finite_points(value, "boxes", 5)


def test_an_integer_beyond_the_float_range_is_refused_naming_the_field() -> None:
    # TOML reads 10**400 as a Python int, which float() cannot hold
    with pytest.raises(InputError, match=r"^wheel_base: expected a finite number, got an integer of 401 digits$"):
        finite_float(10**400, "wheel_base")
    with pytest.raises(InputError, match=r"^workspace: expected finite numbers, got an integer beyond the float range"):
        finite_array([0, 0, 10**400, 1], "workspace", (4,))


@pytest.mark.parametrize(
    ("check", "message"),
    [
        (lambda: finite_float(True, "wheel_base"), "wheel_base: expected a number, got the boolean true"),
        (lambda: meaningful_length(False, "radius"), "radius: expected a number, got the boolean false"),
        (lambda: finite_float("0.2", "wheel_radius"), "wheel_radius: expected a number, got the string '0.2'"),
        (lambda: integer(True, "disks"), "disks: expected a positive integer, got the boolean true"),
        (lambda: integer(2.0, "disks"), "disks: expected a positive integer, got the number 2.0"),
        (lambda: integer(0, "disks"), "disks: expected a positive integer, got 0"),
    ],
)
def test_a_value_of_the_wrong_kind_is_named_as_a_file_would_write_it(check: Callable[[], object], message: str) -> None:
    # TOML and JSON write true/false: Python's repr (True) would name a value the user never wrote
    with pytest.raises(InputError) as refused:
        check()
    assert str(refused.value) == message


@pytest.mark.parametrize("text", ["\u0662.63", "\uff12.63", "1e\u0663"])
def test_plain_decimals_are_ascii_digits_only(text: str) -> None:
    # Python's float() and regex \d read Arabic-Indic and full-width digits; the file formats promise plain decimals
    with pytest.raises(InputError, match="^x: expected a decimal number, got"):
        decimal_number(text, "x")
    assert decimal_number("2.63", "x") == 2.63
